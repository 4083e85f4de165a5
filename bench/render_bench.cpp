// bench/render_bench.cpp: the renderer's figures, as docs/performance.md quotes them:
// - scenes/default.toml (c = -0.2 + 0.8i) at 640x360 and 1920x1080, 1 sample, one directional
//   light with hard shadows, RGBA only, on every core; and the same image with primary rays
//   through Embree (the Embree-overhead comparison);
// - scenes/mesh-beside.toml at 1280x720: floor, mesh, soft shadows, ambient occlusion.
// Counters: Mpixel/s and Giter/s (useful kernel lane-iterations). Frames are rendered, not
// written; bench/render.sh times the whole command, file included.
//
//   qjulia-bench --benchmark_filter=render
#include <fmt/format.h>

#include "bench/bench_support.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"

namespace qjulia::bench {

namespace {

// How a benchmark's scene differs from its file.
enum class Variant { AsIs, ThroughEmbree, WithUnseenSphere };

// samples: per pixel, every pixel alike; 0 keeps the file's sampling.
void registerRender(const std::string& name, const std::string& sceneFile, int width, int height,
                    Variant variant, int samples = 0) {
    benchmark::RegisterBenchmark(
        name.c_str(),
        [=](benchmark::State& state) {
            std::vector<scene::Override> overrides;
            if (samples > 0) overrides.push_back({"image.samples=" + std::to_string(samples)});
            Scene scene = scene::loadScene(std::string(QJULIA_SOURCE_DIR) + "/scenes/" + sceneFile,
                                           overrides);
            scene.image.width = width;
            scene.image.height = height;
            scene.output.aovs.clear();
            render::RenderOptions options;
            options.fractalThroughEmbree = variant == Variant::ThroughEmbree;
            if (variant == Variant::WithUnseenSphere) {
                // Far below, out of view and out of every shadow ray's way: the image stays the
                // same, but each primary and shadow ray now goes through Embree too.
                ObjectDesc sphere;
                sphere.type = ObjectType::Sphere;
                sphere.point = {0, -50, 0};
                sphere.radius = 0.1;
                scene.objects.push_back(sphere);
            }
            double pixels = 0, iterations = 0;
            for (auto _ : state) {
                render::RenderStats stats;
                const render::Framebuffer fb = render::renderScene(scene, options, stats);
                benchmark::DoNotOptimize(fb.rgba.data());
                pixels += double(width) * height;
                iterations += double(stats.kernel.usefulLaneIterations);
            }
            state.counters["Mpixel/s"] =
                benchmark::Counter(pixels * 1e-6, benchmark::Counter::kIsRate);
            state.counters["Giter/s"] =
                benchmark::Counter(iterations * 1e-9, benchmark::Counter::kIsRate);
        })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
}

}  // namespace

void registerRenderBenchmarks() {
    for (const auto& [width, height] : {std::pair{640, 360}, std::pair{1920, 1080}}) {
        const std::string size = fmt::format("{}x{}", width, height);
        registerRender("render/default/" + size, "default.toml", width, height, Variant::AsIs, 1);
        // The same image two ways through Embree (docs/performance.md): with an unseen sphere,
        // so every primary and shadow ray is also traced against Embree's surfaces (what a
        // scene with objects pays), and with primary rays sent to the fractal as Embree user
        // geometry, in packets of 16, instead of the wavefront marcher.
        registerRender("render/default-plus-embree/" + size, "default.toml", width, height,
                       Variant::WithUnseenSphere, 1);
        registerRender("render/default-through-embree/" + size, "default.toml", width, height,
                       Variant::ThroughEmbree, 1);
    }
    // The fractal beside a mesh on a floor: 4 samples, a soft light with 8 shadow rays, 4
    // ambient-occlusion rays per hit.
    registerRender("render/mesh-beside/1280x720", "mesh-beside.toml", 1280, 720, Variant::AsIs);
}

}  // namespace qjulia::bench
