// src/embree/scene.h: one Embree scene per render, holding the [[object]] surfaces and the fractal.
//
// - Planes are user geometry intersected analytically in double precision (an infinite plane as
//   a huge pair of triangles would lose millimetres to float rounding near the camera); finite
//   planes, boxes and meshes are triangles, spheres are Embree sphere points. Transforms are
//   baked into the vertices.
// - The fractal is an RTC_GEOMETRY_TYPE_USER geometry whose bounds are its bounding sphere
//   after its transform, and whose intersect and occluded callbacks sphere-trace every ray of the
//   packet Embree passes (N = 1, 4, 8 or 16) in one wavefront through the Marcher.
// - Geometry IDs are the `id` AOV's object ids (scene.h), and ray masks tell the two kinds
//   apart, so a query can ask for the surfaces only (the renderer marches primary rays to the
//   fractal itself, see renderer.cpp) or for everything.
#pragma once

#include <embree3/rtcore.h>
#include <qjulia/kernels.h>
#include <qjulia/rotation.h>
#include <qjulia/scene.h>

#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "src/embree/device.h"
#include "src/render/marcher.h"

namespace qjulia::embree {

// ---- Ray masks -------------------------------------------------------------------------------

// Bit 0: every surface. Bits 1..31: one per fractal, so that a fractal's own ambient-occlusion
// rays can skip it (its distance-estimate probes cover it) and still see the others; fractals
// from the 31st on share bit 31.
constexpr unsigned kSurfaceMask = 1;
constexpr unsigned kEverythingMask = ~0u;
constexpr unsigned fractalMask(std::size_t index) { return 2u << (index < 30 ? index : 30); }

// ---- Query context ---------------------------------------------------------------------------

// What the fractal's callbacks need from the query that reached them: the hit threshold of its
// rays, eps(t) = epsBase + epsSlope t in world units, and where to count kernel work. Embree
// passes the RTCIntersectContext through untouched, so it leads this struct.
struct QueryContext {
    RTCIntersectContext embree;
    float epsBase = 1e-4f;
    float epsSlope = 0;
    KernelStats* stats = nullptr;
    // When set, the fractal's callbacks count the packets they receive by size N (tests).
    std::array<uint64_t, 17>* packetSizes = nullptr;

    QueryContext() { rtcInitIntersectContext(&embree); }
};

// ---- Object-to-world maps --------------------------------------------------------------------

// The identity is the common case (every [fractal]): skipping its rotation and division, which
// leave a point exactly as it is, saved a few percent of a frame's per-ray set-up. Inline, as the
// renderer calls them per ray: calls across files were another few percent.
inline Vec3<double> toWorld(const Transform& t, const Vec3<double>& p) {
    if (t.isIdentity()) return p;
    return rotate(t.rotation, p * t.scale) + t.translate;
}
inline Vec3<double> toObject(const Transform& t, const Vec3<double>& p) {
    if (t.isIdentity()) return p;
    return rotateFrame(t.rotation, p - t.translate) / t.scale;
}

// ---- The fractal as user geometry ------------------------------------------------------------

// One fractal object: its prepared parameters in object space and where that space sits.
struct FractalObject {
    const render::Marcher* marcher = nullptr;
    BoundingSphere<float> bounds;  // object space
    Transform transform;
    unsigned id = kFractalId;  // its geometry ID, the `id` AOV's
    unsigned mask = fractalMask(0);
};

// A world ray o + t d (d unit) in the fractal's object space, clipped to its bounding sphere (a
// little beyond it, so that a surface grazing the sphere is not cut) and to world distance tMax.
// t0 and t1 are object-space distances, world / scale. False when nothing of the ray is left.
struct ObjectRay {
    Vec3<double> origin, direction;
    double t0 = 0, t1 = 0;
};
inline bool clipToFractal(const FractalObject& fractal, const Vec3<double>& o,
                          const Vec3<double>& d, double tMax, ObjectRay& out) {
    const BoundingSphere<float>& b = fractal.bounds;
    if (b.empty) return false;
    const Transform& transform = fractal.transform;
    out.origin = toObject(transform, o);
    out.direction = transform.isIdentity() ? d : rotateFrame(transform.rotation, d);
    if (!render::clipToSphere(out.origin, out.direction, {b.center.x, b.center.y, b.center.z},
                              b.radius * 1.001, out.t0, out.t1))
        return false;
    out.t1 = std::min(out.t1, tMax / transform.scale);
    return out.t1 > out.t0;
}

// ---- Scene -----------------------------------------------------------------------------------

class Scene {
  public:
    // Builds and commits the scene: the surfaces among `objects` (fractal objects are skipped;
    // they come as `fractals`, which must outlive the scene). Throws EmbreeError.
    Scene(Device& device, const std::vector<ObjectDesc>& objects,
          const std::vector<const FractalObject*>& fractals);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    RTCScene get() const { return scene_; }
    bool hasSurfaces() const { return surfaces_ > 0; }

    // Whether the stretch [0, tFar] of the ray o + t d can reach a surface at all: false when it
    // misses the box around every surface (a little enlarged for float rounding; an infinite
    // plane has no box, and then every ray may). The renderer skips Embree for packets of rays
    // that cannot: a call per packet cost as much as a fifth of a frame for a scene with one
    // small object off to the side, where nearly every ray misses it.
    bool mayReachSurface(const Vec3<double>& o, const Vec3<double>& d, double tFar) const;

  private:
    void addPlane(const ObjectDesc& object, unsigned id);
    void addTriangles(const std::vector<Vec3<float>>& positions,
                      const std::vector<std::array<uint32_t, 3>>& triangles, unsigned id);
    void addSphere(const ObjectDesc& object, unsigned id);
    void addFractal(const FractalObject& fractal);

    void enclose(const Vec3<double>& p, double radius);

    Device& device_;
    RTCScene scene_ = nullptr;
    int surfaces_ = 0;
    // The box around every surface, world space; unbounded with an infinite plane.
    Vec3<double> surfaceLow_{std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity()};
    Vec3<double> surfaceHigh_ = -surfaceLow_;
    bool unboundedSurface_ = false;
    // The analytic planes' parameters, which their callbacks read through user pointers.
    std::vector<std::unique_ptr<struct PlaneData>> planes_;
};

}  // namespace qjulia::embree
