// src/cmd/animate_plan.h: what a `qjulia animate` run renders, checked before any frame is.
#pragma once

#include <qjulia/kernels.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "src/anim/frames.h"
#include "src/cmd/commands.h"
#include "src/scene/sequence_loader.h"

namespace qjulia::cmd {

using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start);
// CPU seconds of the calling thread: what batch work takes from the render, which a busy
// machine's wall times blur (they include waiting for a core).
double threadCpuSeconds();
std::string hostName();
// "0-3, 7, 9-11"
std::string compressRanges(const std::vector<int>& items);

// Everything a run needs, checked before any frame is rendered.
struct Plan {
    scene::Sequence sequence;
    std::optional<anim::OutputPattern> pattern;
    std::vector<int> range;  // every item of --frames
    anim::Shard shard;
    std::vector<int> items;  // this shard's share of the range
    Kernel kernel;
};

// Reads the sequence and checks every frame this run renders: its scene, its fractal's
// parameters and the memory it needs. Throws the scene reader's errors and UsageError.
Plan makePlan(const AnimateArgs& args);

enum class FrameState { Done, Missing, Stale };

// Whether item's file is finished: it exists as a regular file, reads back whole, and carries
// the item's number and the hash of the scene that would render it now. `why` says what is
// wrong with a stale one.
FrameState inspectItem(const Plan& plan, int item, std::string* why = nullptr);

// The contact sheet's columns: a sweep's last axis, else a square.
int columnsFor(const scene::Sequence& sequence, int cells);

}  // namespace qjulia::cmd
