// src/cmd/commands.h: the subcommands of the qjulia binary. Each returns the process exit code
// (0 ok, 1 render or I/O failure, 2 bad input).
#pragma once

namespace qjulia::cmd {

enum ExitCode : int { kOk = 0, kFailure = 1, kBadInput = 2 };

int runInfo();

}  // namespace qjulia::cmd
