#!/usr/bin/env bash
# tests/formats_cli_test.sh QJULIA WORKDIR: which libraries each output format loads, for real.
#   - the binary links neither OpenImageIO nor libtiff nor libjpeg, and --version, info, EXR and
#     PNG renders (with --status of either) work with both modules missing;
#   - JPEG and TIFF stills and sequences (their --status reading each frame back) work without
#     the OpenImageIO module, and the JPEG and TIFF module's libraries are the only ones loaded;
#   - a JPEG or TIFF without its module, and a contact sheet without OpenImageIO's, fail with
#     exit 1, a message that names the module and says how to point at it, and nothing left
#     behind.
set -euo pipefail
qjulia=$1
work=$2
scenes=$(cd "$(dirname "$0")/../scenes" && pwd)
. "$(dirname "$0")/cli_support.sh"
fresh_workdir "$work"
cd "$work"

if ldd "$qjulia" | grep -Eq "OpenImageIO|libtiff|libjpeg"; then
    fail "qjulia links a module's library: $(ldd "$qjulia" | grep -E "OpenImageIO|libtiff|libjpeg")"
fi

missing=$work/no-such-module.so
export QJULIA_OIIO_MODULE=$missing QJULIA_JPEG_TIFF_MODULE=$missing
"$qjulia" --version >/dev/null || fail "--version needs a module"
"$qjulia" info >info.txt || fail "info needs a module"
grep -q "OpenImageIO .*$missing (missing)" info.txt || fail "info does not say the OpenImageIO module is missing: $(cat info.txt)"
grep -q "libtiff .*$missing (missing)" info.txt || fail "info does not say the JPEG and TIFF module is missing: $(cat info.txt)"
"$qjulia" render "$scenes/default.toml" --width 48 --height 32 -q -o still.exr --preview still.png ||
    fail "EXR with a PNG preview needs a module"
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
# EXR and PNG sequences, with both modules missing.
sequence_done exr
sequence_done png

# expect_missing_module WHAT MODULE COMMAND...: exit 1, a message naming MODULE and its variable.
expect_missing_module() {
    local what=$1 module=$2 code=0
    shift 2
    "$@" >/dev/null 2>err.txt || code=$?
    [ "$code" -eq 1 ] || fail "$what without the $module: exit $code, expected 1"
    grep -q "$module" err.txt && grep -q "QJULIA_" err.txt || fail "$what without the $module: $(cat err.txt)"
}
for out in still.jpg still.tif; do
    expect_missing_module "$out" "JPEG and TIFF module" \
        "$qjulia" render "$scenes/default.toml" --width 48 --height 32 -q -o "$out"
    [ ! -e "$out" ] || fail "$out written without the module"
done

# With the JPEG and TIFF module (found beside the binary) and OpenImageIO's still missing: JPEG
# and TIFF stills and sequences, and only libtiff's and libjpeg's libraries loaded for them.
unset QJULIA_JPEG_TIFF_MODULE
for out in still.jpg still.tif; do
    "$qjulia" render "$scenes/default.toml" --width 48 --height 32 -q -o "$out" || fail "$out"
    [ -s "$out" ] || fail "$out is empty"
done
sequence_done jpg
sequence_done tif
# The dynamic loader's own account of every library it opens (LD_DEBUG=files).
LD_DEBUG=files "$qjulia" render "$scenes/default.toml" --width 48 --height 32 -q -o loaded.tif \
    2>opened.txt || fail "TIFF with LD_DEBUG"
grep -q "file=.*libqjulia_jpeg_tiff.so" opened.txt || fail "a TIFF did not open the JPEG and TIFF module"
grep -q "file=.*libtiff" opened.txt || fail "LD_DEBUG shows no libtiff: the check proves nothing"
if grep -Eq "file=.*(OpenImageIO|libqjulia_oiio)" opened.txt; then fail "a TIFF loaded OpenImageIO"; fi
LD_DEBUG=files "$qjulia" render "$scenes/default.toml" --width 48 --height 32 -q -o loaded.exr \
    2>opened.txt || fail "EXR with LD_DEBUG"
if grep -Eq "file=.*(libtiff|libjpeg|libqjulia_)" opened.txt; then
    fail "an EXR loaded $(grep -Eo "file=[^ ]*(libtiff|libjpeg|libqjulia_)[^ ]*" opened.txt | sort -u)"
fi

expect_missing_module "a contact sheet" "OpenImageIO module" \
    "$qjulia" animate "$scenes/animation/rotation-4d.toml" --frames 0-2 --width 32 --height 24 -q \
    -o "seq-png/f_####.png" --contact-sheet sheet.png
[ ! -e sheet.png ] || fail "a contact sheet written without the module"
if ls -A | grep -q "\.tmp-"; then fail "temporary files left: $(ls -A)"; fi

# With OpenImageIO's module, a contact sheet. (Of PNG frames: with TIFF frames, a process loads
# both modules' libraries, and under AddressSanitizer LeakSanitizer's scan at exit then crashes
# on their dynamic TLS, though ASan reports nothing with it off.)
unset QJULIA_OIIO_MODULE
"$qjulia" animate "$scenes/animation/rotation-4d.toml" --frames 0-2 --width 32 --height 24 -q \
    -o "seq-png/f_####.png" --contact-sheet sheet.png >/dev/null || fail "contact sheet"
[ -s sheet.png ] || fail "contact sheet not written"
echo "formats: all passed"
