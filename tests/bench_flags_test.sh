#!/usr/bin/env bash
# tests/bench_flags_test.sh QJULIA_BENCH WORKDIR: qjulia-bench honours Google Benchmark's own
# flags: --benchmark_format=json gives valid JSON on stdout (what compare.py and scripts read),
# --benchmark_out writes the format --benchmark_out_format names, and qjulia-bench's kernel
# summary goes to stderr, where it cannot break either.
set -euo pipefail
bench=$1
work=$2
. "$(dirname "$0")/cli_support.sh"
fresh_workdir "$work"
cd "$work"
cases=(--qjulia_grid=8 "--benchmark_filter=julia/quadratic/f32/(scalar|SCALAR)/real_time/threads:1$"
       --benchmark_min_time=0.01)

"$bench" "${cases[@]}" --benchmark_format=json >out.json 2>err.txt || fail "json run: $(cat err.txt)"
python3 - out.json <<'PY' || fail "stdout is not the JSON report: $(head -c 400 out.json)"
import json, sys
report = json.load(open(sys.argv[1]))
names = [b["name"] for b in report["benchmarks"]]
assert len(names) == 2, names
assert all(n.startswith("julia/quadratic/f32/") for n in names), names
assert all("iters/s" in b and "useful_lanes" in b for b in report["benchmarks"])
PY
grep -q "qjulia-bench kernel summary" err.txt || fail "no kernel summary on stderr: $(cat err.txt)"

"$bench" "${cases[@]}" --benchmark_out=out.csv --benchmark_out_format=csv >console.txt 2>/dev/null ||
    fail "csv run"
grep -q '^name,iterations,real_time' out.csv || fail "--benchmark_out is not CSV: $(head -3 out.csv)"
grep -q 'julia/quadratic/f32/scalar' console.txt || fail "no console report on stdout"
echo "bench flags: all passed"
