// src/embree/scene.h: one Embree scene per render, holding the [[object]] surfaces and the
// user geometries (the renderer's fractals) beside them.
//
// - Planes are user geometry of this room, intersected analytically in double precision (an
//   infinite plane as a huge pair of triangles would lose millimetres to float rounding near the
//   camera); finite planes, boxes and meshes are triangles, spheres are Embree sphere points.
//   Transforms are baked into the vertices.
// - Other rooms' shapes come in as UserGeometry (user_geometry.h): Embree asks them for their
//   bounds and hands them packets of rays.
// - Geometry IDs are the `id` AOV's object ids (scene.h), and ray masks tell surfaces and user
//   geometries apart, so a query can ask for the surfaces only or for everything.
#pragma once

#include <embree3/rtcore.h>
#include <qjulia/scene.h>

#include <algorithm>
#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "src/embree/device.h"
#include "src/embree/reach.h"
#include "src/embree/user_geometry.h"

namespace qjulia::embree {

// ---- Scene -----------------------------------------------------------------------------------

class Scene {
  public:
    // Builds and commits the scene: the surfaces among `objects` (fractal objects are skipped;
    // they come among `userGeometries`, which must outlive the scene). Throws EmbreeError.
    Scene(Device& device, const std::vector<ObjectDesc>& objects,
          const std::vector<UserGeometryEntry>& userGeometries);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    RTCScene get() const { return scene_; }
    bool hasSurfaces() const { return surfaces_ > 0; }

    // Whether the stretch [0, tFar] of the ray o + t d can reach a surface at all: false when it
    // crosses no infinite plane (by the plane's equation) and misses the box around the other
    // surfaces (a little enlarged for float rounding). The renderer skips Embree for packets of
    // rays that cannot: a call per packet was a large part of a frame for a scene with one small
    // object off to the side, where nearly every ray misses it.
    bool mayReachSurface(const Vec3<double>& o, const Vec3<double>& d, double tFar) const;

    // Whether some ray of the cone may reach a shape in `mask`: the surfaces (kSurfaceMask) by
    // the infinite planes' equations and the sphere around the other surfaces' box, user
    // geometries by the spheres around their bounds. False only when none can (reach.h), so the
    // renderer casts no occlusion rays there: a floor's shadow rays toward a sun above it, or its
    // occlusion rays where nothing is within their length.
    bool mayReach(const RayCone& cone, unsigned mask) const;

  private:
    void addPlane(const ObjectDesc& object, unsigned id);
    void addTriangles(const std::vector<Vec3<float>>& positions,
                      const std::vector<std::array<uint32_t, 3>>& triangles, unsigned id);
    void addSphere(const ObjectDesc& object, unsigned id);
    void addUserGeometry(const UserGeometryEntry& entry);

    void enclose(const Vec3<double>& p, double radius);

    Device& device_;
    RTCScene scene_ = nullptr;
    int surfaces_ = 0;
    // The box around every surface, world space; unbounded with an infinite plane.
    Vec3<double> surfaceLow_{std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity()};
    Vec3<double> surfaceHigh_ = -surfaceLow_;
    // The sphere around that box, for cones; radius < 0 when no bounded surface exists.
    Vec3<double> surfaceCentre_;
    double surfaceRadius_ = -1;
    // The spheres around the user geometries' bounds, with their masks, for cones.
    struct Ball {
        Vec3<double> centre;
        double radius;
        unsigned mask;
    };
    std::vector<Ball> userBalls_;
    // The analytic planes' parameters, which their callbacks read through user pointers.
    std::vector<std::unique_ptr<struct PlaneData>> planes_;
    // The user geometries' entries, which their callbacks read through user pointers.
    std::vector<UserGeometryEntry> userGeometries_;
};

}  // namespace qjulia::embree
