// bench/render_bench.cpp: the renderer's headline figure, as README quotes it: scenes/default.toml
// (c = -0.2 + 0.8i) at 1920x1080, 1 sample, one directional light with hard shadows, RGBA only,
// on every core. Counters: Mpixel/s and Giter/s (useful kernel lane-iterations). The frame is
// rendered, not written; bench/render.sh times the whole command, file included.
//
//   qjulia-bench --benchmark_filter=render
#include <fmt/format.h>

#include "bench/bench_support.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"

namespace qjulia::bench {

void registerRenderBenchmarks() {
    for (const auto& [width, height] : {std::pair{640, 360}, std::pair{1920, 1080}}) {
        benchmark::RegisterBenchmark(
            fmt::format("render/default/{}x{}", width, height).c_str(),
            [width, height](benchmark::State& state) {
                Scene scene =
                    scene::loadScene(std::string(QJULIA_SOURCE_DIR) + "/scenes/default.toml");
                scene.image.width = width;
                scene.image.height = height;
                scene.output.aovs.clear();
                double pixels = 0, iterations = 0;
                for (auto _ : state) {
                    render::RenderStats stats;
                    const render::Framebuffer fb =
                        render::renderScene(scene, render::RenderOptions{}, stats);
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
}

}  // namespace qjulia::bench
