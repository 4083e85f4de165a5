// src/cmd/animate.cpp: `qjulia animate`: a sequence of frames or sweep variants, resumable and
// sharded across a job array.
#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "src/anim/contact_sheet.h"
#include "src/anim/frames.h"
#include "src/anim/manifest.h"
#include "src/anim/serial_worker.h"
#include "src/cmd/commands.h"
#include "src/cmd/input_errors.h"
#include "src/cmd/memory.h"
#include "src/cmd/signals.h"
#include "src/io/image_reader.h"
#include "src/io/image_writer.h"
#include "src/render/renderer.h"
#include "src/scene/sequence_loader.h"

namespace qjulia::cmd {

namespace {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU seconds of the calling thread: what batch work takes from the render, which a busy
// machine's wall times blur (they include waiting for a core).
double threadCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

std::string hostName() {
    char name[256] = {};
    return ::gethostname(name, sizeof name - 1) == 0 ? name : "unknown";
}

// "0-3, 7, 9-11"
std::string compressRanges(const std::vector<int>& items) {
    std::vector<std::string> parts;
    for (std::size_t i = 0; i < items.size();) {
        std::size_t j = i;
        while (j + 1 < items.size() && items[j + 1] == items[j] + 1) ++j;
        parts.push_back(i == j ? fmt::format("{}", items[i])
                               : fmt::format("{}-{}", items[i], items[j]));
        i = j + 1;
    }
    return fmt::format("{}", fmt::join(parts, ", "));
}

// Everything a run needs, checked before any frame is rendered.
struct Plan {
    scene::Sequence sequence;
    std::optional<anim::OutputPattern> pattern;
    std::vector<int> range;  // every item of --frames
    anim::Shard shard;
    std::vector<int> items;  // this shard's share of the range
    Kernel kernel;
};

Plan makePlan(const AnimateArgs& args) {
    Plan plan;
    std::vector<scene::Override> sets;
    for (const std::string& s : args.sets) sets.push_back({s});
    // Size overrides go in as scene values, so the frames' scene hash records them.
    if (args.width > 0) sets.push_back({fmt::format("image.width={}", args.width)});
    if (args.height > 0) sets.push_back({fmt::format("image.height={}", args.height)});
    if (args.samples > 0) sets.push_back({fmt::format("image.samples={}", args.samples)});
    plan.sequence = scene::loadSequence(args.scenePath, sets);
    const int count = plan.sequence.count();
    const Scene first = scene::sceneFor(plan.sequence, 0);
    plan.pattern.emplace(args.output.empty() ? first.output.path : args.output);
    (void)io::formatForPath(plan.pattern->pattern());
    if (!args.contactSheet.empty()) (void)io::formatForPath(args.contactSheet);

    const anim::FrameRange range = args.frames.empty() ? anim::FrameRange{0, count - 1, 1}
                                                       : anim::parseFrameRange(args.frames, count);
    plan.range = anim::selectItems(range, {0, 1, "all"});
    plan.shard = args.shard.empty() ? anim::shardFromEnvironment() : anim::parseShard(args.shard);
    plan.items = anim::selectItems(range, plan.shard);
    if (!parseKernel(args.kernel, plan.kernel))
        throw std::invalid_argument(fmt::format("--kernel {}: unknown; available: {}", args.kernel,
                                                fmt::join(availableKernelNames(), ", ")));
    // The kernels' own checks for every frame of this run, and the memory each needs (the frame
    // rendering plus two waiting for the writer), before any work.
    const std::size_t limit =
        args.memoryLimit.empty() ? defaultMemoryLimit() : parseByteSize(args.memoryLimit);
    for (int item : plan.items) {
        const Scene scene = scene::sceneFor(plan.sequence, item);
        (void)prepareFractal(scene.fractal.params);
        const double planned = 3.0 * scene.image.width * scene.image.height *
                                   render::bytesPerPixel(scene, render::RenderOptions{}) +
                               64.0 * (1 << 20);
        if (planned > double(limit))
            throw qjulia::UsageError(fmt::format(
                "frame {} ({}x{}) needs about {} of buffers, over the memory limit of {}; raise "
                "--memory-limit or render it as a still, which streams",
                item, scene.image.width, scene.image.height, formatBytes(planned),
                formatBytes(double(limit))));
    }
    return plan;
}

enum class FrameState { Done, Missing, Stale };

// Whether item's file is finished: it exists, reads back whole, and carries the item's number
// and the hash of the scene that would render it now.
FrameState inspectItem(const Plan& plan, int item, std::string* why = nullptr) {
    const std::string path = plan.pattern->pathFor(plan.sequence.indices(item));
    std::error_code error;
    if (!std::filesystem::exists(path, error)) return FrameState::Missing;
    const io::ImageStamp stamp = io::inspectImage(path);
    const std::string hash = io::hashText(scene::sceneFor(plan.sequence, item).sourceText);
    std::string problem;
    if (!stamp.complete)
        problem = "unreadable: " + stamp.problem;
    else if (stamp.frame != item)
        problem = fmt::format("holds frame {}", stamp.frame);
    else if (stamp.sceneHash != hash)
        problem = "rendered from a different scene";
    if (why) *why = problem;
    return problem.empty() ? FrameState::Done : FrameState::Stale;
}

int columnsFor(const scene::Sequence& sequence, int cells) {
    const std::vector<int> shape = sequence.shape();
    if (sequence.isSweep && shape.size() >= 2) return shape.back();
    return std::max(1, int(std::ceil(std::sqrt(double(cells)))));
}

// ---- --status --------------------------------------------------------------------------------

int reportStatus(const Plan& plan) {
    std::vector<int> done, missing, stale;
    for (int item : plan.range) {
        std::string why;
        switch (inspectItem(plan, item, &why)) {
            case FrameState::Done:
                done.push_back(item);
                break;
            case FrameState::Missing:
                missing.push_back(item);
                break;
            case FrameState::Stale:
                stale.push_back(item);
                fmt::print("stale  {}: {}\n", plan.pattern->pathFor(plan.sequence.indices(item)),
                           why);
                break;
        }
    }
    const std::map<int, anim::FrameRecord> log = anim::readManifest(plan.pattern->manifestPath());
    std::vector<std::string> inFlight;
    for (int item : missing)
        if (auto it = log.find(item); it != log.end() && it->second.status == "queued")
            inFlight.push_back(
                fmt::format("{} ({} shard {})", item, it->second.host, it->second.shard));
    fmt::print("{}: {} of {} done\n", plan.pattern->pattern(), done.size(), plan.range.size());
    if (!done.empty()) fmt::print("done:    {}\n", compressRanges(done));
    if (!missing.empty()) fmt::print("missing: {}\n", compressRanges(missing));
    if (!stale.empty()) fmt::print("stale:   {}\n", compressRanges(stale));
    if (!inFlight.empty())
        fmt::print("queued by a run that has not finished them (manifest): {}\n",
                   fmt::join(inFlight, ", "));
    return missing.empty() && stale.empty() ? kOk : kFailure;
}

// ---- Rendering -------------------------------------------------------------------------------

struct Totals {
    int rendered = 0, skipped = 0, failed = 0;
    double renderSeconds = 0, megapixels = 0;
    double sceneSeconds = 0, setupSeconds = 0, writeSeconds = 0, manifestSeconds = 0;
    double writeCpuSeconds = 0, manifestCpuSeconds = 0;
};

int renderItems(const Plan& plan, const AnimateArgs& args) {
    const std::string manifest = plan.pattern->manifestPath();
    const anim::ManifestInfo info{plan.sequence.path, plan.pattern->pattern(),
                                  plan.sequence.count()};
    const std::string host = hostName();
    const std::string shard = fmt::format("{}/{}", plan.shard.index, plan.shard.count);
    if (!args.quiet)
        fmt::print(stderr, "qjulia: {} of {} {} for shard {} ({}), to {}\n", plan.items.size(),
                   plan.range.size(), plan.sequence.isSweep ? "variants" : "frames", shard,
                   plan.shard.source, plan.pattern->pattern());

    // A sequence gets its own folder (out/shot/frame_####.exr): make it, as a farm job would.
    const std::filesystem::path directory = std::filesystem::path(manifest).parent_path();
    // Shards start at once: another may create it between our check and our call, which then
    // returns false without an error. What matters is that it exists afterwards.
    if (!args.discard && !directory.empty()) {
        std::error_code error;
        std::filesystem::create_directories(directory, error);
        if (!std::filesystem::is_directory(directory))
            throw std::runtime_error(
                fmt::format("cannot create {}: {}", directory.string(), error.message()));
    }

    Totals totals;
    std::mutex totalsMutex;  // the writer thread adds its part
    std::string manifestError;
    std::size_t finished = 0;
    const Clock::time_point start = Clock::now();
    auto report = [&](const std::string& line) {
        if (args.quiet) return;
        ++finished;
        const double elapsed = secondsSince(start);
        const double eta = elapsed / double(finished) * double(plan.items.size() - finished);
        fmt::print(stderr, "qjulia: [{}/{}] {}  {:3.0f}%  ETA {:.1f} s\n", finished,
                   plan.items.size(), line, 100.0 * double(finished) / double(plan.items.size()),
                   eta);
    };
    // Finished frames reach the manifest in batches, at most twice a second and at the end: a
    // locked read-merge-write per frame cost a third of the writer's time. What a batch holds
    // back is no loss if the run dies: --resume and --status judge frames by their files.
    std::vector<anim::FrameRecord> unlogged;
    Clock::time_point lastLogged = Clock::now();
    auto flushLog = [&] {
        if (args.discard || unlogged.empty()) return;
        const Clock::time_point step = Clock::now();
        const double stepCpu = threadCpuSeconds();
        try {
            anim::updateManifest(manifest, info, unlogged);
        } catch (const std::runtime_error& e) {
            if (manifestError.empty()) manifestError = e.what();
        }
        unlogged.clear();
        lastLogged = Clock::now();
        totals.manifestSeconds += secondsSince(step);
        totals.manifestCpuSeconds += threadCpuSeconds() - stepCpu;
    };
    auto updateLog = [&](const anim::FrameRecord& record) {
        unlogged.push_back(record);
        if (secondsSince(lastLogged) >= 0.5) flushLog();
    };

    // --resume: what is finished already is skipped; the rest is queued in the manifest at once
    // (one update, not one per frame), so a farm's --status shows who holds what.
    std::vector<int> toRender;
    for (const int item : plan.items) {
        const std::string path = plan.pattern->pathFor(plan.sequence.indices(item));
        if (args.resume && inspectItem(plan, item) == FrameState::Done) {
            ++totals.skipped;
            report(path + " done already");
        } else {
            toRender.push_back(item);
        }
    }
    if (!toRender.empty() && !args.discard) {
        std::vector<anim::FrameRecord> queued;
        for (const int item : toRender)
            queued.push_back({item, "queued", plan.pattern->pathFor(plan.sequence.indices(item)),
                              host, shard, "", anim::utcNow(), 0, ""});
        anim::updateManifest(manifest, info, queued);
    }

    io::encodeOnWritingThread();  // the render has every core already
    try {
        anim::SerialWorker writer;  // frame f is written while f+1 renders
        for (const int item : toRender) {
            const std::string path = plan.pattern->pathFor(plan.sequence.indices(item));
            const Clock::time_point frameStart = Clock::now();
            auto scene = std::make_shared<const Scene>(scene::sceneFor(plan.sequence, item));
            anim::FrameRecord record{item, "", path, host, shard, io::hashText(scene->sourceText),
                                     "",   0,  ""};
            {
                std::lock_guard<std::mutex> lock(totalsMutex);
                totals.sceneSeconds += secondsSince(frameStart);
            }

            render::RenderOptions options;
            options.kernel = plan.kernel;
            options.cancel = &installStopSignals();
            auto stats = std::make_shared<render::RenderStats>();
            auto fb = std::make_shared<const render::Framebuffer>(
                render::renderScene(*scene, options, *stats));

            // At most one finished frame waits for the writer: memory stays two frames.
            writer.waitUntilAtMost(1);
            writer.submit([&, item, path, scene, stats, fb, record, frameStart]() mutable {
                io::WriteRequest request;
                request.framebuffer = fb.get();
                request.fullWidth = scene->image.width;
                request.fullHeight = scene->image.height;
                request.aovs = scene->output.aovs;
                request.compression = scene->output.compression;
                request.exposure = scene->render.exposure;
                request.filmic = scene->render.filmic;
                request.metadata = {QJULIA_VERSION,           record.sceneHash, scene->sourceText,
                                    stats->kernelName,        stats->seconds,   item,
                                    plan.sequence.label(item)};
                const Clock::time_point step = Clock::now();
                const double stepCpu = threadCpuSeconds();
                try {
                    if (!args.discard) io::writeImage(path, request);
                    record.status = "done";
                } catch (const qjulia::IoError& e) {
                    record.status = "failed";
                    record.error = e.what();
                    fmt::print(stderr, "qjulia: error: {}\n", e.what());
                }
                std::lock_guard<std::mutex> lock(totalsMutex);
                totals.writeSeconds += secondsSince(step);
                totals.writeCpuSeconds += threadCpuSeconds() - stepCpu;
                record.seconds = secondsSince(frameStart);
                record.updated = anim::utcNow();
                updateLog(record);
                (record.status == "done" ? totals.rendered : totals.failed)++;
                totals.renderSeconds += stats->seconds;
                totals.setupSeconds += stats->setupSeconds;
                totals.megapixels += double(fb->width) * fb->height * 1e-6;
                report(fmt::format("{} {} rendered in {:.3f} s", path, plan.sequence.label(item),
                                   stats->seconds));
            });
        }
        writer.drain();
    } catch (...) {
        flushLog();  // the writer has finished what it held: log those frames, then stop
        throw;
    }
    flushLog();

    // The writes overlap the next frame's render, so they cost what they take from it, not their
    // own time: the overhead is their CPU, checked against a --discard run (README, "Batch
    // rendering").
    const double wall = secondsSince(start);
    const int worked = totals.rendered + totals.failed;
    fmt::print(
        "qjulia: animate: {} rendered, {} skipped, {} failed in {:.3f} s; {:.3f} s per frame "
        "({:.3f} s rendering), {:.2f} Mpixel/s, shard {}\n",
        totals.rendered, totals.skipped, totals.failed, wall, worked ? wall / worked : 0.0,
        worked ? totals.renderSeconds / worked : 0.0, wall > 0 ? totals.megapixels / wall : 0.0,
        shard);
    if (worked && !args.quiet) {
        // What the batch adds to a frame's wall time: the serial scene and setup steps, and the
        // background's CPU, which the render's threads give up a share each of.
        const double threads =
            double(tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
        const double overhead = totals.sceneSeconds + totals.setupSeconds +
                                (totals.writeCpuSeconds + totals.manifestCpuSeconds) / threads;
        fmt::print(
            stderr,
            "qjulia: per frame: scene {:.2f} ms, render setup {:.2f} ms; in the background: "
            "image write {:.2f} ms ({:.2f} ms CPU), manifest {:.2f} ms ({:.2f} ms CPU); batch "
            "overhead {:.1f}% of the frame time\n",
            1e3 * totals.sceneSeconds / worked, 1e3 * totals.setupSeconds / worked,
            1e3 * totals.writeSeconds / worked, 1e3 * totals.writeCpuSeconds / worked,
            1e3 * totals.manifestSeconds / worked, 1e3 * totals.manifestCpuSeconds / worked,
            wall > 0 ? 100 * overhead / wall : 0.0);
    }
    if (!manifestError.empty()) {
        fmt::print(stderr, "qjulia: error: {}\n", manifestError);
        return kFailure;
    }
    return totals.failed ? kFailure : kOk;
}

int assembleSheet(const Plan& plan, const AnimateArgs& args) {
    std::vector<anim::SheetCell> cells;
    std::vector<int> unfinished;
    for (int item : plan.range) {
        if (inspectItem(plan, item) != FrameState::Done) unfinished.push_back(item);
        cells.push_back(
            {plan.pattern->pathFor(plan.sequence.indices(item)), plan.sequence.label(item)});
    }
    if (!unfinished.empty()) {
        fmt::print(stderr,
                   "qjulia: error: contact sheet {}: {} not finished yet ({}); run again with "
                   "--resume once every shard is done\n",
                   args.contactSheet, unfinished.size(), compressRanges(unfinished));
        return kFailure;
    }
    const double exposure = scene::sceneFor(plan.sequence, plan.range.front()).render.exposure;
    anim::writeContactSheet(args.contactSheet, cells, columnsFor(plan.sequence, int(cells.size())),
                            exposure);
    if (!args.quiet) fmt::print(stderr, "qjulia: contact sheet {}\n", args.contactSheet);
    return kOk;
}

}  // namespace

int runAnimate(const AnimateArgs& args) {
    Plan plan;
    if (readInput(args.scenePath, [&] { plan = makePlan(args); }) != kOk) return kBadInput;
    if (args.status) return reportStatus(plan);

    std::optional<tbb::global_control> threads;
    if (args.threads > 0)
        threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(args.threads));
    try {
        int code = renderItems(plan, args);
        if (code == kOk && !args.contactSheet.empty()) code = assembleSheet(plan, args);
        return code;
    } catch (const qjulia::Interrupted&) {
        // The frame being rendered is dropped; frames already handed to the writer were finished.
        fmt::print(stderr, "\nqjulia: interrupted; --resume carries on from here\n");
        return exitCodeForSignal();
    } catch (const std::runtime_error& e) {  // manifest or contact sheet I/O
        fmt::print(stderr, "qjulia: error: {}\n", e.what());
        return kFailure;
    }
}

}  // namespace qjulia::cmd
