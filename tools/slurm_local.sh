#!/usr/bin/env bash
# A single-node Slurm on this machine, for tests of `snell farm slurm` (docs/scale-out.md):
#   tools/slurm_local.sh start   install slurm-wlm and munge if missing (Debian, as root),
#                                write a minimal slurm.conf (one node with this machine's
#                                cores, one partition), start munged, slurmctld and slurmd,
#                                and wait until the node is idle
#   tools/slurm_local.sh stop    stop the daemons this script started (by their pid files)
#   tools/slurm_local.sh status  sinfo
# Without systemd: the daemons are started directly and stopped by process id. `start` exits
# 3 with the reason on stderr when Slurm cannot run here (not root, no apt-get, a daemon
# that does not start); callers treat 3 as "skip", any other failure as a failure.
set -euo pipefail

state=/run/snell-slurm  # pid files and logs of the daemons this script started
conf=/etc/slurm/slurm.conf
unavailable() {
    echo "slurm_local: cannot run Slurm here: $*" >&2
    exit 3
}

install_packages() {
    if command -v slurmctld >/dev/null && command -v slurmd >/dev/null &&
        command -v munged >/dev/null && command -v sbatch >/dev/null; then
        return
    fi
    [ "$(id -u)" -eq 0 ] || unavailable "slurm-wlm and munge are not installed and this is not root"
    command -v apt-get >/dev/null || unavailable "slurm-wlm and munge are missing and there is no apt-get"
    echo "slurm_local: installing slurm-wlm and munge"
    if ! DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >"$state/apt.log" 2>&1; then
        DEBIAN_FRONTEND=noninteractive apt-get update -qq >>"$state/apt.log" 2>&1 || true
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >>"$state/apt.log" 2>&1 ||
            unavailable "apt-get install slurm-wlm munge failed (log: $state/apt.log)"
    fi
}

start_munge() {
    if [ -f "$state/munged.pid" ] && kill -0 "$(cat "$state/munged.pid")" 2>/dev/null; then return; fi
    # A munged that the package's init script (or the machine) runs already: use it, and
    # leave it running on `stop` (no pid file of ours).
    if munge -n </dev/null 2>/dev/null | unmunge >/dev/null 2>&1; then return; fi
    install -d -o munge -g munge -m 0700 /etc/munge /var/lib/munge /var/log/munge
    install -d -o munge -g munge -m 0755 /run/munge
    if [ ! -s /etc/munge/munge.key ]; then
        head -c 1024 /dev/urandom >/etc/munge/munge.key
    fi
    chown munge:munge /etc/munge/munge.key
    chmod 0400 /etc/munge/munge.key
    runuser -u munge -- /usr/sbin/munged --force --pid-file=/run/munge/munged.pid ||
        unavailable "munged did not start"
    cp /run/munge/munged.pid "$state/munged.pid"
}

write_conf() {
    local host cpus
    host=$(hostname -s)
    cpus=$(nproc)
    install -d /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
    cat >"$conf" <<CONF
# Written by snell's tools/slurm_local.sh: one node, this machine's cores, no cgroups.
ClusterName=snell-local
SlurmctldHost=$host
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SlurmUser=root
SlurmdUser=root
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=$state/slurmctld.pid
SlurmdPidFile=$state/slurmd.pid
SlurmctldLogFile=$state/slurmctld.log
SlurmdLogFile=$state/slurmd.log
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1
MinJobAge=600
InactiveLimit=0
KillWait=5
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
}

start() {
    mkdir -p "$state"
    install_packages
    start_munge
    write_conf
    if ! [ -f "$state/slurmctld.pid" ] || ! kill -0 "$(cat "$state/slurmctld.pid")" 2>/dev/null; then
        /usr/sbin/slurmctld -i || unavailable "slurmctld did not start (log: $state/slurmctld.log)"
    fi
    if ! [ -f "$state/slurmd.pid" ] || ! kill -0 "$(cat "$state/slurmd.pid")" 2>/dev/null; then
        /usr/sbin/slurmd || unavailable "slurmd did not start (log: $state/slurmd.log)"
    fi
    for _ in $(seq 1 60); do
        if sinfo -h -o %t 2>/dev/null | grep -qx idle; then
            echo "slurm_local: node $(hostname -s) idle with $(nproc) CPUs"
            return
        fi
        sleep 0.5
    done
    sinfo >&2 || true
    tail -n 5 "$state/slurmd.log" >&2 2>/dev/null || true
    unavailable "the node did not become idle within 30 s (logs: $state/slurmd.log, $state/slurmctld.log)"
}

stop_pid() {
    local file="$state/$1.pid"
    [ -f "$file" ] || return 0
    local pid
    pid=$(cat "$file")
    if kill "$pid" 2>/dev/null; then
        for _ in $(seq 1 40); do
            kill -0 "$pid" 2>/dev/null || break
            sleep 0.25
        done
    fi
    rm -f "$file"
}

stop() {
    stop_pid slurmd
    stop_pid slurmctld
    stop_pid munged
    echo "slurm_local: stopped"
}

case "${1:-}" in
    start) start ;;
    stop) stop ;;
    status) sinfo ;;
    *)
        echo "usage: $0 start|stop|status" >&2
        exit 2
        ;;
esac
