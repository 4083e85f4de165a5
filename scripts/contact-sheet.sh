#!/usr/bin/env bash
# contact-sheet.sh: render every scene in scenes/ small and tile the previews into
# scenes/contact-sheet.png (with oiiotool, from openimageio-tools).
# usage: scripts/contact-sheet.sh [BUILD_DIR]   (default build/release)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
work=out/contact-sheet
mkdir -p "$work"
previews=()
for scene in scenes/*.toml; do
    name=$(basename "$scene" .toml)
    "$build/qjulia" render "$scene" -o "$work/$name.exr" --preview "$work/$name.png" \
        --width 320 --height 180 --spp 4 -q
    oiiotool "$work/$name.png" --text:x=8:y=172:size=14:color=1,1,1:font=DejaVuSans "$name" -o "$work/$name-labelled.png" \
        2>/dev/null || cp "$work/$name.png" "$work/$name-labelled.png"
    previews+=("$work/$name-labelled.png")
done
columns=4
rows=$(( (${#previews[@]} + columns - 1) / columns ))
oiiotool "${previews[@]}" --mosaic:pad=4 "${columns}x${rows}" -o scenes/contact-sheet.png
echo "wrote scenes/contact-sheet.png (${#previews[@]} scenes)"
