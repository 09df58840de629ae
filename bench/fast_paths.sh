#!/bin/sh
# Reproduces docs/fast_paths.md's benchmark table (issue 7 "Performance"):
#   bench/fast_paths.sh BUILD_DIR [0|1|all]
# Level 0: every method in full (explicit included). Level 1: the fast paths in full, the
# explicit runs cut after EXPLICIT_STEPS steps (their wall/CPU time to the end of the motion
# extrapolated from the time per step; the bench marks them "extrap.").
# One thread, passive OpenMP waits, nice 5 (the machine is shared); logs to docs/fast_paths/.
set -eu
build=${1:?usage: bench/fast_paths.sh BUILD_DIR [0|1|all]}
which=${2:-all}
root=$(cd "$(dirname "$0")/.." && pwd)
bench="$build/bench/bench_implicit"
out="$root/docs/fast_paths"
mkdir -p "$out"
export OMP_WAIT_POLICY=passive
run() {  # run LOG ARGS..
  log=$1; shift
  { echo "# $(date -u +%FT%TZ) $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"
    echo "# OMP_WAIT_POLICY=passive nice -n 5 bench_implicit $*"; } | tee "$out/$log"
  nice -n 5 "$bench" "$@" 2>&1 | tee -a "$out/$log"
}
if [ "$which" = 0 ] || [ "$which" = all ]; then
  run level0.log --level 0 --threads 1
fi
if [ "$which" = 1 ] || [ "$which" = all ]; then
  run level1.log --level 1 --threads 1 --explicit-max-steps "${EXPLICIT_STEPS:-200}" \
    ${LEVEL1_ARGS:-}
fi
