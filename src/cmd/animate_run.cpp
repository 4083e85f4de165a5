// src/cmd/animate_run.cpp: one run of `qjulia animate`, step by step (SequenceRun).
#include "src/cmd/animate_run.h"

#include <fmt/format.h>

#include <filesystem>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "src/anim/manifest.h"
#include "src/anim/serial_worker.h"
#include "src/cmd/console.h"
#include "src/cmd/memory.h"
#include "src/cmd/signals.h"
#include "src/io/image_writer.h"
#include "src/io/write_request.h"
#include "src/render/renderer.h"

namespace qjulia::cmd {

namespace {

// What a run measures of itself, for its summary and the batch overhead.
struct Totals {
    int rendered = 0, skipped = 0, failed = 0;
    double renderSeconds = 0, megapixels = 0;
    double sceneSeconds = 0, setupSeconds = 0, writeSeconds = 0, manifestSeconds = 0;
    double writeCpuSeconds = 0, manifestCpuSeconds = 0;
};

// A rendered frame on its way to the writer thread.
struct RenderedFrame {
    int item = 0;
    std::string path;
    std::shared_ptr<const Scene> scene;
    std::shared_ptr<const render::RenderStats> stats;
    std::shared_ptr<const render::Framebuffer> pixels;
    anim::FrameRecord record;
    Clock::time_point started;
};

class SequenceRun {
  public:
    SequenceRun(const Plan& plan, const AnimateArgs& args)
        : plan_(plan),
          args_(args),
          manifest_(plan.pattern->manifestPath()),
          info_{plan.sequence.path, plan.pattern->pattern(), plan.sequence.count()},
          host_(hostName()),
          shard_(fmt::format("{}/{}", plan.shard.index, plan.shard.count)) {}

    int run() {
        announce();
        makeOutputFolder();
        const std::vector<int> toRender = skipFinishedAndQueue();
        io::encodeOnWritingThread();  // the render has every core already
        try {
            anim::SerialWorker writer;  // frame f is written while f+1 renders
            for (const int item : toRender) renderItem(item, writer);
            writer.drain();
        } catch (...) {
            flushLog();  // the writer has finished what it held: log those frames, then stop
            throw;
        }
        flushLog();
        printSummary();
        if (!manifestError_.empty()) {
            say(stderr, "qjulia: error: {}\n", manifestError_);
            return kFailure;
        }
        return totals_.failed ? kFailure : kOk;
    }

  private:
    // What the manifest's updates tell the user, as warnings on stderr.
    anim::ManifestNotice notice() const {
        return [](const std::string& message) { say(stderr, "qjulia: warning: {}\n", message); };
    }

    std::string pathOf(int item) const {
        return plan_.pattern->pathFor(plan_.sequence.indices(item));
    }

    void announce() const {
        if (args_.quiet) return;
        say(stderr, "qjulia: {} of {} {} for shard {} ({}), to {}\n", plan_.items.size(),
            plan_.range.size(), plan_.sequence.isSweep ? "variants" : "frames", shard_,
            plan_.shard.source, plan_.pattern->pattern());
    }

    // A sequence gets its own folder (out/shot/frame_####.exr): make it, as a farm job would.
    // Shards start at once: another may create it between our check and our call, which then
    // returns false without an error. What matters is that it exists afterwards.
    void makeOutputFolder() const {
        const std::filesystem::path directory = std::filesystem::path(manifest_).parent_path();
        if (args_.discard || directory.empty()) return;
        std::error_code error;
        std::filesystem::create_directories(directory, error);
        if (!std::filesystem::is_directory(directory))
            throw IoError(fmt::format("cannot create {}: {}", directory.string(), error.message()));
    }

    // --resume: what is finished already is skipped; the rest is queued in the manifest at once
    // (one update, not one per frame), so a farm's --status shows who holds what.
    std::vector<int> skipFinishedAndQueue() {
        std::vector<int> toRender;
        for (const int item : plan_.items) {
            if (args_.resume && inspectItem(plan_, item) == FrameState::Done) {
                ++totals_.skipped;
                report(pathOf(item) + " done already");
            } else {
                toRender.push_back(item);
            }
        }
        if (toRender.empty() || args_.discard) return toRender;
        std::vector<anim::FrameRecord> queued;
        for (const int item : toRender)
            queued.push_back(
                {item, "queued", pathOf(item), host_, shard_, "", anim::utcNow(), 0, ""});
        anim::updateManifest(manifest_, info_, queued, notice());
        return toRender;
    }

    // Renders one item on this thread and hands it to the writer. At most one finished frame
    // waits for the writer, so memory stays two frames.
    void renderItem(int item, anim::SerialWorker& writer) {
        RenderedFrame frame;
        frame.item = item;
        frame.path = pathOf(item);
        frame.started = Clock::now();
        frame.scene = std::make_shared<const Scene>(scene::sceneFor(plan_.sequence, item));
        frame.record = {item,  "",     frame.path,
                        host_, shard_, io::hashText(frame.scene->renderedText),
                        "",    0,      ""};
        {
            std::lock_guard<std::mutex> lock(totalsMutex_);
            totals_.sceneSeconds += secondsSince(frame.started);
        }
        render::RenderOptions options;
        options.kernel = plan_.kernel;
        options.crop = render::cropOf(*frame.scene);
        options.sceneAovs = io::holdsAovs(io::formatForPath(plan_.pattern->pattern()));
        options.cancel = &installStopSignals();
        auto stats = std::make_shared<render::RenderStats>();
        frame.pixels = std::make_shared<const render::Framebuffer>(
            render::renderScene(*frame.scene, options, *stats));
        frame.stats = stats;
        writer.waitUntilAtMost(1);
        writer.submit([this, frame = std::move(frame)]() mutable { writeItem(frame); });
    }

    // On the writer thread: the frame's file, its manifest record, its progress line.
    void writeItem(RenderedFrame& frame) {
        const Scene& scene = *frame.scene;
        io::WriteRequest request = io::writeRequestFor(scene);
        request.framebuffer = frame.pixels.get();
        request.metadata.kernel = frame.stats->kernelName;
        request.metadata.renderSeconds = frame.stats->seconds;
        request.metadata.frame = frame.item;
        request.metadata.label = plan_.sequence.label(frame.item);
        const Clock::time_point step = Clock::now();
        const double stepCpu = threadCpuSeconds();
        anim::FrameRecord& record = frame.record;
        try {
            if (!args_.discard) io::writeImage(frame.path, request);
            record.status = "done";
        } catch (const IoError& e) {
            record.status = "failed";
            record.error = e.what();
            say(stderr, "qjulia: error: {}\n", e.what());
        }
        std::lock_guard<std::mutex> lock(totalsMutex_);
        totals_.writeSeconds += secondsSince(step);
        totals_.writeCpuSeconds += threadCpuSeconds() - stepCpu;
        record.seconds = secondsSince(frame.started);
        record.updated = anim::utcNow();
        log(record);
        (record.status == "done" ? totals_.rendered : totals_.failed)++;
        totals_.renderSeconds += frame.stats->seconds;
        totals_.setupSeconds += frame.stats->setupSeconds;
        totals_.megapixels += double(frame.pixels->width) * frame.pixels->height * 1e-6;
        report(fmt::format("{} {} rendered in {:.3f} s", frame.path,
                           plan_.sequence.label(frame.item), frame.stats->seconds));
    }

    // A line per item on stderr, with the overall percentage and the ETA.
    void report(const std::string& line) {
        if (args_.quiet) return;
        ++finished_;
        const double elapsed = secondsSince(start_);
        const double eta = elapsed / double(finished_) * double(plan_.items.size() - finished_);
        say(stderr, "qjulia: [{}/{}] {}  {:3.0f}%  ETA {:.1f} s\n", finished_, plan_.items.size(),
            line, 100.0 * double(finished_) / double(plan_.items.size()), eta);
    }

    // Finished frames reach the manifest in batches, at most twice a second and at the end: a
    // locked read-merge-write per frame cost a third of the writer's time. What a batch holds
    // back is no loss if the run dies: --resume and --status judge frames by their files.
    void log(const anim::FrameRecord& record) {
        unlogged_.push_back(record);
        if (secondsSince(lastLogged_) >= 0.5) flushLog();
    }

    void flushLog() {
        if (args_.discard || unlogged_.empty()) return;
        const Clock::time_point step = Clock::now();
        const double stepCpu = threadCpuSeconds();
        try {
            anim::updateManifest(manifest_, info_, unlogged_, notice());
        } catch (const std::runtime_error& e) {
            if (manifestError_.empty()) manifestError_ = e.what();
        }
        unlogged_.clear();
        lastLogged_ = Clock::now();
        totals_.manifestSeconds += secondsSince(step);
        totals_.manifestCpuSeconds += threadCpuSeconds() - stepCpu;
    }

    // The summary on stdout, and on stderr what the batch adds to a frame. The writes overlap the
    // next frame's render, so they cost what they take from it, not their own time: the
    // overhead is their CPU, shared over the render's threads, plus the serial scene and set-up
    // steps (docs/performance.md, "Batch rendering").
    void printSummary() const {
        const double wall = secondsSince(start_);
        const int worked = totals_.rendered + totals_.failed;
        say(stdout,
            "qjulia: animate: {} rendered, {} skipped, {} failed in {:.3f} s; {:.3f} s per frame "
            "({:.3f} s rendering), {:.2f} Mpixel/s, shard {}\n",
            totals_.rendered, totals_.skipped, totals_.failed, wall, worked ? wall / worked : 0.0,
            worked ? totals_.renderSeconds / worked : 0.0,
            wall > 0 ? totals_.megapixels / wall : 0.0, shard_);
        if (!worked || args_.quiet) return;
        const double threads = double(workerThreads(args_.threads));
        const double overhead = totals_.sceneSeconds + totals_.setupSeconds +
                                (totals_.writeCpuSeconds + totals_.manifestCpuSeconds) / threads;
        say(stderr,
            "qjulia: per frame: scene {:.2f} ms, render setup {:.2f} ms; in the background: "
            "image write {:.2f} ms ({:.2f} ms CPU), manifest {:.2f} ms ({:.2f} ms CPU); batch "
            "overhead {:.1f}% of the frame time\n",
            1e3 * totals_.sceneSeconds / worked, 1e3 * totals_.setupSeconds / worked,
            1e3 * totals_.writeSeconds / worked, 1e3 * totals_.writeCpuSeconds / worked,
            1e3 * totals_.manifestSeconds / worked, 1e3 * totals_.manifestCpuSeconds / worked,
            wall > 0 ? 100 * overhead / wall : 0.0);
    }

    const Plan& plan_;
    const AnimateArgs& args_;
    const std::string manifest_;
    const anim::ManifestInfo info_;
    const std::string host_, shard_;
    const Clock::time_point start_ = Clock::now();

    Totals totals_;
    std::mutex totalsMutex_;  // the writer thread adds its part
    std::string manifestError_;
    std::size_t finished_ = 0;
    std::vector<anim::FrameRecord> unlogged_;
    Clock::time_point lastLogged_ = Clock::now();
};

}  // namespace

int renderItems(const Plan& plan, const AnimateArgs& args) { return SequenceRun(plan, args).run(); }

}  // namespace qjulia::cmd
