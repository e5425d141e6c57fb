#!/usr/bin/env bash
# A single-node Slurm on this machine, for the `cluster` tests: a private munge daemon (its own
# key and socket) and slurmctld + slurmd from Debian's slurm-wlm, configured for localhost in a
# folder of their own, so nothing under /etc is touched and a system Slurm, if any, is left alone.
#
#   tests/cluster/slurm_localhost.sh start [DIR]   # default DIR: /tmp/sphlab-slurm
#   tests/cluster/slurm_localhost.sh stop  [DIR]
#   tests/cluster/slurm_localhost.sh status [DIR]
#
# Then: export SLURM_CONF=DIR/slurm.conf (sbatch, squeue and sphlab sweep --backend slurm read it).
# Ports: SPHLAB_SLURMCTLD_PORT (default 16817) and SPHLAB_SLURMD_PORT (16818), away from a real
# Slurm's 6817/6818. Needs root (slurmd runs jobs as their user) or a user who may run both.
set -euo pipefail
action=${1:-start}
dir=${2:-/tmp/sphlab-slurm}
ctld_port=${SPHLAB_SLURMCTLD_PORT:-16817}
slurmd_port=${SPHLAB_SLURMD_PORT:-16818}
conf=$dir/slurm.conf
export SLURM_CONF=$conf

stop_pidfile() {  # the daemon whose pid the file names, if it is still that daemon
  local file=$1
  [ -f "$file" ] || return 0
  local pid
  pid=$(cat "$file")
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill "$pid"
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
  fi
  rm -f "$file"
}

case "$action" in
  start)
    for tool in munged slurmctld slurmd scontrol; do
      command -v "$tool" >/dev/null || { echo "slurm_localhost: $tool not found (apt-get install slurm-wlm munge)" >&2; exit 1; }
    done
    mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
    chmod 700 "$dir/munge"
    if [ ! -f "$dir/munge/munge.key" ]; then
      dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
      chmod 400 "$dir/munge/munge.key"
    fi
    if ! [ -f "$dir/munge/munged.pid" ] || ! kill -0 "$(cat "$dir/munge/munged.pid")" 2>/dev/null; then
      # --force: munged refuses to run as root, or with a key in a folder it did not make, else.
      munged --force --socket="$dir/munge/munge.socket" --key-file="$dir/munge/munge.key" \
        --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
        --seed-file="$dir/munge/munged.seed"
    fi
    cat >"$conf" <<CONF
# Written by tests/cluster/slurm_localhost.sh: one node, this machine, no cgroups or accounting.
ClusterName=sphlab-localhost
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/munge.socket
SlurmUser=$(id -un)
SlurmdUser=root
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
MpiDefault=none
SwitchType=switch/none
KillWait=120
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
    stop_pidfile "$dir/slurmctld.pid"
    stop_pidfile "$dir/slurmd.pid"
    slurmctld -f "$conf"
    slurmd -f "$conf" -N localhost
    for _ in $(seq 60); do
      if scontrol ping 2>/dev/null | grep -q UP && sinfo -h -o %T 2>/dev/null | grep -qE "idle|mix|alloc"; then
        echo "slurm_localhost: up; export SLURM_CONF=$conf"
        exit 0
      fi
      sleep 0.5
    done
    echo "slurm_localhost: the controller or the node did not come up; see $dir/slurmctld.log and $dir/slurmd.log" >&2
    tail -5 "$dir/slurmctld.log" "$dir/slurmd.log" >&2 || true
    exit 1
    ;;
  stop)
    stop_pidfile "$dir/slurmd.pid"
    stop_pidfile "$dir/slurmctld.pid"
    stop_pidfile "$dir/munge/munged.pid"
    echo "slurm_localhost: stopped"
    ;;
  status)
    scontrol ping && sinfo
    ;;
  *)
    echo "usage: $0 start|stop|status [DIR]" >&2
    exit 2
    ;;
esac
