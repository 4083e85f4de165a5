// src/anim/frames.h: which items a run renders, and where each one goes.
//
// Items are frames of an animation or variants of a sweep, numbered from 0. A run takes a range
// (--frames A-B[:STEP]) and a shard (--shard I/N: every item f with f mod N = I), so the shards
// of a job array are disjoint and together cover the range, whatever order they run in.
#pragma once

#include <qjulia/error.h>

#include <cstdlib>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace qjulia::anim {

struct FrameRange {
    int first = 0, last = 0, step = 1;  // inclusive
};

// "A-B[:STEP]" or "A"; the frames must lie in [0, count).
FrameRange parseFrameRange(const std::string& text, int count);

struct Shard {
    int index = 0, count = 1;
    std::string source;  // where it came from: --shard, SLURM_ARRAY_TASK_ID, ...
};

// "I/N" with 0 <= I < N.
Shard parseShard(const std::string& text);
// The shard from the environment: SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN) of
// SLURM_ARRAY_TASK_COUNT, else JOB_COMPLETION_INDEX of QJULIA_SHARD_COUNT (Kubernetes Indexed
// Jobs), else the whole run. `getenv` is a parameter for the tests.
Shard shardFromEnvironment(const char* (*getenv)(const char*) =
                               [](const char* name) -> const char* { return std::getenv(name); });

// The items of `range` that belong to `shard`, in increasing order.
std::vector<int> selectItems(const FrameRange& range, const Shard& shard);

// ---- Output names ----------------------------------------------------------------------------

// An output pattern: every run of '#' is replaced by the item's indices, each zero-padded to the
// run's length and joined by '_' (one index for a frame, one per axis for a sweep product). A
// pattern without '#' gets "_####" before its extension.
class OutputPattern {
  public:
    explicit OutputPattern(std::string pattern);
    std::string pathFor(const std::vector<int>& indices) const;
    // out/shot_####.exr -> out/shot.manifest.json: the name with the '#' run and the separators
    // before it removed.
    std::string manifestPath() const;
    const std::string& pattern() const { return pattern_; }

  private:
    std::string pattern_;
};

}  // namespace qjulia::anim
