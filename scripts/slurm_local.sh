#!/usr/bin/env bash
# A real one-node Slurm on 127.0.0.1 for the job-array test (Debian 12's slurmctld, slurmd and
# munge, started directly: there is no systemd). Idempotent; stops only what it started.
#   bash scripts/slurm_local.sh start DIR   # state, config, logs and pid files under DIR
#   bash scripts/slurm_local.sh stop DIR
#   bash scripts/slurm_local.sh env DIR     # prints SLURM_CONF=... for the client commands
# Facts behind the settings: ../shared/reference/slurm-local.md (TaskPlugin=task/none: the cgroup
# plugins make every step die silently; loopback only, and then hostname must resolve).
set -euo pipefail

action=${1:?usage: slurm_local.sh start|stop|env DIR}
dir=$(mkdir -p "${2:?usage: slurm_local.sh start|stop|env DIR}" && cd "$2" && pwd)
conf="$dir/slurm.conf"
export SLURM_CONF="$conf"

pid_alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

write_config() {
  local cpus mem
  cpus=$(nproc)
  mem=$(( $(awk '/MemAvailable/ {print int($2 / 1024)}' /proc/meminfo) * 8 / 10 ))
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"
  cat > "$conf.new" <<CONF
ClusterName=airpilot-test
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
AuthType=auth/munge
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$dir/log/jobcomp.txt
ReturnToService=2
MinJobAge=300
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=16817
SlurmdPort=16818
CommunicationParameters=NoCtldInAddrAny,NoInAddrAny
SchedulerType=sched/backfill
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  # Stale state from another configuration is fatal at start.
  if [ ! -f "$conf" ] || ! cmp -s "$conf" "$conf.new"; then
    rm -rf "$dir/state"/* "$dir/spool"/*
    mv "$conf.new" "$conf"
  else
    rm -f "$conf.new"
  fi
}

start_munge() {
  if pid_alive "$dir/munged.pid"; then return; fi
  if [ -f /run/munge/munged.pid ] && kill -0 "$(cat /run/munge/munged.pid)" 2>/dev/null; then
    return  # somebody else's munged: use it, never stop it
  fi
  mkdir -p /run/munge /etc/munge /var/lib/munge /var/log/munge
  chown munge:munge /run/munge /var/lib/munge /var/log/munge
  if [ ! -f /etc/munge/munge.key ]; then
    mungekey -c -k /etc/munge/munge.key
  fi
  chown munge:munge /etc/munge/munge.key
  chmod 600 /etc/munge/munge.key
  su -s /bin/sh munge -c "munged --pid-file=/run/munge/munged.pid"
  cp /run/munge/munged.pid "$dir/munged.pid"
  for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && return; sleep 0.1; done
  echo "slurm_local: munged does not answer" >&2
  exit 1
}

case "$action" in
  start)
    getent hosts "$(hostname)" >/dev/null || echo "127.0.0.1 $(hostname)" >> /etc/hosts
    write_config
    start_munge
    pid_alive "$dir/slurmctld.pid" || slurmctld -f "$conf"
    pid_alive "$dir/slurmd.pid" || slurmd -f "$conf" -N localhost
    for _ in $(seq 100); do
      state=$(sinfo -h -n localhost -o %T 2>/dev/null || true)
      case "$state" in
        idle*|mixed*|allocated*) echo "slurm_local: node $state ($conf)"; exit 0 ;;
        drain*|down*) scontrol update nodename=localhost state=resume 2>/dev/null || true ;;
      esac
      sleep 0.2
    done
    echo "slurm_local: the node did not come up; logs in $dir/log" >&2
    exit 1
    ;;
  stop)
    if pid_alive "$dir/slurmctld.pid"; then
      scancel --user="$(id -un)" 2>/dev/null || true
      for _ in $(seq 50); do [ -z "$(squeue -h 2>/dev/null)" ] && break; sleep 0.2; done
    fi
    for daemon in slurmd slurmctld; do
      if pid_alive "$dir/$daemon.pid"; then
        pid=$(cat "$dir/$daemon.pid")
        kill "$pid"
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      fi
      rm -f "$dir/$daemon.pid"
    done
    # Step daemons of this cluster, by pid, if any outlived slurmd.
    for pid in $(pgrep -f "slurmstepd.*" 2>/dev/null || true); do
      grep -qs "$dir" "/proc/$pid/cmdline" /proc/"$pid"/environ 2>/dev/null && kill "$pid" 2>/dev/null || true
    done
    if pid_alive "$dir/munged.pid"; then kill "$(cat "$dir/munged.pid")"; fi
    rm -f "$dir/munged.pid"
    echo "slurm_local: stopped"
    ;;
  env)
    echo "SLURM_CONF=$conf"
    ;;
  *)
    echo "usage: slurm_local.sh start|stop|env DIR" >&2
    exit 2
    ;;
esac
