// bench/bench_support.h: registration hooks shared by qjulia-bench's files.
#pragma once

namespace qjulia::bench {

// Side of the point grid the kernel cases fill the bounding sphere with (default 64).
void setGridSize(int n);

void registerTable1Benchmarks();
void registerKernelBenchmarks();
// After the run: Giter/s, useful-lane fraction and speed-up over scalar for each kernel case.
void printKernelSummary();

}  // namespace qjulia::bench
