#!/usr/bin/env bash
# dynstab's own commands on 1 and 2 MPI processes against 1 and 2 OpenMP threads, side by
# side on this machine, from the same mesh:
#  1. the steady solve (LU-SGS to its default tolerances: density residual down 1e-3 and the
#     loads steady to 1e-4 over 20 iterations) at M 2.49, α 5° on level LEVEL: one process of
#     one thread, one process of two threads, `mpirun -n 2` of one thread each (block Jacobi
#     across the processes: the iterations may differ); wall time of the solve and iterations;
#  2. the default case (cases/quickstart.toml at level LEVEL: steady, time-spectral pitch,
#     rotating-frame roll): `dynstab run -j 2` (two threads) against `mpirun -n 2 dynstab run`
#     (two processes of one thread) and `mpirun -n 2 dynstab run -j 2` (two groups of one);
#     wall time of the solve tasks and the largest difference between the derivatives tables.
#   bench/mpi_pipeline.sh [LEVEL]      (default 1; level 1 takes about 15 minutes here)
# Raw output to bench/results/mpi_pipeline_level<L>.txt. Run it on an idle machine.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
level=${1:-1}
dynstab=${DYNSTAB:-$here/build/release/app/dynstab}
out=$here/bench/results/mpi_pipeline_level$level.txt
work=$(mktemp -d /tmp/dynstab_mpi_bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
mpi=(mpirun -n 2 --oversubscribe --bind-to none)

# The wall seconds a task's manifest records.
wall() { sed -n 's/.*"wall_s": *\([0-9.e+-]*\).*/\1/p' "$1"; }

sed -e "s/^level = 1/level = $level/" "$here/cases/quickstart.toml" > "$work/quickstart.toml"
cat > "$work/steady.toml" <<CASE
[case]
name = "steady"
[geometry]
diameter_m = 0.03
cg_x = 5.5
[mesh]
level = $level
[flow]
mach = 2.49
alpha_deg = 5.0
CASE
"$dynstab" mesh "$work/steady.toml" --out "$work/mesh" > "$work/mesh.log" 2>&1
"$dynstab" mesh "$work/quickstart.toml" --out "$work/qmesh" > "$work/qmesh.log" 2>&1
{
  echo "# bench/mpi_pipeline.sh $level on $(nproc --all) cores ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)), $(date -u +%Y-%m-%dT%H:%MZ)"
  echo "## 1. steady solve, level $level, M 2.49, alpha 5 deg (LU-SGS, default tolerances)"
  echo "| run | iterations | solve wall s | CN | Cm |"
  echo "| --- | --- | --- | --- | --- |"
  for run in "1 process, 1 thread" "1 process, 2 threads" "2 processes, 1 thread each"; do
    d="$work/steady_${run// /_}"
    cp -r "$work/mesh" "$d"
    case $run in
      "1 process, 1 thread") "$dynstab" solve "$work/steady.toml" --out "$d" --threads 1 > "$d.log" 2>&1 ;;
      "1 process, 2 threads") "$dynstab" solve "$work/steady.toml" --out "$d" --threads 2 > "$d.log" 2>&1 ;;
      *) "${mpi[@]}" "$dynstab" solve "$work/steady.toml" --out "$d" --threads 1 > "$d.log" 2>&1 ;;
    esac
    line=$(grep "solve: converged after step\|solve: stopped after step" "$d.log" | tail -1)
    its=$(echo "$line" | sed -n 's/.*after step \([0-9]*\).*/\1/p')
    cn=$(echo "$line" | sed -n 's/.* CN \([-0-9.]*\).*/\1/p')
    cm=$(echo "$line" | sed -n 's/.* Cm \([-0-9.]*\);.*/\1/p')
    echo "| $run | $its | $(wall "$d/steady/steady.manifest.json") | $cn | $cm |"
  done
  echo "## 2. the default case at level $level (cases/quickstart.toml): solve tasks' wall s"
  echo "| run | steady | motion harmonic_pitch | motion crrm | whole run s |"
  echo "| --- | --- | --- | --- | --- |"
  for run in "-j 2 (threads)" "mpirun -n 2" "mpirun -n 2 -j 2"; do
    d="$work/q_${run//[ ()]/_}"
    cp -r "$work/qmesh" "$d"
    start=$(date +%s.%N)
    case $run in
      "-j 2 (threads)") "$dynstab" run "$work/quickstart.toml" --out "$d" -j 2 --threads 2 > "$d.log" 2>&1 ;;
      "mpirun -n 2") "${mpi[@]}" "$dynstab" run "$work/quickstart.toml" --out "$d" --threads 1 > "$d.log" 2>&1 ;;
      *) "${mpi[@]}" "$dynstab" run "$work/quickstart.toml" --out "$d" -j 2 --threads 1 > "$d.log" 2>&1 ;;
    esac
    end=$(date +%s.%N)
    echo "| $run | $(wall "$d/steady/steady.manifest.json") | $(wall "$d/motion_harmonic_pitch/motion.manifest.json") | $(wall "$d/motion_crrm/motion.manifest.json") | $(echo "$end - $start" | bc) |"
  done
  echo "## largest difference of the tables from the -j 2 (threads) run"
  for run in "mpirun_-n_2" "mpirun_-n_2_-j_2"; do
    awk -F, -v run="$run" 'NR == FNR { if (FNR > 1) ref[$5 "," $6] = $7; next }
      FNR > 1 { k = $5 "," $6; d = $7 - ref[k]; if (d < 0) d = -d; a = ref[k]; if (a < 0) a = -a
                if (a > 1e-3 && d / a > worst) { worst = d / a; at = k } }
      END { printf "%s: %.2e relative (%s), quantities above 1e-3 in magnitude\n", run, worst, at }' \
      "$work/q_-j_2__threads_/derivatives.csv" "$work/q_$run/derivatives.csv"
  done
  grep -h "Cmq_plus_Cmalphadot.*harmonic_fourier\|^Clp\|Clp  " "$work/q_-j_2__threads_.log" | head -2
} | tee "$out.tmp"
mv "$out.tmp" "$out"
