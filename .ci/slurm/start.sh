#!/usr/bin/env bash
# Start a single-node Slurm cluster (munged + slurmctld + slurmd) on this
# machine for CI, and wait until its one node is idle.
#
# Idempotent: installs slurm-wlm and munge only if they are missing, stops
# the daemons of a previous start (by the pids it recorded) and starts them
# again with a freshly written /etc/slurm/slurm.conf.
#
# Everything Slurm writes (state, spool, pid files, logs) goes under
#   $SLURM_SCRATCH_DIR   (default: ${TMPDIR:-/tmp}/flexdrive-slurm)
# Stop the cluster with .ci/slurm/stop.sh (same SLURM_SCRATCH_DIR).
#
# Must run as root (as CI does): it installs packages, writes /etc/slurm and
# runs slurmd as root. On any failure it prints the daemon logs, stops what it
# started and exits non-zero; it never skips.
set -Eeuo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
scratch="${SLURM_SCRATCH_DIR:-${TMPDIR:-/tmp}/flexdrive-slurm}"
conf=/etc/slurm/slurm.conf
marker="# written by flexdrive .ci/slurm/start.sh"
# Short host name: slurmctld compares SlurmctldHost with the short name, and
# slurmd is told its NodeName explicitly (-N) so an FQDN cannot confuse it.
node="$(hostname -s)"
ready_timeout=60
now_ms() { echo $(($(date +%s%N) / 1000000)); }
t0=$(now_ms)

log() { echo "slurm/start.sh: $*" >&2; }

dump_logs() {
  local f
  # The daemons' stderr (*.out): the same lines as their *.log files, but
  # unbuffered (the *.log files can still be empty while a daemon runs) and
  # including errors from before the log file is opened.
  for f in "$scratch"/log/*.out /var/log/munge/munged.log; do
    [[ -f "$f" ]] || continue
    echo "----- $f (last 80 lines) -----" >&2
    tail -n 80 "$f" >&2 || true
  done
  echo "----- end of logs (timestamped copies: $scratch/log/*.log) -----" >&2
}

die() {
  trap - ERR
  log "FAILED: $*"
  # do not leave half a cluster behind
  SLURM_SCRATCH_DIR="$scratch" bash "$here/stop.sh" || true
  dump_logs
  log "FAILED: $*"
  exit 1
}
trap 'die "command failed (line $LINENO): $BASH_COMMAND"' ERR

[[ $EUID -eq 0 ]] || die "must run as root (installs packages, writes /etc/slurm, runs slurmd as root)"

# ---------------------------------------------------------------- packages
if ! command -v sbatch >/dev/null || ! command -v slurmctld >/dev/null \
  || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  log "installing slurm-wlm and munge"
  t_install=$SECONDS
  apt_install() {
    DEBIAN_FRONTEND=noninteractive apt-get install -y --no-install-recommends \
      slurm-wlm munge
  }
  # Only refresh the package lists if the install fails without it (stale or
  # missing lists on a fresh machine).
  if ! apt_install; then
    log "apt-get install failed; running apt-get update and retrying"
    apt-get update || die "apt-get update failed"
    apt_install || die "apt-get install slurm-wlm munge failed"
  fi
  for cmd in sbatch sinfo scontrol slurmctld slurmd munged munge unmunge; do
    command -v "$cmd" >/dev/null || die "'$cmd' still missing after installing slurm-wlm and munge"
  done
  log "packages installed in $((SECONDS - t_install)) s"
fi

# -------------------------------------------------- stop a previous start
# Restarting (rather than reusing running daemons) makes the result
# independent of what the previous run left behind, and picks up the
# slurm.conf written below.
SLURM_SCRATCH_DIR="$scratch" bash "$here/stop.sh"

mkdir -p "$scratch"/{state,spool,run,log}
# Each start gets fresh logs, so a failure shows this start's messages only.
rm -f "$scratch"/log/*

# The node's memory (MB, 512 MB left to the system): without RealMemory
# slurmd reports 1 MB and every job that asks for memory (--mem) is refused
# with "Requested node configuration is not available".
real_memory_mb=$(($(awk '/^MemTotal:/ {print $2}' /proc/meminfo) / 1024 - 512))

# --------------------------------------------------------------- slurm.conf
mkdir -p /etc/slurm
if [[ -f "$conf" ]] && ! grep -qxF "$marker" "$conf"; then
  backup="$conf.bak.$(date +%Y%m%d-%H%M%S)"
  cp -p "$conf" "$backup"
  log "kept the existing $conf as $backup"
fi
cat >"$conf" <<CONF
$marker
# Single-node cluster for CI; all state under $scratch.
ClusterName=flexdrive-ci
# The address in brackets makes clients and slurmd reach slurmctld over
# loopback, whether or not the host name resolves.
SlurmctldHost=$node(127.0.0.1)
# Everything runs as root: no slurm user needed, jobs run as the submitter.
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
# No cgroups in a container/sandbox: track job processes via /proc (linuxproc)
# and do no task binding/confinement (task/none). The cgroup plugins would
# make slurmd fail at start-up here.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# Schedule individual cores, so the array's tasks run side by side.
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
# slurmd still logs "can not load PMIx library" errors at start-up: harmless.
MpiDefault=none
# Debian's default MailProg (/bin/mail) is not installed; no mail is sent.
MailProg=/bin/true
# No accounting database, no job completion log.
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# A node that was down (e.g. the daemons were killed) comes back by itself
# when its slurmd registers again.
ReturnToService=2
SlurmctldTimeout=30
SlurmdTimeout=30
StateSaveLocation=$scratch/state
SlurmdSpoolDir=$scratch/spool
SlurmctldPidFile=$scratch/run/slurmctld.pid
SlurmdPidFile=$scratch/run/slurmd.pid
SlurmctldLogFile=$scratch/log/slurmctld.log
SlurmdLogFile=$scratch/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
NodeName=$node NodeAddr=127.0.0.1 CPUs=$(nproc) RealMemory=$real_memory_mb State=UNKNOWN
PartitionName=ci Nodes=$node Default=YES MaxTime=INFINITE State=UP
CONF

# -------------------------------------------------------------------- munge
# Debian's munge package does not create its socket directory (normally
# systemd's RuntimeDirectory does that, and there is no systemd here), so
# munged would fail to create /run/munge/munge.socket.2.
install -d -o munge -g munge -m 0755 /run/munge
# munged refuses to run with its log/state dirs not owned by its own user.
install -d -o munge -g munge -m 0700 /var/log/munge /var/lib/munge
# The package creates the key; recreate it only if someone removed it.
if [[ ! -s /etc/munge/munge.key ]]; then
  log "creating /etc/munge/munge.key"
  mungekey --create --keyfile=/etc/munge/munge.key
  chown munge:munge /etc/munge/munge.key
  chmod 0600 /etc/munge/munge.key
fi
munge_ok() { munge -n 2>/dev/null | unmunge >/dev/null 2>&1; }
if munge_ok; then
  # A munged that this script did not start (stop.sh killed ours) is
  # already answering: use it, and leave it alone on stop.
  log "using the munged that is already running"
else
  # munged must run as the munge user (it refuses root-owned key/dirs
  # otherwise). It forks into the background and writes its pid to
  # /run/munge/munged.pid, which is copied into the scratch folder.
  rm -f /run/munge/munged.pid
  runuser -u munge -- munged || die "munged did not start"
  for _ in $(seq 50); do
    munge_ok && break
    sleep 0.2
  done
  munge_ok || die "munged is not answering (munge -n | unmunge)"
  cp /run/munge/munged.pid "$scratch/munged.pid"
fi

# ------------------------------------------------------- slurmctld, slurmd
# -D keeps them in the foreground so that $! is the daemon's own pid.
slurmctld -D >"$scratch/log/slurmctld.out" 2>&1 </dev/null &
echo $! >"$scratch/slurmctld.pid"
slurmd -D -N "$node" >"$scratch/log/slurmd.out" 2>&1 </dev/null &
echo $! >"$scratch/slurmd.pid"

alive() { kill -0 "$(cat "$scratch/$1.pid")" 2>/dev/null; }

log "waiting up to ${ready_timeout} s for node $node to be idle"
deadline=$((SECONDS + ready_timeout))
state=""
last_resume=-100
while :; do
  alive slurmctld || die "slurmctld exited"
  alive slurmd || die "slurmd exited"
  state="$(sinfo -h -n "$node" -o %T 2>/dev/null | head -n 1 || true)"
  case "$state" in
    idle) break ;;
    down* | drain*)
      # State kept from an earlier run (e.g. daemons that were killed) can
      # leave the node down or drained: put it back in service.
      if ((SECONDS - last_resume >= 5)); then
        log "node is '$state': scontrol update state=resume"
        scontrol update nodename="$node" state=resume || true
        last_resume=$SECONDS
      fi
      ;;
  esac
  ((SECONDS < deadline)) || die "node $node not idle after ${ready_timeout} s (last state: '${state:-no answer from slurmctld}')"
  sleep 0.5
done

log "cluster up: node $node idle, $(nproc) CPUs, scratch $scratch (start.sh took $(($(now_ms) - t0)) ms)"
