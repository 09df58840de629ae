#!/usr/bin/env bash
# Figs. 4.14 and 4.15's equivalents: Cmq + Cmalphadot against Mach by both prescribed motions,
# from the stored members of a table's three cases (as far as they are stored):
#   the harmonic pitch on level 1 (cases/table_4_N_pitch_damping_cgNN.toml), with the change
#   from level 0 (..._level0.toml) as its bar (labelled as such: no GCI), and the CPRM
#   (..._cprm.toml); at CG 5.5 D also the free-flight values of data/reference/ (Table IX).
#   bash docs/validation/harmonic_and_cprm.sh table_4_8_pitch_damping_cg55   (from the repository root)
#   bash docs/validation/harmonic_and_cprm.sh table_4_9_pitch_damping_cg60
# Writes docs/validation/TABLE/harmonic_and_cprm.csv and .png. A Mach number whose CPRM member
# is not stored yet has an empty CPRM value (a gap in the figure).
set -euo pipefail
table=${1:?usage: harmonic_and_cprm.sh TABLE (e.g. table_4_8_pitch_damping_cg55)}
store=data/results
here=docs/validation/$table
[[ -d $here ]] || { echo "harmonic_and_cprm.sh: no folder $here" >&2; exit 1; }
ls "$store/$table"-mach*/derivatives.csv > /dev/null 2>&1 || { echo "harmonic_and_cprm.sh: no stored members of $table in $store" >&2; exit 1; }

# One line per Mach number and motion: mach,value,converged (derivatives.csv columns 2, 7, 11;
# the harmonic pitch's least-squares value, as the tables of the validation page).
pick() {
  local case=$1 method=$2
  for f in "$store/$case"-mach*/derivatives.csv; do
    [[ -f $f ]] || continue
    awk -F, -v m="$method" 'FNR > 1 && $5 == "Cmq_plus_Cmalphadot" && $6 == m { print $2 "," $7 "," $11 }' "$f"
  done
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pick "$table" harmonic_lsq | sort -t, -k1,1g > "$tmp/level1"
pick "${table}_level0" harmonic_lsq > "$tmp/level0"
pick "${table}_cprm" cprm > "$tmp/cprm"
cg=$(awk -F, 'FNR == 2 { print $4; exit }' "$store/$table"-mach*/derivatives.csv)

awk -F, -v f0="$tmp/level0" -v fc="$tmp/cprm" '
  BEGIN { while ((getline l < f0) > 0) { split(l, a, ","); v0[a[1] + 0] = a[2] }
          while ((getline l < fc) > 0) { split(l, a, ","); vc[a[1] + 0] = a[2]; cc[a[1] + 0] = a[3] } }
  { m[++n] = $1 + 0; v[n] = $2; c[n] = $3 }
  END {
    print "mach,harmonic,harmonic_converged,level0_to_1_change,cprm,cprm_converged,cprm_magnitude_vs_harmonic_pct"
    for (i = 1; i <= n; ++i) {
      k = m[i]; bar = (k in v0) ? sprintf("%.2f", v[i] - v0[k]) : ""
      if (k in vc) { cp = sprintf("%.2f", vc[k]); cpc = cc[k]; d = sprintf("%.2f", 100 * (vc[k] - v[i]) / v[i]) } else { cp = ""; cpc = ""; d = "" }
      printf "%g,%.2f,%s,%s,%s,%s,%s\n", k, v[i], c[i], bar, cp, cpc, d
    } }' "$tmp/level1" > "$tmp/table.csv"
mv "$tmp/table.csv" "$here/harmonic_and_cprm.csv"

# Free flight (Dupuis and Hathaway 1997, Table IX) where the reference data has this CG.
# (its quantity column is quoted and holds a comma: replaced before splitting)
awk -v cg="$cg" 'NR > 1 { gsub(/"[^"]*"/, "q"); split($0, f, ",")
                         if (f[3] != "" && f[3] + 0 == cg + 0 && f[7] ~ /Table IX/) print f[1] "," f[5] }' data/reference/pitch_damping.csv > "$tmp/free_flight.csv"
free_flight=""
if [[ -s $tmp/free_flight.csv ]]; then
  free_flight=", \"$tmp/free_flight.csv\" using 1:2 with points pt 6 ps 1.5 lc rgb \"dark-orange\" title \"free flight (Dupuis and Hathaway 1997, Table IX), CG $cg D\""
fi
# The not-converged marker only where a harmonic point is not converged.
not_converged=""
if awk -F, 'NR > 1 && $3 == "false" { found = 1 } END { exit !found }' "$here/harmonic_and_cprm.csv"; then
  not_converged=", \"\" using 1:(stringcolumn(3) eq \"false\" ? \$2 : NaN) skip 1 with points pt 6 ps 3 lw 2 lc rgb \"red\" title \"harmonic: not converged (solve stopped at its iteration limit)\""
fi
gnuplot <<GP
set datafile separator ","
set datafile missing ""
set terminal pngcairo size 1000,760 noenhanced
set output "$here/harmonic_and_cprm.png"
set title "Cmq + Cmalphadot against Mach, CG $cg D, level 1: harmonic pitch and CPRM ($table)"
set xlabel "Mach number M"
set ylabel "Cmq + Cmalphadot about the CG [1/rad of q* = qD/(2V)]"
set xrange [0.6:3.5]
set grid
set key outside bottom center vertical Left reverse
plot "$here/harmonic_and_cprm.csv" using 1:2:(abs(\$4)) skip 1 with yerrorlines pt 7 ps 1.2 lw 2 lc rgb "#009e73" title "harmonic pitch, k = 0.1, 1 deg (bar: the change from level 0, no GCI)"$not_converged, \
     "" using 1:5 skip 1 with linespoints pt 5 ps 1.2 lw 2 lc rgb "#0072b2" title "CPRM, 2 deg -> 0 deg (dual time)"$free_flight
GP
echo "$here/harmonic_and_cprm.csv, harmonic_and_cprm.png"
