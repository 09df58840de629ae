#!/usr/bin/python3
"""Static Basic Finner validation of the solver (issue 4, DESIGN §7 step 3).

Problem:   steady Euler solutions of the Basic Finner (CG 5.5 D), + fins:
           (a) alpha = 0, CA vs Mach 0.8, 0.9, 0.95, 1.05, 1.1, 1.2, 1.3, 1.4 (paper Table 4.1,
               Fig. 4.3);
           (b) M 2.49, CA, CN, Cm vs alpha = 0, 5, 10, 15, 20 deg (paper Table 4.2, Fig. 4.4).
Reference: shared/refdata/ca_vs_mach.csv (free-flight CX0, Dupuis & Hathaway 1997, Tables VIII,
           IX; one URANS set) and static_coefficients.csv (free-flight CN_alpha, Cm_alpha about
           5.5 D vs Mach). Table 4.2's own values are not in refdata: at M 2.49 we compare the
           small-alpha slopes with the free-flight Table IX values interpolated to M 2.49.
Expected:  CN_alpha and Cm_alpha within about 10 % of free flight at M 2.49 (linear range);
           an inviscid CA below the free-flight CX0 (no skin friction, about 0.1; the base
           pressure of an inviscid wake is not the real one), with the transonic rise.
Run:       cases/validate_static.py [--level 1] [--threads 2] [--jobs 1] [--only mach|alpha]
           (results in runs/validate_static_L<level>/, the table and plots in docs/solver_validation*)
Each point is its own case (geometry, mesh, steady solve) in its own folder; a rerun skips
the points that are up to date (the pipeline's manifests).
"""
import argparse
import csv
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFDATA = os.path.join(os.path.dirname(ROOT), "shared", "refdata")
if not os.path.isdir(REFDATA):
    REFDATA = "/work/shared/refdata"

MACH_SWEEP = [0.8, 0.9, 0.95, 1.05, 1.1, 1.2, 1.3, 1.4]
ALPHA_SWEEP = [0.0, 5.0, 10.0, 15.0, 20.0]


def case_text(name, level, mach, alpha, max_steps, diameter):
    return f"""[case]
name = "{name}"
description = "validate_static.py point: M {mach}, alpha {alpha} deg, level {level}"
[geometry]
diameter_m = {diameter}
cg_x = 5.5
[mesh]
level = {level}
[flow]
mach = {mach}
alpha_deg = {alpha}
[solver]
max_steps = {max_steps}
residual_drop = 1e-4
load_tolerance = 1e-4
print_interval = 250
output_interval = 2000
"""


def base_split(solution):
    """CA of the aft-facing wall faces (body base and fin trailing edges, S_x/|S| < -0.99:
    their area vector, out of the fluid, points forward) and of the rest, from the wall
    zone's CoefPressure in solution.cgns (VTK's CGNS reader)."""
    try:
        from vtkmodules.vtkIOCGNSReader import vtkCGNSReader
        from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
    except ImportError:
        return float("nan"), float("nan")
    r = vtkCGNSReader()
    r.SetFileName(solution)
    r.UpdateInformation()
    r.EnableAllBases()
    r.EnableAllCellArrays()
    r.Update()

    def leaves(b):
        if isinstance(b, vtkMultiBlockDataSet):
            for i in range(b.GetNumberOfBlocks()):
                yield from leaves(b.GetBlock(i))
        elif b is not None:
            yield b
    base = fore = 0.0
    for ds in leaves(r.GetOutput()):
        cp = ds.GetCellData().GetArray("CoefPressure")
        if cp is None:
            continue
        pts = ds.GetPoints()
        for c in range(ds.GetNumberOfCells()):
            ids = ds.GetCell(c).GetPointIds()
            p = [pts.GetPoint(ids.GetId(k)) for k in range(ids.GetNumberOfIds())]
            n = len(p)
            cx = [sum(q[i] for q in p) / n for i in range(3)]
            s = [0.0, 0.0, 0.0]
            for k in range(n):
                a = [p[k][i] - cx[i] for i in range(3)]
                b = [p[(k + 1) % n][i] - cx[i] for i in range(3)]
                s[0] += 0.5 * (a[1] * b[2] - a[2] * b[1])
                s[1] += 0.5 * (a[2] * b[0] - a[0] * b[2])
                s[2] += 0.5 * (a[0] * b[1] - a[1] * b[0])
            mag = math.sqrt(sum(v * v for v in s))
            contrib = cp.GetValue(c) * s[0] / (math.pi / 4)
            if mag > 0 and s[0] / mag < -0.99:
                base += contrib
            else:
                fore += contrib
    return base, fore


def last_row(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows[-1], len(rows) - 1


def run_point(exe, out_root, level, mach, alpha, max_steps, threads, diameter):
    name = f"M{mach:g}_a{alpha:g}".replace(".", "p")
    folder = os.path.join(out_root, name)
    os.makedirs(folder, exist_ok=True)
    case = os.path.join(folder, "case.toml")
    with open(case, "w") as f:
        f.write(case_text(name, level, mach, alpha, max_steps, diameter))
    log = os.path.join(folder, "solve.log")
    with open(log, "a") as f:
        r = subprocess.run([exe, "solve", case, "--out", os.path.join(folder, "run"), "--threads", str(threads)],
                           stdout=f, stderr=subprocess.STDOUT)
    forces = os.path.join(folder, "run", "steady", "forces.csv")
    if r.returncode != 0 or not os.path.exists(forces):
        return {"mach": mach, "alpha": alpha, "ok": False, "log": log}
    row, steps = last_row(forces)
    converged = None
    with open(log) as f:
        for line in f:
            if line.startswith("solve: converged") or line.startswith("solve: stopped"):
                converged = line.strip()
    out = {"mach": mach, "alpha": alpha, "ok": True, "steps": steps, "status": converged or "?"}
    for k in ("CA", "CN", "Cm", "base.CA"):
        out[k] = float(row[k])
    out["CA_aft"], out["CA_fore"] = base_split(os.path.join(folder, "run", "steady", "solution.cgns"))
    return out


def refdata_rows(name):
    with open(os.path.join(REFDATA, name)) as f:
        return list(csv.DictReader(f))


def table_ix(quantity):
    pts = []
    for r in refdata_rows("static_coefficients.csv"):
        if r["quantity"].startswith(quantity) and "Table IX" in r["table_fig"]:
            pts.append((float(r["mach"]), float(r["value"])))
    return sorted(pts)


def interp(pts, x):
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if x0 <= x <= x1:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    return float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--level", type=int, default=1)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--max-steps", type=int, default=8000)
    ap.add_argument("--only", choices=["mach", "alpha"])
    ap.add_argument("--points", default=None,
                    help="only these points, e.g. 1.1:0,2.49:0,2.49:10 (mach:alpha_deg)")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "release", "app", "dynstab"))
    ap.add_argument("--out", default=None)
    ap.add_argument("--docs", default=os.path.join(ROOT, "docs"))
    a = ap.parse_args()
    out_root = a.out or os.path.join(ROOT, "runs", f"validate_static_L{a.level}")
    os.makedirs(out_root, exist_ok=True)
    if not os.path.exists(a.exe):
        sys.exit(f"validate_static.py: no dynstab executable at {a.exe} (build it, or pass --exe)")

    mach_pts, alpha_pts = [], []
    if a.points:
        for item in a.points.split(","):
            m, al = (float(v) for v in item.split(":"))
            p = run_point(a.exe, out_root, a.level, m, al, a.max_steps, a.threads, 0.04572 if m > 2 else 0.030)
            (alpha_pts if m == 2.49 else mach_pts).append(p)
            print(p, flush=True)
    if a.only != "alpha" and not a.points:
        for m in MACH_SWEEP:
            mach_pts.append(run_point(a.exe, out_root, a.level, m, 0.0, a.max_steps, a.threads, 0.030))
            print(mach_pts[-1], flush=True)
    if a.only != "mach" and not a.points:
        for al in ALPHA_SWEEP:
            alpha_pts.append(run_point(a.exe, out_root, a.level, 2.49, al, a.max_steps, a.threads, 0.04572))
            print(alpha_pts[-1], flush=True)

    # Results table (CSV) and plots.
    res_csv = os.path.join(a.docs, f"solver_validation_L{a.level}.csv")
    with open(res_csv, "w") as f:
        w = csv.writer(f)
        w.writerow(["mach", "alpha_deg", "CA", "CN", "Cm", "CA_base_patch", "CA_aft_faces", "CA_forebody",
                    "steps", "status"])
        for p in mach_pts + alpha_pts:
            if p["ok"]:
                w.writerow([p["mach"], p["alpha"], f"{p['CA']:.5f}", f"{p['CN']:.5f}", f"{p['Cm']:.5f}",
                            f"{p['base.CA']:.5f}", f"{p['CA_aft']:.5f}", f"{p['CA_fore']:.5f}", p["steps"],
                            p["status"]])
    print("wrote", res_csv)

    lines = []
    a5s = [p for p in alpha_pts if p["ok"] and p["alpha"] == 5.0]
    if a5s:
        a5 = a5s[0]
        cna = a5["CN"] / math.radians(a5["alpha"])
        cma = a5["Cm"] / math.radians(a5["alpha"])
        cna_ref = interp(table_ix("CN_alpha"), 2.49)
        cma_ref = interp(table_ix("Cm_alpha"), 2.49)
        lines.append(f"M 2.49, level {a.level}: CN_alpha {cna:.3f} /rad (free flight, Table IX interpolated: "
                     f"{cna_ref:.3f}, {100 * (cna / cna_ref - 1):+.1f} %); Cm_alpha {cma:.3f} /rad "
                     f"(free flight {cma_ref:.3f}, {100 * (cma / cma_ref - 1):+.1f} %)")
    for l in lines:
        print(l)
    with open(os.path.join(a.docs, f"solver_validation_L{a.level}.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")

    # Plots (gnuplot): CA vs Mach with free flight; CN, Cm vs alpha.
    ff = [(float(r["mach"]), float(r["value"])) for r in refdata_rows("ca_vs_mach.csv")
          if r["quantity"].startswith("CX0") and r["kind"] == "experiment_free_flight"]
    dat = os.path.join(out_root, "ref_ca.dat")
    with open(dat, "w") as f:
        for m, v in sorted(ff):
            f.write(f"{m} {v}\n")
    ours = os.path.join(out_root, "ca.dat")
    with open(ours, "w") as f:
        for p in mach_pts + [q for q in alpha_pts if q["alpha"] == 0.0]:
            if p["ok"]:
                f.write(f"{p['mach']} {p['CA']} {p['base.CA']} {p['CA_fore']} {p['CA_aft']}\n")
    al = os.path.join(out_root, "alpha.dat")
    with open(al, "w") as f:
        for p in alpha_pts:
            if p["ok"]:
                f.write(f"{p['alpha']} {p['CA']} {p['CN']} {p['Cm']}\n")
    png1 = os.path.join(a.docs, f"solver_validation_ca_mach_L{a.level}.png")
    png2 = os.path.join(a.docs, f"solver_validation_alpha_L{a.level}.png")
    cna_ref = interp(table_ix("CN_alpha"), 2.49)
    cma_ref = interp(table_ix("Cm_alpha"), 2.49)
    script = f"""set terminal pngcairo size 900,600 font ",11" noenhanced
set output "{png1}"
set title "Basic Finner, alpha = 0: axial force (dynstab Euler, level {a.level})"
set xlabel "Mach"; set ylabel "CA"; set grid; set key top right; set xrange [0.6:3.2]
plot "{dat}" u 1:2 w p pt 7 ps 1.2 t "free flight CX0 (Dupuis and Hathaway 1997, incl. friction)", \\
     "{ours}" u 1:2 w lp pt 5 lw 2 t "dynstab CA (Euler)", \\
     "{ours}" u 1:4 w lp pt 4 dt 2 t "dynstab forebody (all but aft-facing faces)", \\
     "{ours}" u 1:5 w lp pt 6 dt 3 t "dynstab aft-facing faces (base, fin trailing edges)"
set output "{png2}"
set title "Basic Finner, M 2.49: static coefficients about 5.5 D (dynstab Euler, level {a.level})"
set xlabel "alpha [deg]"; set ylabel "coefficient"; set key bottom left; set autoscale x; set xrange [0:20]
plot "{al}" u 1:3 w lp pt 5 lw 2 t "CN", "{al}" u 1:4 w lp pt 7 lw 2 t "Cm", "{al}" u 1:2 w lp pt 9 t "CA", \\
     {cna_ref}*x*pi/180 dt 2 lc 1 t "CN_alpha alpha, free flight (Table IX at M 2.49)", \\
     {cma_ref}*x*pi/180 dt 2 lc 2 t "Cm_alpha alpha, free flight"
"""
    try:
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
        print("wrote", png1, png2)
    except (OSError, subprocess.CalledProcessError) as e:
        print("gnuplot failed:", e)


if __name__ == "__main__":
    main()
