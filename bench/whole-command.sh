#!/usr/bin/env bash
# bench/whole-command.sh: what a user waits for, start-up and writing included: `qjulia
# --version`, `qjulia info`, and `qjulia render scenes/default.toml` at 1280x960 and 1920x1080,
# 1 sample, to EXR (every AOV) and to PNG, on all cores; and, when povray is installed, POV-Ray
# 3.7's whole command on the same set, view and light (bench/povray/julia.pov); and JPEG and
# TIFF at both sizes. Each case runs RUNS times, the binaries interleaved run by run so that a
# noisy machine slows all alike; the median wall time of each is printed, in milliseconds.
# usage: bench/whole-command.sh [RUNS] [QJULIA...]   (defaults: 9, build/release/qjulia)
# Two binaries (the previous build and this one) give an A/B. CASES=REGEX runs only the cases it
# matches ("jpg|tif", "1920").
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-9}
shift || true
binaries=("$@")
[ ${#binaries[@]} -gt 0 ] || binaries=(build/release/qjulia)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# time_ms COMMAND...: the command's wall time in milliseconds, its output discarded.
time_ms() {
    local start end
    start=$(date +%s%N)
    "$@" >/dev/null 2>&1 || { echo "failed: $*" >&2; exit 1; }
    end=$(date +%s%N)
    echo $(((end - start) / 1000000))
}

median() { sort -n | awk '{v[NR]=$1} END {print (NR % 2) ? v[(NR+1)/2] : (v[NR/2] + v[NR/2+1]) / 2}'; }

cases=("version" "info" "exr 1280 960" "png 1280 960" "exr 1920 1080" "png 1920 1080"
       "jpg 1280 960" "tif 1280 960" "jpg 1920 1080" "tif 1920 1080")
run_case() {  # BINARY CASE
    local qjulia=$1 kind size
    read -r kind width height <<<"$2"
    case $kind in
        version) time_ms "$qjulia" --version ;;
        info) time_ms "$qjulia" info ;;
        *) time_ms "$qjulia" render scenes/default.toml --width "$width" --height "$height" \
               --spp 1 -q -o "$out/still.$kind" ;;
    esac
}

printf "%-16s" "case"
for b in "${binaries[@]}"; do printf "%14s" "$(basename "$(dirname "$b")")"; done
if command -v povray >/dev/null; then printf "%14s" "povray"; fi
echo
for c in "${cases[@]}"; do
    [[ $c =~ ${CASES:-.} ]] || continue
    declare -A times=()
    for _ in $(seq "$runs"); do
        for i in "${!binaries[@]}"; do times[$i]+="$(run_case "${binaries[$i]}" "$c") "; done
        if command -v povray >/dev/null && [[ $c == png* ]]; then
            read -r _ width height <<<"$c"
            times[pov]+="$(time_ms povray +Ibench/povray/julia.pov +O"$out/pov.png" +W"$width" \
                +H"$height" +WT"$(nproc)" -D) "
        fi
    done
    printf "%-16s" "$c"
    for i in "${!binaries[@]}"; do printf "%14s" "$(echo "${times[$i]}" | tr ' ' '\n' | grep . | median)"; done
    if [ -n "${times[pov]:-}" ]; then printf "%14s" "$(echo "${times[pov]}" | tr ' ' '\n' | grep . | median)"; fi
    echo
    unset times
done
