// tests/beams_test.cpp: the primary rays' shared cones (src/render/beams.h): every stretch a cone
// clears is empty of the set, and images with and without cones agree.
#include "src/render/beams.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "src/render/marcher.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"

namespace qjulia::render {
namespace {

Scene coneScene(int maxIterations, const char* projection, int width = 96, int height = 64) {
    char text[1024];
    std::snprintf(text, sizeof text, R"(
[image]
width = %d
height = %d
[camera]
projection = "%s"
height = 3.0
position = [0.3, 0.6, 3.0]
look_at = [0.0, 0.0, 0.0]
[fractal]
c = [-0.2, 0.8, 0.0, 0.0]
max_iterations = %d
slice = { basis = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }
)",
                  width, height, projection, maxIterations);
    return scene::parseScene(text, "cones.toml");
}

struct Clearance {
    int coned = 0;         // rays that start where their cone left them
    int insideSample = 0;  // points of the set found on the stretch a cone cleared
};

// Samples every coned ray (pixel centres and random jitters) from its sphere entry to where its
// cone left it, 1/20 of a pixel footprint apart, and tests each sample's membership.
Clearance sampleClearedStretches(const Scene& s) {
    const PreparedFractal<float> f = prepareFloatFractal(s.fractal.params);
    const Camera camera(s.camera, s.image.width, s.image.height);
    PrimaryBeams beams;
    KernelStats stats;
    beams.march(camera, s.image.width, s.image.height, f, Transform{}, Kernel::automatic(), 0, 0,
                s.image.width, s.image.height, stats);
    const Vec3<double> centre{f.bounds.center.x, f.bounds.center.y, f.bounds.center.z};
    std::mt19937 random(7);
    std::uniform_real_distribution<double> unit(0, 1);
    Clearance result;
    std::vector<float> x, y, z, distance;
    std::vector<int32_t> iterations;
    for (int py = 0; py < s.image.height; ++py)
        for (int px = 0; px < s.image.width; ++px)
            for (int sample = 0; sample < 2; ++sample) {
                const double jx = sample ? unit(random) : 0.5, jy = sample ? unit(random) : 0.5;
                const Ray ray = camera.ray(px + jx, py + jy);
                double t0, t1;
                if (!clipToSphere(ray.origin, ray.direction, centre, f.bounds.radius * 1.001, t0,
                                  t1))
                    continue;
                const Beam& beam = beams.at(px, py);
                if (!beam.useful || t0 < beam.earliestEntry || beam.t <= t0) continue;
                ++result.coned;
                x.clear(), y.clear(), z.clear();
                const double step = 0.05 * camera.footprint(beam.t);
                for (double t = t0; t <= beam.t; t += step) {
                    const Vec3<double> p = ray.origin + ray.direction * t;
                    x.push_back(float(p.x)), y.push_back(float(p.y)), z.push_back(float(p.z));
                }
                distance.resize(x.size()), iterations.resize(x.size());
                DistanceOutputs<float> out;
                out.distance = distance.data();
                out.iterations = iterations.data();
                evaluateDistance(f, x.data(), y.data(), z.data(), x.size(), out);
                for (int32_t n : iterations)
                    result.insideSample += n == s.fractal.params.maxIterations + 1;
            }
    return result;
}

TEST(PrimaryCones, ClearOnlyEmptySpace) {
    for (const char* projection : {"perspective", "orthographic"})
        for (int maxIterations : {8, 12, 32}) {
            const Clearance c = sampleClearedStretches(coneScene(maxIterations, projection));
            // Rays that miss the bounding sphere, or that start near the set, are not coned.
            EXPECT_GT(c.coned, 96 * 64 / 2) << "a good part of the rays is coned";
            EXPECT_EQ(c.insideSample, 0) << projection << ", " << maxIterations << " iterations";
        }
}

// The cones change where each ray's samples fall, so silhouettes and thin sheets may flip a
// pixel either way (against a render at a twentieth of the hit threshold, both are as exact:
// docs/performance.md); they must not change the picture, and they must save evaluations.
TEST(PrimaryCones, KeepTheImageAndSaveEvaluations) {
    const Scene s = coneScene(12, "perspective", 240, 160);
    RenderOptions options;
    options.allAovs = true;
    RenderStats coned, alone;
    const Framebuffer with = renderScene(s, options, coned);
    options.primaryCones = false;
    const Framebuffer without = renderScene(s, options, alone);
    int flipped = 0, hits = 0;
    double colourError = 0;
    for (std::size_t p = 0; p < with.id.size(); ++p) {
        hits += without.id[p] != 0;
        if (with.id[p] != without.id[p]) {
            ++flipped;
            continue;
        }
        for (int a = 0; a < 3; ++a)
            colourError += std::abs(with.rgba[4 * p + a] - without.rgba[4 * p + a]);
    }
    EXPECT_GT(hits, 500) << "the set is in view";
    EXPECT_LE(flipped, int(with.id.size() / 100));
    EXPECT_LT(colourError / (3.0 * with.id.size()), 0.005);
    std::printf("[ cones ] %llu points with cones, %llu without\n",
                (unsigned long long)coned.kernel.points, (unsigned long long)alone.kernel.points);
    EXPECT_LT(double(coned.kernel.points), 0.9 * double(alone.kernel.points))
        << "the cones take over a good part of the primary rays' steps";
}

}  // namespace
}  // namespace qjulia::render
