#!/usr/bin/python3
"""scripts/bench-report.py: the kernel comparison of a qjulia-bench JSON report as a picture.

For each formula and precision, a bar per kernel (one thread; the standard case also has the plain
loops of bench/baseline_bench.cpp): Giter/s of useful lane-iterations,
with the useful-lane fraction over each bar and the speed-up over the scalar reference of the
same case under the chart's title. Reads Google Benchmark's own JSON (qjulia-bench
--benchmark_format=json, or --benchmark_out=FILE), so any run can be drawn and compared.

usage: scripts/bench-report.py REPORT.json OUT.png
       (make bench-report runs the kernel cases and writes out/bench-report.png)
"""
import collections
import json
import sys

import matplotlib

matplotlib.use("Agg")  # no display: a file
import matplotlib.pyplot as plt  # noqa: E402


def kernel_cases(report):
    """{(formula, precision): {kernel: (Giter/s, useful fraction)}} of the one-thread cases; the
    median where the run had repetitions."""
    cases = collections.defaultdict(dict)
    for run in report["benchmarks"]:
        name = run.get("run_name", run["name"])
        parts = name.split("/")
        if parts[0] not in ("julia", "baseline") or "threads:1" not in name or "iters/s" not in run:
            continue
        if run.get("run_type") == "aggregate" and run.get("aggregate_name") != "median":
            continue
        formula, precision, kernel = parts[1], parts[2], parts[3]
        cases[(formula, precision)][kernel] = (run["iters/s"] * 1e-9, run.get("useful_lanes", 0))
    return cases


def main(source, target):
    with open(source) as f:
        report = json.load(f)
    cases = kernel_cases(report)
    if not cases:
        sys.exit(f"bench-report: {source} has no julia/ kernel cases on one thread")
    kernels = []
    for by_kernel in cases.values():
        kernels += [k for k in by_kernel if k not in kernels]
    groups = sorted(cases)
    width = 0.8 / len(kernels)
    figure, axes = plt.subplots(figsize=(max(8, 1.6 * len(groups)), 5), dpi=120)
    for i, kernel in enumerate(kernels):
        xs, rates, fractions = [], [], []
        for g, group in enumerate(groups):
            if kernel in cases[group]:
                xs.append(g - 0.4 + width * (i + 0.5))
                rates.append(cases[group][kernel][0])
                fractions.append(cases[group][kernel][1])
        bars = axes.bar(xs, rates, width, label=kernel)
        for bar, fraction in zip(bars, fractions):
            if fraction > 0:
                axes.annotate(f"{fraction:.2f}", (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                              ha="center", va="bottom", fontsize=6, rotation=90)
    axes.set_xticks(range(len(groups)))
    axes.set_xticklabels([f"{f}\n{p}" for f, p in groups], fontsize=8)
    axes.set_ylabel("Giter/s, one core (useful lane-iterations)")
    context = report.get("context", {})
    title = "qjulia kernels: Giter/s by formula, precision and target; useful-lane fraction over each bar"
    best = []
    for group in groups:
        scalar = cases[group].get("scalar")
        if scalar and scalar[0] > 0:
            top = max(rate for rate, _ in cases[group].values())
            best.append(f"{group[0]} {group[1]} {top / scalar[0]:.0f}x")
    subtitle = f"{context.get('host_name', '')}, {context.get('num_cpus', '?')} CPUs at " \
               f"{context.get('mhz_per_cpu', '?')} MHz; best vs scalar reference: " + ", ".join(best)
    axes.set_title(title + "\n" + subtitle, fontsize=8)
    axes.legend(fontsize=7, ncol=min(4, len(kernels)))
    axes.grid(axis="y", alpha=0.3)
    figure.tight_layout()
    figure.savefig(target)
    print(f"bench-report: {target}")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
