// src/cmd/console.h: progress, summaries and messages that cannot stop a command.
//
// What qjulia tells the user goes to stdout and stderr, which may be pipes that their reader
// has closed (`qjulia render ... | head -c 5`). SIGPIPE is ignored (main.cpp), so such a write
// fails with EPIPE instead of killing the process mid-render, and say() drops the failure: the
// render carries on, and its output file is still either complete or absent.
#pragma once

#include <fmt/format.h>

#include <cstdio>
#include <string>
#include <utility>

namespace qjulia::cmd {

// Formats, then writes with stdio, ignoring a failed write: nobody is reading any more, so
// there is nothing to tell and nothing to stop for. (Not fmt::print: it reports a failed write
// by throwing.)
template <typename... Args>
void say(std::FILE* stream, fmt::format_string<Args...> format, Args&&... args) noexcept {
    try {
        const std::string text = fmt::format(format, std::forward<Args>(args)...);
        (void)std::fwrite(text.data(), 1, text.size(), stream);
    } catch (...) {
        // Out of memory for a message: drop it, as above.
    }
}

}  // namespace qjulia::cmd
