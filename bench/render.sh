#!/usr/bin/env bash
# bench/render.sh: the renderer's speed figure: scenes/default.toml (c = -0.2 + 0.8i) at
# 1920x1080, 1 sample, one directional light with hard shadows, RGBA only, on all cores.
# Prints qjulia's summary line (wall time, Mpixel/s, Giter/s, kernel) for each of RUNS runs.
# usage: bench/render.sh [BUILD_DIR] [RUNS]   (defaults: build/release, 3)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
runs=${2:-3}
mkdir -p out
for _ in $(seq "$runs"); do
    "$build/qjulia" render scenes/default.toml -o out/bench-render.exr --width 1920 --height 1080 \
        --spp 1 --set 'output.aovs=[]' -q
done
