#!/usr/bin/env bash
# Fig. 4.20's equivalent from the stored members of cases/table_4_13_pitch_damping_cg.toml:
# Cmq + Cmalphadot of the whole body, the fins and the nose and body against the CG (the
# direct runs' harmonic LSQ values at 5.5 and 8.5 D, the transferred ones elsewhere; the
# transferred value at 8.5 D as well, to show the transfer's error).
#   bash docs/validation/table_4_13_pitch_damping_cg/components.sh   (from the repository root)
set -euo pipefail
here=docs/validation/table_4_13_pitch_damping_cg
{
  echo "cg_xD,method,total,fins,nose_body,base"
  for f in data/results/table_4_13_pitch_damping_cg-cg_x*/derivative_components.csv; do
    awk -F, 'FNR > 1 && $6 == "Cmq_plus_Cmalphadot" && ($7 == "cg_transfer" || $7 == "harmonic_lsq") {
               v[$7 "," $5] = $8; m[$7] = 1; cg = $4 }
             END { for (k in m) printf "%s,%s,%s,%s,%s,%s\n", cg, k,
                     (k "," "total") in v ? v[k ",total"] : v[k ",fins"] + v[k ",nose_body"] + v[k ",base"],
                     v[k ",fins"], v[k ",nose_body"], v[k ",base"] }' "$f"
  done | sort -t, -k1,1g -k2,2
} > "$here/components.csv"
# The curves through the run about 5.5 D (what the others are moved from) and the values moved
# to 6-8.5 D; the direct run about 8.5 D as points.
curve='!(strcol(2) eq "harmonic_lsq" && $1 > 8)'
direct='($1 > 8 && strcol(2) eq "harmonic_lsq")'
gnuplot <<GP
set datafile separator ","
set terminal pngcairo size 900,650
set output "$here/components.png"
set title "Cmq + Cm_alphadot about the CG and its shares, M 2.49, level 1 (Table 4.13, Fig. 4.20)"
set xlabel "CG [D from the nose]"
set ylabel "Cmq + Cm_alphadot [1/rad of q*]"
set key outside below
set bmargin 7
set xrange [4.8:8.7]
set grid
set termoption noenhanced
plot "$here/components.csv" using 1:($curve ? \$3 : 1/0) with linespoints pt 6 lc rgb "black" title "total, about 5.5 D and moved", \
     "" using 1:($curve ? \$4 : 1/0) with linespoints pt 4 lc rgb "#d95f02" title "fins", \
     "" using 1:($curve ? \$5 : 1/0) with linespoints pt 8 lc rgb "#1b9e77" title "nose and body", \
     "" using 1:($direct ? \$3 : 1/0) with points pt 7 ps 1.6 lc rgb "black" title "total, direct run about 8.5 D", \
     "" using 1:($direct ? \$4 : 1/0) with points pt 5 ps 1.6 lc rgb "#d95f02" title "fins, direct", \
     "" using 1:($direct ? \$5 : 1/0) with points pt 9 ps 1.6 lc rgb "#1b9e77" title "nose and body, direct"
GP
