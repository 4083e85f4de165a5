// src/render/ray_directions.cpp: normalize() over arrays of directions in Highway SIMD, in the
// shape of Highway's hwy/examples/skeleton.cc (foreach_target.h, HWY_EXPORT,
// HWY_DYNAMIC_DISPATCH).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/render/ray_directions.cpp"
#include "src/render/ray_directions.h"

#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace qjulia::render::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- Per target ------------------------------------------------------------------------------

void NormalizeDirections(Vec3<double>* directions, std::size_t count) {
    const hn::ScalableTag<double> d;
    const std::size_t lanes = hn::Lanes(d);
    // Vec3<double> is three doubles and nothing else: the array is x, y, z interleaved.
    static_assert(sizeof(Vec3<double>) == 3 * sizeof(double));
    if (count == 0) return;  // an empty vector's data() may be null
    double* xyz = &directions[0].x;
    std::size_t i = 0;
    for (; i + lanes <= count; i += lanes) {
        hn::Vec<decltype(d)> x, y, z;
        hn::LoadInterleaved3(d, xyz + 3 * i, x, y, z);
        const auto length = hn::Sqrt(hn::Add(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), hn::Mul(z, z)));
        hn::StoreInterleaved3(hn::Div(x, length), hn::Div(y, length), hn::Div(z, length), d,
                              xyz + 3 * i);
    }
    for (; i < count; ++i) directions[i] = normalize(directions[i]);
}

}  // namespace qjulia::render::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

// ---- Dispatch (compiled once) ----------------------------------------------------------------

#if HWY_ONCE
#include "src/kernels/dispatch.h"

namespace qjulia::render {

HWY_EXPORT(NormalizeDirections);

void normalizeDirections(Vec3<double>* directions, std::size_t count, int64_t target) {
    QJULIA_DISPATCH(NormalizeDirections, target)(directions, count);
}

}  // namespace qjulia::render
#endif  // HWY_ONCE
