#!/usr/bin/env bash
# install-deps.sh: install every Debian 12 package that qjulia's build, tests and benchmarks need.
#
# Idempotent: when every package is already installed it runs no apt-get at all and returns in
# well under a second. Runs as root, or through sudo when not root.
set -euo pipefail

packages=(
    # Toolchain
    build-essential cmake pkg-config
    # Libraries (find_package targets)
    libembree-dev
    libopenimageio-dev openimageio-tools libopenexr-dev
    libtbb-dev
    libhwy-dev
    libtomlplusplus-dev
    libcli11-dev
    libfmt-dev
    nlohmann-json3-dev
    libgtest-dev libgmock-dev
    libbenchmark-dev
    # qjulia animate: the Slurm integration test runs a private cluster; contact-sheet labels;
    # scripts/encode-video.sh
    slurm-wlm munge
    fonts-dejavu-core
    ffmpeg
    # Fuzzing (scripts/fuzz.sh): clang with libFuzzer's runtime
    clang libclang-rt-14-dev
)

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
