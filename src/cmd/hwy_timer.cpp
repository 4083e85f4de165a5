// src/cmd/hwy_timer.cpp: the qjulia binary's own hwy::platform::TimerResolution, so that its
// start does not run Highway's timer calibration.
//
// Debian's libhwy.so (Highway 1.0.3) calls hwy::platform::TimerResolution() from a static
// initialiser, for its nanobenchmark (hwy::Measure): a loop of back-to-back timer reads that
// took 3.4 ms of every start of the binary, a fifth of `qjulia --version`
// (docs/performance.md). qjulia never calls hwy::Measure: of libhwy it uses only the CPU's target
// detection. The library makes that call through its PLT, so the dynamic linker binds it to
// this definition in the executable, as a program's own malloc replaces libc's; the value is
// only what hwy::Measure would take for the timer's resolution. The test
// cli.hwy_timer_calibration_skipped checks the binding.
#include <hwy/nanobenchmark.h>

#include <cstdint>

namespace hwy::platform {

// What the calibration measures on x86 (a few tens of time-stamp counter ticks; 42 on this
// project's machine).
uint64_t TimerResolution() { return 42; }

}  // namespace hwy::platform
