// src/render/fractal_geometry.h: a fractal as Embree user geometry, sphere-traced by its marcher.
//
// Its bounds are its bounding sphere after its transform, and a packet Embree passes (N = 1, 4,
// 8 or 16) is moved into the fractal's object space and marched in one wavefront through the
// Marcher, with the hit threshold the query carries (QueryContext). The renderer marches primary
// rays to the fractals itself; Embree's queries with the fractals in them are the secondary rays
// (hemisphere and mirror rays) and the test that primary rays give the same image through Embree.
#pragma once

#include <embree3/rtcore.h>
#include <qjulia/kernels.h>
#include <qjulia/scene.h>

#include <algorithm>
#include <array>
#include <cstdint>

#include "src/embree/user_geometry.h"
#include "src/render/marcher.h"

namespace qjulia::render {

// ---- Query context
// ---------------------------------------------------------------------------------

// What a fractal's callbacks need from the query that reached them: the hit threshold of its
// rays, eps(t) = epsBase + epsSlope t in world units, and where to count kernel work. Embree
// passes the RTCIntersectContext through untouched, so it leads this struct.
struct QueryContext {
    RTCIntersectContext embree;
    float epsBase = 1e-4f;
    float epsSlope = 0;
    // Per ray, when set: ray j of a packet (its RTCRay id is j) has threshold
    // laneEpsBase[j] + laneEpsSlope[j] t. Each ray then keeps its own, so its hit does not depend
    // on which rays share its packet: the same for any tile, crop and band.
    const float* laneEpsBase = nullptr;
    const float* laneEpsSlope = nullptr;
    KernelStats* stats = nullptr;
    // When set, the fractal's callbacks count the packets they receive by size N (tests).
    std::array<uint64_t, 17>* packetSizes = nullptr;

    QueryContext() { rtcInitIntersectContext(&embree); }
};

// ---- A world ray in a fractal's object space
// --------------------------------------------------------

// A world ray o + t d (d unit) in the fractal's object space, clipped to its bounding sphere (a
// little beyond it, so that a surface grazing the sphere is not cut) and to world distance tMax.
// t0 and t1 are object-space distances, world / scale.
struct ObjectRay {
    Vec3<double> origin, direction;
    double t0 = 0, t1 = 0;
};

// How far beyond its bounding sphere a fractal's rays are kept.
constexpr double kSphereMargin = 1.001;

// False when nothing of the ray is left. Inline: the renderer clips every primary and shadow ray.
inline bool clipToFractal(const BoundingSphere<float>& bounds, const Transform& transform,
                          const Vec3<double>& o, const Vec3<double>& d, double tMax,
                          ObjectRay& out) {
    if (bounds.empty) return false;
    out.origin = toObject(transform, o);
    out.direction = transform.isIdentity() ? d : rotateFrame(transform.rotation, d);
    if (!clipToSphere(out.origin, out.direction,
                      {bounds.center.x, bounds.center.y, bounds.center.z},
                      bounds.radius * kSphereMargin, out.t0, out.t1))
        return false;
    out.t1 = std::min(out.t1, tMax / transform.scale);
    return out.t1 > out.t0;
}

// ---- The user geometry
// ----------------------------------------------------------------------------

// One fractal object in Embree's scene: its marcher, bounds in object space and transform.
class FractalGeometry : public embree::UserGeometry {
  public:
    FractalGeometry(const Marcher& marcher, const BoundingSphere<float>& bounds,
                    const Transform& transform)
        : marcher_(&marcher), bounds_(bounds), transform_(transform) {}

    const BoundingSphere<float>& sphere() const { return bounds_; }
    const Transform& transform() const { return transform_; }
    bool clip(const Vec3<double>& o, const Vec3<double>& d, double tMax, ObjectRay& out) const {
        return clipToFractal(bounds_, transform_, o, d, tMax, out);
    }

    // One ray as Embree hands it to trace(): origin and direction (of any length) from floats, t
    // over [tnear, tfar] in the direction's units. Adds it to `request`, with the factor that
    // turns the march's object distance back into t; false where it misses the bounding sphere.
    // trace() and the renderer's own wavefronts of occlusion rays both use it, so they agree.
    bool addRay(MarchRequest& request, const Vec3<double>& o, const Vec3<double>& d, float tnear,
                float tfar, float epsBase, float epsSlope, double& tPerObject) const;
    // Whether a marched hit at object distance tObject is within tfar.
    static bool hitWithin(double tObject, double tPerObject, float tfar) {
        return float(tObject * tPerObject) <= tfar;
    }

    embree::Bounds bounds() const override;
    // Marches the packet's active rays in object space. An occlusion query marks the rays that
    // reach the set; an intersection query records the hits nearer than tfar, with a zero normal:
    // the renderer evaluates the gradient for the hits that stay nearest, not for every candidate.
    // The query's context must be a QueryContext.
    void trace(const embree::RayPacket& packet, unsigned mask) const override;

  private:
    const Marcher* marcher_;
    BoundingSphere<float> bounds_;  // object space
    Transform transform_;
};

}  // namespace qjulia::render
