// tests/marcher_test.cpp: the marcher: hits and grazes of thin sheets, occlusion queries, rays
// that share their origin or direction, and its SIMD update pass against the rules ray by ray.
#include "src/render/marcher.h"

#include <gtest/gtest.h>
#include <qjulia/kernels.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <random>
#include <vector>

#include "src/render/march_update.h"

namespace qjulia::render {
namespace {

// A Julia set for c, on the classic slice q = x + y i + z j.
PreparedFractal<float> classicSlice(const Quaternion<float>& c, int maxIterations) {
    FractalParams<float> params;
    params.c = c;
    params.maxIterations = maxIterations;
    params.slice = Slice<float>::classic();
    return prepareFractal(params);
}

TEST(Marcher, HitsASolidSetAndSkipsAGraze) {
    // A real c: a solid, nearly round set.
    const PreparedFractal<float> f =
        classicSlice({0.1f, 0, 0, 0}, FractalParams<float>{}.maxIterations);
    const Marcher marcher(f, 1.0, 512, Kernel::automatic());
    MarchRequest rays;
    // Straight at the centre, and one far off to the side that cannot enter.
    rays.add({0, 0, 3}, {0, 0, -1}, 0, 6, 0, 1e-3);
    rays.add({0, 2.5, 3}, {0, 0, -1}, 0, 6, 0, 1e-3);
    MarchResult result;
    marcher.march(rays, result, nullptr);
    EXPECT_TRUE(result.hit[0]);
    EXPECT_FALSE(result.hit[1]);
    // The hit lies on the set: just inside is inside, a threshold outside is outside.
    std::vector<uint8_t> inside;
    const double t = result.t[0];
    marcher.membership({{0, 0, 3 - (t + 0.01)}, {0, 0, 3 - (t - 0.01)}}, inside, nullptr);
    EXPECT_TRUE(inside[0]);
    EXPECT_FALSE(inside[1]);
}

// Rays that share their origin and threshold (a pinhole's primary rays), or their direction
// (a directional light's shadow rays), march exactly as they do among rays that share nothing:
// the marcher then carries the shared values once (SharedRayValues), which must change nothing.
TEST(Marcher, SharedOriginsAndDirectionsMarchAsEachRaysOwn) {
    const PreparedFractal<float> f = classicSlice({-0.2f, 0.8f, 0, 0}, 12);  // thin sheets
    const Marcher marcher(f, 1.0, 512, Kernel::automatic());
    std::mt19937 random(20261223);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    MarchRequest fromOnePoint, alongOneDirection;
    const Vec3<double> eye{0.1, -0.2, 3}, toLight = normalize(Vec3<double>{0.3, 0.5, 1});
    for (int i = 0; i < 300; ++i) {
        const Vec3<double> target{unit(random) * 0.6, unit(random) * 0.6, unit(random) * 0.2};
        fromOnePoint.add(eye, normalize(target - eye), 1, 5, 0, 1e-3);
        alongOneDirection.add(target - toLight * 2.5, toLight, 0.5, 4.5, 1e-3 * (2 + unit(random)),
                              0);
    }
    int hits = 0;
    for (const MarchRequest* shared : {&fromOnePoint, &alongOneDirection}) {
        // The same rays, and one more whose origin, direction and threshold differ from all of
        // theirs (in sign only, -0 against 0, for the origin), so that nothing is shared.
        MarchRequest own = *shared;
        const Vec3<double> o = own.origin[0], d = own.direction[0];
        own.add({o.x == 0 ? -0.0 : -o.x, o.y, o.z}, {d.y, d.x, d.z}, 1, 5, own.epsBase[0] + 1e-4,
                own.epsSlope[0] + 1e-4);
        MarchResult a, b;
        marcher.march(*shared, a, nullptr);
        marcher.march(own, b, nullptr);
        for (std::size_t i = 0; i < shared->size(); ++i) {
            ASSERT_EQ(a.hit[i], b.hit[i]) << "ray " << i;
            ASSERT_EQ(a.t[i], b.t[i]) << "ray " << i;
            ASSERT_EQ(a.steps[i], b.steps[i]) << "ray " << i;
            hits += a.hit[i];
        }
    }
    EXPECT_GT(hits, 100);
}

// An occlusion query (placeHits false) finds the same hits, but stops at the first point found
// inside instead of bisecting back to the surface.
TEST(Marcher, OcclusionQueriesFindTheSameHitsUnplaced) {
    const PreparedFractal<float> f = classicSlice({-0.2f, 0.8f, 0, 0}, 12);  // thin sheets
    const Marcher marcher(f, 1.0, 512, Kernel::automatic());
    MarchRequest placed;
    std::mt19937 random(20261217);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    for (int i = 0; i < 400; ++i) {
        const Vec3<double> origin{unit(random) * 1.2, unit(random) * 1.2, 3};
        const Vec3<double> target{unit(random) * 0.3, unit(random) * 0.3, 0};
        placed.add(origin, normalize(target - origin), 1, 5, 0, 1e-3);
    }
    MarchRequest unplaced = placed;
    unplaced.placeHits = false;
    MarchResult a, b;
    marcher.march(placed, a, nullptr);
    marcher.march(unplaced, b, nullptr);
    int hits = 0;
    std::vector<Vec3<double>> reached;
    for (std::size_t i = 0; i < placed.size(); ++i) {
        ASSERT_EQ(a.hit[i], b.hit[i]) << "ray " << i;
        if (!a.hit[i]) {
            EXPECT_EQ(a.t[i], b.t[i]);
            EXPECT_EQ(a.steps[i], b.steps[i]);
            continue;
        }
        ++hits;
        EXPECT_GE(b.t[i], a.t[i]) << "ray " << i;
        EXPECT_LT(b.steps[i], a.steps[i]) << "ray " << i << ": no bisection";
        reached.push_back(placed.origin[i] + placed.direction[i] * b.t[i]);
    }
    EXPECT_GT(hits, 100);
    std::vector<uint8_t> inside;
    marcher.membership(reached, inside, nullptr);
    for (std::size_t k = 0; k < reached.size(); ++k) EXPECT_TRUE(inside[k]) << "hit " << k;
}

}  // namespace
}  // namespace qjulia::render

namespace qjulia::render {
namespace {

// ---- The marcher's SIMD update against the rules, ray by ray --------------------------------

namespace update {

struct Rays {
    std::vector<float> ox, oy, oz, dx, dy, dz, t, previous, tFar, epsBase, epsSlope, softness,
        visibility;
    std::vector<int32_t> steps;
    std::vector<uint32_t> index;
    SharedRayValues shared;
    explicit Rays(std::size_t n) {
        for (auto* v : {&ox, &oy, &oz, &dx, &dy, &dz, &t, &previous, &tFar, &epsBase, &epsSlope,
                        &softness, &visibility})
            v->assign(n + kLiveRayPadding, 0.0f);
        steps.assign(n + kLiveRayPadding, 0);
        index.assign(n + kLiveRayPadding, 0);
    }
    LiveRayArrays arrays() {
        return {ox.data(),         oy.data(),      oz.data(),       dx.data(),
                dy.data(),         dz.data(),      t.data(),        previous.data(),
                tFar.data(),       epsBase.data(), epsSlope.data(), softness.data(),
                visibility.data(), steps.data(),   index.data(),    shared};
    }
    // Makes every ray take ray 0's origin and threshold base (a pinhole camera's primary rays) or
    // its direction and threshold slope (a directional light's shadow rays), or all four, and
    // says so to the pass.
    void share(bool originAndBase, bool directionAndSlope, std::size_t n) {
        shared.origin = shared.epsBase = originAndBase;
        shared.direction = shared.epsSlope = directionAndSlope;
        shared.o[0] = ox[0], shared.o[1] = oy[0], shared.o[2] = oz[0];
        shared.d[0] = dx[0], shared.d[1] = dy[0], shared.d[2] = dz[0];
        shared.base = epsBase[0], shared.slope = epsSlope[0];
        for (std::size_t k = 0; k < n; ++k) {
            if (originAndBase) ox[k] = ox[0], oy[k] = oy[0], oz[k] = oz[0], epsBase[k] = epsBase[0];
            if (directionAndSlope)
                dx[k] = dx[0], dy[k] = dy[0], dz[k] = dz[0], epsSlope[k] = epsSlope[0];
        }
    }
};

}  // namespace update

// o + t d as one multiply and one add, each rounded: the volatile keeps the compiler from
// contracting them into a fused multiply-add, which the SIMD pass (compiled without contraction)
// does not do either.
float positionAlong(float o, float t, float d) {
    volatile float moved = t * d;
    return o + moved;
}

// The rules of marcher.h, written out for one ray at a time: what the SIMD pass must reproduce
// bit for bit (kept rays in order with their next positions, exits in order), for any count and
// any mix of outcomes, with each ray's own origin, direction and threshold or with shared ones.
TEST(MarchUpdate, MatchesTheRulesRayByRay) {
    std::vector<Kernel> kernels{Kernel::automatic(), Kernel::scalar()};
    for (Kernel k : availableSimdKernels()) kernels.push_back(k);
    std::mt19937 random(20261212);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    int exitsSeen = 0, insideSeen = 0, keptSeen = 0, sharedKept = 0, calmVectors = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const std::size_t n = std::size_t(random() % 70);
        const bool penumbra = trial % 2 == 1;
        // A calm trial has few exits, so that whole vectors of rays go on before the first one
        // (the pass stores those in place).
        const bool calm = trial % 3 == 2;
        const int maxSteps = calm ? 1000 : 3 + int(random() % 5);
        update::Rays rays(n), expected(n);
        std::vector<float> distance(n + kLiveRayPadding, 0.0f);
        for (std::size_t k = 0; k < n; ++k) {
            for (auto* v : {&rays.ox, &rays.oy, &rays.oz, &rays.dx, &rays.dy, &rays.dz})
                (*v)[k] = unit(random) * 2 - 1;
            rays.t[k] = unit(random) * 3;
            rays.previous[k] = rays.t[k] * 0.9f;
            rays.tFar[k] = rays.t[k] + unit(random) * (calm ? 100.0f : 0.5f);
            rays.epsBase[k] = 1e-3f * unit(random);
            rays.epsSlope[k] = 1e-2f * unit(random);
            rays.softness[k] = 1 + 20 * unit(random);
            rays.visibility[k] = unit(random);
            rays.steps[k] = int32_t(random() % maxSteps);
            rays.index[k] = uint32_t(1000 + k);
            const float pick = unit(random);
            // Inside, below the threshold (probing), or a plain sphere-tracing step.
            const float insideFraction = calm ? 0.01f : 0.15f;
            distance[k] =
                pick < insideFraction ? 0.0f : (pick < 0.5f ? 1e-4f * unit(random) : unit(random));
        }
        // Pairs of trials (one with a penumbra, one without) take turns: each ray's own values,
        // a shared origin, a shared direction, or both (with their thresholds' base and slope).
        const int sharing = (trial / 2) % 4;
        if (n > 0 && sharing > 0) rays.share(sharing & 1, sharing & 2, n);
        expected.shared = rays.shared;
        // The model.
        std::vector<RayExit> modelExits;
        std::size_t kept = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const float t = rays.t[k], de = distance[k];
            const int32_t steps = rays.steps[k] + 1;
            float visibility = rays.visibility[k];
            if (de == 0) {
                modelExits.push_back(
                    {rays.index[k], steps, t, rays.previous[k], 0, visibility, true});
                continue;
            }
            const float e = rays.epsBase[k] + rays.epsSlope[k] * t;
            if (penumbra && t > 0) visibility = std::min(visibility, rays.softness[k] * de / t);
            const float step = de >= e ? de : std::max(de, 0.25f * e);
            const float next = t + step;
            if (!(next <= rays.tFar[k] && steps < maxSteps)) {
                modelExits.push_back(
                    {rays.index[k], steps, t, rays.previous[k], next, visibility, false});
                continue;
            }
            for (auto member :
                 {&update::Rays::ox, &update::Rays::oy, &update::Rays::oz, &update::Rays::dx,
                  &update::Rays::dy, &update::Rays::dz, &update::Rays::tFar, &update::Rays::epsBase,
                  &update::Rays::epsSlope, &update::Rays::softness})
                (expected.*member)[kept] = (rays.*member)[k];
            expected.visibility[kept] = visibility;
            expected.previous[kept] = t;
            expected.t[kept] = next;
            expected.steps[kept] = steps;
            expected.index[kept] = rays.index[k];
            ++kept;
        }
        // Each pinned target (the equivalent of HWY_EXPORT_AND_TEST_P), the fallback that
        // --kernel scalar runs, and Highway's own choice, each on a fresh copy of the rays.
        for (const Kernel kernel : kernels) {
            SCOPED_TRACE(kernelName(kernel));
            // The pass must take a shared quantity from SharedRayValues alone: its arrays hold
            // NaNs, which would show in every position, and must stay as they are.
            update::Rays work = rays;
            const float nan = std::numeric_limits<float>::quiet_NaN();
            auto poisonShared = [&](update::Rays& r) {
                for (std::size_t k = 0; k < r.ox.size(); ++k) {
                    if (r.shared.origin) r.ox[k] = r.oy[k] = r.oz[k] = r.epsBase[k] = nan;
                    if (r.shared.direction) r.dx[k] = r.dy[k] = r.dz[k] = r.epsSlope[k] = nan;
                }
            };
            poisonShared(work);
            RayExits exits;
            std::vector<float> x(n + kLiveRayPadding), y(n + kLiveRayPadding),
                z(n + kLiveRayPadding);
            const Positions positions{x.data(), y.data(), z.data()};
            const std::size_t got = advanceLiveRays(work.arrays(), distance.data(), n, maxSteps,
                                                    penumbra, exits, positions, kernel.target);
            ASSERT_EQ(got, kept) << "trial " << trial;
            ASSERT_EQ(exits.size(), modelExits.size()) << "trial " << trial;
            for (std::size_t x = 0; x < exits.size(); ++x) {
                const RayExit &a = exits[x], &b = modelExits[x];
                EXPECT_EQ(a.ray, b.ray);
                EXPECT_EQ(a.steps, b.steps);
                EXPECT_EQ(a.inside, b.inside);
                EXPECT_EQ(a.t, b.t);
                EXPECT_EQ(a.previous, b.previous);
                if (!b.inside) {
                    EXPECT_EQ(a.next, b.next);
                }
                if (penumbra) {
                    EXPECT_EQ(a.visibility, b.visibility);
                }
                if (kernel == kernels.front()) insideSeen += b.inside;
            }
            // A ray's own values move with it; shared ones' arrays are left as they were.
            using Member = std::vector<float> update::Rays::*;
            auto expectMoved = [&](std::initializer_list<Member> members, bool shared,
                                   std::size_t k) {
                for (Member member : members) {
                    if (shared)
                        EXPECT_TRUE(std::isnan((work.*member)[k])) << "trial " << trial;
                    else
                        EXPECT_EQ((work.*member)[k], (expected.*member)[k]) << "trial " << trial;
                }
            };
            for (std::size_t k = 0; k < kept; ++k) {
                expectMoved({&update::Rays::t, &update::Rays::previous, &update::Rays::tFar}, false,
                            k);
                expectMoved({&update::Rays::ox, &update::Rays::oy, &update::Rays::oz,
                             &update::Rays::epsBase},
                            work.shared.origin, k);
                expectMoved({&update::Rays::dx, &update::Rays::dy, &update::Rays::dz,
                             &update::Rays::epsSlope},
                            work.shared.direction, k);
                ASSERT_EQ(work.steps[k], expected.steps[k]);
                ASSERT_EQ(work.index[k], expected.index[k]);
                ASSERT_EQ(x[k], positionAlong(expected.ox[k], expected.t[k], expected.dx[k]));
                ASSERT_EQ(y[k], positionAlong(expected.oy[k], expected.t[k], expected.dy[k]));
                ASSERT_EQ(z[k], positionAlong(expected.oz[k], expected.t[k], expected.dz[k]));
                if (penumbra) {
                    ASSERT_EQ(work.softness[k], expected.softness[k]);
                    ASSERT_EQ(work.visibility[k], expected.visibility[k]);
                }
            }
            // Rays joining later get their positions by the same arithmetic, wherever they sit.
            const std::size_t begin = n ? std::size_t(random() % n) : 0;
            std::fill(x.begin(), x.end(), -1.0f);
            update::Rays joining = rays;
            poisonShared(joining);
            livePositions(joining.arrays(), begin, n, positions, kernel.target);
            for (std::size_t k = begin; k < n; ++k) {
                ASSERT_EQ(x[k], positionAlong(rays.ox[k], rays.t[k], rays.dx[k]));
                ASSERT_EQ(y[k], positionAlong(rays.oy[k], rays.t[k], rays.dy[k]));
                ASSERT_EQ(z[k], positionAlong(rays.oz[k], rays.t[k], rays.dz[k]));
            }
            for (std::size_t k = 0; k < begin; ++k) ASSERT_EQ(x[k], -1.0f);
            if (kernel == kernels.front()) {
                exitsSeen += int(exits.size());
                keptSeen += int(kept);
                sharedKept += sharing == 3 ? int(kept) : 0;
                calmVectors += calm ? int(kept / 16) : 0;
            }
        }
    }
    // Every outcome occurred, many times.
    EXPECT_GT(keptSeen, 1000);
    EXPECT_GT(sharedKept, 200);
    EXPECT_GT(exitsSeen, 1000);
    EXPECT_GT(insideSeen, 300);
    EXPECT_GT(calmVectors, 100);
}

}  // namespace
}  // namespace qjulia::render
