#!/usr/bin/env bash
# tests/slurm_test.sh QJULIA SOURCE_DIR WORKDIR: qjulia animate on a real Slurm (label: slurm).
#
# Starts a private single-node cluster (scripts/slurm/local-cluster.sh: munged, slurmctld and
# slurmd on localhost), then:
#   1. a 4-task array renders a 12-frame 64x64 animation; every frame exists once, reads back
#      whole and matches a local single-process render bit for bit;
#   2. a second, slower array has one task cancelled (scancel) while it renders; nothing partial
#      is left under a final name, and a resubmission with --resume completes the sequence.
# The daemons are stopped on exit, whatever happens.
set -euo pipefail
qjulia=$1
source_dir=$2
work=$3
. "$(dirname "$0")/cli_support.sh"
# A run cut off before its trap ran leaves its daemons up, and their pid files would go with the
# folder: stop them first.
bash "$source_dir/scripts/slurm/local-cluster.sh" stop "$work/cluster"
fresh_workdir "$work"
cluster="$work/cluster"
sbatch_script="$source_dir/scripts/slurm/render-array.sbatch"

on_fail() {
    for log in "$cluster"/log/*.log "$work"/slurm-*.out; do
        [ -f "$log" ] && { echo "== $log"; tail -n 15 "$log"; }
    done
}
trap 'bash "$source_dir/scripts/slurm/local-cluster.sh" stop "$cluster"' EXIT
status=0
bash "$source_dir/scripts/slurm/local-cluster.sh" start "$cluster" || status=$?
if [ "$status" -eq 77 ]; then
    # A chroot (../shared/tools/fresh-debian-check) has no /sys; real machines and CI do.
    echo "SKIPPED: slurmd needs a mounted cgroup filesystem, which this environment lacks"
    exit 77
fi
[ "$status" -eq 0 ] || fail "the local Slurm cluster did not start"
export SLURM_CONF="$cluster/slurm.conf"
export QJULIA="$qjulia"
cd "$work"

cat >anim.toml <<'TOML'
[image]
width = 64
height = 64
[camera]
position = [0.0, 0.4, 3.2]
look_at = [0.0, 0.0, 0.0]
[fractal]
c = [-0.2, 0.8, 0.0, 0.0]
max_iterations = 10
slice = { basis = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]] }
[output]
path = "local/f_####.exr"
[animation]
frames = 12
[[animation.track]]
key = "fractal.rotation_4d.degrees"
keys = [{ frame = 0, value = 0.0 }, { frame = 12, value = 180.0 }]
TOML

# Waits (bounded) until job $1 has left the queue.
wait_for_job() {
    local listed
    for _ in $(seq 600); do
        # Only a successful, empty listing means done: a transient squeue error is not.
        if listed=$(squeue -h -j "$1" 2>/dev/null) && [ -z "$listed" ]; then return 0; fi
        sleep 0.2
    done
    fail "job $1 did not finish in 120 s"
}

# ---- 1. A 4-task array against a local render -----------------------------------------------
"$qjulia" animate anim.toml -q
job=$(sbatch --parsable --array=0-3 --cpus-per-task=1 --output="$work/slurm-%A_%a.out" \
    "$sbatch_script" anim.toml 'farm/f_####.exr')
wait_for_job "$job"
[ "$(ls farm/f_*.exr | wc -l)" -eq 12 ] || fail "expected 12 frames, got $(ls farm)"
for f in $(seq 0 11); do
    name=$(printf 'f_%04d.exr' "$f")
    idiff -fail 0 -warn 0 "local/$name" "farm/$name" >/dev/null ||
        fail "frame $f from the farm differs from the local render"
done
"$qjulia" animate anim.toml -o 'farm/f_####.exr' --status >/dev/null || fail "farm run incomplete"
for shard in 0 1 2 3; do
    grep -q "\"shard\": \"$shard/4\"" farm/f.manifest.json || fail "manifest lacks shard $shard/4"
done
echo "slurm: 12 frames from 4 array tasks match the local render"

# ---- 2. scancel one task mid-run, then resubmit with --resume -------------------------------
slow=(--spp 64 --set 'image.width=96' --set 'image.height=96')
job=$(sbatch --parsable --array=0-3 --cpus-per-task=1 --output="$work/slurm-%A_%a.out" \
    "$sbatch_script" anim.toml 'cancel/f_####.exr' "${slow[@]}")
# Cancel task 1 once it has started rendering (its first frame is 1).
for _ in $(seq 600); do
    state=$(squeue -h -j "${job}_1" -o %T 2>/dev/null || true)
    [ "$state" = RUNNING ] && [ -f cancel/f.manifest.json ] && break
    sleep 0.1
done
scancel "${job}_1"
wait_for_job "$job"
for f in cancel/f_*.exr; do
    [ -e "$f" ] || continue
    iinfo "$f" >/dev/null 2>&1 || fail "$f is partial under its final name"
done
before=$(ls cancel/f_*.exr 2>/dev/null | wc -l)
[ "$before" -lt 12 ] || fail "the cancelled task finished anyway; nothing was tested"
job=$(sbatch --parsable --array=0-3 --cpus-per-task=1 --output="$work/slurm-%A_%a.out" \
    "$sbatch_script" anim.toml 'cancel/f_####.exr' "${slow[@]}")
wait_for_job "$job"
"$qjulia" animate anim.toml -o 'cancel/f_####.exr' "${slow[@]}" --status >status.txt ||
    fail "not complete after the resubmission: $(cat status.txt)"
grep -q "skipped" slurm-"$job"_*.out || fail "the resubmission re-rendered finished frames"
echo "slurm: cancelled at $before of 12 frames; the --resume resubmission completed the sequence"
