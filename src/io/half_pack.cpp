// src/io/half_pack.cpp: floats to half floats in Highway SIMD, in the shape of Highway's
// hwy/examples/skeleton.cc (foreach_target.h, HWY_EXPORT, HWY_DYNAMIC_DISPATCH).
//
// Imath::half(float) converts one value at a time through branches, and for a frame's RGBA it
// cost more than writing the file. F16C's conversion rounds the same way (to nearest, ties to
// even; subnormals and overflow as IEEE 754 says), so the targets that have it use it. Highway
// 1.0.3 emulates the conversion on targets without F16C by truncating the mantissa, which would
// change the file's pixels from one machine to the next: those targets keep Imath.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/io/half_pack.cpp"
#include "src/io/half_pack.h"

#include <Imath/half.h>

#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

#ifndef QJULIA_IO_HALF_PACK_ONCE
#define QJULIA_IO_HALF_PACK_ONCE
namespace qjulia::io {
inline void floatsToHalvesOneByOne(const float* in, std::size_t count, uint16_t* out) {
    for (std::size_t i = 0; i < count; ++i) out[i] = Imath::half(in[i]).bits();
}
}  // namespace qjulia::io
#endif

HWY_BEFORE_NAMESPACE();
namespace qjulia::io::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- Per target ------------------------------------------------------------------------------

void FloatsToHalves(const float* in, std::size_t count, uint16_t* out) {
#if HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX2 && !defined(HWY_DISABLE_F16C)
    const hn::ScalableTag<float> d;
    const hn::Rebind<hwy::float16_t, decltype(d)> dh;
    const std::size_t lanes = hn::Lanes(d);
    std::size_t i = 0;
    for (; i + lanes <= count; i += lanes)
        hn::StoreU(hn::DemoteTo(dh, hn::LoadU(d, in + i)), dh,
                   reinterpret_cast<hwy::float16_t*>(out + i));
    floatsToHalvesOneByOne(in + i, count - i, out + i);
#else
    floatsToHalvesOneByOne(in, count, out);
#endif
}

}  // namespace qjulia::io::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

// ---- Dispatch (compiled once) ----------------------------------------------------------------

#if HWY_ONCE
namespace qjulia::io {

HWY_EXPORT(FloatsToHalves);

void floatsToHalves(const float* in, std::size_t count, uint16_t* out) {
    HWY_DYNAMIC_DISPATCH(FloatsToHalves)(in, count, out);
}

}  // namespace qjulia::io
#endif  // HWY_ONCE
