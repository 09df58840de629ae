#!/usr/bin/python3
"""Static Basic Finner validation of the solver (docs/design.md §7 step 3).

Problem:   steady Euler solutions of the Basic Finner (CG 5.5 D), + fins:
           (a) alpha = 0, CA vs Mach 0.8, 0.9, 0.95, 1.05, 1.1, 1.2, 1.3, 1.4 (paper Table 4.1,
               Fig. 4.3);
           (b) M 2.49, CA, CN, Cm vs alpha = 0, 5, 10, 15, 20 deg (paper Table 4.2, Fig. 4.4).
Reference: data/reference/ca_vs_mach.csv (free-flight CX0, Dupuis & Hathaway 1997, Tables VIII,
           IX; one URANS set) and static_coefficients.csv (free-flight CN_alpha, Cm_alpha about
           5.5 D vs Mach). Table 4.2's own values are not in refdata: at M 2.49 we compare the
           small-alpha slopes with the free-flight Table IX values interpolated to M 2.49.
Expected:  CN_alpha and Cm_alpha within about 10 % of free flight at M 2.49 (linear range);
           an inviscid CA below the free-flight CX0 (no skin friction, about 0.1; the base
           pressure of an inviscid wake is not the real one), with the transonic rise.
Run:       cases/validate_static.py [--level 1] [--threads 2] [--jobs 1] [--only mach|alpha]
           (results in runs/validate_static_L<level>/, the table and plots in docs/solver_validation/)
Each point is its own case (geometry, mesh, steady solve) in its own folder; a rerun skips
the points that are up to date (the pipeline's manifests).
"""
import argparse
import csv
import json
import math
import os
import re
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REFDATA = os.path.join(ROOT, "data", "reference")

MACH_SWEEP = [0.8, 0.9, 0.95, 1.05, 1.1, 1.2, 1.3, 1.4]
ALPHA_SWEEP = [0.0, 5.0, 10.0, 15.0, 20.0]


def case_text(name, level, mach, alpha, max_steps, diameter, restart=False):
    # Implicit LU-SGS steady solve (the solver's default, README [solver]): converged when the
    # density residual has fallen by 1e-3 (on level 1 it levels off near 5e-4: the base and fin
    # wakes keep moving) and no coefficient moved by more than 1e-5 over the last 20 iterations.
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
steady_method = "implicit"
max_iterations = {max_steps}
residual_drop = 1e-3
load_tolerance = 1e-5
load_window = 20
print_interval = 10
output_interval = 1000
""" + ("restart = true\n" if restart else "")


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


def tail_band(path, n=100):
    """Mean, min and max of CA, CN, Cm over the last n iterations: for a point whose loads have
    not settled (an oscillating wake), the band the last value lies in."""
    with open(path) as f:
        rows = list(csv.DictReader(f))[-n:]
    out = {}
    for k in ("CA", "CN", "Cm"):
        v = [float(r[k]) for r in rows]
        out[k] = (sum(v) / len(v), min(v), max(v))
    return out


def solve_summary(log):
    """The solves of a point's log (a restart appends its own): the last final line ('solve:
    converged|stopped after step N (reason); ...'), the density residual ratio against the first
    solve's start (a restart measures its drop from its own start, the previous solve's last
    residual, so the ratios multiply), the last load change (max change of any coefficient over
    the last load_window iterations), seconds per iteration and the solves' wall time."""
    final, dc, per_step, wall = None, float("nan"), float("nan"), float("nan")
    cum, seg = 1.0, float("nan")
    done = re.compile(r"^\s*done steady .* in (\S+) s")
    prog = re.compile(r"^\s+step\s+(\d+)\s+res\s+(\S+)\s.*dC\s+(\S+)\s+(\S+) s/step")
    with open(log) as f:
        for line in f:
            if line.startswith("solve: converged") or line.startswith("solve: stopped"):
                final = line.strip()
                cum *= seg
            d = done.match(line)
            if d:
                wall = (0.0 if math.isnan(wall) else wall) + float(d.group(1))
            m = prog.match(line)
            if m:
                seg, dc, per_step = float(m.group(2)), float(m.group(3)), float(m.group(4))
    return final, cum, dc, per_step, wall


def run_point(exe, out_root, level, mach, alpha, max_steps, threads, diameter, restart=False, run=True):
    """One point in its own folder. restart: continue the saved steady solution for max_steps more
    iterations; run=False: only read the results already there."""
    name = f"M{mach:g}_a{alpha:g}".replace(".", "p")
    folder = os.path.join(out_root, name)
    os.makedirs(folder, exist_ok=True)
    case = os.path.join(folder, "case.toml")
    log = os.path.join(folder, "solve.log")
    timing = os.path.join(folder, "timing.json")
    t0 = time.monotonic()
    r = subprocess.CompletedProcess([], 0)
    if run:
        with open(case, "w") as f:
            f.write(case_text(name, level, mach, alpha, max_steps, diameter, restart))
        with open(log, "a") as f:
            r = subprocess.run([exe, "solve", case, "--out", os.path.join(folder, "run"), "--threads", str(threads)],
                               stdout=f, stderr=subprocess.STDOUT)
    wall = time.monotonic() - t0
    forces = os.path.join(folder, "run", "steady", "forces.csv")
    if r.returncode != 0 or not os.path.exists(forces):
        return {"mach": mach, "alpha": alpha, "ok": False, "log": log}
    row, steps = last_row(forces)
    final, res, dc, per_step, solve_wall = solve_summary(log)
    # A rerun that finds the point up to date takes a second: keep the load of the real solve.
    if wall > 30 or not os.path.exists(timing):
        with open(timing, "w") as f:
            json.dump({"wall_s": wall, "load": os.getloadavg()[0]}, f)
    with open(timing) as f:
        tj = json.load(f)
    out = {"mach": mach, "alpha": alpha, "ok": True, "steps": steps,
           # Converged: the solver said so, or (after a restart) both criteria of case_text()
           # hold against the first solve's residual.
           "converged": bool(final and final.startswith("solve: converged")) or (res <= 1e-3 and dc <= 1e-5),
           "residual_ratio": res, "load_change": dc, "s_per_iter": per_step,
           "wall_s": solve_wall if not math.isnan(solve_wall) else tj["wall_s"], "load": tj["load"],
           "status": final or "?"}
    for k in ("CA", "CN", "Cm", "base.CA"):
        out[k] = float(row[k])
    out["band"] = tail_band(forces)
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


def cx0_reference():
    """Free-flight CX0 vs Mach: Table IX group means, and below them the mean of the Table VIII
    shots at M 1.056 and 1.058."""
    rows = [r for r in refdata_rows("ca_vs_mach.csv")
            if r["quantity"].startswith("CX0") and r["kind"] == "experiment_free_flight"]
    pts = [(float(r["mach"]), float(r["value"])) for r in rows if "Table IX" in r["table_fig"]]
    low = [(float(r["mach"]), float(r["value"])) for r in rows
           if "Table VIII" in r["table_fig"] and float(r["mach"]) < min(m for m, _ in pts)]
    if low:
        pts.append((sum(m for m, _ in low) / len(low), sum(v for _, v in low) / len(low)))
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
    ap.add_argument("--max-steps", type=int, default=600)
    ap.add_argument("--only", choices=["mach", "alpha"])
    ap.add_argument("--points", default=None,
                    help="only these points, e.g. 1.1:0,2.49:0,2.49:10 (mach:alpha_deg)")
    ap.add_argument("--restart", action="store_true",
                    help="continue the --points' saved steady solutions for --max-steps more iterations")
    ap.add_argument("--report-only", action="store_true",
                    help="run nothing: tables and plots from the results already in the run folders")
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "release", "app", "dynstab"))
    ap.add_argument("--out", default=None)
    ap.add_argument("--docs", default=os.path.join(ROOT, "docs", "solver_validation"))
    a = ap.parse_args()
    out_root = a.out or os.path.join(ROOT, "runs", f"validate_static_L{a.level}")
    os.makedirs(out_root, exist_ok=True)
    if not a.report_only and not os.path.exists(a.exe):
        sys.exit(f"validate_static.py: no dynstab executable at {a.exe} (build it, or pass --exe)")

    mach_pts, alpha_pts = [], []
    if a.points:
        for item in a.points.split(","):
            m, al = (float(v) for v in item.split(":"))
            p = run_point(a.exe, out_root, a.level, m, al, a.max_steps, a.threads, 0.04572 if m > 2 else 0.030,
                          a.restart, not a.report_only)
            (alpha_pts if m == 2.49 else mach_pts).append(p)
            print(p, flush=True)
    if a.only != "alpha" and not a.points:
        for m in MACH_SWEEP:
            mach_pts.append(run_point(a.exe, out_root, a.level, m, 0.0, a.max_steps, a.threads, 0.030,
                                      run=not a.report_only))
            print(mach_pts[-1], flush=True)
    if a.only != "mach" and not a.points:
        for al in ALPHA_SWEEP:
            alpha_pts.append(run_point(a.exe, out_root, a.level, 2.49, al, a.max_steps, a.threads, 0.04572,
                                       run=not a.report_only))
            print(alpha_pts[-1], flush=True)

    # Results table (CSV) and plots.
    res_csv = os.path.join(a.docs, f"solver_validation_L{a.level}.csv")
    with open(res_csv, "w") as f:
        w = csv.writer(f)
        w.writerow(["mach", "alpha_deg", "CA", "CN", "Cm", "CA_base_patch", "CA_aft_faces", "CA_forebody",
                    "iterations", "converged", "residual_ratio", "load_change_20", "s_per_iteration", "wall_s",
                    "load_avg", "CA_mean_last100", "CA_min_last100", "CA_max_last100", "CN_min_last100",
                    "CN_max_last100", "Cm_min_last100", "Cm_max_last100", "status"])
        for p in mach_pts + alpha_pts:
            if p["ok"]:
                w.writerow([p["mach"], p["alpha"], f"{p['CA']:.5f}", f"{p['CN']:.5f}", f"{p['Cm']:.5f}",
                            f"{p['base.CA']:.5f}", f"{p['CA_aft']:.5f}", f"{p['CA_fore']:.5f}", p["steps"],
                            "yes" if p["converged"] else "no", f"{p['residual_ratio']:.3g}",
                            f"{p['load_change']:.2g}", f"{p['s_per_iter']:.3f}", f"{p['wall_s']:.0f}",
                            f"{p['load']:.1f}", f"{p['band']['CA'][0]:.5f}", f"{p['band']['CA'][1]:.5f}",
                            f"{p['band']['CA'][2]:.5f}", f"{p['band']['CN'][1]:.5f}", f"{p['band']['CN'][2]:.5f}",
                            f"{p['band']['Cm'][1]:.5f}", f"{p['band']['Cm'][2]:.5f}", p["status"]])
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
    # CA at alpha = 0 against free-flight CX0: the Table IX group means (M >= 1.077), below that
    # the Table VIII shots at M 1.056/1.058 (held to M 1.05); no free flight below M 1.05 (the
    # URANS value of refdata at M 0.95 is quoted instead).
    ffx = cx0_reference()
    urans = {float(r["mach"]): float(r["value"]) for r in refdata_rows("ca_vs_mach.csv")
             if r["kind"].startswith("cfd_urans")}
    zero = sorted([p for p in mach_pts + alpha_pts if p["ok"] and p["alpha"] == 0.0], key=lambda p: p["mach"])
    if zero:
        lines.append(f"CA at alpha 0, level {a.level}, against free-flight CX0 (incl. skin friction and real base):")
        lines.append("  M      CA       forebody  aft faces  CX0 ref               CA-CX0   converged")
        for p in zero:
            m = p["mach"]
            ref = interp(ffx, m) if m >= ffx[0][0] else (ffx[0][1] if m >= 1.05 else float("nan"))
            src = "free flight"
            if math.isnan(ref) and m in urans:
                ref, src = urans[m], "URANS"
            if math.isnan(ref):
                ref_txt, diff_txt = "  —   (no free flight)", "   —  "
            else:
                ref_txt, diff_txt = f"{ref:.3f} {src:<11s}", f"{p['CA'] - ref:+.3f}"
            lines.append(f"  {m:<5.2f}  {p['CA']:.4f}   {p['CA_fore']:.4f}    {p['CA_aft']:.4f}     "
                         f"{ref_txt} {diff_txt}   "
                         f"{'yes' if p['converged'] else 'no (dC %.1g)' % p['load_change']}")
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
    # The other mesh levels' results (docs/solver_validation/solver_validation_L<n>.csv), for the refinement trend.
    others_mach, others_alpha = [], []
    for lv in range(0, 4):
        other = os.path.join(a.docs, f"solver_validation_L{lv}.csv")
        if lv == a.level or not os.path.exists(other):
            continue
        with open(other) as f:
            rows = list(csv.DictReader(f))
        dm = os.path.join(out_root, f"ca_L{lv}.dat")
        da = os.path.join(out_root, f"alpha_L{lv}.dat")
        with open(dm, "w") as f:
            for r in sorted(rows, key=lambda r: float(r["mach"])):
                if float(r["alpha_deg"]) == 0.0:
                    f.write(f"{r['mach']} {r['CA']}\n")
        with open(da, "w") as f:
            for r in sorted(rows, key=lambda r: float(r["alpha_deg"])):
                if float(r["mach"]) == 2.49:
                    f.write(f"{r['alpha_deg']} {r['CA']} {r['CN']} {r['Cm']}\n")
        others_mach.append(f'"{dm}" u 1:2 w lp pt 12 dt 4 t "dynstab CA, level {lv}"')
        others_alpha.append(f'"{da}" u 1:3 w p pt 12 lc 1 t "CN, level {lv}", "{da}" u 1:4 w p pt 12 lc 2 '
                            f't "Cm, level {lv}", "{da}" u 1:2 w p pt 12 lc 3 t "CA, level {lv}"')
    extra_m = "".join(", \\\n     " + o for o in others_mach)
    extra_a = "".join(", \\\n     " + o for o in others_alpha)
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
     "{ours}" u 1:5 w lp pt 6 dt 3 t "dynstab aft-facing faces (base, fin trailing edges)"{extra_m}
set output "{png2}"
set title "Basic Finner, M 2.49: static coefficients about 5.5 D (dynstab Euler, level {a.level})"
set xlabel "alpha [deg]"; set ylabel "coefficient"; set key bottom left; set autoscale x; set xrange [0:20]
plot "{al}" u 1:3 w lp pt 5 lw 2 t "CN", "{al}" u 1:4 w lp pt 7 lw 2 t "Cm", "{al}" u 1:2 w lp pt 9 t "CA", \\
     {cna_ref}*x*pi/180 dt 2 lc 1 t "CN_alpha alpha, free flight (Table IX at M 2.49)", \\
     {cma_ref}*x*pi/180 dt 2 lc 2 t "Cm_alpha alpha, free flight"{extra_a}
"""
    try:
        subprocess.run(["gnuplot"], input=script, text=True, check=True)
        print("wrote", png1, png2)
    except (OSError, subprocess.CalledProcessError) as e:
        print("gnuplot failed:", e)


if __name__ == "__main__":
    main()
