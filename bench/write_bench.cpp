// bench/write_bench.cpp: what a finished frame costs to write, apart from rendering it, to a
// temporary folder, once per EXR compression:
// - write/exr/640x360: the animation's frame (scenes/animation/rotation-4d.toml, frame 0) as
//   `qjulia animate` writes it, RGBA half, on one thread, since the batch writer runs on one
//   beside the render; CPU time is reported too, because on a busy machine that is what the
//   write takes from the frames;
// - write/still/1280x960: scenes/default.toml at one sample with its six AOVs (14 channels), as
//   `qjulia render` writes a still, on every core; and the same still as PNG.
//
//   qjulia-bench --benchmark_filter=write/
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>

#include "bench/bench_support.h"
#include "src/io/image_writer.h"
#include "src/io/write_request.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"
#include "src/scene/sequence_loader.h"

namespace qjulia::bench {

namespace {

const render::Framebuffer& animationFrame() {
    static const render::Framebuffer frame = [] {
        const scene::Sequence sequence = scene::loadSequence(
            std::string(QJULIA_SOURCE_DIR) + "/scenes/animation/rotation-4d.toml", {});
        const Scene scene = scene::sceneFor(sequence, 0);
        render::RenderStats stats;
        return render::renderScene(scene, render::RenderOptions{}, stats);
    }();
    return frame;
}

struct Still {
    Scene scene;
    render::Framebuffer frame;
};

const Still& defaultStill() {
    static const Still still = [] {
        Still s;
        s.scene = scene::loadScene(std::string(QJULIA_SOURCE_DIR) + "/scenes/default.toml",
                                   {{"image.samples=1"}});
        s.scene.image.width = 1280;
        s.scene.image.height = 960;
        render::RenderStats stats;
        s.frame = render::renderScene(s.scene, render::RenderOptions{}, stats);
        return s;
    }();
    return still;
}

// Writes `request` over and over under names ending in `extension`, counting the bytes.
void writeFrames(benchmark::State& state, io::WriteRequest request, const std::string& extension) {
    const render::Framebuffer& frame = *request.framebuffer;
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / fmt::format("qjulia-bench-write-{}", ::getpid());
    std::filesystem::create_directories(folder);
    double bytes = 0;
    int index = 0;
    for (auto _ : state) {
        const std::string path =
            (folder / fmt::format("frame_{:04}{}", index++ % 8, extension)).string();
        io::writeImage(path, request);
        state.PauseTiming();
        bytes += double(std::filesystem::file_size(path));
        state.ResumeTiming();
    }
    std::filesystem::remove_all(folder);
    state.counters["MB/frame"] = bytes * 1e-6 / double(state.iterations());
    state.counters["Mpixel/s"] =
        benchmark::Counter(double(state.iterations()) * frame.width * frame.height * 1e-6,
                           benchmark::Counter::kIsRate);
}

void writeAnimationFrames(benchmark::State& state, const std::string& compression) {
    const render::Framebuffer& frame = animationFrame();
    io::encodeOnWritingThread(true);  // as qjulia animate writes
    io::WriteRequest request;
    request.framebuffer = &frame;
    request.fullWidth = frame.width;
    request.fullHeight = frame.height;
    request.compression = compression;
    request.metadata.version = "bench";
    writeFrames(state, request, ".exr");
}

void writeStills(benchmark::State& state, const std::string& compression) {
    const Still& still = defaultStill();
    io::encodeOnWritingThread(false);  // as qjulia render writes
    io::WriteRequest request = io::writeRequestFor(still.scene);
    request.framebuffer = &still.frame;
    if (compression != "png") request.compression = compression;
    writeFrames(state, request, compression == "png" ? ".png" : ".exr");
}

}  // namespace

void registerWriteBenchmarks() {
    for (const char* compression : {"none", "rle", "zips", "zip", "zip:1", "piz"})
        benchmark::RegisterBenchmark(
            fmt::format("write/exr/640x360/{}", compression).c_str(),
            [compression](benchmark::State& state) { writeAnimationFrames(state, compression); })
            ->Unit(benchmark::kMillisecond)
            ->MeasureProcessCPUTime()
            ->UseRealTime();
    for (const char* compression :
         {"none", "rle", "zips", "zip", "zip:1", "zip:6", "piz", "dwaa", "dwab", "png"})
        benchmark::RegisterBenchmark(
            fmt::format("write/still/1280x960/{}", compression).c_str(),
            [compression](benchmark::State& state) { writeStills(state, compression); })
            ->Unit(benchmark::kMillisecond)
            ->MeasureProcessCPUTime()
            ->UseRealTime();
}

}  // namespace qjulia::bench
