#!/usr/bin/env bash
# encode-video.sh: a finished qjulia sequence -> an H.264 MP4.
#
#   scripts/encode-video.sh 'out/shot/frame_####.exr' out/shot.mp4 [FPS] [EXPOSURE]
#
# Each EXR frame is tonemapped to an 8-bit sRGB PNG with OpenImageIO's oiiotool (exposure, then
# linear -> sRGB, the same look as qjulia's previews), and ffmpeg encodes the PNGs (libx264,
# yuv420p, CRF 18, so every player takes it). FPS defaults to 24. The frames must be consecutive
# from the first one found; check with `qjulia animate SCENE --status` first. The MP4 is written
# to a temporary name and renamed into place when ffmpeg succeeds.
set -euo pipefail

pattern=${1:?usage: encode-video.sh 'out/shot/frame_####.exr' out.mp4 [FPS] [EXPOSURE]}
output=${2:?usage: encode-video.sh 'out/shot/frame_####.exr' out.mp4 [FPS] [EXPOSURE]}
fps=${3:-24}
exposure=${4:-1}
for tool in oiiotool ffmpeg; do
    command -v "$tool" >/dev/null || { echo "encode-video: $tool is missing (scripts/install-deps.sh)" >&2; exit 1; }
done

# out/shot/frame_####.exr -> the '#' run's width and the glob of the frames.
hashes=$(echo "$pattern" | grep -o '#\+' | head -n 1)
[ -n "$hashes" ] || { echo "encode-video: the pattern needs #### for the frame number" >&2; exit 2; }
width=${#hashes}
glob=${pattern/"$hashes"/*}
frames=$(compgen -G "$glob" | sort) || { echo "encode-video: no frames match $glob" >&2; exit 1; }

# Frame numbers of the first and last file; oiiotool converts the whole range in one process.
numbers=$(for f in $frames; do
    name=$(basename "$f")
    prefix=$(basename "${pattern%%#*}")
    echo "$((10#${name:${#prefix}:$width}))"
done | sort -n)
first=$(echo "$numbers" | head -n 1)
last=$(echo "$numbers" | tail -n 1)
count=$(echo "$numbers" | wc -l)
if [ "$count" -ne $((last - first + 1)) ]; then
    echo "encode-video: frames $first-$last have holes ($count files); finish the sequence first" >&2
    exit 1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf_pattern=${pattern/"$hashes"/%0${width}d}
oiiotool --frames "$first-$last" "$printf_pattern" --ch R,G,B --mulc "$exposure" \
    --colorconvert linear sRGB -d uint8 -o "$work/frame_%06d.png"
echo "encode-video: frames $first-$last at $fps fps"

temporary="$(dirname "$output")/.$(basename "$output" .mp4).tmp-$$.mp4"
ffmpeg -hide_banner -loglevel error -y -framerate "$fps" -start_number "$first" \
    -i "$work/frame_%06d.png" \
    -c:v libx264 -pix_fmt yuv420p -crf 18 -movflags +faststart "$temporary" ||
    { rm -f "$temporary"; echo "encode-video: ffmpeg failed" >&2; exit 1; }
mv "$temporary" "$output"
echo "encode-video: $output"
