// src/cmd/signals.h: SIGINT and SIGTERM stop a render cleanly.
//
// The first signal sets a flag that the render workers poll (RenderOptions::cancel): they stop
// within a tile's sample pass, the temporary output file is removed, and the command exits with
// 128 + the signal number (130 for SIGINT, 143 for SIGTERM). A second signal exits at once.
#pragma once

#include <atomic>

namespace qjulia::cmd {

// Installs the handlers (once) and returns the flag: 0, or the number of the signal received.
const std::atomic<int>& installStopSignals();

// 128 + the signal received.
int exitCodeForSignal();

}  // namespace qjulia::cmd
