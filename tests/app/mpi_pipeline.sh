#!/usr/bin/env bash
# `mpirun -n 2 dynstab run CASE` against `dynstab run CASE`: the level-0 Basic Finner at
# M 1.89 (implicit steady start, time-spectral harmonic pitch, rotating-frame roll; the
# default methods) on two processes gives the serial derivatives table to within the
# solves' convergence tolerance (loads steady to 1e-5 over 20 iterations: the derivatives to
# about 1e-5 relative; asserted 1e-4 relative plus 1e-5, the static side loads being zero
# to round-off), every solve converged, one set of files written by rank 0, and a second
# `mpirun` skips every task (the same plan, up to date). `-j 2` splits the two processes into
# two groups of one, the two motions running at once on them: the serial table again, with
# the files the remote group wrote in its task's manifest. `-j 3` on two processes is
# refused (exit 2) before anything runs.
#   tests/app/mpi_pipeline.sh DYNSTAB MPIEXEC
set -euo pipefail
dynstab=$1
mpiexec=$2
work=$(mktemp -d /tmp/dynstab_mpi_pipeline.XXXXXX)
trap 'rm -rf "$work"' EXIT
cat > "$work/case.toml" <<'CASE'
[case]
name = "mpi_level0"
[geometry]
diameter_m = 0.03
cg_x = 5.5
[mesh]
level = 0
[flow]
mach = 1.89
[motion.harmonic_pitch]
type = "harmonic_pitch"
amplitude_deg = 1.0
reduced_frequency = 0.1
periods = 2
[motion.crrm]
type = "constant_roll_rate"
roll_angle_deg = 90.0
rate = 0.02
CASE
export OMP_NUM_THREADS=1
"$dynstab" run "$work/case.toml" --out "$work/serial" --threads 1 > "$work/serial.log" 2>&1 ||
  { cat "$work/serial.log"; echo "FAIL: the serial run"; exit 1; }
mpi=("$mpiexec" -n 2 --oversubscribe)
set +e
"${mpi[@]}" "$dynstab" run "$work/case.toml" --out "$work/refused" -j 3 > "$work/refused.log" 2>&1
rc=$?
set -e
grep -q -- "-j 3 under mpirun with 2 processes" "$work/refused.log" || { cat "$work/refused.log"; echo "FAIL: -j 3 on 2 processes not refused"; exit 1; }
[ "$rc" -ne 0 ] && [ ! -e "$work/refused/mesh.cgns" ] || { echo "FAIL: -j 3 on 2 processes ran (exit $rc)"; exit 1; }
# The tables row by row: quantity and method, then the value (columns 5, 6, 7).
same_table() {
  awk -F, 'NR == FNR { if (FNR > 1) ref[$5 "," $6] = $7; next }
           FNR > 1 { k = $5 "," $6; n++
             if (!(k in ref)) { print "FAIL: " k " not in the serial table"; bad = 1; next }
             d = $7 - ref[k]; if (d < 0) d = -d; a = ref[k]; if (a < 0) a = -a
             printf "%-40s %16.9g serial %16.9g  (difference %.2e)\n", k, $7, ref[k], d
             if (d > 1e-4 * a + 1e-5) { print "FAIL: " k " differs"; bad = 1 } }
           END { if (n < 10) { print "FAIL: only " n " rows"; bad = 1 } exit bad }' "$1" "$2"
}

"${mpi[@]}" "$dynstab" run "$work/case.toml" --out "$work/mpi" --threads 1 > "$work/mpi.log" 2>&1 ||
  { cat "$work/mpi.log"; echo "FAIL: the run under mpirun"; exit 1; }
grep -q "MPI run: 2 processes" "$work/mpi.log" || { echo "FAIL: not an MPI run of 2 processes"; exit 1; }
grep -q "cells over 2 processes" "$work/mpi.log" || { echo "FAIL: no solve over 2 processes"; exit 1; }
for d in steady motion_harmonic_pitch motion_crrm; do
  grep -q '"converged": true' "$work/mpi/$d/convergence.json" || { echo "FAIL: $d not converged"; exit 1; }
  [ -s "$work/mpi/$d/solution.cgns" ] || { echo "FAIL: $d/solution.cgns missing"; exit 1; }
done
same_table "$work/serial/derivatives.csv" "$work/mpi/derivatives.csv"
"${mpi[@]}" "$dynstab" run "$work/case.toml" --out "$work/mpi" --threads 1 > "$work/again.log" 2>&1 ||
  { cat "$work/again.log"; echo "FAIL: the second run under mpirun"; exit 1; }
grep -q "^0 ran" "$work/again.log" || { cat "$work/again.log"; echo "FAIL: the second run reran tasks"; exit 1; }

"${mpi[@]}" "$dynstab" run "$work/case.toml" --out "$work/groups" --threads 1 -j 2 > "$work/groups.log" 2>&1 ||
  { cat "$work/groups.log"; echo "FAIL: the run under mpirun -j 2"; exit 1; }
grep -q "MPI run: 2 processes in 2 groups" "$work/groups.log" || { echo "FAIL: not two groups"; exit 1; }
same_table "$work/serial/derivatives.csv" "$work/groups/derivatives.csv"
for d in motion_harmonic_pitch motion_crrm; do
  grep -q '"residuals.csv"' "$work/groups/$d/motion.manifest.json" ||
    { echo "FAIL: $d/motion.manifest.json lacks residuals.csv"; exit 1; }
done
echo "PASS: mpirun -n 2 gives the serial derivatives, -j 2 on two groups too; a second run skips every task"
