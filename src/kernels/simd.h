// src/kernels/simd.h: the plain entry points of the per-target Highway kernels.
//
// Each is defined in distance_entry.h, compiled once per (formula, precision) by the
// distance_*.cpp files so that the four heavy translation units build in parallel. `target` is
// Kernel::kAuto (Highway's dynamic dispatch) or one HWY_TARGETS bit that the caller has checked
// is compiled and supported (simdTargets()).
#pragma once

#include <qjulia/kernels.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace qjulia::kernels {

#define QJULIA_DECLARE_SIMD_ENTRY(NAME, T)                                               \
    void NAME(int64_t target, const PreparedFractal<T>& fractal, const T* x, const T* y, \
              const T* z, std::size_t count, const DistanceOutputs<T>& out, KernelStats* stats)
QJULIA_DECLARE_SIMD_ENTRY(evaluateJuliaF32, float);
QJULIA_DECLARE_SIMD_ENTRY(evaluateJuliaF64, double);
QJULIA_DECLARE_SIMD_ENTRY(evaluateMandelbrotF32, float);
QJULIA_DECLARE_SIMD_ENTRY(evaluateMandelbrotF64, double);
#undef QJULIA_DECLARE_SIMD_ENTRY

// The HWY_TARGETS bits compiled into the kernels that this CPU supports, best first: asked once
// (a pinned kernel checks it on every call, and a copy was an allocation per call).
const std::vector<int64_t>& simdTargets();

}  // namespace qjulia::kernels
