// src/render/marcher.cpp
#include "src/render/marcher.h"

#include <algorithm>
#include <cmath>

namespace qjulia::render {

bool clipToSphere(const Vec3<double>& o, const Vec3<double>& d, const Vec3<double>& center,
                  double radius, double& t0, double& t1) {
    const Vec3<double> oc = o - center;
    const double b = dot(oc, d);
    const double c = lengthSquared(oc) - radius * radius;
    const double discriminant = b * b - c;
    if (discriminant <= 0) return false;
    const double root = std::sqrt(discriminant);
    t0 = std::max(0.0, -b - root);
    t1 = -b + root;
    return t1 > t0;
}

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

void evaluate(const PreparedFractal<float>& f, Kernel kernel, Batch& b, std::size_t n,
              KernelStats* stats) {
    DistanceOutputs<float> out;
    out.distance = b.distance.data();
    out.iterations = b.iterations.data();
    evaluateDistance(f, b.x.data(), b.y.data(), b.z.data(), n, out, kernel, stats);
}

constexpr int kBisectionSteps = 6;

// p = o + t d for every live ray. A function of its own, because GCC honours __restrict on
// parameters: with it the loop vectorises, without it (or on locals) it stayed scalar. (Cloned
// for AVX2, GCC contracted it into FMAs in the vector body but not the remainder, so a ray's
// position depended on its place in the batch: the crop and band tests caught it.)
void positionsAlong(const float* __restrict ox, const float* __restrict oy,
                    const float* __restrict oz, const float* __restrict dx,
                    const float* __restrict dy, const float* __restrict dz,
                    const float* __restrict t, std::size_t m, float* __restrict x,
                    float* __restrict y, float* __restrict z) {
    for (std::size_t k = 0; k < m; ++k) {
        x[k] = ox[k] + t[k] * dx[k];
        y[k] = oy[k] + t[k] * dy[k];
        z[k] = oz[k] + t[k] * dz[k];
    }
}

}  // namespace

// The rays still marching, structure-of-arrays.
struct LiveRays {
    std::vector<float> ox, oy, oz, dx, dy, dz, t, previous, tFar, epsBase, epsSlope, softness;
    std::vector<uint32_t> index;

    std::size_t size() const { return index.size(); }
    void clear() { resize(0); }
    void resize(std::size_t n) {
        for (auto* v : {&ox, &oy, &oz, &dx, &dy, &dz, &t, &previous, &tFar, &epsBase, &epsSlope})
            v->resize(n);
        if (!softness.empty() || n == 0) softness.resize(n);
        index.resize(n);
    }
    void push(const MarchRequest& r, std::size_t i, float detail) {
        ox.push_back(float(r.origin[i].x));
        oy.push_back(float(r.origin[i].y));
        oz.push_back(float(r.origin[i].z));
        dx.push_back(float(r.direction[i].x));
        dy.push_back(float(r.direction[i].y));
        dz.push_back(float(r.direction[i].z));
        t.push_back(float(r.tNear[i]));
        previous.push_back(float(r.tNear[i]));
        tFar.push_back(float(r.tFar[i]));
        epsBase.push_back(float(r.epsBase[i]) * detail);
        epsSlope.push_back(float(r.epsSlope[i]) * detail);
        if (!r.softness.empty()) softness.push_back(r.softness[i]);
        index.push_back(uint32_t(i));
    }
};

thread_local Batch batch;
thread_local LiveRays liveRays;

void Marcher::membership(const std::vector<Vec3<double>>& points, std::vector<uint8_t>& inside,
                         KernelStats* stats) const {
    Batch& b = batch;
    b.resize(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) b.set(i, points[i]);
    evaluate(fractal_, kernel_, b, points.size(), stats);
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
    live.clear();
    for (std::size_t i = 0; i < n; ++i) {
        if (!(rays.tFar[i] > rays.tNear[i])) continue;
        live.push(rays, i, float(detail_));
    }
    Batch& b = batch;
    thread_local std::vector<uint32_t> entered;
    thread_local std::vector<float> enteredLo, enteredHi;

    while (live.size() > 0) {
        const std::size_t m = live.size();
        b.resize(m);
        positionsAlong(live.ox.data(), live.oy.data(), live.oz.data(), live.dx.data(),
                       live.dy.data(), live.dz.data(), live.t.data(), m, b.x.data(), b.y.data(),
                       b.z.data());
        evaluate(fractal_, kernel_, b, m, stats);

        // Update and compact in one pass: ray k moves to slot `kept` if it goes on. Raw pointers,
        // hoisted: through the thread-local vectors every access re-derived their addresses.
        std::size_t kept = 0;
        std::vector<uint32_t>& enteredRays = entered;
        std::vector<float>& enteredFrom = enteredLo;
        std::vector<float>& enteredTo = enteredHi;
        enteredRays.clear();
        enteredFrom.clear();
        enteredTo.clear();
        float *ox = live.ox.data(), *oy = live.oy.data(), *oz = live.oz.data();
        float *dx = live.dx.data(), *dy = live.dy.data(), *dz = live.dz.data();
        float *tLive = live.t.data(), *previous = live.previous.data(), *tFar = live.tFar.data();
        float *epsBase = live.epsBase.data(), *epsSlope = live.epsSlope.data();
        float* softness = live.softness.data();
        float* visibility = result.visibility.data();
        uint32_t* index = live.index.data();
        const float* distance = b.distance.data();
        int32_t* stepsOf = result.steps.data();
        const int maxSteps = maxSteps_;
        for (std::size_t k = 0; k < m; ++k) {
            const uint32_t i = index[k];
            const int32_t steps = ++stepsOf[i];
            const float t = tLive[k];
            const float de = distance[k];
            if (de == 0) {  // inside the escape-time set: the ray has entered it
                if (steps == 1) {
                    result.hit[i] = 1;  // it starts inside
                    result.t[i] = t;
                } else {
                    enteredRays.push_back(i);
                    enteredFrom.push_back(previous[k]);
                    enteredTo.push_back(t);
                }
                continue;
            }
            // Within eps of the set the estimate alone cannot tell a surface from a graze past a
            // thin sheet: probe in quarter thresholds (or the estimate, if larger, which is safe)
            // until the ray enters the set or the estimate grows again.
            const float e = epsBase[k] + epsSlope[k] * t;
            if (penumbra && t > 0) visibility[i] = std::min(visibility[i], softness[k] * de / t);
            const float step = de >= e ? de : std::max(de, 0.25f * e);
            const float next = t + step;
            if (!(next <= tFar[k] && steps < maxSteps)) {
                result.t[i] = next;
                continue;
            }
            if (kept != k) {
                ox[kept] = ox[k], oy[kept] = oy[k], oz[kept] = oz[k];
                dx[kept] = dx[k], dy[kept] = dy[k], dz[kept] = dz[k];
                tFar[kept] = tFar[k], epsBase[kept] = epsBase[k], epsSlope[kept] = epsSlope[k];
                index[kept] = i;
                if (penumbra) softness[kept] = softness[k];
            }
            previous[kept] = t;
            tLive[kept] = next;
            ++kept;
        }
        live.resize(kept);

        if (!entered.empty()) {
            // ---- Bisection between the last outside point and the first inside one.
            const std::size_t h = entered.size();
            b.resize(h);
            for (int step = 0; step < kBisectionSteps; ++step) {
                for (std::size_t k = 0; k < h; ++k) {
                    const double mid = 0.5 * (double(enteredLo[k]) + enteredHi[k]);
                    b.set(k, rays.origin[entered[k]] + rays.direction[entered[k]] * mid);
                }
                evaluate(fractal_, kernel_, b, h, stats);
                for (std::size_t k = 0; k < h; ++k) {
                    const float mid = 0.5f * (enteredLo[k] + enteredHi[k]);
                    (b.distance[k] == 0 ? enteredHi[k] : enteredLo[k]) = mid;
                }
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
    }
    if (penumbra)
        for (std::size_t i = 0; i < n; ++i) {
            const float v = result.hit[i] ? 0.0f : std::clamp(result.visibility[i], 0.0f, 1.0f);
            result.visibility[i] = v * v * (3 - 2 * v);  // smoothstep: no kink at the umbra's edge
        }
}

}  // namespace qjulia::render
