// src/render/marcher.h: sphere tracing of many rays at once on the distance estimate.
//
// Rays advance as a wavefront: each round gathers the positions of every live ray into
// structure-of-arrays form and evaluates them in one call of the SIMD kernels, so neighbouring
// rays (a tile's pixels) share vectors. A ray ends when
// - it comes within its hit threshold eps(t) = (epsBase + epsSlope t) * detail of the set, a
//   short bisection places it on the threshold, and escape-time membership confirms that it
//   really enters the set within 2 eps (otherwise it only grazed a thin sheet and marches on,
//   so silhouettes are the set's and not the set dilated by a pixel);
// - it leaves its interval [tNear, tFar] (the bounding sphere), or uses up maxSteps.
//
// Shadow rays may ask for a penumbra (Quilez's distance-estimate soft shadows): along a ray that
// misses, min over its steps of k DE / t is how much of a light of angular radius atan(1/k)
// the nearest approach left uncovered.
#pragma once

#include <qjulia/kernels.h>
#include <qjulia/vec.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace qjulia::render {

struct MarchRequest {
    std::vector<Vec3<double>> origin, direction;
    std::vector<double> tNear, tFar;
    std::vector<double> epsBase, epsSlope;
    // Penumbra sharpness k per ray, or empty for none (then MarchResult::visibility is empty).
    std::vector<float> softness;
    // Per ray, or empty: where to march from instead if the ray's first point is already inside.
    // A ray that starts where a shared cone left it (beams.h) starts over from its own entry then:
    // at a low iteration limit the estimate can overshoot into the set, and only a ray's own march
    // has an outside point to bisect back to.
    std::vector<double> fallback;
    // False for occlusion queries, which need only whether each ray reaches the set: a hit's t is
    // then the first point found inside, and the bisection that would place it on the surface
    // (six more estimates) is skipped.
    bool placeHits = true;

    std::size_t size() const { return origin.size(); }
    void add(const Vec3<double>& o, const Vec3<double>& d, double t0, double t1, double base,
             double slope) {
        origin.push_back(o);
        direction.push_back(d);
        tNear.push_back(t0);
        tFar.push_back(t1);
        epsBase.push_back(base);
        epsSlope.push_back(slope);
    }
    // Keeps the capacity: the renderer reuses requests, and freeing tens of kilobytes per tile
    // made the allocator hand pages back and fault them in again.
    void clear() {
        origin.clear();
        direction.clear();
        tNear.clear();
        tFar.clear();
        epsBase.clear();
        epsSlope.clear();
        softness.clear();
        fallback.clear();
        placeHits = true;
    }
};

struct MarchResult {
    std::vector<uint8_t> hit;
    std::vector<double> t;
    std::vector<int32_t> steps;     // distance evaluations spent on the ray
    std::vector<float> visibility;  // with softness: 0 for hits, else the penumbra in [0, 1]
};

class Marcher {
  public:
    Marcher(const PreparedFractal<float>& fractal, double detail, int maxSteps, Kernel kernel)
        : fractal_(fractal), detail_(detail), maxSteps_(maxSteps), kernel_(kernel) {}

    void march(const MarchRequest& rays, MarchResult& result, KernelStats* stats) const;

    // Whether point p is inside the set by the escape-time test.
    void membership(const std::vector<Vec3<double>>& points, std::vector<uint8_t>& inside,
                    KernelStats* stats) const;

  private:
    const PreparedFractal<float>& fractal_;
    double detail_;
    int maxSteps_;
    Kernel kernel_;
};

// [t0, t1] where the ray o + t d (d unit) is inside the sphere; false if it misses.
// Inline: the renderer clips every primary and shadow ray, and a call per ray showed in a
// frame's profile.
inline bool clipToSphere(const Vec3<double>& o, const Vec3<double>& d, const Vec3<double>& center,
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

}  // namespace qjulia::render
