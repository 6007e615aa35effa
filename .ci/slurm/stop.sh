#!/usr/bin/env bash
# Stop the daemons that .ci/slurm/start.sh started (slurmd, slurmctld, then
# munged), by the pids it recorded in the scratch folder, and wait for them
# to exit. Harmless if they are not running. Only processes whose recorded
# pid still runs the expected program are signalled (a stale pid file could
# name an unrelated process by now).
set -euo pipefail

scratch="${SLURM_SCRATCH_DIR:-${TMPDIR:-/tmp}/flexdrive-slurm}"

# True while $1 runs. A zombie counts as exited: once start.sh has exited the
# daemons' parent is PID 1, which (in containers) may reap them only late.
running() {
  local st
  st="$(sed -n 's/^.*) \(.\).*$/\1/p' "/proc/$1/stat" 2>/dev/null || true)"
  [[ -n "$st" && "$st" != Z ]]
}

stop_one() {
  local name=$1 pidfile="$scratch/$1.pid" pid
  [[ -f "$pidfile" ]] || return 0
  pid="$(cat "$pidfile")"
  if [[ "$pid" =~ ^[0-9]+$ ]] && running "$pid" \
    && [[ "$(cat "/proc/$pid/comm" 2>/dev/null || true)" == "$name" ]]; then
    kill -TERM "$pid" 2>/dev/null || true
    # wait up to 20 s, then force
    for _ in $(seq 100); do
      running "$pid" || break
      sleep 0.2
    done
    if running "$pid"; then
      echo "slurm/stop.sh: $name (pid $pid) ignored SIGTERM; sending SIGKILL" >&2
      kill -KILL "$pid" 2>/dev/null || true
      for _ in $(seq 25); do
        running "$pid" || break
        sleep 0.2
      done
    fi
    echo "slurm/stop.sh: stopped $name (pid $pid)" >&2
  fi
  rm -f "$pidfile"
}

stop_one slurmd
stop_one slurmctld
stop_one munged
