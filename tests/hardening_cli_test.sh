#!/usr/bin/env bash
# tests/hardening_cli_test.sh QJULIA WORKDIR: hostile conditions, for real.
#   - a second SIGINT right after the first still removes the temporary file;
#   - progress and summaries written to a closed pipe do not stop a render: the output is
#     complete and the exit code 0;
#   - a FIFO or a link to a device under a frame's name is stale for --status and --resume,
#     which never block on it;
#   - one frame, and --status, of a million-frame sequence, without checking every frame first;
#   - a NUL in a path, an unaddressable --memory-limit, an empty --frames, a misspelt command
#     and a JPEG wider than libjpeg allows are bad input (exit 2), with messages that say so;
#   - on a full disk (a 64 KiB tmpfs, where this test may mount one) PNG, JPEG, EXR, TIFF, a
#     preview and a contact sheet fail with exit 1 and leave the user's file as it was.
set -euo pipefail
qjulia=$1
work=$2
scene=$(cd "$(dirname "$0")/../scenes" && pwd)/default.toml
. "$(dirname "$0")/cli_support.sh"
fresh_workdir "$work"
cd "$work"

# expect_bad_input MESSAGE_REGEX COMMAND...: exit 2, and stderr matches.
expect_bad_input() {
    local pattern=$1
    shift
    local code=0
    "$@" >out.txt 2>err.txt || code=$?
    [ "$code" -eq 2 ] || fail "$*: exit $code, expected 2: $(cat err.txt)"
    grep -Eq -e "$pattern" err.txt || fail "$*: stderr does not match '$pattern': $(cat err.txt)"
}

# ---- Two SIGINTs close together -------------------------------------------------------------
for round in 1 2 3; do
    "$qjulia" render "$scene" -o poster.exr --width 4000 --height 4000 -q 2>/dev/null &
    pid=$!
    for _ in $(seq 400); do ls .poster.tmp-* >/dev/null 2>&1 && break; sleep 0.02; done
    ls .poster.tmp-* >/dev/null 2>&1 || fail "the streamed poster has no temporary file"
    kill -INT "$pid"
    sleep 0.005
    kill -INT "$pid" 2>/dev/null || true
    code=0
    wait "$pid" || code=$?
    [ "$code" -eq 130 ] || fail "double SIGINT: exit $code"
    ! ls .poster.tmp-* >/dev/null 2>&1 || fail "double SIGINT left a temporary file: $(ls -a)"
    [ ! -e poster.exr ] || fail "double SIGINT left poster.exr"
done
echo "double SIGINT: exit 130 and nothing left behind, 3 of 3"

# ---- Closed pipes -----------------------------------------------------------------------------
# The reader of stderr goes away after 5 bytes, while the progress lines keep coming.
set +o pipefail
"$qjulia" render "$scene" -o piped.exr --width 1200 --height 1200 2>&1 >/dev/null | head -c 5 \
    >/dev/null
code=${PIPESTATUS[0]}
set -o pipefail
[ "$code" -eq 0 ] || fail "closed stderr: exit $code"
iinfo piped.exr >/dev/null || fail "closed stderr: piped.exr is not a complete image"
! ls .piped.tmp-* >/dev/null 2>&1 || fail "closed stderr left a temporary file"
# stdout closed before the summary line.
set +o pipefail
"$qjulia" render "$scene" -o summary.png --width 64 --height 48 -q | true
code=${PIPESTATUS[0]}
set -o pipefail
[ "$code" -eq 0 ] || fail "closed stdout: exit $code"
[ -s summary.png ] || fail "closed stdout: no summary.png"
echo "closed pipes: the renders finished, exit 0"

# ---- Frames that are not regular files --------------------------------------------------------
cat >anim.toml <<'TOML'
[image]
width = 32
height = 24
[fractal]
max_iterations = 6
[output]
path = "anim/f_####.exr"
[animation]
frames = 4
[[animation.track]]
key = "fractal.rotation_4d.degrees"
keys = [{ frame = 0, value = 0.0 }, { frame = 4, value = 90.0 }]
TOML
"$qjulia" animate anim.toml -q >/dev/null
rm anim/f_0002.exr anim/f_0003.exr
mkfifo anim/f_0002.exr
ln -s /dev/zero anim/f_0003.exr
code=0
timeout 30 "$qjulia" animate anim.toml --status >status.txt 2>&1 || code=$?
[ "$code" -ne 124 ] || fail "--status blocked on a FIFO"
[ "$code" -eq 1 ] || fail "--status: exit $code, expected 1 (not all done): $(cat status.txt)"
grep -q "f_0002.exr: not a regular file" status.txt || fail "--status: $(cat status.txt)"
grep -q "f_0003.exr: not a regular file" status.txt || fail "--status: $(cat status.txt)"
code=0
timeout 60 "$qjulia" animate anim.toml --resume -q >/dev/null 2>&1 || code=$?
[ "$code" -eq 0 ] || fail "--resume over a FIFO: exit $code"
[ -f anim/f_0002.exr ] && [ ! -p anim/f_0002.exr ] || fail "--resume left the FIFO"
[ ! -L anim/f_0003.exr ] || fail "--resume left the link to /dev/zero"
timeout 30 "$qjulia" animate anim.toml --status >/dev/null || fail "not complete after --resume"
echo "FIFO and device frames: stale, re-rendered by --resume"
# A manifest that is a directory: a clear error naming it, not a stream's.
mkdir -p mdir/shot/f.manifest.json
sed -e 's|anim/f_|mdir/shot/f_|' anim.toml >mdir.toml
code=0
"$qjulia" animate mdir.toml --status >out.txt 2>err.txt || code=$?
[ "$code" -eq 1 ] || fail "a manifest directory: exit $code"
grep -q "cannot read manifest mdir/shot/f.manifest.json: a directory" err.txt ||
    fail "a manifest directory: $(cat err.txt)"

# ---- A million frames -------------------------------------------------------------------------
# A run checks the frames it renders (and a spot check of the rest), and --status renders
# nothing and checks none: one frame of a million-frame sequence is one frame's work.
sed 's/^frames = .*/frames = 1000000/' "$(dirname "$scene")/animation/rotation-4d.toml" >million.toml
grep -q "^frames = 1000000" million.toml || fail "no frames key to raise in rotation-4d.toml"
"$qjulia" animate million.toml --frames 0-0 --width 16 --height 12 -q -o "million/f_#######.exr" \
    >/dev/null || fail "frame 0 of a million"
code=0
"$qjulia" animate million.toml --status --width 16 --height 12 -o "million/f_#######.exr" \
    >status.txt || code=$?
[ "$code" -eq 1 ] || fail "--status of a million frames, one done: exit $code, expected 1"
grep -q "1 of 1000000 done" status.txt || fail "--status of a million frames: $(cat status.txt)"
echo "a million frames: one rendered, --status of all"

# ---- Bad input -------------------------------------------------------------------------------
mkdir -p o
printf '[output]\npath = "o/x\\u0000.exr"\n' >nul.toml
expect_bad_input "nul.toml:2:8: 'output.path': a path cannot contain a NUL character" \
    "$qjulia" render nul.toml -q
[ -z "$(ls o)" ] || fail "a NUL path wrote $(ls o)"
printf '[[object]]\ntype = "mesh"\npath = "m\\u0000.obj"\n' >nulmesh.toml
expect_bad_input "'object.0.path': a path cannot contain a NUL character" \
    "$qjulia" render nulmesh.toml -o o/y.exr -q
for size in 1e30 17179869184G 18446744073709551615; do
    expect_bad_input "--memory-limit $size: more than can be addressed" \
        "$qjulia" render "$scene" -o o/z.exr --memory-limit "$size" -q
done
expect_bad_input "unknown command 'rendr'; did you mean 'render'\\?" "$qjulia" rendr "$scene"
expect_bad_input "--frames" "$qjulia" animate anim.toml --frames "" -q
[ -z "$(ls o)" ] || fail "bad input wrote $(ls o)"
echo "bad input: NUL paths, link loops, unaddressable sizes, empty --frames, a misspelt command, wide JPEGs: exit 2"
ln -s loop-b.toml loop-a.toml
ln -s loop-a.toml loop-b.toml
expect_bad_input "cannot read scene file loop-a.toml: Too many levels of symbolic links" \
    "$qjulia" render loop-a.toml -q
ln -s loop-b.obj loop-a.obj
ln -s loop-a.obj loop-b.obj
printf '[[object]]\ntype = "mesh"\npath = "loop-a.obj"\n' >loopmesh.toml
expect_bad_input "loop-a.obj:1: Too many levels of symbolic links" \
    "$qjulia" render loopmesh.toml -o o/m.exr -q
expect_bad_input "wide.jpg: a JPEG is at most 65500 pixels" \
    "$qjulia" render "$scene" --width 65501 --height 8 -o o/wide.jpg -q
expect_bad_input "a JPEG is at most 65500 pixels" \
    "$qjulia" render "$scene" --width 8 --height 65501 -o o/tall.exr --preview o/tall.jpg -q
[ -z "$(ls -A o)" ] || fail "an over-wide JPEG left $(ls -A o)"

# ---- A full disk ------------------------------------------------------------------------------
disk="$work/disk"
mkdir -p "$disk"
if mount -t tmpfs -o size=64k tmpfs "$disk" 2>/dev/null; then
    trap 'umount "$disk" 2>/dev/null || true' EXIT
    # expect_full_disk FILE COMMAND...: exit 1, FILE (made small beforehand) unchanged, and no
    # temporary file anywhere on the disk.
    expect_full_disk() {
        local file=$1
        shift
        local before code=0
        before=$(sha256sum "$file")
        "$@" >out.txt 2>err.txt || code=$?
        [ "$code" -eq 1 ] || fail "full disk, $*: exit $code, expected 1: $(cat err.txt)"
        grep -q "No space left on device" err.txt || fail "full disk, $*: $(cat err.txt)"
        [ "$(sha256sum "$file")" = "$before" ] || fail "full disk, $*: $file was replaced"
        [ -z "$(ls -A "$disk" | grep '\.tmp-')" ] || fail "full disk, $*: left $(ls -A "$disk")"
    }
    for ext in png jpg exr tif; do
        "$qjulia" render "$scene" --width 16 --height 16 -o "$disk/keep.$ext" -q >/dev/null
        expect_full_disk "$disk/keep.$ext" \
            "$qjulia" render "$scene" --width 1200 --height 1200 -o "$disk/keep.$ext" -q
    done
    expect_full_disk "$disk/keep.png" "$qjulia" render "$scene" --width 1200 --height 1200 \
        -o "$work/full.exr" --preview "$disk/keep.png" -q
    sed -e 's/width = 32/width = 600/' -e 's/height = 24/height = 450/' anim.toml >big.toml
    "$qjulia" animate big.toml -q >/dev/null
    "$qjulia" animate big.toml --resume --contact-sheet "$disk/keep.png" -q >/dev/null 2>&1 &&
        [ "$(stat -c %s "$disk/keep.png")" -lt 60000 ] &&
        fail "the contact sheet fits the small disk: the test proves nothing"
    "$qjulia" render "$scene" --width 16 --height 16 -o "$disk/keep.png" -q >/dev/null
    expect_full_disk "$disk/keep.png" \
        "$qjulia" animate big.toml --resume --contact-sheet "$disk/keep.png" -q
    echo "full disk: PNG, JPEG, EXR, TIFF, a preview and a contact sheet fail cleanly, the old files kept"
else
    echo "full disk: SKIPPED, no tmpfs can be mounted here"
fi
echo "hardening: all passed"
