// bench/bench_support.h: registration hooks shared by qjulia-bench's files.
#pragma once

#include <benchmark/benchmark.h>

#include <vector>

namespace qjulia::bench {

// The console output, plus the kernel cases' rates kept for the closing summary.
class SummaryReporter : public benchmark::ConsoleReporter {
  public:
    void ReportRuns(const std::vector<Run>& runs) override;
};

// Side of the point grid the kernel cases fill the bounding sphere with (default 64).
void setGridSize(int n);

void registerTable1Benchmarks();
void registerKernelBenchmarks();
void registerNormalBenchmarks();
void registerRenderBenchmarks();
void registerWriteBenchmarks();
// After the run: Giter/s, useful-lane fraction and speed-up over scalar for each kernel case.
void printKernelSummary();

}  // namespace qjulia::bench
