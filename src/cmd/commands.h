// src/cmd/commands.h: the subcommands of the qjulia binary. Each returns the process exit code
// (0 ok, 1 render or I/O failure, 2 bad input).
#pragma once

#include <qjulia/error.h>

#include <string>
#include <vector>

namespace qjulia::cmd {

// Exit codes: kOk, kFailure, kBadInput and exitCodeFor, in qjulia/error.h.

int runInfo();

struct RenderArgs {
    std::string scenePath;
    std::string fromImage;  // instead of scenePath: the scene an EXR or PNG embeds
    std::string output;     // overrides [output] path
    std::string preview;    // a second, 8-bit image of the same render
    int width = 0, height = 0, samples = 0, threads = 0;
    std::string kernel = "auto";
    std::vector<std::string> sets;
    std::vector<int> crop;    // x0 y0 x1 y1
    std::string memoryLimit;  // e.g. 8G; default: 75% of physical memory
    bool quiet = false;
};

int runRender(const RenderArgs& args);

struct AnimateArgs {
    std::string scenePath;
    std::string output;  // the pattern; default: [output] path with _#### before the extension
    std::string frames;  // A-B[:STEP]
    bool framesGiven = false;  // --frames was on the command line, even if empty
    std::string shard;         // I/N; default: from SLURM_ARRAY_TASK_ID / JOB_COMPLETION_INDEX
    std::string contactSheet;
    std::string memoryLimit;
    int width = 0, height = 0, samples = 0, threads = 0;
    std::string kernel = "auto";
    std::vector<std::string> sets;
    bool resume = false, status = false, quiet = false;
    bool discard = false;  // render, write nothing: the pure render time, for benchmarks
};

int runAnimate(const AnimateArgs& args);

struct ExploreArgs {
    std::string scenePath;  // empty: the default scene
    std::string bind = "127.0.0.1";
    int port = 8765;  // 0: any free port
    std::string saveDir = ".";
    std::vector<std::string> allowHosts;
    int threads = 0;
};

int runExplore(const ExploreArgs& args);

}  // namespace qjulia::cmd
