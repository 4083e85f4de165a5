// tests/exactness_test.cpp: the renderer's silhouette is the set's. An orthographic render's hit
// mask is compared with a brute-force mask of the same view: every pixel's ray sampled at a fixed
// tiny step, with no distance estimate, each sample tested for escape-time membership.
#include <gtest/gtest.h>
#include <qjulia/camera.h>

#include "src/render/marcher.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"
#include "tests/render_support.h"

namespace qjulia {
namespace {

TEST(Exactness, OrthographicSilhouetteMatchesBruteForce) {
    const Scene scene = scene::parseScene(R"(
[image]
width = 48
height = 48
samples = 1
[camera]
projection = "orthographic"
position = [0.3, 0.5, 3.0]
look_at = [0.0, 0.0, 0.0]
height = 3.2
[fractal]
c = [-0.2, 0.8, 0.0, 0.0]
max_iterations = 8
slice = { basis = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }
[[light]]
shadows = false
)",
                                          "exactness.toml");
    const render::Framebuffer fb = testing::renderForTest(scene, {.threads = 0, .allAovs = false});

    // The brute-force mask.
    FractalParams<float> params;
    params.c = {-0.2f, 0.8f, 0, 0};
    params.maxIterations = 8;
    params.slice = Slice<float>::classic();
    const PreparedFractal<float> f = prepareFractal(params);
    const Camera camera(scene.camera, 48, 48);
    const Vec3<double> center{f.bounds.center.x, f.bounds.center.y, f.bounds.center.z};
    const double step = 0.0015;
    int both = 0, either = 0;
    std::vector<float> x, y, z, distance;
    std::vector<int32_t> iterations;
    for (int py = 0; py < 48; ++py)
        for (int px = 0; px < 48; ++px) {
            const Ray ray = camera.ray(px + 0.5, py + 0.5);
            double t0, t1;
            bool inside = false;
            if (render::clipToSphere(ray.origin, ray.direction, center, f.bounds.radius, t0, t1)) {
                x.clear();
                y.clear();
                z.clear();
                for (double t = t0; t <= t1; t += step) {
                    const Vec3<double> p = ray.origin + ray.direction * t;
                    x.push_back(float(p.x));
                    y.push_back(float(p.y));
                    z.push_back(float(p.z));
                }
                distance.resize(x.size());
                iterations.resize(x.size());
                DistanceOutputs<float> out;
                out.distance = distance.data();
                out.iterations = iterations.data();
                evaluateDistance(f, x.data(), y.data(), z.data(), x.size(), out);
                for (int32_t n : iterations) inside |= n == params.maxIterations + 1;
            }
            const bool rendered = fb.id[std::size_t(py) * 48 + px] == 1;
            both += inside && rendered;
            either += inside || rendered;
        }
    ASSERT_GT(either, 200) << "the set fills a good part of the view";
    const double iou = double(both) / either;
    RecordProperty("iou", std::to_string(iou));
    std::printf("[ exactness ] IoU %.4f (%d of %d pixels)\n", iou, both, either);
    EXPECT_GE(iou, 0.98);
}

}  // namespace
}  // namespace qjulia
