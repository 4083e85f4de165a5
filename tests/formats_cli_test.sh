#!/usr/bin/env bash
# tests/formats_cli_test.sh QJULIA WORKDIR: which libraries each output format loads, for real.
#   - the binary links no OpenImageIO, and --version, info, EXR and PNG renders (with --resume
#     and --status of either) work with the OpenImageIO module missing;
#   - a JPEG, a TIFF and a contact sheet without the module fail with exit 1, a message that
#     names the module and says how to point at it, and nothing left behind;
#   - with the module, every format writes, and JPEG and TIFF frames read back as done.
set -euo pipefail
qjulia=$1
work=$2
scenes=$(cd "$(dirname "$0")/../scenes" && pwd)
. "$(dirname "$0")/cli_support.sh"
fresh_workdir "$work"
cd "$work"

if ldd "$qjulia" | grep -q OpenImageIO; then
    fail "qjulia links OpenImageIO: $(ldd "$qjulia" | grep OpenImageIO)"
fi

missing=$work/no-such-module.so
export QJULIA_OIIO_MODULE=$missing
"$qjulia" --version >/dev/null || fail "--version needs the module"
"$qjulia" info >info.txt || fail "info needs the module"
grep -q "OpenImageIO .*$missing (missing)" info.txt || fail "info does not say the module is missing: $(cat info.txt)"
"$qjulia" render "$scenes/default.toml" --width 48 --height 32 -q -o still.exr --preview still.png ||
    fail "EXR with a PNG preview needs the module"
[ -s still.exr ] && [ -s still.png ] || fail "EXR or PNG not written"

# sequence_done EXT: three frames rendered to .EXT, and --status finds all three done (it reads
# each back and checks its stamp).
sequence_done() {
    local ext=$1
    "$qjulia" animate "$scenes/animation/rotation-4d.toml" --frames 0-2 --width 32 --height 24 \
        -q -o "seq-$ext/f_####.$ext" >/dev/null || fail "animate to .$ext"
    "$qjulia" animate "$scenes/animation/rotation-4d.toml" --frames 0-2 --width 32 --height 24 \
        --status -o "seq-$ext/f_####.$ext" >status.txt || fail "--status of .$ext"
    grep -Eq "3 (of 3 )?(frames )?done|done: 3" status.txt || fail "--status of .$ext: $(cat status.txt)"
}
# EXR and PNG sequences, with the module missing.
sequence_done exr
sequence_done png

for out in still.jpg still.tif; do
    code=0
    "$qjulia" render "$scenes/default.toml" --width 48 --height 32 -q -o "$out" 2>err.txt || code=$?
    [ "$code" -eq 1 ] || fail "$out without the module: exit $code, expected 1"
    grep -q "OpenImageIO module" err.txt && grep -q "QJULIA_OIIO_MODULE" err.txt ||
        fail "$out without the module: $(cat err.txt)"
    [ ! -e "$out" ] || fail "$out written without the module"
done
code=0
"$qjulia" animate "$scenes/animation/rotation-4d.toml" --frames 0-2 --width 32 --height 24 -q \
    -o "seq-png/f_####.png" --contact-sheet sheet.png >/dev/null 2>err.txt || code=$?
[ "$code" -eq 1 ] || fail "a contact sheet without the module: exit $code, expected 1"
grep -q "OpenImageIO module" err.txt || fail "contact sheet without the module: $(cat err.txt)"
[ ! -e sheet.png ] || fail "a contact sheet written without the module"
if ls -A | grep -q "\.tmp-"; then fail "temporary files left: $(ls -A)"; fi

# With the module (found beside the binary), the others write.
unset QJULIA_OIIO_MODULE
for out in still.jpg still.tif; do
    "$qjulia" render "$scenes/default.toml" --width 48 --height 32 -q -o "$out" || fail "$out"
    [ -s "$out" ] || fail "$out is empty"
done
"$qjulia" animate "$scenes/animation/rotation-4d.toml" --frames 0-2 --width 32 --height 24 -q \
    -o "seq-png/f_####.png" --contact-sheet sheet.png >/dev/null || fail "contact sheet"
[ -s sheet.png ] || fail "contact sheet not written"
# JPEG and TIFF frames carry their stamp too.
sequence_done jpg
sequence_done tif
echo "formats: all passed"
