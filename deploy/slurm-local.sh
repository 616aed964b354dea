#!/usr/bin/env bash
# slurm-local.sh start|stop|status: a single-node Slurm cluster on this machine, for
# trying `magfiltd --executor slurm` and for the e2e.slurm test. Installs slurm-wlm and
# munge (apt-get) when missing, writes /etc/slurm/slurm.conf for this host (its CPUs and
# memory from `slurmd -C`), and starts munged, slurmctld and slurmd as root with
# ProctrackType=proctrack/linuxproc, TaskPlugin=task/none, SelectType=select/cons_tres and
# no accounting daemon. Exits non-zero with the reason when the cluster does not come up.
set -euo pipefail

STATE=${SLURM_LOCAL_STATE:-/var/lib/magfilt-slurm-local}
CONF=/etc/slurm/slurm.conf
say() { echo "slurm-local: $*" >&2; }
die() {
  say "$*"
  for f in "$STATE"/slurmctld.log "$STATE"/slurmd.log; do
    [[ -f "$f" ]] && { echo "--- $f (last lines)" >&2; tail -15 "$f" >&2; }
  done
  exit 1
}

install() {
  local missing=()
  for p in slurm-wlm munge; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [[ ${#missing[@]} -eq 0 ]] && return 0
  [[ $(id -u) -eq 0 ]] || die "packages ${missing[*]} missing and not root (run as root)"
  say "installing ${missing[*]}"
  apt-get update >/dev/null || die "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive apt-get install -y "${missing[@]}" >/dev/null ||
    die "apt-get install ${missing[*]} failed"
}

running() { scontrol ping 2>/dev/null | grep -q "is UP"; }

node_idle() { sinfo -h -N -o '%T' 2>/dev/null | grep -Eq '^(idle|mixed|allocated)'; }

write_conf() {
  local host cpus mem
  host=$(hostname -s)
  # slurmd -C prints this node's line; keep its CPUs and memory, leave 512 MiB free.
  cpus=$(slurmd -C 2>/dev/null | sed -n 's/.*CPUs=\([0-9]*\).*/\1/p' | head -1)
  mem=$(slurmd -C 2>/dev/null | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -1)
  [[ -n "$cpus" ]] || cpus=$(nproc)
  [[ -n "$mem" ]] || mem=1024
  mem=$((mem > 1024 ? mem - 512 : mem))
  mkdir -p /etc/slurm "$STATE/ctld" "$STATE/d"
  cat >"$CONF" <<CONF
# written by magfilt deploy/slurm-local.sh: one node, everything as root, no accounting.
ClusterName=magfilt-local
SlurmctldHost=$host
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
SchedulerType=sched/backfill
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/d
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
ReturnToService=2
MinJobAge=600
KillWait=5
SchedulerParameters=sched_interval=1
DefMemPerCPU=512
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
  install
  if running && node_idle; then
    say "already running ($(sinfo -h -o '%P %D %T' | head -1))"
    return 0
  fi
  write_conf
  # munge: a key once, then the daemon.
  if [[ ! -s /etc/munge/munge.key ]]; then
    mkdir -p /etc/munge
    dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
  fi
  chown munge:munge /etc/munge/munge.key 2>/dev/null || true
  chmod 400 /etc/munge/munge.key
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge 2>/dev/null || true
  if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    if id munge >/dev/null 2>&1; then
      su -s /bin/sh munge -c /usr/sbin/munged || /usr/sbin/munged --force || die "munged did not start"
    else
      /usr/sbin/munged --force || die "munged did not start"
    fi
    for _ in $(seq 1 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
    munge -n | unmunge >/dev/null 2>&1 || die "munge does not answer (munge -n | unmunge)"
  fi
  pgrep -x slurmctld >/dev/null || /usr/sbin/slurmctld -c || die "slurmctld did not start"
  for _ in $(seq 1 100); do running && break; sleep 0.1; done
  running || die "slurmctld does not answer scontrol ping"
  pgrep -x slurmd >/dev/null || /usr/sbin/slurmd || die "slurmd did not start"
  for _ in $(seq 1 150); do node_idle && break; sleep 0.2; done
  if ! node_idle; then
    scontrol update nodename="$(hostname -s)" state=resume >/dev/null 2>&1 || true
    sleep 1
  fi
  node_idle || die "the node is not idle after 30 s: $(sinfo -h -N -o '%N %T %E' 2>&1)"
  say "up: $(sinfo -h -N -o 'node %N, %c CPUs, %m MiB, %T' | head -1)"
}

stop() {
  for d in slurmd slurmctld; do
    if [[ -f "$STATE/$d.pid" ]]; then
      kill "$(cat "$STATE/$d.pid")" 2>/dev/null || true
    fi
  done
  for _ in $(seq 1 50); do
    pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null || break
    sleep 0.1
  done
  say "stopped slurmctld and slurmd (munged left running)"
}

case "${1:-}" in
  start) start ;;
  stop) stop ;;
  status)
    running || die "slurmctld is not running"
    sinfo
    ;;
  *)
    echo "usage: $0 start|stop|status" >&2
    exit 2
    ;;
esac
