// bench/bench_main.cpp: qjulia-bench's entry point: Google Benchmark plus a summary table of the
// figures docs/performance.md quotes.
//
//   qjulia-bench                          every case, default sizes
//   qjulia-bench --benchmark_filter=julia/quadratic/f32
//   qjulia-bench --qjulia_grid=96         a denser point grid (the big cases)
//   qjulia-bench --benchmark_format=json  any of Google Benchmark's flags; the summary goes to
//                                         stderr, so stdout is the format asked for
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "bench/bench_support.h"

int main(int argc, char** argv) {
    // Our own flags first; Google Benchmark rejects flags it does not know.
    std::vector<char*> rest;
    for (int i = 0; i < argc; ++i) {
        const char* prefix = "--qjulia_grid=";
        if (std::strncmp(argv[i], prefix, std::strlen(prefix)) == 0) {
            qjulia::bench::setGridSize(std::atoi(argv[i] + std::strlen(prefix)));
            continue;
        }
        rest.push_back(argv[i]);
    }
    int restCount = static_cast<int>(rest.size());
    qjulia::bench::registerTable1Benchmarks();
    qjulia::bench::registerKernelBenchmarks();
    qjulia::bench::registerBaselineBenchmarks();
    qjulia::bench::registerNormalBenchmarks();
    qjulia::bench::registerRenderBenchmarks();
    qjulia::bench::registerWriteBenchmarks();
    benchmark::Initialize(&restCount, rest.data());
    if (benchmark::ReportUnrecognizedArguments(restCount, rest.data())) return 1;
    qjulia::bench::SummaryReporter reporter;
    benchmark::RunSpecifiedBenchmarks(&reporter);
    benchmark::Shutdown();
    qjulia::bench::printKernelSummary();
    return 0;
}
