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
# number of executions per target. The targets run side by side, one per core.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}

cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"

mkdir -p build/fuzz/artifacts
# One target per core, side by side: libFuzzer runs one input at a time, so running them in turn
# would leave every core but one idle.
run_target() {
    local target=$1 binary=build/fuzz/qjulia_fuzz_$1 work log runs
    work=$(mktemp -d)
    cp tests/fuzz/corpus/"$target"/* "$work"/
    cp tests/fuzz/regressions/* "$work"/ 2>/dev/null || true
    log=build/fuzz/$target.log
    if "$binary" "$work" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix=build/fuzz/artifacts/ >"$log" 2>&1; then
        runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$')
        echo "fuzz $target: ${runs:-?} executions in ${seconds} s, no failures"
        rm -rf "$work"
    else
        echo "fuzz $target: FAILED; the input is in build/fuzz/artifacts/:" >&2
        grep -E "ERROR|SUMMARY|Test unit written" "$log" | head -n 20 >&2
        rm -rf "$work"
        return 1
    fi
}
pids=()
for target in scene mesh; do
    run_target "$target" &
    pids+=($!)
done
status=0
for pid in "${pids[@]}"; do wait "$pid" || status=1; done
exit $status
