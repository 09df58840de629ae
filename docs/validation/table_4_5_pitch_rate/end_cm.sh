#!/usr/bin/env bash
# Fig. 4.11's equivalent from the stored member of cases/table_4_5_pitch_rate.toml: Cm at the
# end of each CPRM run (alpha = 0) against its rate q*, with the least-squares line, Cm/q* of
# each run, the damping of every pair of rates (Eq. 3.13) and the distance the body travels
# during each run (V t = Δα/(2 q*) body diameters), and each run's start-up transient.
#   bash docs/validation/table_4_5_pitch_rate/end_cm.sh   (from the repository root)
set -euo pipefail
here=docs/validation/table_4_5_pitch_rate
store=data/results/table_4_5_pitch_rate
cp "$store/derivatives.csv" "$store/cprm_Cm.csv" "$here/"
awk -F, 'NR > 1 && $3 + 0 == 0 { q[++n] = $2; c[n] = $4 }
  END {
    for (i = 1; i <= n; ++i) { sq += q[i]; sc += c[i]; sqq += q[i] * q[i]; sqc += q[i] * c[i] }
    b = (n * sqc - sq * sc) / (n * sqq - sq * sq); a = (sc - b * sq) / n
    print "q_star,Cm_end,Cm_over_q_star,lsq_line,travel_D"
    for (i = 1; i <= n; ++i)
      printf "%g,%.9g,%.6g,%.9g,%.4g\n", q[i], c[i], c[i] / q[i], a + b * q[i], (4 * atan2(1, 1) / 45) / (2 * q[i])
    printf "# least-squares slope %.4f, intercept %.5f\n", b, a > "/dev/stderr"
    for (i = 1; i <= n; ++i) for (j = i + 1; j <= n; ++j)
      printf "# pair %g/%g: Cmq + Cmalphadot %.2f\n", q[i], q[j], (c[i] - c[j]) / (q[i] - q[j]) > "/dev/stderr"
  }' "$store/cprm_Cm.csv" > "$here/end_cm.csv" 2> "$here/pairs.txt"
# The start-up transient of each run (Fig. 4.10): the largest departure of Cm from its tangent
# at the target after the impulsive start, and the last alpha where it is more than 1 % of the
# end value, with the distance travelled until then.
awk -F, 'NR > 1 { q = $2; a = $3; d = $4 - $5; d = d < 0 ? -d : d
                  if (!(q in a0)) { a0[q] = a; order[++n] = q } else if (d > big[q]) { big[q] = d; at[q] = a }
                  dev[q, ++m[q]] = d; al[q, m[q]] = a; cm[q] = $4 }
  END { for (i = 1; i <= n; ++i) { q = order[i]; thr = 0.01 * (cm[q] < 0 ? -cm[q] : cm[q]); last = a0[q]
          for (k = 1; k <= m[q]; ++k) if (dev[q, k] > thr) last = al[q, k]
          printf "# q* %g: largest departure from the tangent %.3f at alpha %.2f; beyond 1 %% of the end Cm until alpha %.3f, after %.2f D of travel\n",
                 q, big[q], at[q], last, (last - a0[q]) * 4 * atan2(1, 1) / 180 / (2 * q) } }' \
  "$store/cprm_Cm.csv" > "$here/transient.txt"
gnuplot <<GP
set datafile separator ","
set terminal pngcairo size 900,650
set output "$here/end_cm.png"
set title "Cm at alpha = 0 at the end of each CPRM run, M 1.89, level 1 (Table 4.5, Fig. 4.11)"
set xlabel "q* = qD/(2V)"
set ylabel "Cm at the end of the run"
set key top right
set grid
plot "$here/end_cm.csv" using 1:2 skip 1 with points pt 7 ps 1.5 title "computed", \
     "" using 1:4 skip 1 with lines lw 2 title "least-squares line", \
     "" using 1:(\$1 * $(awk -F, 'NR == 2 { print $3 }' "$here/end_cm.csv")) skip 1 with lines dt 2 title "slope of the slowest run (q* = 0.001)"
GP
echo "$here/end_cm.csv, end_cm.png, pairs.txt, transient.txt"
