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

thread_local Batch batch;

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
    auto eps = [&](std::size_t i, double t) {
        return (rays.epsBase[i] + rays.epsSlope[i] * t) * detail_;
    };
    auto at = [&](std::size_t i, double t) { return rays.origin[i] + rays.direction[i] * t; };

    std::vector<std::size_t> live;
    for (std::size_t i = 0; i < n; ++i)
        if (rays.tFar[i] > rays.tNear[i]) live.push_back(i);
    std::vector<double> previous(rays.tNear);  // the last t known to be outside the set
    Batch& b = batch;
    std::vector<std::size_t> stillLive, entered;

    while (!live.empty()) {
        // ---- One step for every live ray: sphere tracing far from the set, probing near it.
        b.resize(live.size());
        for (std::size_t k = 0; k < live.size(); ++k) b.set(k, at(live[k], result.t[live[k]]));
        evaluate(fractal_, kernel_, b, live.size(), stats);
        stillLive.clear();
        entered.clear();
        for (std::size_t k = 0; k < live.size(); ++k) {
            const std::size_t i = live[k];
            ++result.steps[i];
            const double t = result.t[i];
            const double de = b.distance[k];
            if (de == 0) {  // inside the escape-time set: the ray has entered it
                if (t == rays.tNear[i]) {
                    result.hit[i] = 1;  // it starts inside
                } else {
                    entered.push_back(i);
                }
                continue;
            }
            // Within eps of the set the estimate alone cannot tell a surface from a graze past a
            // thin sheet: probe in quarter thresholds (or the estimate, if larger, which is safe)
            // until the ray enters the set or the estimate grows again.
            const double e = eps(i, t);
            const double step = de >= e ? de : std::max(de, 0.25 * e);
            previous[i] = t;
            result.t[i] = t + step;
            if (result.t[i] <= rays.tFar[i] && result.steps[i] < maxSteps_) stillLive.push_back(i);
        }

        if (!entered.empty()) {
            // ---- Bisection between the last outside point and the first inside one.
            std::vector<double> lo(entered.size()), hi(entered.size());
            for (std::size_t k = 0; k < entered.size(); ++k) {
                lo[k] = previous[entered[k]];
                hi[k] = result.t[entered[k]];
            }
            b.resize(entered.size());
            for (int step = 0; step < kBisectionSteps; ++step) {
                for (std::size_t k = 0; k < entered.size(); ++k)
                    b.set(k, at(entered[k], 0.5 * (lo[k] + hi[k])));
                evaluate(fractal_, kernel_, b, entered.size(), stats);
                for (std::size_t k = 0; k < entered.size(); ++k)
                    (b.distance[k] == 0 ? hi[k] : lo[k]) = 0.5 * (lo[k] + hi[k]);
            }
            for (std::size_t k = 0; k < entered.size(); ++k) {
                const std::size_t i = entered[k];
                result.steps[i] += kBisectionSteps;
                result.hit[i] = 1;
                // The outside end: the estimate's gradient there is the surface normal (inside,
                // where the estimate is 0, it vanishes). It is within 1/64 of a step of the
                // surface.
                result.t[i] = lo[k];
            }
        }
        live.swap(stillLive);
    }
}

}  // namespace qjulia::render
