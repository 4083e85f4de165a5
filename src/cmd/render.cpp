// src/cmd/render.cpp: `qjulia render`: a scene file becomes an image.
#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>
#include <unistd.h>

#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>

#include "src/cmd/commands.h"
#include "src/cmd/console.h"
#include "src/cmd/input_errors.h"
#include "src/cmd/memory.h"
#include "src/cmd/signals.h"
#include "src/io/image_writer.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"

namespace qjulia::cmd {

namespace {

double secondsBetween(std::chrono::steady_clock::time_point a,
                      std::chrono::steady_clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

// Percentage lines on a pipe or file; a bar with an ETA on a terminal.
class Progress {
  public:
    explicit Progress(bool quiet) : quiet_(quiet), terminal_(::isatty(STDERR_FILENO) != 0) {}

    void operator()(int done, int total) {
        if (quiet_) return;
        std::lock_guard<std::mutex> lock(mutex_);
        const int percent = done * 100 / total;
        if (terminal_) {
            const double elapsed =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
            const double eta = done > 0 ? elapsed * (total - done) / done : 0;
            const int filled = percent / 4;
            say(stderr, "\r[{:<25}] {:3d}%  ETA {:.1f} s ", std::string(filled, '#'), percent, eta);
            if (done == total) say(stderr, "\n");
        } else if (percent >= lastPrinted_ + 10 || done == total) {
            lastPrinted_ = percent;
            say(stderr, "qjulia: {}% ({} of {} tiles)\n", percent, done, total);
        }
    }

  private:
    bool quiet_, terminal_;
    int lastPrinted_ = -10;
    std::mutex mutex_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// ---- The steps of a render ------------------------------------------------------------------

// The scene as the flags make it, and how to render it. Everything is checked before any pixel
// is computed: kOk, or the error has been printed and this is the exit code.
int readRender(const RenderArgs& args, Scene& scene, render::RenderOptions& options) {
    const int input = readInput(args.scenePath, [&] {
        std::vector<scene::Override> overrides;
        for (const std::string& s : args.sets) overrides.push_back({s});
        scene = scene::loadScene(args.scenePath, overrides);
        if (args.width > 0) scene.image.width = args.width;
        if (args.height > 0) scene.image.height = args.height;
        if (args.samples > 0) scene.image.samples = args.samples;
        if (!args.output.empty()) scene.output.path = args.output;
        (void)prepareFractal(scene.fractal.params);  // the kernels' own checks, before any work
        (void)io::formatForPath(scene.output.path);
        if (!args.preview.empty()) (void)io::formatForPath(args.preview);
        if (!parseKernel(args.kernel, options.kernel))
            throw std::invalid_argument(fmt::format("--kernel {}: unknown; available: {}",
                                                    args.kernel,
                                                    fmt::join(availableKernelNames(), ", ")));
    });
    if (input != kOk) return input;
    if (!args.crop.empty()) {
        const auto& c = args.crop;
        options.crop = {c[0], c[1], c[2], c[3]};
        if (c[0] < 0 || c[1] < 0 || c[2] > scene.image.width || c[3] > scene.image.height ||
            c[0] >= c[2] || c[1] >= c[3]) {
            say(stderr, "qjulia: error: --crop {} {} {} {} is not inside the {}x{} image\n", c[0],
                c[1], c[2], c[3], scene.image.width, scene.image.height);
            return kBadInput;
        }
    }
    // A format's own limits are bad input too, found before any work.
    const int width = options.crop.width() > 0 ? options.crop.width() : scene.image.width;
    const int height = options.crop.height() > 0 ? options.crop.height() : scene.image.height;
    return readInput(args.scenePath, [&] {
        io::checkImageSize(scene.output.path, width, height);
        if (!args.preview.empty()) io::checkImageSize(args.preview, width, height);
    });
}

// What a render of width x height pixels (the crop) holds at once (plannedBytes), refused up
// front, with exit code 2, when over the limit.
int checkMemory(const RenderArgs& args, const Scene& scene, const render::RenderOptions& options,
                int width, int height) {
    const int rows = render::bandRows(scene, options, width, height);
    std::vector<std::string> outputs{scene.output.path};
    if (!args.preview.empty()) outputs.push_back(args.preview);
    const int threads = workerThreads(args.threads);
    const double planned = plannedBytes(scene, options, width, height, rows, 1, outputs, threads);
    std::size_t limit = 0;
    try {
        limit = args.memoryLimit.empty() ? defaultMemoryLimit() : parseByteSize(args.memoryLimit);
    } catch (const std::invalid_argument& e) {
        say(stderr, "qjulia: error: {}\n", e.what());
        return kBadInput;
    }
    if (planned <= double(limit)) return kOk;
    say(stderr,
        "qjulia: error: this render needs about {} of memory ({}x{} in bands of {} rows, "
        "with its files' encoders), over the memory limit of {}; raise --memory-limit or "
        "lower the size\n",
        formatBytes(planned), width, height, rows, formatBytes(double(limit)));
    return kBadInput;
}

// Everything the files need but the pixels.
io::WriteRequest writeRequestFor(const Scene& scene, const render::RenderOptions& options) {
    io::WriteRequest request;
    request.fullWidth = scene.image.width;
    request.fullHeight = scene.image.height;
    request.originX = options.crop.width() > 0 ? options.crop.x0 : 0;
    request.originY = options.crop.width() > 0 ? options.crop.y0 : 0;
    request.aovs = scene.output.aovs;
    request.compression = scene.output.compression;
    request.exposure = scene.render.exposure;
    request.filmic = scene.render.filmic;
    const Kernel kernel = options.kernel;
    const std::string kernelUsed =
        kernelName(kernel.target == Kernel::kAuto ? bestSimdKernel() : kernel);
    request.metadata = {
        QJULIA_VERSION, io::hashText(scene.sourceText), scene.sourceText, kernelUsed, -1, -1, ""};
    request.cancel = options.cancel;  // SIGINT stops a band's write too
    return request;
}

// How long the render took, apart from writing its files.
struct RenderTimes {
    render::RenderStats stats;
    double writeSeconds = 0;  // inside renderBands' sink, so not the render's time
};

// Renders the crop and writes the output (and the preview): an image of one band is written
// when complete, with its render time in the header; a larger one streams band by band into its
// files as the bands finish. kOk, or the error has been printed and this is the exit code.
int renderAndWrite(const RenderArgs& args, const Scene& scene, const render::RenderOptions& options,
                   int width, int height, RenderTimes& times) {
    io::WriteRequest request = writeRequestFor(scene, options);
    const bool streaming = render::bandRows(scene, options, width, height) < height;
    std::vector<std::unique_ptr<io::ImageStream>> files;
    std::vector<std::string> paths{scene.output.path};
    if (!args.preview.empty()) paths.push_back(args.preview);
    auto openFiles = [&] {
        for (const std::string& path : paths)
            files.push_back(std::make_unique<io::ImageStream>(path, request, width, height));
    };
    const auto start = std::chrono::steady_clock::now();
    try {
        if (streaming) openFiles();  // before any pixel: an unwritable path fails at once
        render::renderBands(scene, options, times.stats, [&](render::Framebuffer& band, int y) {
            const auto sinkStart = std::chrono::steady_clock::now();
            if (!streaming) {
                request.metadata.renderSeconds = secondsBetween(start, sinkStart);
                openFiles();
            }
            for (auto& file : files) file->write(band, y);
            times.writeSeconds += secondsBetween(sinkStart, std::chrono::steady_clock::now());
        });
        if (options.cancel->load()) throw Interrupted();
        const auto commitStart = std::chrono::steady_clock::now();
        for (auto& file : files) file->commit();
        times.writeSeconds += secondsBetween(commitStart, std::chrono::steady_clock::now());
    } catch (const Interrupted&) {
        files.clear();  // removes the temporary files
        say(stderr, "\nqjulia: interrupted; {} was not written\n", scene.output.path);
        return exitCodeForSignal();
    } catch (const IoError& e) {
        files.clear();
        say(stderr, "qjulia: error: {}\n", e.what());
        return kFailure;
    }
    return kOk;
}

// The last line on stdout. Rendering and writing separately: the Mpixel/s figure is the
// renderer's.
void printSummary(const RenderArgs& args, const Scene& scene, int width, int height,
                  const RenderTimes& times) {
    const double renderSeconds = times.stats.seconds - times.writeSeconds;
    const double megapixels = double(width) * height * 1e-6;
    const int threadCount = workerThreads(args.threads);
    say(stdout,
        "qjulia: {} {}x{} ({} spp) in {:.3f} s (+{:.3f} s writing): {:.2f} Mpixel/s, {:.2f} "
        "Giter/s, kernel {}, {} threads\n",
        scene.output.path, width, height, scene.image.samples, renderSeconds, times.writeSeconds,
        megapixels / renderSeconds,
        double(times.stats.kernel.usefulLaneIterations) * 1e-9 / renderSeconds,
        times.stats.kernelName, threadCount);
}

}  // namespace

int runRender(const RenderArgs& args) {
    Scene scene;
    render::RenderOptions options;
    if (const int input = readRender(args, scene, options); input != kOk) return input;
    const int width = options.crop.width() > 0 ? options.crop.width() : scene.image.width;
    const int height = options.crop.height() > 0 ? options.crop.height() : scene.image.height;
    if (const int memory = checkMemory(args, scene, options, width, height); memory != kOk)
        return memory;

    std::optional<tbb::global_control> threads;
    if (args.threads > 0)
        threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(args.threads));
    Progress progress(args.quiet);
    options.progress = [&](int done, int total) { progress(done, total); };
    options.cancel = &installStopSignals();
    RenderTimes times;
    if (const int rendered = renderAndWrite(args, scene, options, width, height, times);
        rendered != kOk)
        return rendered;
    printSummary(args, scene, width, height, times);
    return kOk;
}

}  // namespace qjulia::cmd
