// src/render/marcher.cpp
#include "src/render/marcher.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include "src/render/march_update.h"

namespace qjulia::render {

namespace {

// Positions gathered for one kernel call.
// Kept per thread and only ever grown: reallocating (and zero-filling) them every round cost
// more than the sphere tracing itself.
struct Batch {
    std::vector<float> x, y, z, distance;
    std::vector<int32_t> iterations;
    void resize(std::size_t n) {
        if (x.size() >= n) return;
        x.resize(n);
        y.resize(n);
        z.resize(n);
        distance.resize(n);
        iterations.resize(n);
    }
    void set(std::size_t i, const Vec3<double>& p) {
        x[i] = float(p.x);
        y[i] = float(p.y);
        z[i] = float(p.z);
    }
};

// The estimates of b's first n points, and their iteration counts where `counts` asks for them:
// marching reads only the estimate, and converting and storing the counts was a part of every
// round's Finish pass.
void evaluate(const PreparedFractal<float>& f, Kernel kernel, Batch& b, std::size_t n,
              KernelStats* stats, bool counts = false) {
    DistanceOutputs<float> out;
    out.distance = b.distance.data();
    if (counts) out.iterations = b.iterations.data();
    evaluateDistance(f, b.x.data(), b.y.data(), b.z.data(), n, out, kernel, stats);
}

constexpr int kBisectionSteps = 6;

}  // namespace

// The rays still marching, structure-of-arrays with the padding advanceLiveRays needs.
struct LiveRays {
    std::vector<float> ox, oy, oz, dx, dy, dz, t, previous, tFar, epsBase, epsSlope, softness,
        visibility;
    std::vector<int32_t> steps;
    std::vector<uint32_t> index;
    std::size_t count = 0;
    SharedRayValues shared;  // set before the first push

    // Room for n rays; only ever grows, like the batch.
    void reserve(std::size_t n) {
        const std::size_t size = n + kLiveRayPadding;
        if (index.size() >= size) return;
        for (auto* v : {&ox, &oy, &oz, &dx, &dy, &dz, &t, &previous, &tFar, &epsBase, &epsSlope,
                        &softness, &visibility})
            v->resize(size);
        steps.resize(size);
        index.resize(size);
    }
    void push(const MarchRequest& r, std::size_t i, float detail) {
        push(r, i, detail, r.tNear[i], 0);
    }
    void push(const MarchRequest& r, std::size_t i, float detail, double tStart,
              int32_t stepsSoFar) {
        const std::size_t k = count++;
        if (!shared.origin) {
            ox[k] = float(r.origin[i].x);
            oy[k] = float(r.origin[i].y);
            oz[k] = float(r.origin[i].z);
        }
        if (!shared.direction) {
            dx[k] = float(r.direction[i].x);
            dy[k] = float(r.direction[i].y);
            dz[k] = float(r.direction[i].z);
        }
        t[k] = previous[k] = float(tStart);
        tFar[k] = float(r.tFar[i]);
        if (!shared.epsBase) epsBase[k] = float(r.epsBase[i]) * detail;
        if (!shared.epsSlope) epsSlope[k] = float(r.epsSlope[i]) * detail;
        softness[k] = r.softness.empty() ? 0.0f : r.softness[i];
        visibility[k] = 1.0f;
        steps[k] = stepsSoFar;
        index[k] = uint32_t(i);
    }
    LiveRayArrays arrays() {
        return {ox.data(),         oy.data(),      oz.data(),       dx.data(),
                dy.data(),         dz.data(),      t.data(),        previous.data(),
                tFar.data(),       epsBase.data(), epsSlope.data(), softness.data(),
                visibility.data(), steps.data(),   index.data(),    shared};
    }
};

namespace {

// The bits in which a value differs from another: compared bit for bit, so that -0 and 0 (and
// NaNs) are told apart, since a shared value must be each ray's.
uint64_t bitsDiffering(double a, double b) {
    return std::bit_cast<uint64_t>(a) ^ std::bit_cast<uint64_t>(b);
}
uint64_t bitsDiffering(const Vec3<double>& a, const Vec3<double>& b) {
    return bitsDiffering(a.x, b.x) | bitsDiffering(a.y, b.y) | bitsDiffering(a.z, b.z);
}

// What all of a request's rays share, as the live rays hold it (the same float conversions as
// LiveRays::push).
SharedRayValues sharedValues(const MarchRequest& r, float detail) {
    SharedRayValues s;
    const std::size_t n = r.size();
    if (n == 0) return s;
    // Whole blocks without a branch per ray, which the compiler vectorises, until one differs.
    auto same = [n](const auto& values) {
        constexpr std::size_t kBlock = 64;
        for (std::size_t start = 1; start < n; start += kBlock) {
            uint64_t differing = 0;
            const std::size_t end = std::min(n, start + kBlock);
            for (std::size_t i = start; i < end; ++i)
                differing |= bitsDiffering(values[i], values[0]);
            if (differing != 0) return false;
        }
        return true;
    };
    s.origin = same(r.origin);
    s.direction = same(r.direction);
    s.epsBase = same(r.epsBase);
    s.epsSlope = same(r.epsSlope);
    s.o[0] = float(r.origin[0].x), s.o[1] = float(r.origin[0].y), s.o[2] = float(r.origin[0].z);
    s.d[0] = float(r.direction[0].x), s.d[1] = float(r.direction[0].y),
    s.d[2] = float(r.direction[0].z);
    s.base = float(r.epsBase[0]) * detail;
    s.slope = float(r.epsSlope[0]) * detail;
    return s;
}

}  // namespace

thread_local Batch batch;
thread_local LiveRays liveRays;

void Marcher::membership(const std::vector<Vec3<double>>& points, std::vector<uint8_t>& inside,
                         KernelStats* stats) const {
    Batch& b = batch;
    b.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) b.set(i, points[i]);
    evaluate(fractal_, kernel_, b, points.size(), stats, /*counts=*/true);
    inside.resize(points.size());
    const int32_t insideCount = fractal_.params.maxIterations + 1;
    for (std::size_t i = 0; i < points.size(); ++i) inside[i] = b.iterations[i] == insideCount;
}

void Marcher::march(const MarchRequest& rays, MarchResult& result, KernelStats* stats) const {
    const std::size_t n = rays.size();
    result.hit.assign(n, 0);
    result.t = rays.tNear;
    result.steps.assign(n, 0);
    const bool penumbra = !rays.softness.empty();
    if (penumbra)
        result.visibility.assign(n, 1.0f);
    else
        result.visibility.clear();

    // The live rays' state, structure-of-arrays and compacted every round, so that computing the
    // positions is one vectorisable loop and the update one pass without indirection. Float is
    // ample: positions need about 1e-7 relative where thresholds are 1e-3 of the distance.
    LiveRays& live = liveRays;
    live.reserve(n);
    live.count = 0;
    live.shared = sharedValues(rays, float(detail_));
    for (std::size_t i = 0; i < n; ++i) {
        if (!(rays.tFar[i] > rays.tNear[i])) continue;
        live.push(rays, i, float(detail_));
    }
    Batch& b = batch;
    thread_local std::vector<uint32_t> entered;
    thread_local std::vector<float> enteredLo, enteredHi;
    thread_local RayExits exits;
    entered.clear();
    enteredLo.clear();
    enteredHi.clear();

    // advanceLiveRays reads the estimates and writes the next positions in whole vectors.
    b.resize(n + kLiveRayPadding);
    const Positions positions{b.x.data(), b.y.data(), b.z.data()};
    livePositions(live.arrays(), 0, live.count, positions, kernel_.target);
    while (live.count > 0) {
        const std::size_t m = live.count;
        evaluate(fractal_, kernel_, b, m, stats);

        // Step the rays that go on, compact them and place them for the next round; finish the
        // others here, in their order.
        exits.clear();
        live.count = advanceLiveRays(live.arrays(), b.distance.data(), m, maxSteps_, penumbra,
                                     exits, positions, kernel_.target);
        const std::size_t kept = live.count;
        for (std::size_t e = 0; e < exits.size(); ++e) {
            const RayExit x = exits[e];
            result.steps[x.ray] = x.steps;
            if (penumbra) result.visibility[x.ray] = x.visibility;
            if (!x.inside) {  // it left its interval or used up its steps
                result.t[x.ray] = x.next;
            } else if (x.steps == 1 && !rays.fallback.empty() &&
                       rays.fallback[x.ray] < rays.tNear[x.ray]) {
                live.push(rays, x.ray, float(detail_), rays.fallback[x.ray], x.steps);
            } else if (x.steps == 1 || !rays.placeHits) {  // it starts inside, or t is moot
                result.hit[x.ray] = 1;
                result.t[x.ray] = x.t;
            } else {
                entered.push_back(x.ray);
                enteredLo.push_back(x.previous);
                enteredHi.push_back(x.t);
            }
        }
        livePositions(live.arrays(), kept, live.count, positions, kernel_.target);
    }

    // ---- Bisection between the last outside point and the first inside one, for every ray that
    // entered, all at once: bisecting each round's few entries on their own made two thirds of
    // the kernel calls, most of them for less than a vector of points.
    if (!entered.empty()) {
        const std::size_t h = entered.size();
        b.resize(h);
        for (int step = 0; step < kBisectionSteps; ++step) {
            for (std::size_t k = 0; k < h; ++k) {
                const double mid = 0.5 * (double(enteredLo[k]) + enteredHi[k]);
                b.set(k, rays.origin[entered[k]] + rays.direction[entered[k]] * mid);
            }
            evaluate(fractal_, kernel_, b, h, stats);
            halveBrackets(b.distance.data(), h, enteredLo.data(), enteredHi.data(), kernel_.target);
        }
        for (std::size_t k = 0; k < h; ++k) {
            const uint32_t i = entered[k];
            result.steps[i] += kBisectionSteps;
            result.hit[i] = 1;
            // The outside end: the estimate's gradient there is the surface normal (inside,
            // where the estimate is 0, it vanishes). It is within 1/64 of a step of the
            // surface.
            result.t[i] = enteredLo[k];
        }
    }
    if (penumbra)
        for (std::size_t i = 0; i < n; ++i) {
            const float v = result.hit[i] ? 0.0f : std::clamp(result.visibility[i], 0.0f, 1.0f);
            result.visibility[i] = v * v * (3 - 2 * v);  // smoothstep: no kink at the umbra's edge
        }
}

}  // namespace qjulia::render
