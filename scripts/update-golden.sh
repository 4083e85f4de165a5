#!/usr/bin/env bash
# update-golden.sh: regenerate the golden-image references in tests/golden/ (64x64 renders).
# Run only when a change to the images is intended, and look at the new ones before committing.
# usage: scripts/update-golden.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
for name in default julia-cubic mandelbrot-4d floor-sun mesh-beside mirror-floor dof-closeup fractal-pair; do
    "$build/qjulia" render "scenes/$name.toml" -o "tests/golden/$name.exr" \
        --preview "out/golden-$name.png" --width 64 --height 64 -q
done
