// src/cmd/signals.cpp: the stop flag, and the second signal's immediate exit.
#include "src/cmd/signals.h"

#include <signal.h>
#include <unistd.h>

#include "src/util/atomic_file.h"

namespace qjulia::cmd {

namespace {

std::atomic<int> received{0};
static_assert(std::atomic<int>::is_always_lock_free, "the flag is set from a signal handler");

void onSignal(int signal) {
    if (received.exchange(signal) == 0) return;  // the first: the workers stop within a pass
    // The second one: stop now, but leave no temporary file behind.
    util::removeTemporaryFilesNow();
    _exit(128 + signal);
}

}  // namespace

const std::atomic<int>& installStopSignals() {
    static const bool installed = [] {
        struct sigaction action = {};
        action.sa_handler = onSignal;
        sigemptyset(&action.sa_mask);
        sigaction(SIGINT, &action, nullptr);
        sigaction(SIGTERM, &action, nullptr);
        return true;
    }();
    (void)installed;
    return received;
}

int exitCodeForSignal() { return 128 + received.load(); }

}  // namespace qjulia::cmd
