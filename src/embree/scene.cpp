// src/embree/scene.cpp
#include "src/embree/scene.h"

#include <qjulia/rotation.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "src/util/thread_edges.h"

namespace qjulia::embree {

// ---- Analytic planes -------------------------------------------------------------------------

// World space. halfSize 0 = unbounded.
struct PlaneData {
    Vec3<double> point, normal, axisU, axisV;
    double halfSize = 0;
};

namespace {

// Embree builds its BVH on TBB's workers inside libembree3 and libtbb, which Debian builds without
// TSan, so the bounds callbacks' reads of what the building thread wrote before rtcCommitScene
// look racy to it. Under TSan these state that one edge (as thread_edges.h does for the tile
// loop); elsewhere they are empty.
#ifdef QJULIA_TSAN
char commitEdge = 0;
void beforeCommit() { __tsan_release(&commitEdge); }
void inBuild() { __tsan_acquire(&commitEdge); }
#else
void beforeCommit() {}
void inBuild() {}
#endif

// Embree needs finite bounds; this is far beyond any scene's camera and still well inside the
// range where its BVH builder keeps float precision.
constexpr float kUnboundedExtent = 1e5f;

void planeBounds(const RTCBoundsFunctionArguments* args) {
    inBuild();
    const auto* plane = static_cast<const PlaneData*>(args->geometryUserPtr);
    RTCBounds* b = args->bounds_o;
    if (plane->halfSize == 0) {
        *b = {-kUnboundedExtent, -kUnboundedExtent, -kUnboundedExtent, 0,
              kUnboundedExtent,  kUnboundedExtent,  kUnboundedExtent,  0};
        return;
    }
    Vec3<double> lo{1e300, 1e300, 1e300}, hi = -lo;
    for (double su : {-1.0, 1.0})
        for (double sv : {-1.0, 1.0}) {
            const Vec3<double> corner =
                plane->point + (plane->axisU * su + plane->axisV * sv) * plane->halfSize;
            for (int a = 0; a < 3; ++a)
                lo[a] = std::min(lo[a], corner[a]), hi[a] = std::max(hi[a], corner[a]);
        }
    const double pad = 1e-6 * (1 + plane->halfSize);
    *b = {float(lo.x - pad), float(lo.y - pad), float(lo.z - pad), 0,
          float(hi.x + pad), float(hi.y + pad), float(hi.z + pad), 0};
}

// t of the ray's crossing with the plane, or NaN where it misses (or lies outside [tnear, tfar]).
double planeCrossing(const PlaneData& plane, const RayPacket& rays, unsigned i) {
    const Vec3<double> o = rays.origin(i), d = rays.direction(i);
    const double facing = dot(plane.normal, d);
    if (std::abs(facing) < 1e-300) return NAN;
    const double t = dot(plane.normal, plane.point - o) / facing;
    if (!(t >= rays.tnear(i) && t <= rays.tfar(i))) return NAN;
    if (plane.halfSize > 0) {
        const Vec3<double> q = o + d * t - plane.point;
        if (std::abs(dot(q, plane.axisU)) > plane.halfSize ||
            std::abs(dot(q, plane.axisV)) > plane.halfSize)
            return NAN;
    }
    return t;
}

// Intersection and occlusion alike: RayPacket::recordHit marks an occluded ray as blocked.
void planeTrace(const PlaneData& plane, const RayPacket& rays) {
    for (unsigned i = 0; i < rays.size(); ++i) {
        if (!rays.active(i, kEverythingMask)) continue;
        const double t = planeCrossing(plane, rays, i);
        if (!std::isnan(t)) rays.recordHit(i, float(t), plane.normal);
    }
}

void planeIntersect(const RTCIntersectFunctionNArguments* args) {
    planeTrace(
        *static_cast<const PlaneData*>(args->geometryUserPtr),
        RayPacket(args->valid, RTCRayHitN_RayN(args->rayhit, args->N),
                  RTCRayHitN_HitN(args->rayhit, args->N), args->N, args->geomID, args->context));
}

void planeOccluded(const RTCOccludedFunctionNArguments* args) {
    planeTrace(*static_cast<const PlaneData*>(args->geometryUserPtr),
               RayPacket(args->valid, args->ray, nullptr, args->N, args->geomID, args->context));
}

// ---- Other rooms' user geometry ----------------------------------------------------------------

void userBounds(const RTCBoundsFunctionArguments* args) {
    inBuild();
    const Bounds b =
        static_cast<const UserGeometryEntry*>(args->geometryUserPtr)->geometry->bounds();
    *args->bounds_o = {float(b.low.x),  float(b.low.y),  float(b.low.z),  0,
                       float(b.high.x), float(b.high.y), float(b.high.z), 0};
}

void userIntersect(const RTCIntersectFunctionNArguments* args) {
    const auto& entry = *static_cast<const UserGeometryEntry*>(args->geometryUserPtr);
    entry.geometry->trace(
        RayPacket(args->valid, RTCRayHitN_RayN(args->rayhit, args->N),
                  RTCRayHitN_HitN(args->rayhit, args->N), args->N, args->geomID, args->context),
        entry.mask);
}

void userOccluded(const RTCOccludedFunctionNArguments* args) {
    const auto& entry = *static_cast<const UserGeometryEntry*>(args->geometryUserPtr);
    entry.geometry->trace(
        RayPacket(args->valid, args->ray, nullptr, args->N, args->geomID, args->context),
        entry.mask);
}

// ---- Triangulated primitives -----------------------------------------------------------------

void boxTriangles(const ObjectDesc& box, std::vector<Vec3<float>>& positions,
                  std::vector<std::array<uint32_t, 3>>& triangles) {
    for (int corner = 0; corner < 8; ++corner) {
        const Vec3<double> local{(corner & 1 ? 0.5 : -0.5) * box.extent.x,
                                 (corner & 2 ? 0.5 : -0.5) * box.extent.y,
                                 (corner & 4 ? 0.5 : -0.5) * box.extent.z};
        const Vec3<double> p = toWorld(box.transform, box.point + local);
        positions.push_back({float(p.x), float(p.y), float(p.z)});
    }
    // Two triangles per face, wound outward (the renderer faces normals to the ray anyway).
    static const uint32_t faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                         {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& f : faces) {
        triangles.push_back({f[0], f[1], f[2]});
        triangles.push_back({f[0], f[2], f[3]});
    }
}

}  // namespace

// ---- Scene -----------------------------------------------------------------------------------

Scene::Scene(Device& device, const std::vector<ObjectDesc>& objects,
             const std::vector<UserGeometryEntry>& userGeometries)
    : device_(device) {
    scene_ = rtcNewScene(device.get());
    device.check("rtcNewScene");
    try {
        userGeometries_.reserve(userGeometries.size());  // Embree keeps pointers to them
        for (const UserGeometryEntry& entry : userGeometries) addUserGeometry(entry);
        for (std::size_t i = 0; i < objects.size(); ++i) {
            const ObjectDesc& o = objects[i];
            const unsigned id = unsigned(kFirstObjectId + i);
            switch (o.type) {
                case ObjectType::Fractal:
                    continue;  // among `userGeometries`
                case ObjectType::Plane:
                    if (o.size > 0) {
                        // A finite plane is a square: two triangles, exact in float.
                        PlaneData p;
                        std::vector<Vec3<float>> corners;
                        const Vec3<double> n = normalize(o.normal);
                        const Vec3<double> helper =
                            std::abs(n.x) < 0.9 ? Vec3<double>{1, 0, 0} : Vec3<double>{0, 1, 0};
                        const Vec3<double> u = normalize(cross(helper, n)), v = cross(n, u);
                        for (double su : {-1.0, 1.0})
                            for (double sv : {-1.0, 1.0}) {
                                const Vec3<double> c = toWorld(
                                    o.transform, o.point + (u * su + v * sv) * (0.5 * o.size));
                                corners.push_back({float(c.x), float(c.y), float(c.z)});
                            }
                        addTriangles(corners, {{0, 1, 3}, {0, 3, 2}}, id);
                    } else {
                        addPlane(o, id);
                    }
                    break;
                case ObjectType::Sphere:
                    addSphere(o, id);
                    break;
                case ObjectType::Box: {
                    std::vector<Vec3<float>> positions;
                    std::vector<std::array<uint32_t, 3>> triangles;
                    boxTriangles(o, positions, triangles);
                    addTriangles(positions, triangles, id);
                    break;
                }
                case ObjectType::Mesh: {
                    std::vector<Vec3<float>> positions;
                    positions.reserve(o.mesh->positions.size());
                    for (const Vec3<float>& p : o.mesh->positions) {
                        const Vec3<double> w = toWorld(o.transform, Vec3<double>{p.x, p.y, p.z});
                        positions.push_back({float(w.x), float(w.y), float(w.z)});
                    }
                    addTriangles(positions, o.mesh->triangles, id);
                    break;
                }
            }
            ++surfaces_;
        }
        // The surfaces' box, enlarged by far more than float rounding of their vertices.
        const double margin =
            1e-5 * (1 + std::max({std::abs(surfaceLow_.x), std::abs(surfaceLow_.y),
                                  std::abs(surfaceLow_.z), std::abs(surfaceHigh_.x),
                                  std::abs(surfaceHigh_.y), std::abs(surfaceHigh_.z)}));
        if (surfaceLow_.x <= surfaceHigh_.x) {  // some surface besides infinite planes
            surfaceLow_ = surfaceLow_ - Vec3<double>{margin, margin, margin};
            surfaceHigh_ = surfaceHigh_ + Vec3<double>{margin, margin, margin};
            surfaceCentre_ = (surfaceLow_ + surfaceHigh_) * 0.5;
            surfaceRadius_ = length(surfaceHigh_ - surfaceLow_) * 0.5;
        }
        beforeCommit();
        rtcCommitScene(scene_);
        device.check("rtcCommitScene");
    } catch (...) {
        rtcReleaseScene(scene_);
        throw;
    }
}

Scene::~Scene() {
    if (scene_) rtcReleaseScene(scene_);
}

namespace {

// Attaches a built geometry under `id` and hands Embree its only reference.
void attach(Device& device, RTCScene scene, RTCGeometry geometry, unsigned mask, unsigned id) {
    rtcSetGeometryMask(geometry, mask);
    rtcCommitGeometry(geometry);
    rtcAttachGeometryByID(scene, geometry, id);
    rtcReleaseGeometry(geometry);
    device.check("adding a geometry");
}

}  // namespace

void Scene::enclose(const Vec3<double>& p, double radius) {
    for (int a = 0; a < 3; ++a) {
        surfaceLow_[a] = std::min(surfaceLow_[a], p[a] - radius);
        surfaceHigh_[a] = std::max(surfaceHigh_[a], p[a] + radius);
    }
}

bool Scene::mayReachSurface(const Vec3<double>& o, const Vec3<double>& d, double tFar) const {
    const RayCone ray = RayCone::ray(o, d, tFar);
    for (const auto& plane : planes_)
        if (reach::coneMayCrossPlane(ray, plane->point, plane->normal)) return true;
    if (surfaceRadius_ < 0) return false;
    // The slab test: the stretch of each axis's slab the ray spends inside, intersected.
    double t0 = 0, t1 = tFar;
    for (int a = 0; a < 3; ++a) {
        if (d[a] == 0) {
            if (o[a] < surfaceLow_[a] || o[a] > surfaceHigh_[a]) return false;
            continue;
        }
        const double enter = (surfaceLow_[a] - o[a]) / d[a],
                     leave = (surfaceHigh_[a] - o[a]) / d[a];
        t0 = std::max(t0, std::min(enter, leave));
        t1 = std::min(t1, std::max(enter, leave));
        if (!(t0 <= t1)) return false;
    }
    return true;
}

bool Scene::mayReach(const RayCone& cone, unsigned mask) const {
    if (mask & kSurfaceMask) {
        for (const auto& plane : planes_)
            if (reach::coneMayCrossPlane(cone, plane->point, plane->normal)) return true;
        if (surfaceRadius_ >= 0 && reach::coneMayReachBall(cone, surfaceCentre_, surfaceRadius_))
            return true;
    }
    for (const Ball& ball : userBalls_)
        if ((ball.mask & mask) && reach::coneMayReachBall(cone, ball.centre, ball.radius))
            return true;
    return false;
}

void Scene::addPlane(const ObjectDesc& o, unsigned id) {
    auto data = std::make_unique<PlaneData>();
    data->point = toWorld(o.transform, o.point);
    data->normal = normalize(rotate(o.transform.rotation, normalize(o.normal)));
    const Vec3<double> helper =
        std::abs(data->normal.x) < 0.9 ? Vec3<double>{1, 0, 0} : Vec3<double>{0, 1, 0};
    data->axisU = normalize(cross(helper, data->normal));
    data->axisV = cross(data->normal, data->axisU);
    RTCGeometry g = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_USER);
    device_.check("rtcNewGeometry(user)");
    rtcSetGeometryUserPrimitiveCount(g, 1);
    rtcSetGeometryUserData(g, data.get());
    rtcSetGeometryBoundsFunction(g, planeBounds, nullptr);
    rtcSetGeometryIntersectFunction(g, planeIntersect);
    rtcSetGeometryOccludedFunction(g, planeOccluded);
    planes_.push_back(std::move(data));
    attach(device_, scene_, g, kSurfaceMask, id);
}

void Scene::addTriangles(const std::vector<Vec3<float>>& positions,
                         const std::vector<std::array<uint32_t, 3>>& triangles, unsigned id) {
    RTCGeometry g = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    device_.check("rtcNewGeometry(triangle)");
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size()));
    auto* indices = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(uint32_t), triangles.size()));
    if (!vertices || !indices) {
        rtcReleaseGeometry(g);
        device_.check("allocating mesh buffers");
        throw EmbreeError("Embree: cannot allocate mesh buffers");
    }
    for (std::size_t i = 0; i < positions.size(); ++i) {
        vertices[3 * i] = positions[i].x;
        vertices[3 * i + 1] = positions[i].y;
        vertices[3 * i + 2] = positions[i].z;
    }
    for (std::size_t i = 0; i < triangles.size(); ++i)
        for (int k = 0; k < 3; ++k) indices[3 * i + k] = triangles[i][k];
    for (const Vec3<float>& p : positions) enclose({p.x, p.y, p.z}, 0);
    attach(device_, scene_, g, kSurfaceMask, id);
}

void Scene::addSphere(const ObjectDesc& o, unsigned id) {
    RTCGeometry g = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_SPHERE_POINT);
    device_.check("rtcNewGeometry(sphere)");
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT4, 4 * sizeof(float), 1));
    const Vec3<double> c = toWorld(o.transform, o.point);
    v[0] = float(c.x), v[1] = float(c.y), v[2] = float(c.z);
    v[3] = float(o.radius * o.transform.scale);
    enclose({v[0], v[1], v[2]}, v[3]);
    attach(device_, scene_, g, kSurfaceMask, id);
}

void Scene::addUserGeometry(const UserGeometryEntry& entry) {
    const Bounds bounds = entry.geometry->bounds();
    if (bounds.empty) return;  // nothing to hit
    userGeometries_.push_back(entry);
    if (bounds.ballRadius >= 0)
        userBalls_.push_back({bounds.ballCentre, bounds.ballRadius, entry.mask});
    else
        userBalls_.push_back(
            {(bounds.low + bounds.high) * 0.5, length(bounds.high - bounds.low) * 0.5, entry.mask});
    RTCGeometry g = rtcNewGeometry(device_.get(), RTC_GEOMETRY_TYPE_USER);
    device_.check("rtcNewGeometry(user)");
    rtcSetGeometryUserPrimitiveCount(g, 1);
    rtcSetGeometryUserData(g, &userGeometries_.back());
    rtcSetGeometryBoundsFunction(g, userBounds, nullptr);
    rtcSetGeometryIntersectFunction(g, userIntersect);
    rtcSetGeometryOccludedFunction(g, userOccluded);
    attach(device_, scene_, g, entry.mask, entry.id);
}

}  // namespace qjulia::embree
