// src/cmd/render.cpp: `qjulia render`: a scene file becomes an image.
#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "src/cmd/commands.h"
#include "src/cmd/console.h"
#include "src/cmd/input_errors.h"
#include "src/cmd/memory.h"
#include "src/cmd/signals.h"
#include "src/io/image_reader.h"
#include "src/io/image_writer.h"
#include "src/io/write_request.h"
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

// The command line's changes to the scene, as overrides: --set, and the flags that stand for
// scene keys. As overrides they are part of the scene as rendered, which the image embeds.
std::vector<scene::Override> overridesOf(const RenderArgs& args) {
    std::vector<scene::Override> overrides;
    for (const std::string& s : args.sets) overrides.push_back({s, ""});
    if (args.width > 0)
        overrides.push_back(
            {fmt::format("image.width={}", args.width), fmt::format("--width {}", args.width)});
    if (args.height > 0)
        overrides.push_back(
            {fmt::format("image.height={}", args.height), fmt::format("--height {}", args.height)});
    if (args.samples > 0)
        overrides.push_back(
            {fmt::format("image.samples={}", args.samples), fmt::format("--spp {}", args.samples)});
    if (!args.crop.empty())
        overrides.push_back({fmt::format("image.crop=[{}]", fmt::join(args.crop, ", ")),
                             fmt::format("--crop {}", fmt::join(args.crop, " "))});
    if (!args.output.empty())
        overrides.push_back({"output.path=" + scene::tomlString(args.output), "-o " + args.output});
    return overrides;
}

// The scene of `render --from IMAGE`: the one the image embeds (the scene as it was rendered),
// with this command line's overrides on top. Writing over the image it came from is refused.
Scene sceneFromImage(const RenderArgs& args) {
    const std::string text = io::embeddedScene(args.fromImage);
    Scene scene = scene::parseScene(text, args.fromImage + " (its scene)", overridesOf(args));
    std::error_code error;
    if (std::filesystem::equivalent(scene.output.path, args.fromImage, error))
        throw std::invalid_argument(fmt::format(
            "--from {}: the scene would write over the image it comes from; give -o OUT",
            args.fromImage));
    return scene;
}

// The scene as the flags make it, and how to render it. Everything is checked before any pixel
// is computed: kOk, or the error has been printed and this is the exit code.
int readRender(const RenderArgs& args, Scene& scene, render::RenderOptions& options) {
    const std::string& source = args.fromImage.empty() ? args.scenePath : args.fromImage;
    const int input = readInput(source, [&] {
        if (args.scenePath.empty() == args.fromImage.empty())
            throw std::invalid_argument("give a scene file, or --from IMAGE, but not both");
        scene = args.fromImage.empty() ? scene::loadScene(args.scenePath, overridesOf(args))
                                       : sceneFromImage(args);
        (void)prepareFractal(scene.fractal.params);  // the kernels' own checks, before any work
        (void)io::formatForPath(scene.output.path);
        if (!args.preview.empty()) (void)io::formatForPath(args.preview);
        if (!parseKernel(args.kernel, options.kernel))
            throw std::invalid_argument(fmt::format("--kernel {}: unknown; available: {}",
                                                    args.kernel,
                                                    fmt::join(availableKernelNames(), ", ")));
    });
    if (input != kOk) return input;
    options.crop = render::cropOf(scene);
    // The preview is colour alone, so only the output decides.
    options.sceneAovs = io::holdsAovs(io::formatForPath(scene.output.path));
    // A format's own limits are bad input too, found before any work.
    const int width = options.crop.width() > 0 ? options.crop.width() : scene.image.width;
    const int height = options.crop.height() > 0 ? options.crop.height() : scene.image.height;
    return readInput(source, [&] {
        io::checkImageSize(scene.output.path, width, height);
        io::checkBitDepth(scene.output.path, scene.output.bitDepth);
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
    const double planned = plannedBytes(scene, options, width, rows, 1, outputs, threads);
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
    io::WriteRequest request = io::writeRequestFor(scene);
    const Kernel kernel = options.kernel;
    request.metadata.kernel =
        kernelName(kernel.target == Kernel::kAuto ? bestSimdKernel() : kernel);
    request.metadata.renderSecondsAtCommit = true;  // known once the render is done
    request.cancel = options.cancel;                // SIGINT stops a band's write too
    return request;
}

// How long the render took, apart from writing its files.
struct RenderTimes {
    render::RenderStats stats;
    double sinkSeconds = 0;   // writing inside renderBands' sink, counted in stats.seconds
    double writeSeconds = 0;  // all of the writing: the sink's and the files' commit after it
};

// Renders the crop and writes the output (and the preview), streamed band by band into the
// files as the bands finish; the render time goes into the header at commit. kOk, or the error
// has been printed and this is the exit code.
int renderAndWrite(const RenderArgs& args, const Scene& scene, const render::RenderOptions& options,
                   int width, int height, RenderTimes& times) {
    const io::WriteRequest request = writeRequestFor(scene, options);
    std::vector<std::unique_ptr<io::ImageStream>> files;
    std::vector<std::string> paths{scene.output.path};
    if (!args.preview.empty()) paths.push_back(args.preview);
    try {
        // Before any pixel: an unwritable path fails at once.
        for (const std::string& path : paths) {
            io::WriteRequest forPath = request;
            if (files.size() == 1) forPath.bitDepth = 8;  // the preview
            files.push_back(std::make_unique<io::ImageStream>(path, forPath, width, height));
        }
        render::renderBands(scene, options, times.stats, [&](render::Framebuffer& band, int y) {
            const auto sinkStart = std::chrono::steady_clock::now();
            for (auto& file : files) file->write(band, y);
            const double seconds = secondsBetween(sinkStart, std::chrono::steady_clock::now());
            times.sinkSeconds += seconds;
            times.writeSeconds += seconds;
        });
        if (options.cancel->load()) throw Interrupted();
        const auto commitStart = std::chrono::steady_clock::now();
        const double renderSeconds = times.stats.seconds - times.sinkSeconds;
        for (auto& file : files) file->commit(renderSeconds);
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
    const double renderSeconds = times.stats.seconds - times.sinkSeconds;
    const double megapixels = double(width) * height * 1e-6;
    const int threadCount = workerThreads(args.threads);
    // Under adaptive sampling, the range a pixel may take and what the pixels took on average.
    const int fewest = adaptiveMinSamples(scene.image);
    const std::string sampling =
        scene.image.noiseThreshold > 0 && fewest < scene.image.samples
            ? fmt::format("{}-{} spp adaptive, {:.1f} on average", fewest, scene.image.samples,
                          double(times.stats.pixelSamples) /
                              double(std::max<uint64_t>(1, times.stats.pixels)))
            : fmt::format("{} spp", scene.image.samples);
    say(stdout,
        "qjulia: {} {}x{} ({}) in {:.3f} s (+{:.3f} s writing): {:.2f} Mpixel/s, {:.2f} "
        "Giter/s, kernel {}, {} threads\n",
        scene.output.path, width, height, sampling, renderSeconds, times.writeSeconds,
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
