// src/cmd/explore.cpp: `qjulia explore`: the page's server, until SIGINT or SIGTERM.
#include <oneapi/tbb/global_control.h>

#include <chrono>
#include <optional>
#include <thread>

#include "src/cmd/commands.h"
#include "src/cmd/console.h"
#include "src/cmd/input_errors.h"
#include "src/cmd/signals.h"
#include "src/explore/server.h"

namespace qjulia::cmd {

int runExplore(const ExploreArgs& args) {
    explore::ServerOptions options;
    options.scenePath = args.scenePath;
    options.bind = args.bind;
    options.port = args.port;
    options.saveDir = args.saveDir;
    options.allowHosts = args.allowHosts;
    std::optional<explore::Server> server;
    const int input = readInput(args.scenePath, [&] { server.emplace(options); });
    if (input != kOk) return input;
    try {
        server->bind();
    } catch (const IoError& e) {
        say(stderr, "qjulia: error: {}\n", e.what());
        return kFailure;
    }
    std::optional<tbb::global_control> threads;
    if (args.threads > 0)
        threads.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(args.threads));
    const std::atomic<int>& stopSignal = installStopSignals();
    // The URL alone on stdout, for scripts and for the user to open; notes go to stderr.
    say(stdout, "{}\n", server->url());
    std::fflush(stdout);
    say(stderr, "qjulia: exploring {}; saving into {}; Ctrl-C stops\n",
        args.scenePath.empty() ? "the default scene" : args.scenePath, args.saveDir);
    std::thread serving([&] { server->run(); });
    while (stopSignal.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    server->stop();
    serving.join();
    say(stderr, "qjulia: explore stopped\n");
    return kOk;
}

}  // namespace qjulia::cmd
