#!/usr/bin/env bash
# tests/compositing_cli_test.sh QJULIA WORKDIR: images that re-render exactly, for real.
#   - a render with every kind of override (--width, --height, --spp, --set, --crop) embeds the
#     scene as rendered, and `render --from` of its EXR and of its PNG gives the same pixels, bit
#     for bit, in every channel (OpenImageIO's idiff, with no tolerance), as it does for a frame
#     of an animation;
#   - --from refuses to write over the image it reads, and images without a scene;
#   - output.bit_depth = 16 writes 16-bit PNG and TIFF, and is refused for JPEG.
set -euo pipefail
qjulia=$1
work=$2
scenes=$(cd "$(dirname "$0")/../scenes" && pwd)
. "$(dirname "$0")/cli_support.sh"
fresh_workdir "$work"
cd "$work"

# identical A B: every channel of every pixel equal.
identical() {
    idiff -q -a -fail 0 -failpercent 0 -warn 0 "$1" "$2" >idiff.txt 2>&1 ||
        fail "$1 and $2 differ: $(cat idiff.txt)"
}

# The mesh scene from another folder: its mesh path must resolve to the same file.
"$qjulia" render "$scenes/mesh-beside.toml" -q -o first.exr --width 96 --height 64 --spp 2 \
    --crop 10 8 90 60 --set 'fractal.c=[-0.3, 0.62, 0.1, 0]' --set 'output.aovs=["Z", "N", "cryptomatte"]' \
    --set 'background.transparent=true' --preview first.png >/dev/null
mkdir -p elsewhere && cd elsewhere
"$qjulia" render --from ../first.exr -o again.exr -q >/dev/null || fail "--from first.exr"
"$qjulia" render --from ../first.png -o again-from-png.exr -q >/dev/null || fail "--from first.png"
cd "$work"
identical first.exr elsewhere/again.exr
identical first.exr elsewhere/again-from-png.exr
# The embedded scene names every override.
oiiotool --info -v first.exr | grep -A200 "qjulia:scene" >scene.txt
for key in "width = 96" "height = 64" "samples = 2" "crop = \[ 10, 8, 90, 60 \]" "transparent = true"; do
    grep -Eq "$key" scene.txt || fail "the embedded scene lacks '$key': $(cat scene.txt)"
done

# A frame of an animation embeds its own still scene, the track's values applied.
"$qjulia" animate "$scenes/animation/rotation-4d.toml" --frames 3-3 --width 48 --height 32 -q \
    -o anim/f_####.exr >/dev/null || fail "animate"
"$qjulia" render --from anim/f_0003.exr -o anim/again.exr -q >/dev/null || fail "--from a frame"
identical anim/f_0003.exr anim/again.exr

# --from with overrides of its own, and with neither a scene nor --from.
"$qjulia" render --from first.exr -o smaller.exr --set image.crop=[0,0,48,32] -q >/dev/null ||
    fail "--from with --set"
oiiotool --info smaller.exr | grep -Eq "48 x +32" || fail "--from ignored --set: $(oiiotool --info smaller.exr)"

# expect_exit CODE MESSAGE ARGS...: the command exits with CODE and says MESSAGE on stderr.
expect_exit() {
    local expected=$1 message=$2 code=0
    shift 2
    "$qjulia" "$@" >out.txt 2>err.txt || code=$?
    [ "$code" -eq "$expected" ] || fail "$*: exit $code, expected $expected: $(cat err.txt)"
    grep -q -- "$message" err.txt || fail "$*: no '$message' in: $(cat err.txt)"
}
cp first.exr keep.exr
"$qjulia" render --from keep.exr --set 'output.path="keep.exr"' -q >/dev/null 2>err.txt && fail "--from overwrote its image"
grep -q "would write over the image it comes from" err.txt || fail "overwrite: $(cat err.txt)"
identical first.exr keep.exr
expect_exit 2 "give a scene file, or --from IMAGE" render
expect_exit 2 "excludes" render "$scenes/default.toml" --from first.exr
oiiotool --pattern constant:color=0.5,0.5,0.5 8x8 3 -o plain.exr
expect_exit 2 "holds no qjulia scene" render --from plain.exr -o x.exr
expect_exit 2 "only EXR and PNG" render --from first.jpg -o x.exr
expect_exit 2 "cannot read" render --from missing.exr -o x.exr

# 16 bits a channel.
for ext in png tif; do
    "$qjulia" render "$scenes/default.toml" --width 40 --height 30 -q -o deep.$ext \
        --set output.bit_depth=16 >/dev/null || fail "16-bit $ext"
    oiiotool --info deep.$ext | grep -q "uint16" || fail "deep.$ext is not 16-bit: $(oiiotool --info deep.$ext)"
    "$qjulia" render "$scenes/default.toml" --width 40 --height 30 -q -o shallow.$ext >/dev/null
    oiiotool --info shallow.$ext | grep -q "uint8" || fail "shallow.$ext is not 8-bit"
done
expect_exit 2 "holds 8 bits a channel" render "$scenes/default.toml" -o deep.jpg --set output.bit_depth=16
[ ! -e deep.jpg ] || fail "a 16-bit JPEG was written"

echo "compositing: all passed"
