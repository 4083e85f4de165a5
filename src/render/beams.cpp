// src/render/beams.cpp: cone marching for blocks of primary rays (the maths is in beams.h).
#include "src/render/beams.h"

#include <qjulia/rotation.h>

#include <algorithm>
#include <cmath>

#include "src/render/fractal_geometry.h"
#include "src/render/marcher.h"

namespace qjulia::render {

namespace {

// The fraction of the distance estimate that is trusted as empty (beams.h).
constexpr double kTrustedFraction = 0.9;
// A cone stops when its clear margin D - r falls below this fraction of its radius.
constexpr double kStopMargin = 0.25;
// Enough for any cone to cross the empty part of a bounding sphere; a cone that is still going
// then simply hands over to its rays.
constexpr int kMaxBeamSteps = 48;

struct Cone {
    Vec3<double> origin, direction;  // the centre ray, object space
    double r0 = 0, k = 0;            // radius r(t) = r0 + k t
    double tExit = 0;                // where the centre ray leaves the bounding sphere
    double radius(double t) const { return r0 + k * t; }
};

}  // namespace

void PrimaryBeams::march(const Camera& camera, int imageWidth, int imageHeight,
                         const PreparedFractal<float>& fractal, const Transform& transform,
                         Kernel kernel, int x0, int y0, int x1, int y1, KernelStats& stats) {
    blockX0_ = x0 / kBlock;
    blockY0_ = y0 / kBlock;
    columns_ = (x1 - 1) / kBlock - blockX0_ + 1;
    const int rows = (y1 - 1) / kBlock - blockY0_ + 1;
    beams_.assign(std::size_t(columns_ * rows), Beam{});
    const BoundingSphere<float>& bounds = fractal.bounds;
    if (camera.hasLens() || bounds.empty) return;
    const Vec3<double> centre{bounds.center.x, bounds.center.y, bounds.center.z};
    const double sphereRadius = bounds.radius * kSphereMargin;  // as clipToFractal clips rays

    auto objectRay = [&](double px, double py) {
        const Ray world = camera.ray(px, py);
        return Ray{toObject(transform, world.origin),
                   transform.isIdentity() ? world.direction
                                          : rotateFrame(transform.rotation, world.direction)};
    };

    // ---- Each block's cone, from its corner rays.
    thread_local std::vector<Cone> cones;
    thread_local std::vector<uint32_t> live;  // beams still marching
    thread_local std::vector<double> t;
    cones.assign(beams_.size(), Cone{});
    t.assign(beams_.size(), 0.0);
    live.clear();
    for (int row = 0; row < rows; ++row)
        for (int column = 0; column < columns_; ++column) {
            const std::size_t b = std::size_t(row * columns_ + column);
            const double bx0 = double((blockX0_ + column) * kBlock);
            const double by0 = double((blockY0_ + row) * kBlock);
            const double bx1 = std::min<double>(bx0 + kBlock, imageWidth);
            const double by1 = std::min<double>(by0 + kBlock, imageHeight);
            const Ray axis = objectRay(0.5 * (bx0 + bx1), 0.5 * (by0 + by1));
            Cone& cone = cones[b];
            cone.origin = axis.origin;
            cone.direction = axis.direction;
            for (double px : {bx0, bx1})
                for (double py : {by0, by1}) {
                    const Ray corner = objectRay(px, py);
                    cone.r0 = std::max(cone.r0, length(corner.origin - axis.origin));
                    cone.k = std::max(cone.k, length(corner.direction - axis.direction));
                }
            double tEnter, tExit;
            if (!clipToSphere(axis.origin, axis.direction, centre, sphereRadius, tEnter, tExit))
                continue;
            cone.tExit = tExit;
            t[b] = tEnter;
            live.push_back(uint32_t(b));
        }

    // ---- The cones advance together, one kernel call per round.
    thread_local std::vector<float> px, py, pz, de;
    for (int round = 0; round < kMaxBeamSteps && !live.empty(); ++round) {
        const std::size_t n = live.size();
        px.resize(n), py.resize(n), pz.resize(n), de.resize(n);
        for (std::size_t j = 0; j < n; ++j) {
            const Cone& cone = cones[live[j]];
            const Vec3<double> p = cone.origin + cone.direction * t[live[j]];
            px[j] = float(p.x), py[j] = float(p.y), pz[j] = float(p.z);
        }
        DistanceOutputs<float> out;
        out.distance = de.data();
        evaluateDistance(fractal, px.data(), py.data(), pz.data(), n, out, kernel, &stats);
        std::size_t kept = 0;
        for (std::size_t j = 0; j < n; ++j) {
            const uint32_t b = live[j];
            const Cone& cone = cones[b];
            Beam& beam = beams_[b];
            beam.steps += 1;
            const double margin = kTrustedFraction * double(de[j]) - cone.radius(t[b]);
            if (round == 0) {
                if (!(margin > 0)) continue;  // the set is already near: nothing to share
                beam.useful = true;
                beam.earliestEntry = t[b] - margin;
            }
            beam.t = t[b];
            if (margin < kStopMargin * cone.radius(t[b])) continue;
            t[b] += margin / (1 + cone.k);
            beam.t = t[b];
            if (t[b] >= cone.tExit) continue;  // outside, the estimate is not trusted
            live[kept++] = b;
        }
        live.resize(kept);
    }
}

}  // namespace qjulia::render
