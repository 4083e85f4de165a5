// tests/embree_test.cpp: the Embree room: device and scene lifetimes, the error callback, every
// primitive against its analytic answer, and the fractal's user-geometry callbacks on packets of
// 1, 4, 8 and 16 rays against the wavefront marcher. The fractal's geometry is the renderer's
// (src/render/fractal_geometry.h), through the Embree room's generic user-geometry hook, which a
// plain analytic sphere also tests on its own.
#include <gtest/gtest.h>
#include <qjulia/rotation.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "src/embree/device.h"
#include "src/embree/scene.h"
#include "src/render/fractal_geometry.h"
#include "src/render/marcher.h"
#include "src/render/renderer.h"

namespace qjulia {
namespace {

// ---- Helpers ---------------------------------------------------------------------------------

struct Hit {
    bool hit = false;
    float t = 0;
    unsigned geomID = RTC_INVALID_GEOMETRY_ID;
    Vec3<double> normal;
};

Hit intersect1(const embree::Scene& scene, const Vec3<double>& o, const Vec3<double>& d,
               unsigned mask = embree::kEverythingMask) {
    render::QueryContext context;
    RTCRayHit rh{};
    rh.ray.org_x = float(o.x), rh.ray.org_y = float(o.y), rh.ray.org_z = float(o.z);
    rh.ray.dir_x = float(d.x), rh.ray.dir_y = float(d.y), rh.ray.dir_z = float(d.z);
    rh.ray.tnear = 0;
    rh.ray.tfar = std::numeric_limits<float>::infinity();
    rh.ray.mask = mask;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene.get(), &context.embree, &rh);
    Hit h;
    h.hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    h.t = rh.ray.tfar;
    h.geomID = rh.hit.geomID;
    if (h.hit) h.normal = normalize(Vec3<double>{rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z});
    return h;
}

ObjectDesc object(ObjectType type) {
    ObjectDesc o;
    o.type = type;
    return o;
}

// ---- Device ----------------------------------------------------------------------------------

TEST(EmbreeDevice, ReportsTheLoadedVersion) {
    embree::Device device;
    EXPECT_EQ(device.version().substr(0, 2), "3.");
}

TEST(EmbreeDevice, ErrorCallbackBecomesAnEmbreeErrorWithEmbreesMessage) {
    embree::Device device;
    // A user-geometry call on a triangle mesh: Embree reports an invalid operation.
    RTCGeometry triangles = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryUserPrimitiveCount(triangles, 1);
    rtcReleaseGeometry(triangles);
    try {
        device.check("the test's call");
        FAIL() << "no error was raised";
    } catch (const qjulia::EmbreeError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("the test's call failed"), std::string::npos) << what;
        EXPECT_NE(what.find("invalid operation"), std::string::npos) << what;
    }
    EXPECT_NO_THROW(device.check("the next call")) << "the error must be cleared once reported";
}

TEST(EmbreeDevice, UnknownConfigurationFailsCleanly) {
    // Embree ignores unknown keys but fails to create a device whose thread count is not a
    // number; the failure must surface as an EmbreeError naming Embree's error code.
    try {
        embree::Device device("threads=abc");
        FAIL() << "the device was created";
    } catch (const qjulia::EmbreeError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot create the Embree device: unknown"),
                  std::string::npos)
            << e.what();
    }
}

TEST(EmbreeScene, ManyScenesOnOneDeviceComeAndGo) {
    embree::Device device;
    std::vector<ObjectDesc> objects{object(ObjectType::Sphere), object(ObjectType::Box)};
    for (int round = 0; round < 20; ++round) {
        embree::Scene scene(device, objects, {});
        EXPECT_TRUE(scene.hasSurfaces());
        EXPECT_TRUE(intersect1(scene, {0, 0, 5}, {0, 0, -1}).hit);
    }
    EXPECT_NO_THROW(device.check("after the scenes"));
}

// The renderer skips Embree for rays that cannot reach a surface's box: such a ray must miss
// every surface, and the test must pass rays that do hit, from every side, grazing included.
TEST(EmbreeScene, RaysThatCannotReachASurfaceMissEveryOne) {
    embree::Device device;
    ObjectDesc sphere = object(ObjectType::Sphere);
    sphere.point = {1, 0.5, 0};
    sphere.radius = 0.4;
    ObjectDesc box = object(ObjectType::Box);
    box.point = {-1, 0, 0.5};
    box.extent = {0.5, 0.3, 0.8};
    box.transform.rotation = fromAxisAngle(Vec3<double>{0, 1, 0}, 0.6);
    embree::Scene scene(device, {sphere, box}, {});
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1, 1);
    int culled = 0, hits = 0;
    for (int k = 0; k < 4000; ++k) {
        const Vec3<double> o{u(rng) * 4, u(rng) * 4, u(rng) * 4};
        // Aimed near the objects, so that many rays hit and many pass close by.
        const Vec3<double> target{u(rng) * 1.6, u(rng) * 0.9, u(rng) * 1.2};
        const Vec3<double> d = normalize(target - o);
        const double tFar = k % 3 == 0 ? length(target - o) : 1e30;  // some stop short
        const Hit h = intersect1(scene, o, d, embree::kSurfaceMask);
        const bool reached = h.hit && h.t <= tFar;
        if (!scene.mayReachSurface(o, d, tFar)) {
            ++culled;
            ASSERT_FALSE(reached) << "ray " << k << " hits at " << h.t;
        }
        hits += reached;
    }
    EXPECT_GT(culled, 400);
    EXPECT_GT(hits, 400);
    // Axis-parallel rays beside the box, and through it.
    EXPECT_FALSE(scene.mayReachSurface({3, 3, 3}, {0, 0, -1}, 1e30));
    EXPECT_TRUE(scene.mayReachSurface({1, 0.5, 3}, {0, 0, -1}, 1e30));
    EXPECT_FALSE(scene.mayReachSurface({1, 0.5, 4}, {0, 0, -1}, 2)) << "stops short of them";

    // An infinite plane is reached by the rays that cross it. With no surface, none may.
    embree::Scene floor(device, {object(ObjectType::Plane)}, {});
    EXPECT_FALSE(floor.mayReachSurface({0, 5, 0}, {0, 1, 0}, 1e30));
    EXPECT_TRUE(floor.mayReachSurface({0, 5, 0}, normalize(Vec3<double>{1, -1, 0}), 1e30));
    EXPECT_FALSE(floor.mayReachSurface({0, 5, 0}, normalize(Vec3<double>{1, -1, 0}), 7))
        << "stops short of it";
    EXPECT_TRUE(floor.mayReachSurface({0, -1e-3, 0}, {0, 1, 0}, 1)) << "from below";
    embree::Scene empty(device, {}, {});
    EXPECT_FALSE(empty.mayReachSurface({0, 0, 5}, {0, 0, -1}, 1e30));
}

// ---- Primitives against analytic answers -----------------------------------------------------

TEST(EmbreePrimitives, InfinitePlaneHitsWhereTheRayMeetsIt) {
    embree::Device device;
    ObjectDesc plane = object(ObjectType::Plane);
    plane.point = {0, -1, 0};
    plane.transform.translate = {0, -0.5, 0};  // the plane ends at y = -1.5
    embree::Scene scene(device, {plane}, {});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int k = 0; k < 200; ++k) {
        const Vec3<double> o{u(rng) * 5, 2 + u(rng), u(rng) * 5};
        const Vec3<double> d = normalize(Vec3<double>{u(rng), -1.2, u(rng)});
        const Hit h = intersect1(scene, o, d);
        ASSERT_TRUE(h.hit);
        EXPECT_EQ(h.geomID, unsigned(kFirstObjectId));
        EXPECT_NEAR(h.t, (o.y + 1.5) / -d.y, 1e-5 * (1 + h.t));
        EXPECT_NEAR(std::abs(h.normal.y), 1.0, 1e-6);
    }
    EXPECT_FALSE(intersect1(scene, {0, 0, 0}, {0, 1, 0}).hit);  // away from it
}

TEST(EmbreePrimitives, FinitePlaneIsASquareOfItsSize) {
    embree::Device device;
    ObjectDesc square = object(ObjectType::Plane);
    square.normal = {0, 0, 1};
    square.size = 2;
    square.transform.rotation = fromAxisAngle(Vec3<double>{0, 0, 1}, std::numbers::pi / 4);
    embree::Scene scene(device, {square}, {});
    // Rotated 45 degrees about its normal: a diamond with corners at distance sqrt(2) on the axes.
    EXPECT_TRUE(intersect1(scene, {1.35, 0, 3}, {0, 0, -1}).hit);
    EXPECT_FALSE(intersect1(scene, {0.9, 0.9, 3}, {0, 0, -1}).hit);
    const Hit centre = intersect1(scene, {0, 0, 3}, {0, 0, -1});
    ASSERT_TRUE(centre.hit);
    EXPECT_NEAR(centre.t, 3, 1e-6);
}

TEST(EmbreePrimitives, SphereMatchesTheQuadraticsRoot) {
    embree::Device device;
    ObjectDesc sphere = object(ObjectType::Sphere);
    sphere.point = {0.5, 0, 0};
    sphere.radius = 0.5;
    sphere.transform.scale = 2;  // centre (1, 0, 0), radius 1
    embree::Scene scene(device, {sphere}, {});
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-0.7, 0.7);
    for (int k = 0; k < 200; ++k) {
        const Vec3<double> o{1 + u(rng), u(rng), 4};
        const Vec3<double> d{0, 0, -1};
        const double r2 = (o.x - 1) * (o.x - 1) + o.y * o.y;
        const Hit h = intersect1(scene, o, d);
        ASSERT_EQ(h.hit, r2 < 1);
        if (!h.hit) continue;
        EXPECT_NEAR(h.t, 4 - std::sqrt(1 - r2), 2e-5);
        const Vec3<double> p = o + d * double(h.t);
        EXPECT_LT(length(h.normal - normalize(p - Vec3<double>{1, 0, 0})), 1e-3);
    }
}

TEST(EmbreePrimitives, BoxFacesAreWhereItsSizeAndTransformPutThem) {
    embree::Device device;
    ObjectDesc box = object(ObjectType::Box);
    box.extent = {2, 1, 0.5};
    box.transform.translate = {0, 1, 0};
    box.transform.rotation = fromAxisAngle(Vec3<double>{0, 1, 0}, std::numbers::pi / 2);
    embree::Scene scene(device, {box}, {});
    // After a quarter turn about y the x extent (2) lies along z, the z extent (0.5) along x.
    const Hit fromFront = intersect1(scene, {0, 1, 5}, {0, 0, -1});
    ASSERT_TRUE(fromFront.hit);
    EXPECT_NEAR(fromFront.t, 5 - 1, 1e-5);
    EXPECT_NEAR(std::abs(fromFront.normal.z), 1, 1e-6);
    const Hit fromSide = intersect1(scene, {5, 1, 0}, {-1, 0, 0});
    ASSERT_TRUE(fromSide.hit);
    EXPECT_NEAR(fromSide.t, 5 - 0.25, 1e-5);
    const Hit fromAbove = intersect1(scene, {0, 5, 0}, {0, -1, 0});
    ASSERT_TRUE(fromAbove.hit);
    EXPECT_NEAR(fromAbove.t, 5 - 1.5, 1e-5);
    EXPECT_FALSE(intersect1(scene, {0.3, 5, 0}, {0, -1, 0}).hit);
}

TEST(EmbreePrimitives, MeshTrianglesAreTransformed) {
    embree::Device device;
    auto mesh = std::make_shared<TriangleMesh>();
    mesh->positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh->triangles = {{0, 1, 2}};
    ObjectDesc o = object(ObjectType::Mesh);
    o.mesh = mesh;
    o.transform.scale = 3;
    o.transform.translate = {0, 0, -2};
    embree::Scene scene(device, {o}, {});
    const Hit h = intersect1(scene, {1, 1, 0}, {0, 0, -1});  // inside the scaled triangle
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 2, 1e-6);
    EXPECT_NEAR(std::abs(h.normal.z), 1, 1e-6);
    EXPECT_FALSE(intersect1(scene, {2, 2, 0}, {0, 0, -1}).hit);  // beyond its hypotenuse
}

// ---- The generic user-geometry hook ---------------------------------------------------------

// A unit sphere at `centre` as another room would add a shape: bounds and a packet tracer.
class AnalyticSphere : public embree::UserGeometry {
  public:
    explicit AnalyticSphere(Vec3<double> centre) : centre_(centre) {}
    embree::Bounds bounds() const override {
        return {centre_ - Vec3<double>{1, 1, 1}, centre_ + Vec3<double>{1, 1, 1}, false, centre_,
                1};
    }
    void trace(const embree::RayPacket& rays, unsigned mask) const override {
        ++packets;
        for (unsigned i = 0; i < rays.size(); ++i) {
            if (!rays.active(i, mask)) continue;
            const Vec3<double> o = rays.origin(i), d = rays.direction(i);
            const Vec3<double> oc = o - centre_;
            const double a = dot(d, d), b = dot(oc, d), c = dot(oc, oc) - 1;
            const double disc = b * b - a * c;
            if (disc < 0) continue;
            const double t = (-b - std::sqrt(disc)) / a;
            if (t < rays.tnear(i) || t > rays.tfar(i)) continue;
            rays.recordHit(i, float(t), normalize(o + d * t - centre_));
        }
    }
    mutable std::atomic<int> packets{0};

  private:
    Vec3<double> centre_;
};

// A unit direction at angle theta from the unit axis, turned phi about it.
Vec3<double> directionInCone(const Vec3<double>& axis, double theta, double phi) {
    const Vec3<double> helper =
        std::abs(axis.x) < 0.9 ? Vec3<double>{1, 0, 0} : Vec3<double>{0, 1, 0};
    const Vec3<double> a = normalize(cross(helper, axis)), b = cross(axis, a);
    return normalize(axis * std::cos(theta) +
                     (a * std::cos(phi) + b * std::sin(phi)) * std::sin(theta));
}

// The direction of the cone nearest to `toward`: the axis turned toward it by at most halfAngle.
Vec3<double> nearestInCone(const Vec3<double>& axis, double halfAngle, const Vec3<double>& toward) {
    const Vec3<double> t = normalize(toward);
    const double angle = std::acos(std::clamp(dot(axis, t), -1.0, 1.0));
    const Vec3<double> side = t - axis * dot(axis, t);
    if (length(side) < 1e-12) return angle < 1 ? axis : directionInCone(axis, halfAngle, 0);
    const double turn = std::min(angle, halfAngle);
    return normalize(axis * std::cos(turn) + normalize(side) * std::sin(turn));
}

bool occluded1(const embree::Scene& scene, const Vec3<double>& o, const Vec3<double>& d,
               double tFar, unsigned mask) {
    RTCRay ray{};
    ray.org_x = float(o.x), ray.org_y = float(o.y), ray.org_z = float(o.z);
    ray.dir_x = float(d.x), ray.dir_y = float(d.y), ray.dir_z = float(d.z);
    ray.tnear = 0, ray.tfar = float(tFar), ray.mask = mask;
    render::QueryContext context;
    rtcOccluded1(scene.get(), &context.embree, &ray);
    return ray.tfar < 0;
}

// The renderer casts no shadow or occlusion rays from a point whose cone of rays cannot reach
// anything: no ray of such a cone may be blocked, rim and grazing rays included, for every kind
// of shape and mask; and the test must still pass cones that do reach something.
TEST(EmbreeScene, ConesThatCannotReachAnythingHoldNoBlockedRay) {
    embree::Device device;
    ObjectDesc floor = object(ObjectType::Plane);
    floor.point = {0, -1, 0};
    floor.normal = normalize(Vec3<double>{0.2, 1, -0.1});
    ObjectDesc ball = object(ObjectType::Sphere);
    ball.point = {1.5, 0, 0};
    ball.radius = 0.3;
    ObjectDesc box = object(ObjectType::Box);
    box.point = {-1.5, 0, 0.5};
    box.extent = {0.3, 0.4, 0.2};
    // Two user geometries: one gives its own ball, the other only its box.
    const AnalyticSphere user({0, 1.5, -1});
    struct BoxOnly : AnalyticSphere {
        using AnalyticSphere::AnalyticSphere;
        embree::Bounds bounds() const override {
            embree::Bounds b = AnalyticSphere::bounds();
            b.ballRadius = -1;
            return b;
        }
    } boxOnly({0.5, -0.3, 1.5});
    const unsigned userMask = embree::userGeometryMask(0) | embree::userGeometryMask(1);
    embree::Scene scene(
        device, {floor, ball, box},
        {{&user, 9, embree::userGeometryMask(0)}, {&boxOnly, 10, embree::userGeometryMask(1)}});
    std::mt19937 rng(23);
    std::uniform_real_distribution<double> u(0, 1);
    const unsigned masks[] = {embree::kSurfaceMask, userMask, embree::kEverythingMask};
    int culled = 0, reaching = 0;
    for (int k = 0; k < 3000; ++k) {
        const Vec3<double> o{u(rng) * 6 - 3, u(rng) * 4 - 1.5, u(rng) * 6 - 3};
        const Vec3<double> axis =
            directionInCone({0, 1, 0}, std::acos(1 - 2 * u(rng)), 2 * std::numbers::pi * u(rng));
        const double halfAngles[] = {0, 0.035 * u(rng), 0.5 * u(rng), std::numbers::pi / 2,
                                     std::numbers::pi * u(rng)};
        const double halfAngle = halfAngles[k % 5];
        const double tFar = k % 2 ? 1e30 : 0.05 + 2 * u(rng);
        const unsigned mask = masks[k % 3];
        const embree::RayCone cone = embree::RayCone::around(o, axis, halfAngle, tFar);
        // The rays aimed as near each shape as the cone allows, then random ones.
        bool anyBlocked = false;
        for (const Vec3<double>& target :
             {ball.point, box.point, Vec3<double>{0, 1.5, -1}, Vec3<double>{0.5, -0.3, 1.5}})
            anyBlocked |=
                occluded1(scene, o, nearestInCone(axis, halfAngle, target - o), tFar, mask);
        const double height = dot(floor.normal, o - floor.point);
        anyBlocked |= occluded1(
            scene, o, nearestInCone(axis, halfAngle, floor.normal * (height > 0 ? -1 : 1)), tFar,
            mask);
        for (int j = 0; j < 48 && !anyBlocked; ++j) {
            // Half the rays on the rim, where a padded test is tightest.
            const double theta = j % 2 ? halfAngle : halfAngle * std::sqrt(u(rng));
            anyBlocked = occluded1(
                scene, o, directionInCone(axis, theta, 2 * std::numbers::pi * u(rng)), tFar, mask);
        }
        if (!scene.mayReach(cone, mask)) {
            ++culled;
            ASSERT_FALSE(anyBlocked) << "cone " << k;
        }
        reaching += anyBlocked;
    }
    EXPECT_GT(culled, 500);
    EXPECT_GT(reaching, 500);

    // A floor's shadow rays toward a sun above it, and its occlusion hemisphere with nothing else
    // in reach: nothing to cast. Tilted toward the floor, or from below it: they reach it.
    embree::Scene flat(device, {object(ObjectType::Plane)}, {});
    const Vec3<double> onFloor{0, 1e-3, 0}, up{0, 1, 0};
    const double sunRadius = 2 * std::numbers::pi / 180;
    EXPECT_FALSE(flat.mayReach(
        embree::RayCone::around(onFloor, directionInCone(up, 1.5, 0), sunRadius, 1e30),
        embree::kSurfaceMask));
    EXPECT_TRUE(flat.mayReach(
        embree::RayCone::around(onFloor, directionInCone(up, 1.56, 0), sunRadius, 1e30),
        embree::kSurfaceMask));
    EXPECT_FALSE(flat.mayReach({onFloor, up, 0, 1, 0.4}, embree::kEverythingMask));
    EXPECT_TRUE(flat.mayReach({-onFloor, up, 0, 1, 0.4}, embree::kSurfaceMask));
    EXPECT_FALSE(flat.mayReach({-onFloor, up, 0, 1, 0.4}, userMask)) << "the mask leaves it out";
}

TEST(EmbreeUserGeometry, AnotherRoomsShapeIsIntersectedAndOccludesThroughTheHook) {
    embree::Device device;
    const AnalyticSphere sphere({0, 0, -3});
    struct Nothing : embree::UserGeometry {
        embree::Bounds bounds() const override { return {{0, 0, 0}, {0, 0, 0}, true}; }
        void trace(const embree::RayPacket&, unsigned) const override { ADD_FAILURE(); }
    } nothing;
    ObjectDesc aside = object(ObjectType::Sphere);  // a surface well away from the rays
    aside.point = {10, 10, 10};
    embree::Scene scene(
        device, {aside},
        {{&sphere, 7, embree::userGeometryMask(0)}, {&nothing, 8, embree::userGeometryMask(1)}});
    // Straight at it: the near side, at t = 2.5, with the outward normal and its geometry ID.
    const Hit h = intersect1(scene, {0, 0, 0.5}, {0, 0, -1});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.t, 2.5, 1e-5);
    EXPECT_EQ(h.geomID, 7u);
    EXPECT_NEAR(h.normal.z, 1, 1e-5);
    // A direction of length 2: t is in the ray's own units.
    EXPECT_NEAR(intersect1(scene, {0, 0, 0.5}, {0, 0, -2}).t, 1.25, 1e-5);
    // Beside it, and with the surfaces' mask alone: the hook is not asked.
    EXPECT_FALSE(intersect1(scene, {3, 0, 0.5}, {0, 0, -1}).hit);
    const int before = sphere.packets.load();
    const Hit surfacesOnly = intersect1(scene, {0, 0, 0.5}, {0, 0, -1}, embree::kSurfaceMask);
    EXPECT_FALSE(surfacesOnly.hit);
    EXPECT_EQ(sphere.packets.load(), before);
    // Occlusion: blocked before tfar, open when tfar stops short of it.
    for (float tfar : {10.0f, 1.0f}) {
        RTCRay ray{};
        ray.org_x = 0, ray.org_y = 0, ray.org_z = 0.5f;
        ray.dir_x = 0, ray.dir_y = 0, ray.dir_z = -1;
        ray.tnear = 0, ray.tfar = tfar, ray.mask = embree::userGeometryMask(0);
        render::QueryContext context;
        rtcOccluded1(scene.get(), &context.embree, &ray);
        EXPECT_EQ(ray.tfar<0, tfar> 2.5f) << tfar;
    }
}

TEST(EmbreePrimitives, MasksSeparateSurfacesFromTheFractal) {
    embree::Device device;
    const Scene defaults;
    const PreparedFractal<float> fractal = render::prepareFloatFractal(defaults.fractal.params);
    const render::Marcher marcher(fractal, 1, 256, Kernel::scalar());
    const render::FractalGeometry fractalObject(marcher, fractal.bounds, {});
    ObjectDesc wall = object(ObjectType::Plane);
    wall.point = {0, 0, -3};
    wall.normal = {0, 0, 1};
    embree::Scene scene(device, {wall},
                        {{&fractalObject, kFractalId, embree::userGeometryMask(0)}});
    const Hit everything = intersect1(scene, {0, 0, 5}, {0, 0, -1});
    const Hit surfaces = intersect1(scene, {0, 0, 5}, {0, 0, -1}, embree::kSurfaceMask);
    ASSERT_TRUE(everything.hit && surfaces.hit);
    EXPECT_EQ(everything.geomID, unsigned(kFractalId));
    EXPECT_EQ(surfaces.geomID, unsigned(kFirstObjectId));
    EXPECT_NEAR(surfaces.t, 8, 1e-5);
}

// ---- The fractal's callbacks on packets ------------------------------------------------------

class FractalPackets : public ::testing::Test {
  protected:
    FractalPackets()
        : fractal(render::prepareFloatFractal(Scene{}.fractal.params)),
          marcher(fractal, 1, 256, Kernel::scalar()) {}

    // Rays from a camera-like point toward the set's bounding sphere, rounded to float as Embree
    // holds them.
    void makeRays(int count) {
        std::mt19937 rng(3);
        std::uniform_real_distribution<double> u(-0.9, 0.9);
        for (int k = 0; k < count; ++k) {
            const Vec3<float> o{0.1f, 0.3f, 3.0f};
            const Vec3<double> target{u(rng), u(rng) * 0.8, u(rng) * 0.5};
            const Vec3<double> d = normalize(target - Vec3<double>{o.x, o.y, o.z});
            origins.push_back(o);
            directions.push_back({float(d.x), float(d.y), float(d.z)});
        }
    }

    // The wavefront marcher's answer for the same rays and threshold.
    void reference(float epsSlope, std::vector<uint8_t>& hit, std::vector<double>& t) {
        const BoundingSphere<float>& b = fractal.bounds;
        const Vec3<double> centre{b.center.x, b.center.y, b.center.z};
        render::MarchRequest request;
        for (std::size_t k = 0; k < origins.size(); ++k) {
            const Vec3<double> o{origins[k].x, origins[k].y, origins[k].z};
            const Vec3<double> d{directions[k].x, directions[k].y, directions[k].z};
            const Vec3<double> unit = normalize(d);
            double t0 = 0, t1 = -1;
            if (!render::clipToSphere(o, unit, centre, b.radius * 1.001, t0, t1)) t1 = -1;
            request.add(o, unit, t0, t1, 0, epsSlope);
        }
        render::MarchResult result;
        marcher.march(request, result, nullptr);
        hit = result.hit;
        t = result.t;
    }

    PreparedFractal<float> fractal;
    render::Marcher marcher;
    std::vector<Vec3<float>> origins, directions;
};

template <int N, typename Packet>
void fillPacket(Packet& p, const std::vector<Vec3<float>>& o, const std::vector<Vec3<float>>& d,
                std::size_t start, int* valid) {
    for (int j = 0; j < N; ++j) {
        const std::size_t i = start + j;
        valid[j] = i < o.size() ? -1 : 0;
        const std::size_t s = std::min(i, o.size() - 1);
        p.ray.org_x[j] = o[s].x, p.ray.org_y[j] = o[s].y, p.ray.org_z[j] = o[s].z;
        p.ray.dir_x[j] = d[s].x, p.ray.dir_y[j] = d[s].y, p.ray.dir_z[j] = d[s].z;
        p.ray.tnear[j] = 0;
        p.ray.tfar[j] = std::numeric_limits<float>::infinity();
        p.ray.mask[j] = embree::kEverythingMask;
        p.ray.time[j] = 0;
        p.ray.id[j] = j;
        p.ray.flags[j] = 0;
        p.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
    }
}

TEST_F(FractalPackets, EveryPacketSizeAgreesWithTheMarcher) {
    makeRays(97);  // not a multiple of any packet size: partial packets too
    const float slope = 0.004f;
    std::vector<uint8_t> hit;
    std::vector<double> t;
    reference(slope, hit, t);
    ASSERT_GT(std::count(hit.begin(), hit.end(), 1), 20) << "the rays should mostly find the set";

    embree::Device device;
    const render::FractalGeometry object(marcher, fractal.bounds, {});
    embree::Scene scene(device, {}, {{&object, kFractalId, embree::userGeometryMask(0)}});
    for (int n : {1, 4, 8, 16}) {
        std::array<uint64_t, 17> sizes{};
        render::QueryContext context;
        context.epsBase = 0;
        context.epsSlope = slope;
        context.packetSizes = &sizes;
        std::vector<float> tEmbree(origins.size());
        std::vector<unsigned> geom(origins.size());
        for (std::size_t start = 0; start < origins.size(); start += n) {
            alignas(64) int valid[16];
            auto take = [&](auto& packet, int width) {
                for (int j = 0; j < width && start + j < origins.size(); ++j)
                    tEmbree[start + j] = packet.ray.tfar[j], geom[start + j] = packet.hit.geomID[j];
            };
            if (n == 1) {
                RTCRayHit rh{};
                const std::size_t i = start;
                rh.ray.org_x = origins[i].x, rh.ray.org_y = origins[i].y,
                rh.ray.org_z = origins[i].z;
                rh.ray.dir_x = directions[i].x, rh.ray.dir_y = directions[i].y;
                rh.ray.dir_z = directions[i].z;
                rh.ray.tfar = std::numeric_limits<float>::infinity();
                rh.ray.mask = embree::kEverythingMask;
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                rtcIntersect1(scene.get(), &context.embree, &rh);
                tEmbree[i] = rh.ray.tfar, geom[i] = rh.hit.geomID;
            } else if (n == 4) {
                alignas(16) RTCRayHit4 p;
                fillPacket<4>(p, origins, directions, start, valid);
                rtcIntersect4(valid, scene.get(), &context.embree, &p);
                take(p, 4);
            } else if (n == 8) {
                alignas(32) RTCRayHit8 p;
                fillPacket<8>(p, origins, directions, start, valid);
                rtcIntersect8(valid, scene.get(), &context.embree, &p);
                take(p, 8);
            } else {
                alignas(64) RTCRayHit16 p;
                fillPacket<16>(p, origins, directions, start, valid);
                rtcIntersect16(valid, scene.get(), &context.embree, &p);
                take(p, 16);
            }
        }
        EXPECT_GT(sizes[n], 0u) << "Embree did not pass packets of " << n;
        for (std::size_t k = 0; k < origins.size(); ++k) {
            ASSERT_EQ(geom[k] != RTC_INVALID_GEOMETRY_ID, bool(hit[k]))
                << "N=" << n << " ray " << k;
            if (hit[k]) {
                EXPECT_NEAR(tEmbree[k], t[k], 1e-5 * t[k]) << "N=" << n << " ray " << k;
            }
        }
    }
}

TEST_F(FractalPackets, OcclusionAgreesWithTheMarcherAndHonoursTfar) {
    makeRays(64);
    std::vector<uint8_t> hit;
    std::vector<double> t;
    reference(0.004f, hit, t);
    embree::Device device;
    const render::FractalGeometry object(marcher, fractal.bounds, {});
    embree::Scene scene(device, {}, {{&object, kFractalId, embree::userGeometryMask(0)}});
    render::QueryContext context;
    context.epsBase = 0;
    context.epsSlope = 0.004f;
    for (std::size_t start = 0; start < origins.size(); start += 16) {
        alignas(64) int valid[16];
        alignas(64) RTCRayHit16 p;
        fillPacket<16>(p, origins, directions, start, valid);
        RTCRay16 rays = p.ray;
        for (int j = 0; j < 16; ++j)  // half the rays stop short of their hit
            if (j % 2 && hit[start + j]) rays.tfar[j] = float(t[start + j] * 0.5);
        rtcOccluded16(valid, scene.get(), &context.embree, &rays);
        for (int j = 0; j < 16; ++j) {
            const bool blocked = rays.tfar[j] == -std::numeric_limits<float>::infinity();
            EXPECT_EQ(blocked, hit[start + j] && j % 2 == 0) << "ray " << start + j;
        }
    }
}

TEST(FractalUserGeometry, BoundsFollowTheTransform) {
    const Scene defaults;
    const PreparedFractal<float> fractal = render::prepareFloatFractal(defaults.fractal.params);
    const render::Marcher marcher(fractal, 1, 256, Kernel::scalar());
    Transform moved;
    moved.translate = {10, 0, 0};
    moved.scale = 0.5;
    embree::Device device;
    const render::FractalGeometry object(marcher, fractal.bounds, moved);
    embree::Scene scene(device, {}, {{&object, kFractalId, embree::userGeometryMask(0)}});
    RTCBounds bounds;
    rtcGetSceneBounds(scene.get(), &bounds);
    const double r = fractal.bounds.radius * 1.001 * 0.5;
    EXPECT_NEAR(bounds.lower_x, 10 + 0.5 * fractal.bounds.center.x - r, 1e-4);
    EXPECT_NEAR(bounds.upper_x, 10 + 0.5 * fractal.bounds.center.x + r, 1e-4);
    // Its ball for cones is the clip sphere, moved and scaled the same way.
    const embree::Bounds ball = object.bounds();
    EXPECT_NEAR(ball.ballRadius, r, 1e-6);
    EXPECT_NEAR(ball.ballCentre.x, 10 + 0.5 * fractal.bounds.center.x, 1e-6);
    const Vec3<double> above = ball.ballCentre + Vec3<double>{0, r + 0.1, 0};
    EXPECT_FALSE(scene.mayReach(embree::RayCone::around(above, {0, 1, 0}, 1.5, 1e30),
                                embree::kEverythingMask));
    EXPECT_TRUE(scene.mayReach({above, {0, -1, 0}, 0, 1, 0.2}, embree::kEverythingMask));
    EXPECT_FALSE(scene.mayReach({above, {0, -1, 0}, 0, 1, 0.05}, embree::kEverythingMask))
        << "too short";
    // A ray through the moved set hits it at half the distance it had from twice as far away in
    // the unmoved scene; the original place is empty.
    const render::FractalGeometry inPlace(marcher, fractal.bounds, {});
    embree::Scene unmoved(device, {}, {{&inPlace, kFractalId, embree::userGeometryMask(0)}});
    const Hit original = intersect1(unmoved, {0, 0, 10}, {0, 0, -1});
    const Hit scaled = intersect1(scene, {10, 0, 5}, {0, 0, -1});
    ASSERT_TRUE(original.hit && scaled.hit);
    EXPECT_NEAR(scaled.t, 0.5 * original.t, 1e-3);
    EXPECT_FALSE(intersect1(scene, {0, 0, 5}, {0, 0, -1}).hit);
}

}  // namespace
}  // namespace qjulia
