#!/usr/bin/env bash
# Fig. 4.18's equivalent from the stored members of cases/table_4_12_roll_damping_alpha.toml
# (as far as they are stored): Clp against alpha at M 2.49 (rotating frame at alpha = 0, dual
# time at alpha > 0), with the change from alpha = 0.
#   bash docs/validation/table_4_12_roll_damping_alpha/clp_alpha.sh   (from the repository root)
set -euo pipefail
here=docs/validation/table_4_12_roll_damping_alpha
{
  echo "alpha_deg,Clp,change_from_alpha0_pct,converged,motion_core_s"
  for f in data/results/table_4_12_roll_damping_alpha-alpha_deg*/derivatives.csv; do
    awk -F, 'FNR > 1 && $5 == "Clp" { printf "%s,%s,%s,%.0f\n", $3, $7, $11, $10 }' "$f"
  done | sort -t, -k1,1g | awk -F, '{ if (NR == 1) c0 = $2; printf "%s,%s,%.2f,%s,%s\n", $1, $2, 100 * ($2 - c0) / (c0 < 0 ? -c0 : c0), $3, $4 }'
} > "$here/clp_alpha.csv"
gnuplot <<GP
set datafile separator ","
set terminal pngcairo size 900,650
set output "$here/clp_alpha.png"
set title "Clp against alpha, M 2.49, level 1 (Table 4.12, Fig. 4.18)"
set xlabel "alpha [deg]"
set ylabel "Clp [1/rad of p* = pD/(2V)]"
set xrange [-1:21]
set yrange [-25:-10]
set grid
set key bottom right
plot "$here/clp_alpha.csv" using 1:2 skip 1 with linespoints pt 7 ps 1.5 lw 2 title "dynstab (rotating frame at 0, dual time above)", \
     -18.3 with lines dt 2 lc rgb "dark-orange" title "free flight at small yaw, M 2.375 (Dupuis and Hathaway 1997, Table IX): -18.3", \
     -20.2 with lines dt 3 lc rgb "gray40" title "wind tunnel at alpha = 0, M 2.54 (Regan 1964): -20.2"
GP
echo "$here/clp_alpha.csv, clp_alpha.png"
