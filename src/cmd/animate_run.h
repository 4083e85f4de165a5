// src/cmd/animate_run.h: rendering a run's frames, each written in the background while the next
// renders, logged to the shared manifest, with progress, an ETA and the batch overhead.
#pragma once

#include "src/cmd/animate_plan.h"
#include "src/cmd/commands.h"

namespace qjulia::cmd {

// Renders the plan's items (skipping finished ones with --resume) and returns the exit code:
// kFailure when a frame or the manifest could not be written. Throws Interrupted when a signal
// stops it, after logging every frame that was finished.
int renderItems(const Plan& plan, const AnimateArgs& args);

}  // namespace qjulia::cmd
