// src/kernels/distance_entry.h: one Highway kernel entry point, in the shape of Highway's
// hwy/examples/skeleton.cc (foreach_target.h, HWY_EXPORT, HWY_DYNAMIC_DISPATCH).
//
// The including .cpp defines QJULIA_KERNEL_T (float or double), QJULIA_KERNEL_MANDELBROT (0 or 1),
// QJULIA_KERNEL_NAME (the per-target function) and QJULIA_KERNEL_ENTRY (the plain wrapper
// declared in simd.h). The lane management is in distance-inl.h, one vector's step in
// lane_group-inl.h.
//
// No include guard: foreach_target.h includes this file once per target.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/kernels/distance_entry.h"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "src/kernels/distance-inl.h"

// ---- Per-target entry ------------------------------------------------------------------------

HWY_BEFORE_NAMESPACE();
namespace qjulia::kernels::HWY_NAMESPACE {

void QJULIA_KERNEL_NAME(const PreparedFractal<QJULIA_KERNEL_T>& fractal, const QJULIA_KERNEL_T* x,
                        const QJULIA_KERNEL_T* y, const QJULIA_KERNEL_T* z, std::size_t count,
                        const DistanceOutputs<QJULIA_KERNEL_T>& out, KernelStats* stats) {
    using D = hn::ScalableTag<QJULIA_KERNEL_T>;
    const D d;
    RunFormula<D, QJULIA_KERNEL_MANDELBROT != 0>(d, fractal, x, y, z, count, out, stats);
}

}  // namespace qjulia::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

// ---- Dispatch (compiled once) ----------------------------------------------------------------

#if HWY_ONCE
#include "src/kernels/dispatch.h"
#include "src/kernels/simd.h"

namespace qjulia::kernels {

HWY_EXPORT(QJULIA_KERNEL_NAME);

void QJULIA_KERNEL_ENTRY(int64_t target, const PreparedFractal<QJULIA_KERNEL_T>& fractal,
                         const QJULIA_KERNEL_T* x, const QJULIA_KERNEL_T* y,
                         const QJULIA_KERNEL_T* z, std::size_t count,
                         const DistanceOutputs<QJULIA_KERNEL_T>& out, KernelStats* stats) {
    QJULIA_DISPATCH(QJULIA_KERNEL_NAME, target)(fractal, x, y, z, count, out, stats);
}

}  // namespace qjulia::kernels
#endif  // HWY_ONCE
