#!/usr/bin/env bash
# Starts a single-node Slurm cluster on this machine for the sweep tests (the ctest
# fixture "slurm"): MUNGE for authentication, slurmctld and one slurmd for this host,
# with a slurm.conf written from what `slurmd -C` sees (CPUs, memory). Everything Slurm
# keeps (configuration, state, spool, logs, pid files) lives in the directory given as
# the argument, so nothing under /etc/slurm changes; commands find the cluster through
# SLURM_CONF=DIR/slurm.conf. Idempotent: a cluster already started from DIR is reused,
# a running munged is reused. Needs root (slurmd runs jobs as their users) and the
# packages from scripts/install-deps.sh. tests/slurm/stop.sh undoes it.
set -euo pipefail
dir=$(realpath -m "${1:?usage: start.sh STATE_DIR}")
conf="$dir/slurm.conf"
mkdir -p "$dir"
export SLURM_CONF="$conf"

fail() { echo "slurm fixture: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "must run as root: slurmd starts jobs as their users"
for tool in munged munge unmunge slurmctld slurmd sbatch sinfo scontrol; do
  command -v "$tool" >/dev/null || fail "$tool is missing; run scripts/install-deps.sh"
done

# MUNGE: one daemon per machine; start it only if none answers.
munge_answers() { munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; }
if ! munge_answers; then
  [ -s /etc/munge/munge.key ] || mungekey --create --keyfile=/etc/munge/munge.key
  chown munge:munge /etc/munge/munge.key && chmod 0400 /etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  runuser -u munge -- munged
  touch "$dir/munged-started-by-fixture"
  for _ in $(seq 50); do munge_answers && break; sleep 0.1; done
  munge_answers || fail "munged does not answer (see /var/log/munge/munged.log)"
fi

alive() { [ -s "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }
if alive "$dir/slurmctld.pid" && alive "$dir/slurmd.pid" && scontrol ping >/dev/null 2>&1; then
  echo "slurm fixture: reusing the cluster of $conf"
else
  # A fresh start: stop what is left of an earlier one (by its own pid files).
  for d in slurmd slurmctld; do alive "$dir/$d.pid" && kill "$(cat "$dir/$d.pid")"; done
  sleep 0.5
  rm -rf "$dir/state" "$dir/spool"
  mkdir -p "$dir/state" "$dir/spool" "$dir/log"

  # Two free TCP ports, so that another cluster on this machine (a second build
  # directory, a real installation) does not collide with this one.
  port_in_use() { (exec 3<>"/dev/tcp/127.0.0.1/$1") 2>/dev/null; }
  port=6817
  while port_in_use "$port" || port_in_use "$((port + 1))"; do port=$((port + 2)); done

  host=$(hostname -s)
  node=$(slurmd -C | head -n 1)  # NodeName=HOST CPUs=.. Boards=.. ... RealMemory=..
  cat >"$conf" <<CONF
# Written by tests/slurm/start.sh: a one-node cluster on localhost for the sweep tests.
ClusterName=rotorlab-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
# No cgroups in a container: track job processes through /proc, no task binding.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
MpiDefault=none
# Jobs share the node CPU by CPU, so an array runs as many tasks at once as fit.
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
KillWait=10
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -c
  slurmd
fi

# Ready when the node takes jobs.
host=$(hostname -s)
for _ in $(seq 120); do
  state=$(sinfo --noheader --nodes="$host" --format=%T 2>/dev/null || true)
  case "$state" in
    idle|mixed|allocated) echo "slurm fixture: node $host is $state ($conf)"; exit 0 ;;
    down*|drain*) scontrol update nodename="$host" state=resume 2>/dev/null || true ;;
  esac
  sleep 0.5
done
fail "node $host did not become idle (state: ${state:-none}); see $dir/log/"
