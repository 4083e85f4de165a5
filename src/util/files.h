// src/util/files.h: why a path the user named cannot be read as a file, in words.
#pragma once

#include <filesystem>
#include <string>
#include <system_error>

namespace qjulia::util {

// Empty when `path` is a regular file (after its links); otherwise why not: "no such file",
// "a directory", "not a regular file" (a FIFO, a device), or the system's own reason, such as
// "Too many levels of symbolic links" for a link loop.
inline std::string whyNotARegularFile(const std::string& path) {
    std::error_code error;
    const std::filesystem::file_status status = std::filesystem::status(path, error);
    if (error && error != std::errc::no_such_file_or_directory) return error.message();
    switch (status.type()) {
        case std::filesystem::file_type::regular:
            return "";
        case std::filesystem::file_type::not_found:
            return "no such file";
        case std::filesystem::file_type::directory:
            return "a directory";
        default:
            return "not a regular file";
    }
}

}  // namespace qjulia::util
