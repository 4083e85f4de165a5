#!/usr/bin/env bash
# bench/povray.sh: POV-Ray 3.7's julia_fractal on the view, set and light of scenes/default.toml
# (bench/povray/julia.pov), at 1920x1080 on all cores, for the side-by-side in
# docs/performance.md. Prints POV-Ray's own trace time and its CPU seconds, per run.
# Needs povray (apt-get install povray). usage: bench/povray.sh [RUNS]   (default 3)
set -euo pipefail
cd "$(dirname "$0")/.."
runs=${1:-3}
command -v povray >/dev/null || { echo "povray is not installed (apt-get install povray)" >&2; exit 1; }
mkdir -p out
for _ in $(seq "$runs"); do
    povray +Ibench/povray/julia.pov +Oout/bench-povray.png +W1920 +H1080 +WT"$(nproc)" -D 2>&1 |
        grep -E -A1 "^  Trace Time" | sed "s/^ *//"
done
