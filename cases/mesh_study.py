#!/usr/bin/python3
"""Table of a mesh study: reads every mesh_quality.json under a folder (one per level, as
`dynstab mesh cases/mesh_study.toml` writes them) and prints a Markdown table of the cell
counts, quality and the errors of the fluid volume and wall patch areas against the
geometry stage (geometry.json) and the analytic domain.

Usage: cases/mesh_study.py runs/mesh_study
"""
import glob
import json
import os
import sys


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    rows = []
    for path in glob.glob(os.path.join(sys.argv[1], "**", "mesh_quality.json"), recursive=True):
        with open(path) as f:
            rows.append(json.load(f))
    if not rows:
        sys.exit(f"no mesh_quality.json under {sys.argv[1]}")
    rows.sort(key=lambda q: q["mesher"]["level"])
    walls = [n for n, a in rows[0]["mesher"]["patch_area"].items() if "geometry" in a]
    print("| level | cells | hexa / penta | azimuthal | min volume | min scaled Jacobian | max non-orth. | "
          "max skewness | max aspect | max growth (volume) | max line growth | generation s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for q in rows:
        m = q["mesher"]
        print(f"| {m['level']} | {q['n_cells']} | {q['n_hexa']} / {q['n_penta']} | {m['azimuthal_cells']} | "
              f"{q['min_volume']:.2e} | {q['min_scaled_jacobian']:.3f} | {q['max_non_orthogonality_deg']:.1f}° | "
              f"{q['max_skewness']:.2f} | {q['max_aspect_ratio']:.0f} | {q['max_growth_ratio']:.1f} | "
              f"{m['max_line_growth']:.3f} | {m['generation_s']:.2f} |")
    print()
    print("| level | fluid volume vs domain − body | " + " | ".join(walls) + " |")
    print("|---|---|" + "---|" * len(walls))
    for q in rows:
        m = q["mesher"]
        errs = " | ".join(f"{100 * m['patch_area'][n]['relative_error']:+.3f} %" for n in walls)
        print(f"| {m['level']} | {100 * m['fluid_volume_relative_error']:+.4f} % | {errs} |")


if __name__ == "__main__":
    main()
