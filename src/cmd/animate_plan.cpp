// src/cmd/animate_plan.cpp: reading and checking a run's sequence, and judging its frame files.
#include "src/cmd/animate_plan.h"

#include <fmt/format.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "src/cmd/console.h"
#include "src/cmd/memory.h"
#include "src/io/image_reader.h"
#include "src/io/image_writer.h"
#include "src/render/renderer.h"

namespace qjulia::cmd {

double secondsSince(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

double threadCpuSeconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

std::string hostName() {
    char name[256] = {};
    return ::gethostname(name, sizeof name - 1) == 0 ? name : "unknown";
}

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

namespace {

// A line on stderr each second while a long run's frames are checked, and how long it took:
// a million frames take most of a minute, which must not look like a hang.
class CheckProgress {
  public:
    CheckProgress(bool quiet, std::size_t total) : quiet_(quiet), total_(total) {}
    ~CheckProgress() {
        if (shown_)
            say(stderr, "\rqjulia: checked the scenes of {} frames in {:.1f} s\n", total_,
                secondsSince(start_));
    }
    void step() {
        if (quiet_ || (++done_ & 1023) != 0 || secondsSince(last_) < 1) return;
        last_ = Clock::now();
        shown_ = true;
        say(stderr, "\rqjulia: checking the frames' scenes: {} of {}", done_, total_);
    }

  private:
    bool quiet_, shown_ = false;
    std::size_t total_, done_ = 0;
    Clock::time_point start_ = Clock::now(), last_ = Clock::now();
};

}  // namespace

Plan makePlan(const AnimateArgs& args) {
    Plan plan;
    std::vector<scene::Override> sets;
    for (const std::string& s : args.sets) sets.push_back({s});
    // Size overrides go in as scene values, so the frames' scene hash records them.
    if (args.width > 0) sets.push_back({fmt::format("image.width={}", args.width)});
    if (args.height > 0) sets.push_back({fmt::format("image.height={}", args.height)});
    if (args.samples > 0) sets.push_back({fmt::format("image.samples={}", args.samples)});
    // A spot check of the whole sequence here (every item of a short one); below, every item
    // this run renders. A million-frame sequence checked whole took a minute before each shard,
    // and --status, which renders nothing, checked it all too.
    constexpr int kSpotChecks = 64;
    plan.sequence = scene::loadSequence(args.scenePath, sets, kSpotChecks);
    const int count = plan.sequence.count();
    const Scene first = scene::sceneFor(plan.sequence, 0);
    plan.pattern.emplace(args.output.empty() ? first.output.path : args.output);
    (void)io::formatForPath(plan.pattern->pattern());
    if (!args.contactSheet.empty()) (void)io::formatForPath(args.contactSheet);

    // An empty --frames is a mistake, not "every frame".
    const anim::FrameRange range = !args.framesGiven ? anim::FrameRange{0, count - 1, 1}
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
    const int threads = workerThreads(args.threads);
    CheckProgress progress(args.quiet || args.status, plan.items.size());
    for (int item : args.status ? std::vector<int>{} : plan.items) {
        progress.step();
        const Scene scene = scene::sceneFor(plan.sequence, item);
        (void)prepareFractal(scene.fractal.params);
        io::checkImageSize(plan.pattern->pattern(), scene.image.width, scene.image.height);
        io::checkBitDepth(plan.pattern->pattern(), scene.output.bitDepth);
        render::RenderOptions options;
        options.sceneAovs = io::holdsAovs(io::formatForPath(plan.pattern->pattern()));
        const double planned = plannedBytes(scene, options, scene.image.width, scene.image.height,
                                            3, {plan.pattern->pattern()}, threads);
        if (planned > double(limit))
            throw qjulia::UsageError(fmt::format(
                "frame {} ({}x{}) needs about {} of memory, over the memory limit of {}; raise "
                "--memory-limit or render it as a still, which streams",
                item, scene.image.width, scene.image.height, formatBytes(planned),
                formatBytes(double(limit))));
    }
    return plan;
}

FrameState inspectItem(const Plan& plan, int item, std::string* why) {
    const std::string path = plan.pattern->pathFor(plan.sequence.indices(item));
    std::error_code error;
    if (!std::filesystem::exists(path, error)) return FrameState::Missing;
    // A FIFO or a device under a frame's name (or a link to one) is no finished frame, and
    // reading it could block forever: stale, without opening it.
    if (!std::filesystem::is_regular_file(path, error)) {
        if (why) *why = "not a regular file";
        return FrameState::Stale;
    }
    const io::ImageStamp stamp = io::inspectImage(path);
    const std::string hash = io::hashText(scene::sceneFor(plan.sequence, item).renderedText);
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

}  // namespace qjulia::cmd
