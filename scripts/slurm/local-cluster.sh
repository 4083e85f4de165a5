#!/usr/bin/env bash
# local-cluster.sh: a private single-node Slurm cluster on localhost, for the integration test.
#
#   local-cluster.sh start DIR   writes DIR/slurm.conf, starts munged, slurmctld and slurmd
#   local-cluster.sh stop DIR    stops them (and nothing else); also those of an earlier run in
#                                DIR that was cut off before it stopped them
#
# Everything lives in DIR: the munge key and socket, the Slurm state, spool, logs and pid files,
# on ports picked at random, so it neither needs nor touches /etc/slurm or a system munged.
# Jobs see it through SLURM_CONF=DIR/slurm.conf. Runs as root (the daemons' user) or as any user
# when run unprivileged with SlurmUser set to that user.
set -euo pipefail

command=${1:?usage: local-cluster.sh start|stop DIR}
dir=${2:?usage: local-cluster.sh start|stop DIR}

# Stops daemon $2 whose pid file is $1. Only a process of that name: a pid file left by a run that
# was cut off (the machine restarted, say) may name an unrelated process by now.
stop_pid_file() {
    local file=$1 name=$2
    [ -f "$file" ] || return 0
    local pid
    pid=$(cat "$file")
    if [ "$(cat "/proc/$pid/comm" 2>/dev/null)" = "$name" ]; then
        kill "$pid" 2>/dev/null || true
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
        kill -9 "$pid" 2>/dev/null || true
    fi
    rm -f "$file"
}

if [ "$command" = stop ]; then
    stop_pid_file "$dir/slurmd.pid" slurmd
    stop_pid_file "$dir/slurmctld.pid" slurmctld
    stop_pid_file "$dir/munged.pid" munged
    exit 0
fi
[ "$command" = start ] || { echo "local-cluster: unknown command $command" >&2; exit 2; }

# slurmd 22.05 (Debian 12) cannot start without a mounted cgroup filesystem, whatever the
# plugins; a chroot or a bare container lacks one. Say so, with a distinct exit code.
if ! [ -e /sys/fs/cgroup/cgroup.controllers ] && ! [ -d /sys/fs/cgroup/cpu ] &&
    ! [ -d /sys/fs/cgroup/memory ]; then
    echo "local-cluster: no cgroup filesystem at /sys/fs/cgroup; slurmd cannot run here" >&2
    exit 77
fi

# ---- Munge: a private key and socket -------------------------------------------------------
mkdir -p "$dir"
chmod 700 "$dir"
dir=$(cd "$dir" && pwd)
mkdir -p "$dir/munge" "$dir/state" "$dir/spool" "$dir/log"
chmod 700 "$dir/munge"
head -c 1024 /dev/urandom >"$dir/munge/munge.key"
chmod 400 "$dir/munge/munge.key"
munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
    --pid-file="$dir/munged.pid" --log-file="$dir/log/munged.log" \
    --seed-file="$dir/munge/seed"

# ---- slurm.conf ----------------------------------------------------------------------------
user=$(id -un)
host=$(hostname -s)
cpus=$(nproc)
memory_mb=$(( $(awk '/MemTotal/ {print $2}' /proc/meminfo) / 1024 * 9 / 10 ))
port=$(( 20000 + RANDOM % 20000 ))
cat >"$dir/slurm.conf" <<CONF
ClusterName=qjulia-local
SlurmctldHost=$host(127.0.0.1)
SlurmUser=$user
SlurmdUser=$user
SlurmctldPort=$port
SlurmdPort=$(( port + 1 ))
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/munge/socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
ReturnToService=2
SlurmdTimeout=30
InactiveLimit=0
KillWait=5
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=$memory_mb State=UNKNOWN
PartitionName=local Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF

# ---- Daemons -------------------------------------------------------------------------------
export SLURM_CONF=$dir/slurm.conf
slurmctld -i
slurmd
# Whether this cluster's daemon $1 runs: its pid file names a live process. sinfo alone is not
# enough: a daemon of a stale cluster left by an interrupted run can answer it while ours died
# (a port taken, say), and the jobs would then wait for a controller that is not there.
alive() { [ -s "$dir/$1.pid" ] && kill -0 "$(cat "$dir/$1.pid")" 2>/dev/null; }
died() { [ -s "$dir/$1.pid" ] && ! kill -0 "$(cat "$dir/$1.pid")" 2>/dev/null; }
for _ in $(seq 100); do
    for daemon in slurmctld slurmd; do
        if died "$daemon"; then
            echo "local-cluster: $daemon exited; logs in $dir/log" >&2
            tail -n 20 "$dir"/log/*.log >&2 || true
            exit 1
        fi
    done
    if alive slurmctld && alive slurmd &&
        sinfo -h -o %t 2>/dev/null | grep -qE '^(idle|mix|alloc)'; then
        echo "local-cluster: up (SLURM_CONF=$dir/slurm.conf)"
        exit 0
    fi
    sleep 0.2
done
echo "local-cluster: the node did not come up; logs in $dir/log" >&2
tail -n 20 "$dir"/log/*.log >&2 || true
exit 1
