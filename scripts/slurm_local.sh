#!/usr/bin/env bash
# A throw-away single-node SLURM cluster on this machine, for tests/test_slurm.py and for
# trying profiles/slurm by hand (docs/cluster.md).
#
#   scripts/slurm_local.sh start    # write slurm.conf, start munged, slurmctld, slurmd
#   scripts/slurm_local.sh status   # daemons alive? sinfo; prints the SLURM_CONF to export
#   scripts/slurm_local.sh stop     # kill exactly the PIDs that `start` recorded
#   eval "$(scripts/slurm_local.sh env)"   # point sbatch/squeue/sinfo at this cluster
#
# Everything (config, munge key and socket, spool, state, logs, PID files) lives in one state
# directory, $HSRDYNA_SLURM_DIR (default /tmp/hsrdyna-slurm).  One thing must live outside it:
# /etc/slurm/slurm.conf is made a symlink to the state dir's slurm.conf, because the executor
# plugin's job step strips every SLURM_* variable, SLURM_CONF included, before its nested
# `srun` (snakemake-executor-plugin-slurm issue #164), so srun inside a job only finds the
# config at the compiled-in default path.  A real /etc/slurm/slurm.conf (not a link made by
# this script) is never touched: `start` refuses instead.  Hence one local cluster at a time.
#
# There is no systemd (nor a writable cgroup hierarchy) on the CI machines, so the daemons run
# in the foreground (-D / -F) as background children of this script, detached with setsid,
# process tracking is by process tree (proctrack/linuxproc) and there is no task plugin.
# Accounting is off: the Snakemake profile therefore queries job states with squeue, which
# only works while finished jobs are kept by slurmctld: MinJobAge is set long enough for that.
set -euo pipefail

state_dir="${HSRDYNA_SLURM_DIR:-/tmp/hsrdyna-slurm}"
ctld_port="${HSRDYNA_SLURM_CTLD_PORT:-6817}"
slurmd_port="${HSRDYNA_SLURM_SLURMD_PORT:-6818}"
# How long `start` waits for the node to become idle; slurmd registers within seconds.
start_timeout_s="${HSRDYNA_SLURM_START_TIMEOUT:-60}"
conf="$state_dir/slurm.conf"
etc_conf=/etc/slurm/slurm.conf
marker="# Written by scripts/slurm_local.sh"
pid_dir="$state_dir/pids"
daemons=(munged slurmctld slurmd)

log() { echo "slurm_local: $*" >&2; }

# PID recorded for a daemon, if that process is still alive and still the daemon we started
# (a recycled PID must never be killed).
live_pid() {
    local name=$1 pid
    [ -f "$pid_dir/$name.pid" ] || return 1
    pid=$(cat "$pid_dir/$name.pid")
    [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null || return 1
    grep -q "$name" "/proc/$pid/cmdline" 2>/dev/null || return 1
    echo "$pid"
}

all_running() {
    local d
    for d in "${daemons[@]}"; do
        live_pid "$d" >/dev/null || return 1
    done
}

node_state() {
    SLURM_CONF="$conf" sinfo --noheader --nodes="$(hostname)" --format=%T 2>/dev/null | head -n 1
}

write_conf() {
    local host cpus mem_mb
    host=$(hostname)
    cpus=$(nproc)
    # slurmd drains a node whose configured memory exceeds what it finds, so take the figure
    # slurmd itself measures (falls back to MemTotal).
    mem_mb=$(slurmd -C 2>/dev/null | sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' | head -n 1)
    if [ -z "$mem_mb" ]; then
        mem_mb=$(awk '/MemTotal/ {print int($2 / 1024)}' /proc/meminfo)
    fi
    mkdir -p "$state_dir"/{spool,state,log,munge}
    cat > "$conf" <<EOF
$marker: a single-node test cluster, not for production.
ClusterName=hsrdyna-local
# The loopback address, so the cluster works where the hostname does not resolve.
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$state_dir/munge/munge.socket
StateSaveLocation=$state_dir/state
SlurmdSpoolDir=$state_dir/spool
SlurmctldPidFile=$state_dir/slurmctld.pid
SlurmdPidFile=$state_dir/slurmd.pid
SlurmctldLogFile=$state_dir/log/slurmctld.log
SlurmdLogFile=$state_dir/log/slurmd.log
SlurmctldDebug=info
SlurmdDebug=info
# no systemd/cgroups here
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
# no slurmdbd: squeue is the status source, see MinJobAge
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
# Finished jobs stay visible to squeue (and scontrol show job) for 30 min, so Snakemake's
# squeue status checks and the test's job history see them.
MinJobAge=1800
MailProg=/bin/true
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$mem_mb State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
EOF
}

# Point /etc/slurm/slurm.conf at our config (see the header for why), unless it is a real
# config or belongs to another local cluster that is still up.
link_etc_conf() {
    local target other
    if [ -L "$etc_conf" ]; then
        target=$(readlink "$etc_conf")
        [ "$target" = "$conf" ] && return 0
        if [ -e "$target" ] && ! head -n 1 "$target" | grep -qF "$marker"; then
            log "$etc_conf links to $target, which is not ours: not touching it"
            return 1
        fi
        other=$(dirname "$target")
        if HSRDYNA_SLURM_DIR="$other" "${BASH_SOURCE[0]}" status >/dev/null 2>&1; then
            log "another local cluster is running (state dir $other): stop it first"
            return 1
        fi
        rm -f "$etc_conf"
    elif [ -e "$etc_conf" ]; then
        log "$etc_conf is a real SLURM config: not replacing it; is SLURM already set up here?"
        return 1
    fi
    mkdir -p "$(dirname "$etc_conf")"
    ln -s "$conf" "$etc_conf"
}

start_daemon() {
    # $1 = name, rest = command line. setsid: the daemon must outlive this script and must
    # not get the terminal's SIGINT; its PID is that of the exec'd daemon.
    local name=$1
    shift
    setsid "$@" >>"$state_dir/log/$name.out" 2>&1 < /dev/null &
    echo $! > "$pid_dir/$name.pid"
}

cmd_start() {
    local d
    local cmd
    for cmd in munged mungekey slurmctld slurmd sinfo; do
        command -v "$cmd" >/dev/null 2>&1 || {
            log "$cmd not found: run scripts/install_slurm.sh (needs root and apt)"
            exit 2
        }
    done
    if all_running; then
        log "already running (state dir $state_dir)"
        cmd_status
        return 0
    fi
    # A half-started cluster (some daemon died) is torn down and started afresh.
    cmd_stop >/dev/null 2>&1 || true
    mkdir -p "$state_dir" "$pid_dir"
    # munged refuses key/socket directories that others can write to.
    chmod 700 "$state_dir"
    write_conf
    link_etc_conf || exit 1
    chmod 700 "$state_dir/munge"
    if [ ! -s "$state_dir/munge/munge.key" ]; then
        mungekey --create --keyfile="$state_dir/munge/munge.key" --bits=1024
        chmod 400 "$state_dir/munge/munge.key"
    fi

    start_daemon munged munged --foreground --force \
        --key-file="$state_dir/munge/munge.key" \
        --socket="$state_dir/munge/munge.socket" \
        --pid-file="$state_dir/munge/munged.pid" \
        --seed-file="$state_dir/munge/munged.seed" \
        --log-file="$state_dir/log/munged.log"
    wait_for "munge socket" test -S "$state_dir/munge/munge.socket"
    start_daemon slurmctld slurmctld -D -i -f "$conf"
    wait_for "slurmctld" env SLURM_CONF="$conf" scontrol ping
    start_daemon slurmd slurmd -D -f "$conf"
    wait_for "node $(hostname) idle" node_is_idle
    for d in "${daemons[@]}"; do
        log "$d pid $(cat "$pid_dir/$d.pid")"
    done
    log "cluster up; use it with: export SLURM_CONF=$conf"
}

node_is_idle() {
    local state
    state=$(node_state)
    # A node that came back from an earlier run may still say "down" or "drained" once.
    case "$state" in
        idle*) return 0 ;;
        down* | drain*) SLURM_CONF="$conf" scontrol update nodename="$(hostname)" state=resume \
            >/dev/null 2>&1 || true ;;
    esac
    return 1
}

wait_for() {
    local what=$1 deadline d
    shift
    deadline=$((SECONDS + start_timeout_s))
    until "$@" >/dev/null 2>&1; do
        for d in "${daemons[@]}"; do
            if [ -f "$pid_dir/$d.pid" ] && ! live_pid "$d" >/dev/null; then
                log "$d exited while waiting for $what; its log:"
                tail -n 20 "$state_dir/log/$d.log" "$state_dir/log/$d.out" >&2 2>/dev/null || true
                cmd_stop >/dev/null 2>&1 || true
                exit 1
            fi
        done
        if [ "$SECONDS" -ge "$deadline" ]; then
            log "timed out after ${start_timeout_s}s waiting for $what"
            tail -n 20 "$state_dir"/log/*.log >&2 2>/dev/null || true
            cmd_stop >/dev/null 2>&1 || true
            exit 1
        fi
        sleep 0.5
    done
}

cmd_stop() {
    local d pid _
    # slurmd first so no job is started while slurmctld goes away; munged last since the
    # others authenticate through it while shutting down.
    for d in slurmd slurmctld munged; do
        if pid=$(live_pid "$d"); then
            kill -TERM "$pid" 2>/dev/null || true
            for _ in $(seq 1 50); do
                kill -0 "$pid" 2>/dev/null || break
                sleep 0.2
            done
            if kill -0 "$pid" 2>/dev/null; then
                log "$d ($pid) ignored SIGTERM, sending SIGKILL"
                kill -KILL "$pid" 2>/dev/null || true
            fi
            log "stopped $d (pid $pid)"
        fi
        rm -f "$pid_dir/$d.pid"
    done
    # Job steps of killed jobs are children of slurmstepd processes that slurmd started;
    # with proctrack/linuxproc they die with their job, nothing else to reap here.
    rm -f "$state_dir/munge/munge.socket" "$state_dir/munge/munge.socket.lock"
    # Our /etc link only; config, logs and the munge key stay in the state dir for post-mortems.
    if [ -L "$etc_conf" ] && [ "$(readlink "$etc_conf")" = "$conf" ]; then
        rm -f "$etc_conf"
    fi
}

cmd_status() {
    local d pid rc=0
    for d in "${daemons[@]}"; do
        if pid=$(live_pid "$d"); then
            echo "$d running (pid $pid)"
        else
            echo "$d not running"
            rc=3
        fi
    done
    if [ "$rc" -eq 0 ]; then
        SLURM_CONF="$conf" sinfo
        echo "export SLURM_CONF=$conf"
    fi
    return "$rc"
}

case "${1:-}" in
    start) cmd_start ;;
    stop) cmd_stop ;;
    status) cmd_status ;;
    env) echo "export SLURM_CONF=$conf" ;;
    *)
        echo "usage: $0 start|stop|status|env" >&2
        exit 64
        ;;
esac
