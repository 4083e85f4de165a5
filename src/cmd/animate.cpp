// src/cmd/animate.cpp: `qjulia animate`: a sequence of frames or sweep variants, resumable and
// sharded across a job array: --status, the run itself (animate_run.cpp) and the contact sheet.
#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>

#include <map>
#include <optional>

#include "src/anim/contact_sheet.h"
#include "src/anim/manifest.h"
#include "src/cmd/animate_plan.h"
#include "src/cmd/animate_run.h"
#include "src/cmd/commands.h"
#include "src/cmd/console.h"
#include "src/cmd/input_errors.h"
#include "src/cmd/signals.h"

namespace qjulia::cmd {

namespace {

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
                say(stdout, "stale  {}: {}\n", plan.pattern->pathFor(plan.sequence.indices(item)),
                    why);
                break;
        }
    }
    std::string damage;
    const std::map<int, anim::FrameRecord> log =
        anim::readManifest(plan.pattern->manifestPath(), &damage);
    if (!damage.empty())
        say(stderr, "qjulia: warning: {} cannot be read ({}); the frames' files say the rest\n",
            plan.pattern->manifestPath(), damage);
    std::vector<std::string> inFlight;
    for (int item : missing)
        if (auto it = log.find(item); it != log.end() && it->second.status == "queued")
            inFlight.push_back(
                fmt::format("{} ({} shard {})", item, it->second.host, it->second.shard));
    say(stdout, "{}: {} of {} done\n", plan.pattern->pattern(), done.size(), plan.range.size());
    if (!done.empty()) say(stdout, "done:    {}\n", compressRanges(done));
    if (!missing.empty()) say(stdout, "missing: {}\n", compressRanges(missing));
    if (!stale.empty()) say(stdout, "stale:   {}\n", compressRanges(stale));
    if (!inFlight.empty())
        say(stdout, "queued by a run that has not finished them (manifest): {}\n",
            fmt::join(inFlight, ", "));
    return missing.empty() && stale.empty() ? kOk : kFailure;
}

// ---- The contact sheet -----------------------------------------------------------------------

int assembleSheet(const Plan& plan, const AnimateArgs& args) {
    std::vector<anim::SheetCell> cells;
    std::vector<int> unfinished;
    for (int item : plan.range) {
        if (inspectItem(plan, item) != FrameState::Done) unfinished.push_back(item);
        cells.push_back(
            {plan.pattern->pathFor(plan.sequence.indices(item)), plan.sequence.label(item)});
    }
    if (!unfinished.empty()) {
        say(stderr,
            "qjulia: error: contact sheet {}: {} not finished yet ({}); run again with "
            "--resume once every shard is done\n",
            args.contactSheet, unfinished.size(), compressRanges(unfinished));
        return kFailure;
    }
    const double exposure = scene::sceneFor(plan.sequence, plan.range.front()).render.exposure;
    anim::writeContactSheet(args.contactSheet, cells, columnsFor(plan.sequence, int(cells.size())),
                            exposure);
    if (!args.quiet) say(stderr, "qjulia: contact sheet {}\n", args.contactSheet);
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
        say(stderr, "\nqjulia: interrupted; --resume carries on from here\n");
        return exitCodeForSignal();
    } catch (const std::runtime_error& e) {  // manifest or contact sheet I/O
        say(stderr, "qjulia: error: {}\n", e.what());
        return kFailure;
    }
}

}  // namespace qjulia::cmd
