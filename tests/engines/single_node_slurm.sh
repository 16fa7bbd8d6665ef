#!/bin/bash
# Starts a private single-node Slurm (its own munge key and socket, state in
# a scratch folder, ports of its own), runs the command given with SLURM_CONF
# pointing at it, and stops the daemons again, whatever happens.
#   single_node_slurm.sh SCRATCH COMMAND...
# Exit 77 with the reason on stderr when the daemons cannot start here (not
# root, no Slurm installed, the node never comes up): the test skips.
set -uo pipefail
scratch=$1
shift
skip() { echo "single-node Slurm: $*" >&2; exit 77; }
for tool in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$tool" > /dev/null || skip "$tool is not installed (Debian: apt-get install slurm-wlm munge)"
done
[ "$(id -u)" -eq 0 ] || skip "slurmd must start as root to run jobs as their user"
rm -rf "$scratch" && mkdir -p "$scratch"/{munge,state,spool,log} || skip "cannot create $scratch"
chmod 700 "$scratch/munge"
mungekey -c -k "$scratch/munge/munge.key" -b 1024 2> "$scratch/log/mungekey.log" || skip "mungekey failed: $(cat "$scratch/log/mungekey.log")"
chmod 400 "$scratch/munge/munge.key"
socket=$scratch/munge/munge.socket
munged --key-file="$scratch/munge/munge.key" --socket="$socket" --pid-file="$scratch/munge/munged.pid" \
  --log-file="$scratch/log/munged.log" --seed-file="$scratch/munge/munged.seed" -f \
  || skip "munged did not start: $(tail -3 "$scratch/log/munged.log" 2>/dev/null)"
# Ports of our own, away from a real Slurm's 6817/6818 and from another run.
port=$((20000 + $$ % 20000 * 2))
node=$(hostname)
cat > "$scratch/slurm.conf" <<CONF
ClusterName=orchardtest
SlurmctldHost=$node
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$socket
CredType=cred/munge
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/slurmctld.pid
SlurmdPidFile=$scratch/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
ReturnToService=2
SchedulerType=sched/builtin
NodeName=$node CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$scratch/slurm.conf
stop() {
  for pidfile in slurmd.pid slurmctld.pid munge/munged.pid; do
    [ -f "$scratch/$pidfile" ] && kill "$(cat "$scratch/$pidfile")" 2> /dev/null
  done
  sleep 0.5
}
trap stop EXIT
slurmctld || skip "slurmctld did not start: $(tail -3 "$scratch/log/slurmctld.log" 2>/dev/null)"
slurmd || skip "slurmd did not start: $(tail -3 "$scratch/log/slurmd.log" 2>/dev/null)"
for _ in $(seq 1 60); do
  sinfo -h -o %t 2> /dev/null | grep -q idle && break
  sleep 0.5
done
sinfo -h -o %t 2> /dev/null | grep -q idle || skip "the node did not come up: $(tail -3 "$scratch/log/slurmd.log" 2>/dev/null)"
"$@"
