// src/cmd/console.h: progress, summaries and messages that cannot stop a command.
//
// What qjulia tells the user goes to stdout and stderr, which may be pipes that their reader
// has closed (`qjulia render ... | head -c 5`). SIGPIPE is ignored (main.cpp), so such a write
// fails with EPIPE instead of killing the process mid-render, and say() drops the failure: the
// render carries on, and its output file is still either complete or absent.
#pragma once

#include <fmt/format.h>

#include <cstdio>
#include <utility>

namespace qjulia::cmd {

template <typename... Args>
void say(std::FILE* stream, fmt::format_string<Args...> format, Args&&... args) noexcept {
    try {
        fmt::print(stream, format, std::forward<Args>(args)...);
    } catch (...) {
        // Nobody is reading any more: nothing to tell, and nothing to stop for.
    }
}

}  // namespace qjulia::cmd
