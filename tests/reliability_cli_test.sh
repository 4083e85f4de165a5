#!/usr/bin/env bash
# tests/reliability_cli_test.sh QJULIA WORKDIR: interruption and faults, for real.
#   - SIGINT and SIGTERM during a render stop it within 1 s, exit 130 / 143, remove the
#     temporary file and leave the existing output untouched; the same for animate, whose
#     manifest still logs every frame it finished;
#   - two renders writing one path at once leave one complete image, one or the other;
#   - a full disk (a 64 KiB tmpfs) is an I/O error, exit 1, with no partial file.
set -euo pipefail
qjulia=$1
work=$2
scene=$(cd "$(dirname "$0")/../scenes" && pwd)/default.toml
. "$(dirname "$0")/cli_support.sh"
fresh_workdir "$work"
cd "$work"

# Milliseconds since the epoch.
now() { date +%s%3N; }

# ---- Signals: render ----------------------------------------------------------------------
"$qjulia" render "$scene" -o keep.exr --width 32 --height 24 -q >/dev/null
before=$(sha256sum keep.exr)
for signal in INT TERM; do
    expected=$([ "$signal" = INT ] && echo 130 || echo 143)
    "$qjulia" render "$scene" -o keep.exr --width 1920 --height 1080 --spp 64 2>progress.txt &
    pid=$!
    for _ in $(seq 100); do grep -q "tiles" progress.txt 2>/dev/null && break; sleep 0.05; done
    grep -q "tiles" progress.txt || fail "the render did not start"
    sent=$(now)
    kill -"$signal" "$pid"
    code=0
    wait "$pid" || code=$?
    took=$(($(now) - sent))
    [ "$code" -eq "$expected" ] || fail "SIG$signal: exit $code, expected $expected"
    [ "$took" -lt 1000 ] || fail "SIG$signal: took $took ms to stop"
    [ "$(sha256sum keep.exr)" = "$before" ] || fail "SIG$signal changed the existing keep.exr"
    ! ls .keep.tmp-* >/dev/null 2>&1 || fail "SIG$signal left a temporary file: $(ls -a)"
    echo "SIG$signal: stopped in $took ms, exit $code, keep.exr untouched"
done

# ---- Signals: a poster streamed band by band ------------------------------------------------
# 6000x6000 with every AOV renders in bands of 160 rows, streamed into a temporary file that
# exists while it renders; an interrupt must remove it.
"$qjulia" render "$scene" -o poster.exr --width 6000 --height 6000 2>progress.txt &
pid=$!
for _ in $(seq 400); do ls .poster.tmp-* >/dev/null 2>&1 && break; sleep 0.05; done
ls .poster.tmp-* >/dev/null 2>&1 || fail "the streamed poster has no temporary file while rendering"
sleep 0.3
kill -INT "$pid"
code=0
wait "$pid" || code=$?
[ "$code" -eq 130 ] || fail "poster SIGINT: exit $code"
! ls .poster.tmp-* >/dev/null 2>&1 || fail "poster SIGINT left its temporary file"
[ ! -e poster.exr ] || fail "poster SIGINT left poster.exr"
echo "poster SIGINT: exit 130, the streamed temporary file removed"

# ---- Signals: animate ---------------------------------------------------------------------
cat >anim.toml <<'TOML'
[image]
width = 640
height = 360
samples = 16
[output]
path = "anim/f_####.exr"
[animation]
frames = 50
[[animation.track]]
key = "fractal.rotation_4d.degrees"
keys = [{ frame = 0, value = 0.0 }, { frame = 50, value = 90.0 }]
TOML
"$qjulia" animate anim.toml 2>progress.txt &
pid=$!
for _ in $(seq 1200); do grep -q "\[1/50\]" progress.txt 2>/dev/null && break; sleep 0.05; done
grep -q "\[1/50\]" progress.txt || fail "animate wrote no frame in 60 s: $(cat progress.txt)"
sent=$(now)
kill -INT "$pid"
code=0
wait "$pid" || code=$?
took=$(($(now) - sent))
[ "$code" -eq 130 ] || fail "animate SIGINT: exit $code: $(cat progress.txt)"
[ "$took" -lt 1000 ] || fail "animate SIGINT: took $took ms"
! ls anim/.f_*.tmp-* >/dev/null 2>&1 || fail "animate left a temporary file"
for f in anim/f_*.exr; do iinfo "$f" >/dev/null || fail "$f is partial"; done
# The manifest takes finished frames in batches: the interrupted run still logs every one.
whole=$(ls anim/f_*.exr | wc -l)
logged=$(grep -c '"status": "done"' anim/f.manifest.json || true)
[ "$logged" -eq "$whole" ] || fail "animate SIGINT: $whole whole frames, $logged logged as done"
echo "animate SIGINT: stopped in $took ms with $whole whole frames, each logged as done"

# ---- The manifest, batched, still logs every frame an interrupted run finished ------------
# Frames of a few milliseconds: many are finished but not yet logged when the signal comes.
cat >quick.toml <<'TOML'
[image]
width = 64
height = 48
[output]
path = "quick/f_####.exr"
[animation]
frames = 3000
[[animation.track]]
key = "fractal.rotation_4d.degrees"
keys = [{ frame = 0, value = 0.0 }, { frame = 3000, value = 360.0 }]
TOML
"$qjulia" animate quick.toml -q >/dev/null 2>&1 &
pid=$!
for _ in $(seq 400); do [ "$(ls quick/f_*.exr 2>/dev/null | wc -l)" -ge 20 ] && break; sleep 0.05; done
kill -INT "$pid"
code=0
wait "$pid" || code=$?
[ "$code" -eq 130 ] || fail "quick animate SIGINT: exit $code"
whole=$(ls quick/f_*.exr | wc -l)
[ "$whole" -ge 20 ] && [ "$whole" -lt 3000 ] || fail "the signal came at $whole frames"
logged=$(grep -c '"status": "done"' quick/f.manifest.json || true)
[ "$logged" -eq "$whole" ] || fail "quick animate SIGINT: $whole whole frames, $logged logged as done"
echo "quick animate SIGINT: $whole frames, each logged as done"

# ---- Two renders, one path ----------------------------------------------------------------
"$qjulia" render "$scene" -o a.exr --width 320 --height 180 -q --set 'fractal.c=[-0.2,0.8,0,0]' >/dev/null
"$qjulia" render "$scene" -o b.exr --width 320 --height 180 -q --set 'fractal.c=[-1,0.2,0,0]' >/dev/null
for round in 1 2 3; do
    "$qjulia" render "$scene" -o same.exr --width 320 --height 180 -q --set 'fractal.c=[-0.2,0.8,0,0]' >/dev/null &
    first=$!
    "$qjulia" render "$scene" -o same.exr --width 320 --height 180 -q --set 'fractal.c=[-1,0.2,0,0]' >/dev/null &
    second=$!
    wait "$first" || fail "the first concurrent render failed"
    wait "$second" || fail "the second concurrent render failed"
    if ! idiff -fail 0 -warn 0 same.exr a.exr >/dev/null && ! idiff -fail 0 -warn 0 same.exr b.exr >/dev/null; then
        fail "round $round: same.exr is neither render: a mixed file"
    fi
done
echo "concurrent writers: one complete image each time"

# ---- A full disk --------------------------------------------------------------------------
mkdir -p full
if mount -t tmpfs -o size=64k tmpfs full 2>/dev/null; then
    trap 'umount "$work/full" 2>/dev/null || true' EXIT
    code=0
    "$qjulia" render "$scene" -o full/big.exr --width 512 --height 512 -q 2>err.txt || code=$?
    [ "$code" -eq 1 ] || fail "full disk: exit $code, expected 1"
    grep -q "cannot write full/big.exr" err.txt || fail "full disk: $(cat err.txt)"
    [ -z "$(ls -A full)" ] || fail "full disk left files: $(ls -A full)"
    # A file under the writer's 1 MiB buffer fails only when the buffer goes out, at close.
    code=0
    "$qjulia" render "$scene" -o full/small.exr --width 128 --height 128 -q \
        --set 'output.compression="none"' 2>small.txt || code=$?
    [ "$code" -eq 1 ] || fail "full disk, small file: exit $code, expected 1"
    grep -q "cannot write full/small.exr: No space left on device" small.txt ||
        fail "full disk, small file: $(cat small.txt)"
    [ -z "$(ls -A full)" ] || fail "full disk left files: $(ls -A full)"
    umount full
    trap - EXIT
    echo "full disk: exit 1, $(head -c 120 err.txt)"
else
    echo "full disk: SKIPPED (mounting a tmpfs needs root)"
fi
echo "reliability: all checks passed"
