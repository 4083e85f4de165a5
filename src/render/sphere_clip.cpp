// src/render/sphere_clip.cpp: clipRaysToSphere in Highway SIMD, in the shape of Highway's
// hwy/examples/skeleton.cc (foreach_target.h, HWY_EXPORT, HWY_DYNAMIC_DISPATCH).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/render/sphere_clip.cpp"
#include "src/render/sphere_clip.h"

#include <algorithm>
#include <bit>

#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"
#include "src/render/marcher.h"

HWY_BEFORE_NAMESPACE();
namespace qjulia::render::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- Per target ------------------------------------------------------------------------------

constexpr std::size_t kMaxLanes = HWY_MAX_BYTES / sizeof(double);

std::size_t ClipRaysToSphere(const Vec3<double>* origin, const Vec3<double>* direction,
                             const double* tMax, std::size_t count, const Vec3<double>& centre,
                             double radius, double scale, const ClippedRays& where) {
    const hn::ScalableTag<double> d;
    const std::size_t lanes = hn::Lanes(d);
    static_assert(sizeof(Vec3<double>) == 3 * sizeof(double));  // x, y, z interleaved
    if (count == 0) return 0;       // an empty vector's data() may be null
    const ClippedRays out = where;  // a copy: stores through vector types may alias a reference
    const double* o = &origin[0].x;
    const double* dir = &direction[0].x;
    const auto cx = hn::Set(d, centre.x), cy = hn::Set(d, centre.y), cz = hn::Set(d, centre.z);
    const auto radiusSquared = hn::Set(d, radius * radius);
    const auto zero = hn::Zero(d), scaleV = hn::Set(d, scale);
    const hn::Rebind<uint32_t, decltype(d)> du32;  // the rays' indices, a lane per ray
    const auto firstLanes = hn::Iota(du32, 0);
    std::size_t kept = 0, i = 0;
    for (; i + lanes <= count; i += lanes) {
        hn::Vec<decltype(d)> ox, oy, oz, dx, dy, dz;
        hn::LoadInterleaved3(d, o + 3 * i, ox, oy, oz);
        hn::LoadInterleaved3(d, dir + 3 * i, dx, dy, dz);
        const auto ocx = hn::Sub(ox, cx), ocy = hn::Sub(oy, cy), ocz = hn::Sub(oz, cz);
        const auto b = hn::Add(hn::Add(hn::Mul(ocx, dx), hn::Mul(ocy, dy)), hn::Mul(ocz, dz));
        const auto c =
            hn::Sub(hn::Add(hn::Add(hn::Mul(ocx, ocx), hn::Mul(ocy, ocy)), hn::Mul(ocz, ocz)),
                    radiusSquared);
        const auto discriminant = hn::Sub(hn::Mul(b, b), c);
        const auto reaches = hn::Gt(discriminant, zero);
        // Lanes that miss take the square root of a negative; their NaNs are masked out below.
        const auto root = hn::Sqrt(discriminant);
        const auto minusB = hn::Neg(b);
        const auto entry = hn::Sub(minusB, root);
        // std::max(0.0, entry) and std::min(exit, limit), NaNs and signed zeros included.
        const auto t0 = hn::IfThenElse(hn::Lt(zero, entry), entry, zero);
        const auto exit = hn::Add(minusB, root);
        const auto limit = hn::Div(hn::LoadU(d, tMax + i), scaleV);
        const auto t1 = hn::IfThenElse(hn::Lt(limit, exit), limit, exit);
        const auto keep = hn::And(reaches, hn::And(hn::Gt(exit, t0), hn::Gt(t1, t0)));
        if (hn::AllFalse(d, keep)) continue;
        if (hn::AllTrue(d, keep)) {
            // Whole vectors where every ray reaches the sphere: a lit surface's shadow rays, and
            // the primary rays toward the middle of the fractal.
            std::copy_n(origin + i, lanes, out.origin + kept);
            std::copy_n(direction + i, lanes, out.direction + kept);
            hn::StoreU(t0, d, out.t0 + kept);
            hn::StoreU(t1, d, out.t1 + kept);
            hn::StoreU(hn::Add(firstLanes, hn::Set(du32, uint32_t(i))), du32, out.ray + kept);
            kept += lanes;
            continue;
        }
        // The kept lanes are copied one by one: Highway's Compress of 64-bit lanes went through a
        // table that the compiler copied onto the stack at every call, which cost more than the
        // clipping.
        alignas(64) double entries[kMaxLanes], exits[kMaxLanes];
        hn::Store(t0, d, entries);
        hn::Store(t1, d, exits);
        uint8_t bytes[8] = {};
        hn::StoreMaskBits(d, keep, bytes);
        for (uint32_t bits = bytes[0] | uint32_t(bytes[1]) << 8; bits != 0; bits &= bits - 1) {
            const std::size_t lane = std::size_t(std::countr_zero(bits));
            out.origin[kept] = origin[i + lane], out.direction[kept] = direction[i + lane];
            out.t0[kept] = entries[lane], out.t1[kept] = exits[lane];
            out.ray[kept++] = uint32_t(i + lane);
        }
    }
    for (; i < count; ++i) {
        double t0, t1;
        if (!clipToSphere(origin[i], direction[i], centre, radius, t0, t1)) continue;
        t1 = std::min(t1, tMax[i] / scale);
        if (!(t1 > t0)) continue;
        out.origin[kept] = origin[i], out.direction[kept] = direction[i];
        out.t0[kept] = t0, out.t1[kept] = t1;
        out.ray[kept++] = uint32_t(i);
    }
    return kept;
}

}  // namespace qjulia::render::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

// ---- Dispatch (compiled once) ----------------------------------------------------------------

#if HWY_ONCE
#include "src/kernels/dispatch.h"

namespace qjulia::render {

HWY_EXPORT(ClipRaysToSphere);

std::size_t clipRaysToSphere(const Vec3<double>* origin, const Vec3<double>* direction,
                             const double* tMax, std::size_t count, const Vec3<double>& centre,
                             double radius, double scale, const ClippedRays& out, int64_t target) {
    return QJULIA_DISPATCH(ClipRaysToSphere, target)(origin, direction, tMax, count, centre, radius,
                                                     scale, out);
}

}  // namespace qjulia::render
#endif  // HWY_ONCE
