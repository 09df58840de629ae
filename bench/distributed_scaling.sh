#!/usr/bin/env bash
# The residual with its halo exchange on 1 and then 2 MPI processes, side by side on this
# machine (one thread each): the parallel efficiency of the residual, t1 / (2 t2).
#   bench/distributed_scaling.sh [LEVEL] [ROUNDS]      (default: level 1, 20 rounds)
# Raw output to bench/results/distributed_scaling_level<L>.txt. Run it on an idle machine.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
level=${1:-1}
rounds=${2:-20}
bench=${BENCH:-$here/build/release/bench/bench_distributed}
out=$here/bench/results/distributed_scaling_level$level.txt
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
{
  echo "# bench/distributed_scaling.sh $level $rounds on $(nproc --all) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)), $(date -u +%Y-%m-%dT%H:%MZ)"
  for n in 1 2; do
    mpirun -n "$n" --oversubscribe --bind-to core "$bench" --level "$level" --evaluations "$rounds"
  done
} | tee "$out.tmp"
mv "$out.tmp" "$out"
