// bench/bench_support.h: registration hooks shared by qjulia-bench's files.
#pragma once

#include <benchmark/benchmark.h>
#include <qjulia/kernels.h>

#include <memory>
#include <vector>

namespace qjulia::bench {

// Google Benchmark's own display reporter (console, json or csv, as --benchmark_format says),
// with the kernel cases' figures kept on the way for printKernelSummary.
class SummaryReporter : public benchmark::BenchmarkReporter {
  public:
    SummaryReporter();
    bool ReportContext(const Context& context) override { return display_->ReportContext(context); }
    void ReportRuns(const std::vector<Run>& runs) override;
    void Finalize() override { display_->Finalize(); }

  private:
    std::unique_ptr<benchmark::BenchmarkReporter> display_;
};

// Side of the point grid the kernel cases fill the bounding sphere with (default 64).
void setGridSize(int n);

void registerTable1Benchmarks();
void registerKernelBenchmarks();
void registerNormalBenchmarks();
void registerRenderBenchmarks();
void registerWriteBenchmarks();
void registerBaselineBenchmarks();
// The kernel cases' points: the grid of gridSize^3 over the set's bounding sphere, in 4x2x2
// bricks.
void standardPoints(const PreparedFractal<float>& f, std::vector<float>& x, std::vector<float>& y,
                    std::vector<float>& z);
// After the run, on stderr (stdout is the reporter's: json stays json): Giter/s, useful-lane
// fraction and speed-up over scalar for each kernel case.
void printKernelSummary();

}  // namespace qjulia::bench
