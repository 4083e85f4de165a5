// src/embree/user_geometry.h: shapes whose owners intersect rays themselves, in Embree's scene.
//
// Embree's RTC_GEOMETRY_TYPE_USER hands a callback packets of N rays (N = 1, 4, 8 or 16) in its
// own SOA layout. This room owns that layout: a UserGeometry sees a RayPacket with plain
// accessors and says where each of its rays hits, so that a room above (the renderer's fractals)
// can live in the same scene as the surfaces without knowing Embree's structs.
#pragma once

#include <embree3/rtcore.h>
#include <qjulia/vec.h>

#include <limits>

namespace qjulia::embree {

// ---- Ray masks
// -----------------------------------------------------------------------------------

// Bit 0: every surface. Bits 1..31: one per user geometry, so that a query can leave one out
// (a fractal's own ambient-occlusion rays skip it and still see the others); user geometries from
// the 31st on share bit 31.
constexpr unsigned kSurfaceMask = 1;
constexpr unsigned kEverythingMask = ~0u;
constexpr unsigned userGeometryMask(unsigned index) { return 2u << (index < 30 ? index : 30); }

// ---- One packet of rays
// ----------------------------------------------------------------------------

// The rays of one callback, lane by lane. Directions need not be unit; t is in their units.
class RayPacket {
  public:
    RayPacket(const int* valid, RTCRayN* ray, RTCHitN* hit, unsigned size, unsigned geometryId,
              const RTCIntersectContext* context)
        : valid_(valid),
          ray_(ray),
          hit_(hit),
          size_(size),
          geometryId_(geometryId),
          context_(context) {}

    unsigned size() const { return size_; }
    // The query's context: a caller that extends RTCIntersectContext (it leads the caller's
    // struct) reads its own fields through it.
    const RTCIntersectContext* context() const { return context_; }
    // Whether lane i is in the query and its mask selects `mask`.
    bool active(unsigned i, unsigned mask) const {
        return valid_[i] == -1 && (RTCRayN_mask(ray_, size_, i) & mask);
    }

    Vec3<double> origin(unsigned i) const {
        return {RTCRayN_org_x(ray_, size_, i), RTCRayN_org_y(ray_, size_, i),
                RTCRayN_org_z(ray_, size_, i)};
    }
    Vec3<double> direction(unsigned i) const {
        return {RTCRayN_dir_x(ray_, size_, i), RTCRayN_dir_y(ray_, size_, i),
                RTCRayN_dir_z(ray_, size_, i)};
    }
    float tnear(unsigned i) const { return RTCRayN_tnear(ray_, size_, i); }
    // The ray's id, as the query's caller set it.
    unsigned id(unsigned i) const { return RTCRayN_id(ray_, size_, i); }
    float tfar(unsigned i) const { return RTCRayN_tfar(ray_, size_, i); }

    // An intersection query: lane i now ends at t, on this geometry, with geometric normal n.
    // An occlusion query: lane i is blocked (t and n are ignored).
    void recordHit(unsigned i, float t, const Vec3<double>& normal) const {
        if (!hit_) {
            RTCRayN_tfar(ray_, size_, i) = -std::numeric_limits<float>::infinity();
            return;
        }
        RTCRayN_tfar(ray_, size_, i) = t;
        RTCHitN_Ng_x(hit_, size_, i) = float(normal.x);
        RTCHitN_Ng_y(hit_, size_, i) = float(normal.y);
        RTCHitN_Ng_z(hit_, size_, i) = float(normal.z);
        RTCHitN_u(hit_, size_, i) = 0;
        RTCHitN_v(hit_, size_, i) = 0;
        RTCHitN_primID(hit_, size_, i) = 0;
        RTCHitN_geomID(hit_, size_, i) = geometryId_;
        RTCHitN_instID(hit_, size_, i, 0) = context_->instID[0];
    }
    // Whether this is an occlusion query, which needs only whether a ray is blocked.
    bool anyHit() const { return hit_ == nullptr; }

  private:
    const int* valid_;
    RTCRayN* ray_;
    RTCHitN* hit_;  // null for an occlusion query
    unsigned size_, geometryId_;
    const RTCIntersectContext* context_;
};

// ---- The hook
// ----------------------------------------------------------------------------------------

// World-space bounds; `empty` means there is nothing to hit, and the geometry is left out.
// A shape may also give a ball around it tighter than the box's own (ballRadius >= 0), which
// Scene::mayReach then tests instead.
struct Bounds {
    Vec3<double> low, high;
    bool empty = false;
    Vec3<double> ballCentre{0, 0, 0};
    double ballRadius = -1;
};

// A shape Embree holds by its bounds and asks to intersect its rays. It must outlive the Scene
// and be safe to call from several threads at once (Embree's and the renderer's).
class UserGeometry {
  public:
    virtual ~UserGeometry() = default;
    virtual Bounds bounds() const = 0;
    // For each lane with packet.active(i, mask): packet.recordHit where the ray meets the shape
    // within [tnear, tfar]. For an intersection query the hit must be nearer than tfar.
    virtual void trace(const RayPacket& packet, unsigned mask) const = 0;
};

// A user geometry as a scene holds it: its geometry ID (the `id` AOV's object id) and mask.
struct UserGeometryEntry {
    const UserGeometry* geometry = nullptr;
    unsigned id = 0;
    unsigned mask = userGeometryMask(0);
};

}  // namespace qjulia::embree
