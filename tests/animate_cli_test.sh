#!/usr/bin/env bash
# tests/animate_cli_test.sh QJULIA WORKDIR: qjulia animate for real. Shards against a full run
# (bit for bit), --status, stale detection, and --resume after a SIGKILL mid-sequence.
set -euo pipefail
qjulia=$1
work=$2
scripts=$(cd "$(dirname "$0")/../scripts" && pwd)
. "$(dirname "$0")/cli_support.sh"
fresh_workdir "$work"
cd "$work"

cat >anim.toml <<'TOML'
[image]
width = 48
height = 32
[fractal]
c = [-0.2, 0.8, 0.0, 0.0]
max_iterations = 8
[output]
path = "full/f_####.exr"
aovs = ["Z", "N"]
[animation]
frames = 8
[[animation.track]]
key = "fractal.rotation_4d.degrees"
keys = [{ frame = 0, value = 0.0 }, { frame = 8, value = 90.0 }]
TOML

# ---- A full run and a 3-shard run give the same pixels, frame by frame.
"$qjulia" animate anim.toml -q
for i in 0 1 2; do "$qjulia" animate anim.toml -o 'sharded/f_####.exr' --shard "$i/3" -q; done
for f in 0 1 2 3 4 5 6 7; do
    name=$(printf 'f_%04d.exr' "$f")
    [ -f "full/$name" ] || fail "full/$name missing"
    idiff -fail 0 -warn 0 "full/$name" "sharded/$name" >/dev/null ||
        fail "frame $f differs between the full run and its shard"
done
# Shards started at once race to create the output folder: each must carry on.
pids=()
for i in 0 1 2 3; do "$qjulia" animate anim.toml -o "parallel/new/f_####.exr" --shard "$i/4" -q >/dev/null & pids+=($!); done
for pid in "${pids[@]}"; do wait "$pid" || fail "a shard started alongside others failed"; done
[ "$(ls parallel/new/f_*.exr | wc -l)" -eq 8 ] || fail "parallel shards left $(ls parallel/new)"
SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=3 "$qjulia" animate anim.toml -o 'env/f_####.exr' -q
[ "$(ls env/*.exr | wc -l)" -eq 3 ] || fail "SLURM_ARRAY_TASK_ID 1 of 3 should render frames 1, 4, 7"
[ "$(grep -c '"status": "done"' full/f.manifest.json)" -eq 8 ] ||
    fail "the manifest logs $(grep -c '"status": "done"' full/f.manifest.json) of 8 frames as done"

# ---- --status: complete, then stale when the scene changes, missing when a file goes.
"$qjulia" animate anim.toml --status >status.txt || fail "--status of a full run: $(cat status.txt)"
grep -q "8 of 8 done" status.txt || fail "status: $(cat status.txt)"
if "$qjulia" animate anim.toml --status --set fractal.max_iterations=9 >status.txt; then
    fail "--status after a scene change should exit 1"
fi
grep -q "stale:   0-7" status.txt || fail "status after a scene change: $(cat status.txt)"
rm full/f_0003.exr
head -c 300 full/f_0004.exr >cut.exr && mv cut.exr full/f_0005.exr  # truncated
"$qjulia" animate anim.toml --status >status.txt && fail "--status with holes should exit 1"
grep -q "missing: 3" status.txt || fail "status: $(cat status.txt)"
grep -q "stale:   5" status.txt || fail "status: $(cat status.txt)"
"$qjulia" animate anim.toml --resume -q 2>resume.txt >resume.txt
grep -q "2 rendered, 6 skipped" resume.txt || fail "resume: $(cat resume.txt)"
"$qjulia" animate anim.toml --status >/dev/null || fail "not complete after --resume"

# ---- The finished sequence encodes to an MP4 with every frame.
bash "$scripts/encode-video.sh" 'full/f_####.exr' full.mp4 12 >/dev/null
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames \
    -of csv=p=0 full.mp4)
[ "$frames" -eq 8 ] || fail "full.mp4 has $frames frames, expected 8"

# ---- SIGKILL mid-sequence, then --resume: no partial file under a final name, and it completes.
# On one thread and 120 frames the run lasts about a second, so that the kill lands mid-sequence
# even when a loaded machine delays this loop's polls (the threads leave the frames as they are).
sed -e 's/frames = 8/frames = 120/' -e 's/width = 48/width = 160/' -e 's/height = 32/height = 120/' \
    -e 's|full/|killed/|' anim.toml >long.toml
echo '[render]' >>long.toml
"$qjulia" animate long.toml --spp 4 --threads 1 -q &
pid=$!
for _ in $(seq 1200); do
    [ "$(ls killed/*.exr 2>/dev/null | wc -l)" -ge 3 ] && break
    sleep 0.05
done
kill -9 "$pid" || true
wait "$pid" 2>/dev/null || true
finished=$(ls killed/f_*.exr 2>/dev/null | wc -l)
[ "$finished" -ge 3 ] && [ "$finished" -lt 120 ] || fail "the kill came at $finished frames"
for f in killed/f_*.exr; do
    iinfo "$f" >/dev/null 2>&1 || fail "$f is a partial file under its final name"
done
"$qjulia" animate long.toml --spp 4 --status >status.txt && fail "--status of a killed run should exit 1"
grep -q "queued by a run that has not finished them (manifest): .*shard 0/1" status.txt ||
    fail "--status does not show the killed run's frames: $(cat status.txt)"
"$qjulia" animate long.toml --spp 4 --resume -q >resume.txt 2>&1
grep -q "skipped" resume.txt || fail "resume: $(cat resume.txt)"
"$qjulia" animate long.toml --spp 4 --status >status.txt || fail "after kill + resume: $(cat status.txt)"
grep -q "120 of 120 done" status.txt || fail "status: $(cat status.txt)"

# ---- Bad input: exit 2, nothing written.
for args in "--shard 3/3" "--frames 5-2" "--frames 0-8" "-o x.bmpx" "--kernel nope"; do
    # shellcheck disable=SC2086
    if "$qjulia" animate anim.toml -o 'bad/f_####.exr' $args -q 2>err.txt; then
        fail "animate $args succeeded"
    else
        code=$?
        [ "$code" -eq 2 ] || fail "animate $args: exit $code, expected 2: $(cat err.txt)"
    fi
    [ ! -e bad ] || fail "animate $args wrote bad/"
done
echo "animate CLI: all checks passed"
