// src/render/march_update.cpp: the marcher's per-ray update in Highway SIMD, one vector of rays
// at a time, in the shape of Highway's hwy/examples/skeleton.cc (foreach_target.h, HWY_EXPORT,
// HWY_DYNAMIC_DISPATCH).
//
// For each live ray, with estimate DE at t and hit threshold e = epsBase + epsSlope t:
//   DE = 0            the ray has entered the set: it leaves (the marcher bisects or hits);
//   DE >= e           step DE (sphere tracing: DE bounds the distance to the set);
//   DE < e            step max(DE, e / 4): probe a thin sheet in quarter thresholds;
// and it leaves when t + step passes tFar or its steps reach maxSteps. With a penumbra, the
// running min of k DE / t (Quilez) is kept. As a scalar loop this was a quarter of a frame, most
// of it in mispredicted branches; here the decisions are masks, the rays that go on are
// compacted with Compress, and those that leave are written out with it.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/render/march_update.cpp"
#include "src/render/march_update.h"

#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace qjulia::render::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- Per target ------------------------------------------------------------------------------

// p = o + t d, as a multiply and an add (the file is compiled without FP contraction).
template <class D, class V>
HWY_INLINE void StorePosition(D d, V ox, V oy, V oz, V dx, V dy, V dz, V t, const Positions& p,
                              std::size_t at) {
    hn::StoreU(hn::Add(ox, hn::Mul(t, dx)), d, p.x + at);
    hn::StoreU(hn::Add(oy, hn::Mul(t, dy)), d, p.y + at);
    hn::StoreU(hn::Add(oz, hn::Mul(t, dz)), d, p.z + at);
}

// Each ray's value of a quantity that may be shared (SharedRayValues): the vector at k of its
// array, or the shared value in every lane.
template <class D>
struct PerRay {
    float* array;
    bool shared;
    hn::Vec<D> value;
    PerRay(D d, float* a, bool isShared, float sharedValue)
        : array(a), shared(isShared), value(hn::Set(d, sharedValue)) {}
    HWY_INLINE hn::Vec<D> at(D d, std::size_t k) const {
        return shared ? value : hn::LoadU(d, array + k);
    }
};

template <class D>
struct RayGeometry {
    PerRay<D> ox, oy, oz, dx, dy, dz;
    RayGeometry(D d, const LiveRayArrays& a)
        : ox(d, a.ox, a.shared.origin, a.shared.o[0]),
          oy(d, a.oy, a.shared.origin, a.shared.o[1]),
          oz(d, a.oz, a.shared.origin, a.shared.o[2]),
          dx(d, a.dx, a.shared.direction, a.shared.d[0]),
          dy(d, a.dy, a.shared.direction, a.shared.d[1]),
          dz(d, a.dz, a.shared.direction, a.shared.d[2]) {}
};

void LivePositions(const LiveRayArrays& a, std::size_t begin, std::size_t end, const Positions& p) {
    const hn::ScalableTag<float> d;
    const RayGeometry<decltype(d)> g(d, a);
    for (std::size_t k = begin; k < end; k += hn::Lanes(d)) {
        StorePosition(d, g.ox.at(d, k), g.oy.at(d, k), g.oz.at(d, k), g.dx.at(d, k), g.dy.at(d, k),
                      g.dz.at(d, k), hn::LoadU(d, a.t + k), p, k);
    }
}

std::size_t AdvanceLiveRays(const LiveRayArrays& arrays, const float* distance, std::size_t count,
                            int maxSteps, bool penumbra, RayExits* leaving,
                            const Positions& where) {
    // Copies, not references: a store through Highway's (may_alias) vector types could change any
    // memory, and GCC reloaded every array's address after each store.
    const LiveRayArrays a = arrays;
    const Positions positions = where;
    uint32_t* const exitRay = leaving->ray.data();
    int32_t* const exitSteps = leaving->steps.data();
    int32_t* const exitInside = leaving->inside.data();
    float* const exitT = leaving->t.data();
    float* const exitPrevious = leaving->previous.data();
    float* const exitNext = leaving->next.data();
    float* const exitVisibility = leaving->visibility.data();
    std::size_t exits = leaving->count;
    const hn::ScalableTag<float> d;
    const hn::RebindToSigned<decltype(d)> di;
    const hn::RebindToUnsigned<decltype(d)> du;
    const std::size_t lanes = hn::Lanes(d);
    const auto zero = hn::Zero(d);
    const auto quarter = hn::Set(d, 0.25f);
    const auto oneStep = hn::Set(di, 1);
    const auto stepLimit = hn::Set(di, maxSteps);
    const RayGeometry<decltype(d)> g(d, a);
    const PerRay<decltype(d)> epsBase(d, a.epsBase, a.shared.epsBase, a.shared.base);
    const PerRay<decltype(d)> epsSlope(d, a.epsSlope, a.shared.epsSlope, a.shared.slope);

    std::size_t kept = 0;
    for (std::size_t k = 0; k < count; k += lanes) {
        // Every array is loaded before any is stored: the compacted stores at kept <= k overwrite
        // at most this vector's own entries.
        const auto valid = hn::FirstN(d, count - k);
        const auto de = hn::LoadU(d, distance + k);
        const auto t = hn::LoadU(d, a.t + k);
        const auto steps = hn::Add(hn::LoadU(di, a.steps + k), oneStep);
        const auto inside = hn::Eq(de, zero);
        const auto e = hn::Add(epsBase.at(d, k), hn::Mul(epsSlope.at(d, k), t));
        auto visibility = zero, softness = zero;
        if (penumbra) {
            visibility = hn::LoadU(d, a.visibility + k);
            softness = hn::LoadU(d, a.softness + k);
            const auto candidate = hn::Div(hn::Mul(softness, de), t);
            const auto lower =
                hn::And(hn::AndNot(inside, hn::Gt(t, zero)), hn::Lt(candidate, visibility));
            visibility = hn::IfThenElse(lower, candidate, visibility);
        }
        const auto probe = hn::Mul(quarter, e);
        const auto step =
            hn::IfThenElse(hn::Ge(de, e), de, hn::IfThenElse(hn::Lt(de, probe), probe, de));
        const auto next = hn::Add(t, step);
        const auto tFar = hn::LoadU(d, a.tFar + k);
        const auto goesOn = hn::And(hn::AndNot(inside, hn::And(valid, hn::Le(next, tFar))),
                                    hn::RebindMask(d, hn::Lt(steps, stepLimit)));

        const auto leaves = hn::AndNot(goesOn, valid);
        if (!hn::AllFalse(d, leaves)) {
            const auto leavesI = hn::RebindMask(di, leaves);
            hn::StoreU(hn::Compress(hn::LoadU(du, a.index + k), hn::RebindMask(du, leaves)), du,
                       exitRay + exits);
            hn::StoreU(hn::Compress(steps, leavesI), di, exitSteps + exits);
            hn::StoreU(hn::Compress(hn::VecFromMask(di, hn::RebindMask(di, inside)), leavesI), di,
                       exitInside + exits);
            hn::StoreU(hn::Compress(t, leaves), d, exitT + exits);
            hn::StoreU(hn::Compress(hn::LoadU(d, a.previous + k), leaves), d, exitPrevious + exits);
            hn::StoreU(hn::Compress(next, leaves), d, exitNext + exits);
            if (penumbra) hn::StoreU(hn::Compress(visibility, leaves), d, exitVisibility + exits);
            exits += hn::CountTrue(d, leaves);
        }

        // Until the round's first exit every ray stays where it is: only its step changes.
        // (More than half the vectors of a frame come before their round's first exit.)
        if (kept == k && hn::AllFalse(d, leaves)) {
            StorePosition(d, g.ox.at(d, k), g.oy.at(d, k), g.oz.at(d, k), g.dx.at(d, k),
                          g.dy.at(d, k), g.dz.at(d, k), next, positions, k);
            hn::StoreU(t, d, a.previous + k);
            hn::StoreU(next, d, a.t + k);
            hn::StoreU(steps, di, a.steps + k);
            if (penumbra) hn::StoreU(visibility, d, a.visibility + k);
            kept += hn::CountTrue(d, goesOn);
            continue;
        }
        const auto goesOnI = hn::RebindMask(di, goesOn);
        const auto goesOnU = hn::RebindMask(du, goesOn);
        // A shared quantity stays as it is; a ray's own moves with the ray.
        auto compact = [&](const PerRay<decltype(d)>& q) {
            if (q.shared) return q.value;
            const auto v = hn::Compress(hn::LoadU(d, q.array + k), goesOn);
            hn::StoreU(v, d, q.array + kept);
            return v;
        };
        const auto ox = compact(g.ox), oy = compact(g.oy), oz = compact(g.oz);
        const auto dx = compact(g.dx), dy = compact(g.dy), dz = compact(g.dz);
        const auto nextKept = hn::Compress(next, goesOn);
        StorePosition(d, ox, oy, oz, dx, dy, dz, nextKept, positions, kept);
        compact(epsBase);
        compact(epsSlope);
        hn::StoreU(hn::Compress(tFar, goesOn), d, a.tFar + kept);
        hn::StoreU(hn::Compress(t, goesOn), d, a.previous + kept);
        hn::StoreU(nextKept, d, a.t + kept);
        hn::StoreU(hn::Compress(steps, goesOnI), di, a.steps + kept);
        hn::StoreU(hn::Compress(hn::LoadU(du, a.index + k), goesOnU), du, a.index + kept);
        if (penumbra) {
            hn::StoreU(hn::Compress(softness, goesOn), d, a.softness + kept);
            hn::StoreU(hn::Compress(visibility, goesOn), d, a.visibility + kept);
        }
        kept += hn::CountTrue(d, goesOn);
    }
    leaving->count = exits;
    return kept;
}

void HalveBrackets(const float* distance, std::size_t count, float* lo, float* hi) {
    const hn::ScalableTag<float> d;
    const std::size_t lanes = hn::Lanes(d);
    const auto half = hn::Set(d, 0.5f);
    std::size_t k = 0;
    for (; k + lanes <= count; k += lanes) {
        const auto l = hn::LoadU(d, lo + k), h = hn::LoadU(d, hi + k);
        const auto mid = hn::Mul(half, hn::Add(l, h));
        const auto inside = hn::Eq(hn::LoadU(d, distance + k), hn::Zero(d));
        hn::StoreU(hn::IfThenElse(inside, l, mid), d, lo + k);
        hn::StoreU(hn::IfThenElse(inside, mid, h), d, hi + k);
    }
    for (; k < count; ++k) (distance[k] == 0 ? hi[k] : lo[k]) = 0.5f * (lo[k] + hi[k]);
}

}  // namespace qjulia::render::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

// ---- Dispatch (compiled once) ----------------------------------------------------------------

#if HWY_ONCE
#include "src/kernels/dispatch.h"

namespace qjulia::render {

HWY_EXPORT(AdvanceLiveRays);
HWY_EXPORT(LivePositions);
HWY_EXPORT(HalveBrackets);

std::size_t advanceLiveRays(const LiveRayArrays& rays, const float* distance, std::size_t count,
                            int maxSteps, bool penumbra, RayExits& exits,
                            const Positions& positions, int64_t target) {
    exits.reserve(count);  // before the pass takes the arrays' addresses
    return QJULIA_DISPATCH(AdvanceLiveRays, target)(rays, distance, count, maxSteps, penumbra,
                                                    &exits, positions);
}

void livePositions(const LiveRayArrays& rays, std::size_t begin, std::size_t end,
                   const Positions& positions, int64_t target) {
    QJULIA_DISPATCH(LivePositions, target)(rays, begin, end, positions);
}

void halveBrackets(const float* distance, std::size_t count, float* lo, float* hi, int64_t target) {
    QJULIA_DISPATCH(HalveBrackets, target)(distance, count, lo, hi);
}

}  // namespace qjulia::render
#endif  // HWY_ONCE
