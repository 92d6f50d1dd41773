#!/usr/bin/env bash
# A real one-node SLURM cluster on this machine (Debian's slurm-wlm + munge), for CI and for
# trying the SLURM profile before a cluster account exists. docs/cluster.md explains it.
#
#   workflow/profiles/slurm/local-cluster.sh start    # install if needed, start, wait for the node
#   workflow/profiles/slurm/local-cluster.sh status   # exit 0 when the node answers
#   workflow/profiles/slurm/local-cluster.sh stop     # stop what `start` started, by PID
#
# Needs root and apt-get. The node is this host (`hostname -s`) with its CPUs and 85 % of its
# memory. State (logs, spool, PIDs) lives in $LANDSAFE_SLURM_DIR (default /var/tmp/landsafe-slurm).
# /etc/slurm/slurm.conf is written only when absent or when this script wrote it (it carries
# the marker line below), so a real cluster's configuration is never replaced.
set -euo pipefail

STATE=${LANDSAFE_SLURM_DIR:-/var/tmp/landsafe-slurm}
CONF=/etc/slurm/slurm.conf
MARKER="# written by landsafe workflow/profiles/slurm/local-cluster.sh"

alive() { [ -f "$1" ] && kill -0 "$(cat "$1")" 2>/dev/null; }

install_packages() {
    if command -v slurmctld >/dev/null && command -v munged >/dev/null && command -v sbatch >/dev/null; then
        return
    fi
    command -v apt-get >/dev/null || { echo "local-cluster: no apt-get here; install slurm-wlm and munge yourself" >&2; exit 2; }
    # Debian's policy-rc.d blocks service starts during install; this script starts the daemons itself.
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null \
        || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null; }
}

write_conf() {
    if [ -f "$CONF" ] && ! grep -qF "$MARKER" "$CONF"; then
        echo "local-cluster: $CONF exists and was not written by this script; using it as it is" >&2
        return
    fi
    local node cpus mem_mb
    node=$(hostname -s)
    cpus=$(nproc)
    # RealMemory below what slurmd measures, else the node is drained as "Low RealMemory".
    mem_mb=$(awk '/^MemTotal:/ {printf "%d", $2 / 1024 * 0.85}' /proc/meminfo)
    mkdir -p /etc/slurm
    cat >"$CONF" <<EOF
$MARKER
ClusterName=landsafe-local
SlurmctldHost=$node
SlurmUser=root
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
StateSaveLocation=$STATE/ctld
SlurmdSpoolDir=$STATE/d
SlurmctldPidFile=$STATE/slurmctld.pid
SlurmdPidFile=$STATE/slurmd.pid
SlurmctldLogFile=$STATE/slurmctld.log
SlurmdLogFile=$STATE/slurmd.log
NodeName=$node CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=main Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
}

start_munge() {
    if alive /run/munge/munged.pid; then return; fi
    mkdir -p /run/munge /var/log/munge /var/lib/munge /etc/munge
    chown munge:munge /run/munge /var/log/munge /var/lib/munge
    if [ ! -s /etc/munge/munge.key ]; then
        dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
        chown munge:munge /etc/munge/munge.key
        chmod 400 /etc/munge/munge.key
    fi
    runuser -u munge -- /usr/sbin/munged   # daemonizes; PID in /run/munge/munged.pid
    : >"$STATE/munged.started-here"
}

node_idle() { sinfo -h -N -o '%T' 2>/dev/null | grep -qE '^(idle|mixed|allocated)'; }

start() {
    install_packages
    mkdir -p "$STATE/ctld" "$STATE/d"
    write_conf
    start_munge
    alive "$STATE/slurmctld.bg.pid" || { slurmctld -D >>"$STATE/slurmctld.out" 2>&1 & echo $! >"$STATE/slurmctld.bg.pid"; }
    alive "$STATE/slurmd.bg.pid" || { slurmd -D >>"$STATE/slurmd.out" 2>&1 & echo $! >"$STATE/slurmd.bg.pid"; }
    for _ in $(seq 60); do
        if node_idle; then
            echo "local-cluster: node $(hostname -s) up ($(nproc) CPUs); state in $STATE"
            return
        fi
        sleep 1
    done
    echo "local-cluster: node not idle after 60 s; logs in $STATE" >&2
    sinfo -N -l >&2 || true
    tail -n 20 "$STATE"/slurmctld.log "$STATE"/slurmd.log >&2 || true
    exit 1
}

stop_pid() {  # stop_pid PIDFILE: SIGTERM, then SIGKILL after 10 s
    local pidfile=$1 pid
    alive "$pidfile" || { rm -f "$pidfile"; return; }
    pid=$(cat "$pidfile")
    kill "$pid"
    for _ in $(seq 20); do kill -0 "$pid" 2>/dev/null || break; sleep 0.5; done
    kill -0 "$pid" 2>/dev/null && kill -9 "$pid"
    rm -f "$pidfile"
}

stop() {
    stop_pid "$STATE/slurmd.bg.pid"
    stop_pid "$STATE/slurmctld.bg.pid"
    if [ -f "$STATE/munged.started-here" ]; then
        stop_pid /run/munge/munged.pid
        rm -f "$STATE/munged.started-here"
    fi
    echo "local-cluster: stopped"
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    status) node_idle ;;
    *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
