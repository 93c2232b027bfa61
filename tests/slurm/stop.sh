#!/usr/bin/env bash
# Stops the single-node Slurm cluster that tests/slurm/start.sh started from the given
# directory (by its pid files), and munged if that script started it. Safe to run twice.
set -uo pipefail
dir=$(realpath -m "${1:?usage: stop.sh STATE_DIR}")
stop() {  # pid file: TERM, wait up to 10 s
  [ -s "$1" ] || return 0
  local pid; pid=$(cat "$1")
  kill "$pid" 2>/dev/null || return 0
  for _ in $(seq 100); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.1; done
  echo "slurm fixture: $1 ($pid) did not stop" >&2
}
stop "$dir/slurmd.pid"
stop "$dir/slurmctld.pid"
if [ -e "$dir/munged-started-by-fixture" ]; then
  stop /run/munge/munged.pid
  rm -f "$dir/munged-started-by-fixture"
fi
exit 0
