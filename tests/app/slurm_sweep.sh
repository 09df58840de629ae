#!/usr/bin/env bash
# `dynstab slurm` on a real Slurm: starts munge, slurmctld and slurmd on this machine with a
# one-node configuration of its own (ports and folders of its own), submits the scripts of a
# level-0 two-member Mach sweep and checks that its summary equals the one `dynstab run` makes
# alone (every column but the times and the commit), and with two MPI processes per task
# (--ranks 2) the same summary to within the solves' tolerance. Exit 77 (ctest: skipped) when Slurm or
# munge is not installed or this is not root (slurmd must run as root).
#   tests/app/slurm_sweep.sh DYNSTAB
set -euo pipefail
dynstab=$1
for p in munged slurmctld slurmd sbatch squeue; do
  command -v "$p" > /dev/null || { echo "skipped: $p not installed (scripts/setup installs slurm-wlm and munge)"; exit 77; }
done
[ "$(id -u)" -eq 0 ] || { echo "skipped: slurmd needs root"; exit 77; }

work=$(mktemp -d /tmp/dynstab_slurm.XXXXXX)
cleanup() {
  for f in slurmd slurmctld munged; do
    [ -f "$work/run/$f.pid" ] && kill "$(cat "$work/run/$f.pid")" 2> /dev/null || true
  done
  sleep 1
  rm -rf "$work"
}
trap cleanup EXIT
mkdir -p "$work"/{run,state,spool,log,case}
port=$((20000 + RANDOM % 20000))
host=$(hostname -s)
head -c 1024 /dev/urandom > "$work/run/munge.key"
chmod 400 "$work/run/munge.key"
munged -f --key-file="$work/run/munge.key" --socket="$work/run/munge.socket" --pid-file="$work/run/munged.pid" \
  --log-file="$work/log/munged.log" --seed-file="$work/run/munge.seed"
cat > "$work/slurm.conf" <<CONF
ClusterName=dynstabtest
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$port
SlurmdPort=$((port + 1))
AuthType=auth/munge
AuthInfo=socket=$work/run/munge.socket
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/run/slurmctld.pid
SlurmdPidFile=$work/run/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$work/slurm.conf
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for i in $(seq 1 30); do
  sinfo -h -o %T 2> /dev/null | grep -q idle && break
  sleep 1
done
sinfo -h -o %T | grep -q idle || { echo "slurm: the node did not come up"; cat "$work/log/"*.log; exit 1; }

cat > "$work/case/sweep.toml" <<CASE
[case]
name = "slurm_sweep"
[mesh]
level = 0
[flow]
mach = 2.0
[sweep.flow]
mach = [2.0, 2.5]
CASE
# --force is refused (every element would force it again): exit 2, nothing written.
status=0
"$dynstab" slurm "$work/case/sweep.toml" --out "$work/out" --force mesh 2> "$work/force.err" || status=$?
[ "$status" -eq 2 ] && grep -q -- "--force is not supported" "$work/force.err" && [ ! -e "$work/out/slurm" ] ||
  { echo "dynstab slurm --force: exit $status, $(cat "$work/force.err")"; exit 1; }
"$dynstab" slurm "$work/case/sweep.toml" --out "$work/out" --threads 1
ids=$("$work/out/slurm/submit.sh")
echo "submitted jobs $ids"
for i in $(seq 1 300); do
  [ -z "$(squeue -h)" ] && break
  sleep 2
done
[ -z "$(squeue -h)" ] || { echo "slurm: jobs still queued after 600 s"; squeue; exit 1; }
"$dynstab" run "$work/case/sweep.toml" --out "$work/plain" --threads 1 > "$work/plain.log"
# Every column but wall_s (13), member_wall_s, member_core_s and made_by (23-25).
strip() { cut -d, -f1-12,14-22 "$1"; }
if ! diff <(strip "$work/plain/summary.csv") <(strip "$work/out/summary.csv"); then
  echo "the summary through Slurm differs from dynstab run's"
  tail -n 5 "$work/out/slurm/logs/"*.out
  exit 1
fi
rows=$(($(wc -l < "$work/out/summary.csv") - 1))
[ "$rows" -ge 6 ] || { echo "summary has $rows rows"; exit 1; }
echo "slurm: $rows summary rows, equal to dynstab run's"

# Each solve task on two MPI processes (srun --ntasks=2 --mpi=pmix): the same summary to
# within the solves' convergence tolerance (loads steady to 1e-4 over 20 iterations for
# the steady starts: asserted 1e-3 relative plus 1e-5 on the value column).
"$dynstab" slurm "$work/case/sweep.toml" --out "$work/mpi" --threads 1 --ranks 2
grep -q -- "--ntasks=2 --mpi=pmix" "$work/mpi/slurm/wave2.sbatch" || { echo "no MPI srun in the scripts"; exit 1; }
"$work/mpi/slurm/submit.sh" > /dev/null
for i in $(seq 1 300); do
  [ -z "$(squeue -h)" ] && break
  sleep 2
done
[ -z "$(squeue -h)" ] || { echo "slurm: MPI jobs still queued after 600 s"; squeue; exit 1; }
grep -q "over 2 processes" "$work/mpi/"*/steady/steady.log ||
  { echo "the steady solves did not run over 2 processes"; tail -n 20 "$work/mpi/slurm/logs/"*.out; exit 1; }
awk -F, 'NR == FNR { if (FNR > 1) ref[$1 "," $7 "," $8] = $9; next }
         FNR > 1 { k = $1 "," $7 "," $8; n++; d = $9 - ref[k]; if (d < 0) d = -d; a = ref[k]; if (a < 0) a = -a
                   if (!(k in ref) || d > 1e-3 * a + 1e-5) { print "differs: " k " " $9 " against " ref[k]; bad = 1 } }
         END { if (n < 6) bad = 1; exit bad }' "$work/plain/summary.csv" "$work/mpi/summary.csv" ||
  { echo "the summary of the MPI tasks through Slurm differs from dynstab run's"; tail -n 5 "$work/mpi/slurm/logs/"*.out; exit 1; }
echo "slurm: the tasks on 2 MPI processes each give dynstab run's summary"
