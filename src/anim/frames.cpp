// src/anim/frames.cpp
#include "src/anim/frames.h"

#include <fmt/format.h>

#include <charconv>
#include <filesystem>

namespace qjulia::anim {

namespace {

std::optional<int> toInt(const std::string& text) {
    int value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, error] = std::from_chars(text.data(), end, value);
    if (error != std::errc() || ptr != end || text.empty()) return std::nullopt;
    return value;
}

}  // namespace

// ---- Ranges and shards -----------------------------------------------------------------------

FrameRange parseFrameRange(const std::string& text, int count) {
    const std::string usage =
        fmt::format("--frames {}: expected A, A-B or A-B:STEP with 0 <= A <= B < {}", text, count);
    FrameRange range;
    std::string span = text;
    if (const std::size_t colon = text.find(':'); colon != std::string::npos) {
        const auto step = toInt(text.substr(colon + 1));
        if (!step || *step < 1) throw UsageError(usage + " and STEP >= 1");
        range.step = *step;
        span = text.substr(0, colon);
    }
    const std::size_t dash = span.find('-');
    const auto first = toInt(span.substr(0, dash));
    const auto last = dash == std::string::npos ? first : toInt(span.substr(dash + 1));
    if (!first || !last || *first < 0 || *first > *last || *last >= count) throw UsageError(usage);
    range.first = *first;
    range.last = *last;
    return range;
}

Shard parseShard(const std::string& text) {
    const std::size_t slash = text.find('/');
    const auto index = toInt(text.substr(0, slash));
    const int count = slash == std::string::npos ? 0 : toInt(text.substr(slash + 1)).value_or(0);
    if (!index || count < 1 || *index < 0 || *index >= count)
        throw UsageError(fmt::format("--shard {}: expected I/N with 0 <= I < N", text));
    return {*index, count, "--shard"};
}

Shard shardFromEnvironment(const char* (*getenv)(const char*)) {
    auto read = [&](const char* name) -> std::optional<int> {
        const char* value = getenv(name);
        if (!value) return std::nullopt;
        const auto n = toInt(value);
        if (!n) throw UsageError(fmt::format("{}={}: not an integer", name, value));
        return n;
    };
    auto make = [](int index, int count, const std::string& source) {
        if (count < 1 || index < 0 || index >= count)
            throw UsageError(
                fmt::format("{} gives shard {} of {}: out of range", source, index, count));
        return Shard{index, count, source};
    };
    if (const auto id = read("SLURM_ARRAY_TASK_ID")) {
        const auto count = read("SLURM_ARRAY_TASK_COUNT");
        if (!count)
            throw UsageError("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
        // --array=1-8 numbers tasks from 1: the shard is the task's place in the array.
        return make(*id - read("SLURM_ARRAY_TASK_MIN").value_or(0), *count, "SLURM_ARRAY_TASK_ID");
    }
    if (const auto index = read("JOB_COMPLETION_INDEX")) {
        const auto count = read("QJULIA_SHARD_COUNT");
        if (!count)
            throw UsageError(
                "JOB_COMPLETION_INDEX is set: set QJULIA_SHARD_COUNT to the Job's completions");
        return make(*index, *count, "JOB_COMPLETION_INDEX");
    }
    return {0, 1, "none"};
}

std::vector<int> selectItems(const FrameRange& range, const Shard& shard) {
    std::vector<int> items;
    for (int f = range.first; f <= range.last; f += range.step)
        if (f % shard.count == shard.index) items.push_back(f);
    return items;
}

// ---- Output names ----------------------------------------------------------------------------

OutputPattern::OutputPattern(std::string pattern) : pattern_(std::move(pattern)) {
    const std::filesystem::path path(pattern_);
    if (path.filename().string().find('#') == std::string::npos) {
        const std::filesystem::path stem = path.parent_path() / path.stem();
        pattern_ = stem.string() + "_####" + path.extension().string();
    }
    if (std::filesystem::path(pattern_).parent_path().string().find('#') != std::string::npos)
        throw UsageError(
            fmt::format("output pattern {}: put the #### in the file name, not in a "
                        "directory",
                        pattern_));
}

std::string OutputPattern::pathFor(const std::vector<int>& indices) const {
    std::string out;
    for (std::size_t i = 0; i < pattern_.size();) {
        if (pattern_[i] != '#') {
            out += pattern_[i++];
            continue;
        }
        std::size_t width = 0;
        while (i < pattern_.size() && pattern_[i] == '#') ++width, ++i;
        for (std::size_t k = 0; k < indices.size(); ++k)
            out += fmt::format("{}{:0{}d}", k ? "_" : "", indices[k], width);
    }
    return out;
}

std::string OutputPattern::manifestPath() const {
    const std::filesystem::path path(pattern_);
    std::string name = path.filename().string();
    name = name.substr(0, name.find('#'));
    while (!name.empty() && (name.back() == '_' || name.back() == '-' || name.back() == '.'))
        name.pop_back();
    if (name.empty()) name = "frames";
    return (path.parent_path() / (name + ".manifest.json")).string();
}

}  // namespace qjulia::anim
