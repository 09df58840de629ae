#!/usr/bin/env bash
# The cost of one Cmq + Cmα̇ by each method on level 1 (validation page, Table 4.7): runs
# cases/table_4_7_method_cost.toml (a 30-iteration time-spectral window and a 1 %-of-a-period
# explicit window of the Table 4.8 harmonic pitch, at M 0.9 and M 1.89) one Mach number at a
# time, one thread, each under /usr/bin/time, and prints each motion's steps or iterations and
# wall seconds (its manifest) and the process's CPU seconds. Not a test ("Performance").
#
#   bench/method_cost.sh [MEMBER_REGEX ...]     (default: mach0.9 mach1.89)
#
# The steady starts are linked from Table 4.8's runs when they exist under runs/ (same inputs),
# else computed first (and then counted in the process's CPU seconds: read the manifests).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DYN=${DYNSTAB:-$ROOT/build/release/app/dynstab}
cd "$ROOT"
members=("$@")
[ ${#members[@]} -gt 0 ] || members=(mach0.9 mach1.89)
for m in "${members[@]}"; do
  log=$(mktemp /tmp/dynstab_cost.XXXXXX)
  /usr/bin/time -f "process: %U s user, %S s system, %e s wall" \
    "$DYN" solve cases/table_4_7_method_cost.toml --members "${m}\$" -j 1 --threads 1 >"$log" 2>&1 || { cat "$log"; exit 1; }
  echo "== member $m"
  grep -E "explicit steps of|forces.csv \(|^process:" "$log"
  for d in runs/table_4_7_method_cost/*-"$m"/motion_*; do
    printf '%s: ' "$(basename "$d")"
    grep -hE '"wall_s"' "$d"/motion.manifest.json | tr -d ' ,\n'; echo
  done
  rm -f "$log"
done
