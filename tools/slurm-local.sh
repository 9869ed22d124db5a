#!/usr/bin/env bash
# A single-node Slurm cluster on this Debian machine, for testing
# `duet compare --slurm` (tests/slurm.rs): installs slurm-wlm and munge from
# apt, writes a munge key and a slurm.conf for this host (its name, CPUs and
# memory as slurmd reads them), starts munged, slurmctld and slurmd by hand
# (no systemd needed) and waits until `sinfo` shows the node idle.
#
#   tools/slurm-local.sh         install (once) and start; running it again is fine
#   tools/slurm-local.sh stop    stop the daemons this script started
#
# Runs as root. The cluster has no accounting (sacct does not work) and no
# cgroups (proctrack/linuxproc, task/none), so it runs in a container too.
# A slurm.conf this script did not write is left alone: it stops instead.
set -euo pipefail

CONF=/etc/slurm/slurm.conf
MARK="# written by duet's tools/slurm-local.sh"
STATE=/var/spool/duet-slurm-local   # the pids of what this script started
RUN=/run/slurm
LOG=/var/log/slurm

say() { echo "slurm-local: $*" >&2; }
die() { say "$*"; exit 1; }

[ "$(id -u)" = 0 ] || die "run me as root (I install packages and start daemons)"

# Is the pid in FILE alive and still the program NAME?
alive() {
  local file=$1 name=$2 pid
  [ -s "$file" ] || return 1
  pid=$(cat "$file")
  [ -r "/proc/$pid/comm" ] && [ "$(cat "/proc/$pid/comm")" = "$name" ]
}

stop() {
  local name
  for name in slurmd slurmctld munged; do
    if alive "$STATE/$name.pid" "$name"; then
      say "stopping $name ($(cat "$STATE/$name.pid"))"
      kill "$(cat "$STATE/$name.pid")"
      for _ in $(seq 50); do
        alive "$STATE/$name.pid" "$name" || break
        sleep 0.1
      done
    fi
    rm -f "$STATE/$name.pid"
  done
}

if [ "${1:-start}" = stop ]; then
  stop
  exit 0
fi
[ "${1:-start}" = start ] || die "usage: $0 [start|stop]"

if ! command -v slurmctld >/dev/null || ! command -v slurmd >/dev/null || ! command -v munged >/dev/null; then
  say "installing slurm-wlm and munge"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

mkdir -p "$STATE" "$RUN" "$LOG" /var/spool/slurmctld /var/spool/slurmd /run/munge /var/log/munge /var/lib/munge
chown slurm:slurm "$RUN" "$LOG" /var/spool/slurmctld
chown munge:munge /run/munge /var/log/munge /var/lib/munge /etc/munge
chmod 0755 /run/munge

# The munge key: Debian's package makes one; make it if it is not there.
if [ ! -s /etc/munge/munge.key ]; then
  say "creating the munge key"
  dd if=/dev/urandom of=/etc/munge/munge.key bs=1 count=1024 status=none
fi
chown munge:munge /etc/munge/munge.key
chmod 0400 /etc/munge/munge.key

# This host as slurmd sees it: `NodeName=... CPUs=... RealMemory=...`.
host=$(hostname -s)
node=$(slurmd -C | head -n 1)
case "$node" in
  NodeName=*) ;;
  *) die "slurmd -C did not describe this host: $node" ;;
esac

conf=$(cat <<EOF
$MARK; a single-node cluster on $host.
ClusterName=duet-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=slurm
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=$RUN/slurmctld.pid
SlurmdPidFile=$RUN/slurmd.pid
SlurmctldLogFile=$LOG/slurmctld.log
SlurmdLogFile=$LOG/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MinJobAge=600
$node NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
)

changed=no
if [ -e "$CONF" ] && ! head -n 1 "$CONF" | grep -qF "$MARK"; then
  die "$CONF exists and was not written by this script: leaving it (and this machine's Slurm) alone"
fi
if [ ! -e "$CONF" ] || [ "$(cat "$CONF")" != "$conf" ]; then
  say "writing $CONF"
  printf '%s\n' "$conf" > "$CONF"
  changed=yes
fi
if [ "$changed" = yes ] && { alive "$STATE/slurmctld.pid" slurmctld || alive "$STATE/slurmd.pid" slurmd; }; then
  say "the configuration changed: restarting slurmctld and slurmd"
  for name in slurmd slurmctld; do
    if alive "$STATE/$name.pid" "$name"; then
      kill "$(cat "$STATE/$name.pid")"
      while alive "$STATE/$name.pid" "$name"; do sleep 0.1; done
    fi
  done
fi

# munged: started unless a munge daemon already answers.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  say "starting munged"
  runuser -u munge -- /usr/sbin/munged
  for _ in $(seq 50); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
    sleep 0.1
  done
  munge -n | unmunge >/dev/null || die "munged does not answer (see /var/log/munge/munged.log)"
  # The daemon's own pid file, not its parent's pid, which exits.
  alive /run/munge/munged.pid munged || die "munged answers but its pid file /run/munge/munged.pid does not name it"
  cp /run/munge/munged.pid "$STATE/munged.pid"
fi

# slurmctld and slurmd: each daemonizes and writes its pid file.
start() {
  local name=$1 pidfile=$2
  if alive "$STATE/$name.pid" "$name"; then
    return
  fi
  say "starting $name"
  rm -f "$pidfile"
  "/usr/sbin/$name"
  for _ in $(seq 100); do
    alive "$pidfile" "$name" && break
    sleep 0.1
  done
  alive "$pidfile" "$name" || die "$name did not start (see $LOG/$name.log)"
  cp "$pidfile" "$STATE/$name.pid"
}
start slurmctld "$RUN/slurmctld.pid"
start slurmd "$RUN/slurmd.pid"

# Wait for the node to come up idle; a node left down or drained by an
# earlier run is resumed.
for _ in $(seq 120); do
  state=$(sinfo -h -n "$host" -o %T 2>/dev/null | head -n 1 || true)
  case "$state" in
    idle | mixed | allocated) say "node $host is $state"; exit 0 ;;
    down* | drain* | drained*) scontrol update NodeName="$host" State=RESUME 2>/dev/null || true ;;
  esac
  sleep 0.5
done
die "node $host is not idle after 60 s (state: ${state:-unknown}; see $LOG/slurmctld.log and $LOG/slurmd.log)"
