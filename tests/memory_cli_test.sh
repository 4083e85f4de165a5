#!/usr/bin/env bash
# tests/memory_cli_test.sh QJULIA WORKDIR: --memory-limit bounds what a render really takes.
# For renders of every kind that weighs (a poster 65535 pixels wide with every AOV, a still with
# a preview, a JPEG and a TIFF through the JPEG and TIFF module, a mesh, several samples, an
# animation's frames), the estimate qjulia refuses with is read back; the render then runs
# under a limit of exactly that, must succeed, and its peak resident memory (GNU time's
# maximum RSS) must stay within it.
set -euo pipefail
qjulia=$1
work=$2
scenes=$(cd "$(dirname "$0")/../scenes" && pwd)
. "$(dirname "$0")/cli_support.sh"
fresh_workdir "$work"
cd "$work"
[ -x /usr/bin/time ] || fail "GNU time is not installed (scripts/install-deps.sh --test installs it)"

# estimate_mib COMMAND...: the MiB qjulia says the command needs, from its refusal.
estimate_mib() {
    local code=0
    "$@" --memory-limit 1K -q >/dev/null 2>err.txt || code=$?
    [ "$code" -eq 2 ] || fail "$*: under 1K of memory exit $code, expected 2: $(cat err.txt)"
    sed -n 's/.*needs about \([0-9.]*\) \([KMG]\)iB.*/\1 \2/p' err.txt |
        awk '{m = $1; if ($2 == "K") m /= 1024; if ($2 == "G") m *= 1024; printf "%d\n", m + 1}'
}

# bounded COMMAND...: the command runs under its own estimate, within it.
bounded() {
    local mib peak
    mib=$(estimate_mib "$@")
    [ -n "$mib" ] || fail "$*: no estimate in: $(cat err.txt)"
    /usr/bin/time -f "%M" -o rss.txt "$@" --memory-limit "${mib}M" -q >/dev/null 2>err.txt ||
        fail "$*: failed under its own estimate of $mib MiB: $(cat err.txt)"
    peak=$(($(tail -1 rss.txt) / 1024))
    [ "$peak" -le "$mib" ] || fail "$*: peak RSS $peak MiB over its estimate of $mib MiB"
    echo "  $peak MiB of $mib MiB: ${*:2}"
}

bounded "$qjulia" render "$scenes/default.toml" --width 65535 --height 64 -o poster.exr
bounded "$qjulia" render "$scenes/default.toml" --width 1600 --height 1600 -o still.exr --preview still.png
bounded "$qjulia" render "$scenes/default.toml" --width 65535 --height 48 --set 'output.aovs=[]' -o wide.png
bounded "$qjulia" render "$scenes/default.toml" --width 2400 --height 1800 -o still.jpg
bounded "$qjulia" render "$scenes/mesh-beside.toml" --width 640 --height 360 -o mesh.tif
bounded "$qjulia" render "$scenes/floor-sun.toml" --width 1200 --height 400 --spp 4 -o sun.exr
bounded "$qjulia" animate "$scenes/animation/rotation-4d.toml" --frames 0-3 -o "seq/f_####.exr"
# A PNG holds colour alone: the scene's AOVs are neither rendered nor counted.
with_aovs=$(estimate_mib "$qjulia" render "$scenes/default.toml" --width 1920 --height 1080 -o c.png)
without=$(estimate_mib "$qjulia" render "$scenes/default.toml" --width 1920 --height 1080 \
    --set 'output.aovs=[]' -o c.png)
[ "$with_aovs" -eq "$without" ] ||
    fail "a 1080p PNG needs $with_aovs MiB with the scene's AOVs listed, $without MiB without"
# The adversarial case: its old estimate (288 MiB) let it peak at 755 MB.
code=0
"$qjulia" render "$scenes/default.toml" --width 65535 --height 64 --memory-limit 200M -q \
    -o refused.exr 2>err.txt || code=$?
[ "$code" -eq 2 ] && grep -q "over the memory limit" err.txt || fail "a 65535x64 poster under 200M: exit $code: $(cat err.txt)"
echo "memory: all passed"
