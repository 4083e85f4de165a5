#!/usr/bin/env bash
# fuzz.sh: build the libFuzzer targets (the `fuzz` preset, clang) and run each for a bounded time.
#
#   scripts/fuzz.sh [SECONDS]     default 60 per target
#
# Each target starts from its committed seed corpus (tests/fuzz/corpus/<target>/, copied to a
# scratch folder so the run adds nothing to the repository) plus every regression input
# (tests/fuzz/regressions/). A crash, a sanitizer report, a timeout (10 s per input) or an
# out-of-memory (2 GiB) fails the run and leaves the input in build/fuzz/artifacts/: add it to
# tests/fuzz/regressions/ with the fix, where the normal test suite replays it too. Prints the
# number of executions per target.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"

mkdir -p build/fuzz/artifacts
status=0
for target in scene mesh; do
    binary=build/fuzz/qjulia_fuzz_$target
    work=$(mktemp -d)
    cp tests/fuzz/corpus/$target/* "$work"/
    cp tests/fuzz/regressions/* "$work"/ 2>/dev/null || true
    log=build/fuzz/$target.log
    if "$binary" "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix=build/fuzz/artifacts/ >"$log" 2>&1; then
        runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
        echo "fuzz $target: ${runs:-?} executions in ${seconds} s, no failures"
    else
        status=1
        echo "fuzz $target: FAILED; the input is in build/fuzz/artifacts/:" >&2
        grep -E "ERROR|SUMMARY|Test unit written" "$log" | head -n 20 >&2
    fi
    rm -rf "$work"
done
exit $status
