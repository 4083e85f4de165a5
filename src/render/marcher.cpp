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

constexpr int kBisectionSteps = 5;
constexpr int kGrazeSamples = 5;  // membership probes over [t, t + 2 eps]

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
    const int32_t insideCount = fractal_.params.maxIterations + 1;
    auto eps = [&](std::size_t i, double t) {
        return (rays.epsBase[i] + rays.epsSlope[i] * t) * detail_;
    };
    auto at = [&](std::size_t i, double t) { return rays.origin[i] + rays.direction[i] * t; };

    std::vector<std::size_t> live, candidates;
    for (std::size_t i = 0; i < n; ++i)
        if (rays.tFar[i] > rays.tNear[i]) live.push_back(i);
    std::vector<double> previous(rays.tNear);  // the last t known to be outside the threshold
    Batch& b = batch;
    std::vector<std::size_t> stillLive, grazed;

    while (!live.empty()) {
        // ---- One sphere-tracing step for every live ray.
        b.resize(live.size());
        for (std::size_t k = 0; k < live.size(); ++k) b.set(k, at(live[k], result.t[live[k]]));
        evaluate(fractal_, kernel_, b, live.size(), stats);
        stillLive.clear();
        grazed.clear();
        candidates.clear();
        for (std::size_t k = 0; k < live.size(); ++k) {
            const std::size_t i = live[k];
            ++result.steps[i];
            const double t = result.t[i];
            const double de = b.distance[k];
            if (de < eps(i, t)) {
                candidates.push_back(i);
                continue;
            }
            previous[i] = t;
            result.t[i] = t + de;
            if (result.t[i] <= rays.tFar[i] && result.steps[i] < maxSteps_) stillLive.push_back(i);
        }

        if (!candidates.empty()) {
            // ---- Bisection between the last outside point and the candidate.
            std::vector<double> lo(candidates.size()), hi(candidates.size());
            for (std::size_t k = 0; k < candidates.size(); ++k) {
                lo[k] = previous[candidates[k]];
                hi[k] = result.t[candidates[k]];
            }
            b.resize(candidates.size());
            for (int step = 0; step < kBisectionSteps; ++step) {
                for (std::size_t k = 0; k < candidates.size(); ++k)
                    b.set(k, at(candidates[k], 0.5 * (lo[k] + hi[k])));
                evaluate(fractal_, kernel_, b, candidates.size(), stats);
                for (std::size_t k = 0; k < candidates.size(); ++k) {
                    const double mid = 0.5 * (lo[k] + hi[k]);
                    (b.distance[k] < eps(candidates[k], mid) ? hi[k] : lo[k]) = mid;
                }
            }
            // ---- Thin sheets: does the ray enter the set within 2 eps of the candidate?
            b.resize(candidates.size() * kGrazeSamples);
            for (std::size_t k = 0; k < candidates.size(); ++k) {
                const std::size_t i = candidates[k];
                const double e = eps(i, hi[k]);
                for (int s = 0; s < kGrazeSamples; ++s)
                    b.set(k * kGrazeSamples + s, at(i, hi[k] + e * 2.0 * s / (kGrazeSamples - 1)));
            }
            evaluate(fractal_, kernel_, b, candidates.size() * kGrazeSamples, stats);
            for (std::size_t k = 0; k < candidates.size(); ++k) {
                const std::size_t i = candidates[k];
                bool enters = false;
                for (int s = 0; s < kGrazeSamples; ++s)
                    enters |= b.iterations[k * kGrazeSamples + s] == insideCount;
                result.steps[i] += kBisectionSteps + 1;
                if (enters) {
                    result.hit[i] = 1;
                    result.t[i] = hi[k];
                    continue;
                }
                // A graze: march on past it, one threshold at a time until the DE grows again.
                previous[i] = hi[k];
                result.t[i] = hi[k] + eps(i, hi[k]);
                if (result.t[i] <= rays.tFar[i] && result.steps[i] < maxSteps_) grazed.push_back(i);
            }
        }
        if (!grazed.empty()) {  // neighbours stay neighbours in the next batch
            const std::size_t middle = stillLive.size();
            stillLive.insert(stillLive.end(), grazed.begin(), grazed.end());
            std::inplace_merge(stillLive.begin(), stillLive.begin() + middle, stillLive.end());
        }
        live.swap(stillLive);
    }
}

}  // namespace qjulia::render
