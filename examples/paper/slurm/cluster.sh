#!/usr/bin/env bash
# Starts or stops a single-node Slurm cluster on this machine (as root), after the recipe
# verified on the project machine (shared ops notes): munge, slurmctld and slurmd with
# proctrack/linuxproc and task/none, one node with all cores.
#
#   examples/paper/slurm/cluster.sh install   # apt-get slurm-wlm munge (about a minute)
#   examples/paper/slurm/cluster.sh start     # prints the state folder; the node goes idle
#   examples/paper/slurm/cluster.sh stop      # stops only the daemons it started
#
# The state folder (logs, pid files) is $SLURM_LOCAL_DIR, default target/slurm-local.
set -euo pipefail
dir=${SLURM_LOCAL_DIR:-$PWD/target/slurm-local}
case "${1:-}" in
install)
  if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge
  fi
  ;;
start)
  mkdir -p "$dir/state" "$dir/spool"
  if [ ! -s /etc/munge/munge.key ]; then
    mungekey -c -f 2>/dev/null || create-munge-key -f
  fi
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown -R munge:munge /etc/munge /run/munge /var/log/munge /var/lib/munge
  if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    su -s /bin/sh munge -c /usr/sbin/munged
    echo started > "$dir/munged.started"
  fi
  host=$(hostname -s)
  mkdir -p /etc/slurm
  cat > /etc/slurm/slurm.conf <<CONF
ClusterName=local
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ReturnToService=2
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  /usr/sbin/slurmctld
  /usr/sbin/slurmd
  for _ in $(seq 1 60); do
    if sinfo -h -o %T 2>/dev/null | grep -q idle; then
      echo "slurm: node idle ($dir)"
      exit 0
    fi
    sleep 1
  done
  echo "slurm: node did not become idle; logs in $dir" >&2
  exit 1
  ;;
stop)
  for p in slurmd slurmctld; do
    if [ -s "$dir/$p.pid" ]; then kill "$(cat "$dir/$p.pid")" 2>/dev/null || true; fi
  done
  if [ -e "$dir/munged.started" ]; then
    pkill -x munged 2>/dev/null || true
    rm -f "$dir/munged.started"
  fi
  ;;
*)
  echo "usage: $0 install|start|stop" >&2
  exit 2
  ;;
esac
