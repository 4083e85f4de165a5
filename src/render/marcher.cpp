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

}  // namespace

// The rays still marching, structure-of-arrays.
struct LiveRays {
    std::vector<float> ox, oy, oz, dx, dy, dz, t, previous, tFar, epsBase, epsSlope;
    std::vector<uint32_t> index;

    std::size_t size() const { return index.size(); }
    void clear() { resize(0); }
    void resize(std::size_t n) {
        for (auto* v : {&ox, &oy, &oz, &dx, &dy, &dz, &t, &previous, &tFar, &epsBase, &epsSlope})
            v->resize(n);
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
        index.push_back(uint32_t(i));
    }
    void move(std::size_t from, std::size_t to) {
        if (from == to) return;
        for (auto* v : {&ox, &oy, &oz, &dx, &dy, &dz, &tFar, &epsBase, &epsSlope})
            (*v)[to] = (*v)[from];
        index[to] = index[from];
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
        for (std::size_t k = 0; k < m; ++k) {
            b.x[k] = live.ox[k] + live.t[k] * live.dx[k];
            b.y[k] = live.oy[k] + live.t[k] * live.dy[k];
            b.z[k] = live.oz[k] + live.t[k] * live.dz[k];
        }
        evaluate(fractal_, kernel_, b, m, stats);

        // Update and compact in one pass: ray k moves to slot `kept` if it goes on.
        std::size_t kept = 0;
        entered.clear();
        enteredLo.clear();
        enteredHi.clear();
        for (std::size_t k = 0; k < m; ++k) {
            const uint32_t i = live.index[k];
            const int32_t steps = ++result.steps[i];
            const float t = live.t[k];
            const float de = b.distance[k];
            if (de == 0) {  // inside the escape-time set: the ray has entered it
                if (steps == 1) {
                    result.hit[i] = 1;  // it starts inside
                    result.t[i] = t;
                } else {
                    entered.push_back(i);
                    enteredLo.push_back(live.previous[k]);
                    enteredHi.push_back(t);
                }
                continue;
            }
            // Within eps of the set the estimate alone cannot tell a surface from a graze past a
            // thin sheet: probe in quarter thresholds (or the estimate, if larger, which is safe)
            // until the ray enters the set or the estimate grows again.
            const float e = live.epsBase[k] + live.epsSlope[k] * t;
            const float step = de >= e ? de : std::max(de, 0.25f * e);
            const float next = t + step;
            if (!(next <= live.tFar[k] && steps < maxSteps_)) {
                result.t[i] = next;
                continue;
            }
            live.move(k, kept);
            live.previous[kept] = t;
            live.t[kept] = next;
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
}

}  // namespace qjulia::render
