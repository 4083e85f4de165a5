// bench/write_bench.cpp: what a finished frame costs to write, apart from rendering it: the
// animation's 640x360 frame (scenes/animation/rotation-4d.toml, frame 0) rendered once, then
// written as `qjulia animate` writes it, RGBA half, to a temporary folder, once per EXR
// compression. One thread, since the batch writer runs on one beside the render; CPU time is
// reported too, because on a busy machine that is what the write takes from the frames.
//
//   qjulia-bench --benchmark_filter=write/
#include <fmt/format.h>
#include <unistd.h>

#include <filesystem>

#include "bench/bench_support.h"
#include "src/io/image_writer.h"
#include "src/render/renderer.h"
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

void writeFrames(benchmark::State& state, const std::string& compression) {
    const render::Framebuffer& frame = animationFrame();
    io::encodeOnWritingThread();  // as qjulia animate writes
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / fmt::format("qjulia-bench-write-{}", ::getpid());
    std::filesystem::create_directories(folder);
    io::WriteRequest request;
    request.framebuffer = &frame;
    request.fullWidth = frame.width;
    request.fullHeight = frame.height;
    request.compression = compression;
    request.metadata.version = "bench";
    double bytes = 0;
    int index = 0;
    for (auto _ : state) {
        const std::string path = (folder / fmt::format("frame_{:04}.exr", index++ % 8)).string();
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

}  // namespace

void registerWriteBenchmarks() {
    for (const char* compression : {"none", "rle", "zips", "zip", "zip:1", "piz"})
        benchmark::RegisterBenchmark(
            fmt::format("write/exr/640x360/{}", compression).c_str(),
            [compression](benchmark::State& state) { writeFrames(state, compression); })
            ->Unit(benchmark::kMillisecond)
            ->MeasureProcessCPUTime()
            ->UseRealTime();
}

}  // namespace qjulia::bench
