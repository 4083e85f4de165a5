// src/util/atomic_file.cpp: temporary names, the rename into place, and clean-up.
#include "src/util/atomic_file.h"

#include <fmt/format.h>
#include <qjulia/error.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace qjulia::util {

std::string temporaryPathFor(const std::string& path) {
    static std::atomic<unsigned> counter{0};
    char host[64] = {};
    if (::gethostname(host, sizeof host - 1) != 0) std::strcpy(host, "host");
    const std::filesystem::path target(path);
    const std::string name = fmt::format(".{}.tmp-{}-{}-{}{}", target.stem().string(), host,
                                         ::getpid(), counter++, target.extension().string());
    return (target.parent_path() / name).string();
}

AtomicFile::AtomicFile(std::string path)
    : path_(std::move(path)), temporary_(temporaryPathFor(path_)) {}

AtomicFile::~AtomicFile() {
    if (!done_) abandon();
}

void AtomicFile::commit() {
    std::error_code error;
    std::filesystem::rename(temporary_, path_, error);
    if (error) {
        abandon();
        throw IoError(fmt::format("cannot write {}: {}", path_, error.message()));
    }
    done_ = true;
}

void AtomicFile::abandon() {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    done_ = true;
}

void writeFileAtomically(const std::string& path, std::string_view contents) {
    AtomicFile file(path);
    std::FILE* out = std::fopen(file.temporaryPath().c_str(), "wb");
    if (!out) throw IoError(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
    const bool written = std::fwrite(contents.data(), 1, contents.size(), out) == contents.size();
    const int writeErrno = errno;
    // fclose flushes: a full disk shows up here as often as in fwrite.
    if (std::fclose(out) != 0 || !written)
        throw IoError(
            fmt::format("cannot write {}: {}", path, std::strerror(written ? errno : writeErrno)));
    file.commit();
}

}  // namespace qjulia::util
