#!/usr/bin/env bash
# install-deps.sh: install the Debian 12 packages qjulia needs.
#
#   scripts/install-deps.sh          what the build and a render need (make render)
#   scripts/install-deps.sh --test   that, and the extras of the tests, the benchmarks, the farm
#                                    test and fuzzing (make test, make package, CI)
#   scripts/install-deps.sh --bench  that, and matplotlib for make bench-report
#
# Idempotent: when every package is already installed it runs no apt-get at all and returns in
# well under a second. Runs as root, or through sudo when not root.
set -euo pipefail

packages=(
    # Toolchain
    build-essential cmake pkg-config
    # Libraries (find_package targets)
    libembree-dev
    # Debian's OpenImageIO CMake package names its command-line tools as imported targets, and
    # find_package fails when they are missing: openimageio-tools is a build dependency.
    libopenimageio-dev openimageio-tools libopenexr-dev libpng-dev
    # JPEG and TIFF (the JPEG and TIFF module, src/io/jpeg_tiff_module.h)
    libjpeg62-turbo-dev libtiff-dev
    # EXR's ZIP blocks compressed through ISA-L and libdeflate (src/io/zip_deflate.h)
    libisal-dev libdeflate-dev
    libtbb-dev
    libhwy-dev
    libtomlplusplus-dev
    libcli11-dev
    libfmt-dev
    nlohmann-json3-dev
    libmurmurhash-dev
    # qjulia explore's HTTP server
    libcpp-httplib-dev
    # Contact-sheet labels (qjulia animate --contact-sheet)
    fonts-dejavu-core
)

case "${1:-}" in
    "") ;;
    --test | --bench)
        packages+=(
            # Tests and benchmarks (BUILD_TESTING)
            libgtest-dev libgmock-dev
            libbenchmark-dev
            # The Slurm integration test runs a private cluster; scripts/encode-video.sh
            slurm-wlm munge
            ffmpeg
            # Test scripts: JSON checks (python3), peak memory (GNU time)
            python3 time
            # Fuzzing (scripts/fuzz.sh): clang with libFuzzer's runtime
            clang libclang-rt-14-dev
            # make package: dpkg-shlibdeps works out the .deb's dependencies
            dpkg-dev
            # qjulia explore's browser test: a real headless Chromium driven by Selenium
            chromium chromium-driver python3-selenium
        )
        # make bench-report draws with Debian's matplotlib
        [ "$1" = --bench ] && packages+=(python3-matplotlib)
        ;;
    *)
        echo "usage: scripts/install-deps.sh [--test | --bench]" >&2
        exit 2
        ;;
esac

# ---- Which packages are missing -------------------------------------------------------------
missing=()
for pkg in "${packages[@]}"; do
    status=$(dpkg-query -W -f='${db:Status-Status}' "$pkg" 2>/dev/null || true)
    [ "$status" = "installed" ] || missing+=("$pkg")
done

if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#packages[@]} packages already installed"
    exit 0
fi

# ---- Install them ---------------------------------------------------------------------------
if [ "$(id -u)" -eq 0 ]; then
    as_root=()
elif command -v sudo >/dev/null 2>&1; then
    as_root=(sudo)
else
    echo "install-deps: need root or sudo to install: ${missing[*]}" >&2
    exit 1
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${as_root[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    "${missing[@]}"
echo "install-deps: done"
