#!/usr/bin/env bash
# install_test.sh BUILD_DIR SOURCE_DIR [SANITIZE]: installs the build into a temporary prefix,
# checks what the prefix holds, and builds and runs tests/consumer, an out-of-tree project that
# finds the installed package with find_package(qjulia) and links qjulia::math and
# qjulia::kernels. SANITIZE is the build's -fsanitize= list, which the consumer must link with
# too when the installed library was built with it.
set -euo pipefail
build=$1
source=$2
sanitize=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
for file in bin/qjulia include/qjulia/quaternion.h include/qjulia/kernels.h \
            lib/cmake/qjulia/qjuliaConfig.cmake share/man/man1/qjulia.1 \
            share/qjulia/scenes/default.toml share/doc/qjulia/LICENSE \
            lib/qjulia/libqjulia_oiio.so lib/qjulia/libqjulia_http.so; do
    if [ ! -e "$work/prefix/$file" ]; then
        echo "install_test: $file is not installed" >&2
        exit 1
    fi
done
# The installed binary renders an installed scene.
"$work/prefix/bin/qjulia" render "$work/prefix/share/qjulia/scenes/default.toml" \
    -o "$work/default.png" --width 32 --height 18 -q >/dev/null
[ -s "$work/default.png" ] || { echo "install_test: the installed qjulia rendered nothing" >&2; exit 1; }
# The installed binary finds its modules in lib/qjulia.
"$work/prefix/bin/qjulia" info >"$work/info.txt"
for module in libqjulia_jpeg_tiff.so libqjulia_oiio.so libqjulia_http.so; do
    grep -q "$work/prefix/lib/qjulia/$module (present)" "$work/info.txt" ||
        { echo "install_test: the installed qjulia does not find $module: $(cat "$work/info.txt")" >&2; exit 1; }
done
# A JPEG goes through the JPEG and TIFF module, which the installed binary finds in lib/qjulia.
"$work/prefix/bin/qjulia" render "$work/prefix/share/qjulia/scenes/default.toml" \
    -o "$work/default.jpg" --width 32 --height 18 -q >/dev/null
[ -s "$work/default.jpg" ] || { echo "install_test: the installed qjulia wrote no JPEG" >&2; exit 1; }

flags=()
[ -z "$sanitize" ] || flags=(-DCMAKE_CXX_FLAGS="-fsanitize=$sanitize"
                             -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=$sanitize")
cmake -S "$source/tests/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$work/prefix" \
    -DCMAKE_BUILD_TYPE=Release "${flags[@]}" >"$work/configure.log" ||
    { cat "$work/configure.log" >&2; exit 1; }
cmake --build "$work/consumer" >"$work/build.log" || { cat "$work/build.log" >&2; exit 1; }
"$work/consumer/consumer"
