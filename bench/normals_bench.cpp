// bench/normals_bench.cpp: which surface normal is better at a hit: the kernel's exact gradient
// (dual numbers), or central differences of the DE scaled to the hit threshold?
//
// "Better" is measured against what the pixel should show: the average of the exact normals over
// the pixel's footprint. The reference renders the same view at 4x the resolution and averages
// each 4x4 block of normals (only where all 16 sub-pixels hit). Each method then computes the
// normal at the low-resolution hit points; the counters give the mean and 90th-percentile angle
// to the reference, and the rate.
//
//   qjulia-bench --benchmark_filter=normals
#include <fmt/format.h>
#include <qjulia/camera.h>
#include <qjulia/kernels.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "bench/bench_support.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"

namespace qjulia::bench {

namespace {

constexpr int kWidth = 320, kHeight = 180, kSuper = 4;

struct HitSet {
    PreparedFractal<float> fractal;
    std::vector<float> x, y, z, threshold;  // hit points and their hit thresholds
    std::vector<Vec3<double>> reference;    // the footprint-averaged normal
};

const HitSet& hitSet() {
    static const HitSet set = [] {
        // One sample a pixel: P and N are then each pixel's one hit.
        Scene scene = scene::loadScene(std::string(QJULIA_SOURCE_DIR) + "/scenes/default.toml",
                                       {{"image.samples=1"}});
        scene.output.aovs = {"P", "N", "Z", "id"};
        render::RenderOptions options;
        options.allAovs = true;
        render::RenderStats stats;
        scene.image.width = kWidth;
        scene.image.height = kHeight;
        const render::Framebuffer low = render::renderScene(scene, options, stats);
        scene.image.width = kWidth * kSuper;
        scene.image.height = kHeight * kSuper;
        const render::Framebuffer high = render::renderScene(scene, options, stats);

        HitSet s;
        s.fractal = render::prepareFloatFractal(scene.fractal.params);
        const Camera camera(scene.camera, kWidth, kHeight);
        for (int py = 0; py < kHeight; ++py)
            for (int px = 0; px < kWidth; ++px) {
                const int i = py * kWidth + px;
                if (low.id[i] != 1) continue;
                Vec3<double> sum{0, 0, 0};
                bool covered = true;
                for (int sy = 0; sy < kSuper && covered; ++sy)
                    for (int sx = 0; sx < kSuper; ++sx) {
                        const int j = (py * kSuper + sy) * kWidth * kSuper + px * kSuper + sx;
                        if (high.id[j] != 1) covered = false;
                        sum = sum + Vec3<double>{high.normal[3 * j], high.normal[3 * j + 1],
                                                 high.normal[3 * j + 2]};
                    }
                if (!covered || !(length(sum) > 0)) continue;
                s.x.push_back(low.position[3 * i]);
                s.y.push_back(low.position[3 * i + 1]);
                s.z.push_back(low.position[3 * i + 2]);
                s.threshold.push_back(float(camera.footprint(low.depth[i]) * scene.fractal.detail));
                s.reference.push_back(normalize(sum));
            }
        return s;
    }();
    return set;
}

void analyticNormals(const HitSet& s, std::vector<Vec3<double>>& normals) {
    const std::size_t n = s.x.size();
    std::vector<float> de(n), gx(n), gy(n), gz(n);
    DistanceOutputs<float> out;
    out.distance = de.data();
    out.gradient[0] = gx.data();
    out.gradient[1] = gy.data();
    out.gradient[2] = gz.data();
    evaluateDistance(s.fractal, s.x.data(), s.y.data(), s.z.data(), n, out);
    normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) normals[i] = Vec3<double>{gx[i], gy[i], gz[i]};
}

// (DE(p + h e_a) - DE(p - h e_a)) / 2h per axis, all six offsets in one SIMD call.
void centralNormals(const HitSet& s, float scale, std::vector<Vec3<double>>& normals) {
    const std::size_t n = s.x.size();
    std::vector<float> x(6 * n), y(6 * n), z(6 * n), de(6 * n);
    for (std::size_t i = 0; i < n; ++i)
        for (int k = 0; k < 6; ++k) {
            const float h = (k % 2 ? -scale : scale) * s.threshold[i];
            x[6 * i + k] = s.x[i] + (k / 2 == 0 ? h : 0);
            y[6 * i + k] = s.y[i] + (k / 2 == 1 ? h : 0);
            z[6 * i + k] = s.z[i] + (k / 2 == 2 ? h : 0);
        }
    DistanceOutputs<float> out;
    out.distance = de.data();
    evaluateDistance(s.fractal, x.data(), y.data(), z.data(), 6 * n, out);
    normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const float* d = &de[6 * i];
        normals[i] = Vec3<double>{d[0] - d[1], d[2] - d[3], d[4] - d[5]};
    }
}

void reportErrors(benchmark::State& state, const HitSet& s,
                  const std::vector<Vec3<double>>& normals) {
    std::vector<double> degrees;
    for (std::size_t i = 0; i < normals.size(); ++i) {
        const double len = length(normals[i]);
        const double c = len > 0 ? dot(normals[i], s.reference[i]) / len : -1;
        degrees.push_back(std::acos(std::clamp(c, -1.0, 1.0)) * 180 / std::numbers::pi);
    }
    std::sort(degrees.begin(), degrees.end());
    double mean = 0;
    for (double d : degrees) mean += d;
    state.counters["mean_error_deg"] = mean / double(degrees.size());
    state.counters["p90_error_deg"] = degrees[degrees.size() * 9 / 10];
    state.counters["hits"] = double(degrees.size());
    state.counters["normals/s"] =
        benchmark::Counter(double(s.x.size()) * state.iterations(), benchmark::Counter::kIsRate);
}

}  // namespace

void registerNormalBenchmarks() {
    benchmark::RegisterBenchmark("normals/analytic_gradient", [](benchmark::State& state) {
        const HitSet& s = hitSet();
        std::vector<Vec3<double>> normals;
        for (auto _ : state) analyticNormals(s, normals);
        reportErrors(state, s, normals);
    })->Unit(benchmark::kMillisecond);
    for (const float scale : {0.25f, 0.5f, 1.0f, 2.0f}) {
        benchmark::RegisterBenchmark(
            fmt::format("normals/central_differences/h={}x_threshold", scale).c_str(),
            [scale](benchmark::State& state) {
                const HitSet& s = hitSet();
                std::vector<Vec3<double>> normals;
                for (auto _ : state) centralNormals(s, scale, normals);
                reportErrors(state, s, normals);
            })
            ->Unit(benchmark::kMillisecond);
    }
}

}  // namespace qjulia::bench
