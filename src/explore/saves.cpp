// src/explore/saves.cpp
#include "src/explore/saves.h"

#include <fmt/format.h>
#include <qjulia/error.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "src/util/atomic_file.h"

namespace qjulia::explore {

std::string sanitizedStem(const std::string& requested, const std::string& extension) {
    std::string name = requested;
    if (name.size() > extension.size() &&
        name.compare(name.size() - extension.size(), extension.size(), extension) == 0)
        name.resize(name.size() - extension.size());
    std::string stem;
    for (char c : name) {
        const bool kept = std::isalnum((unsigned char)c) || c == '-' || c == '_' || c == '.';
        if (kept)
            stem += c;
        else if (!stem.empty() && stem.back() != '-')
            stem += '-';
    }
    while (!stem.empty() && (stem.front() == '.' || stem.front() == '-')) stem.erase(0, 1);
    if (stem.size() > 64) stem.resize(64);
    while (!stem.empty() && (stem.back() == '.' || stem.back() == '-')) stem.pop_back();
    return stem.empty() ? "view" : stem;
}

std::string freshPath(const std::string& folder, const std::string& stem,
                      const std::string& extension) {
    const std::filesystem::path directory(folder);
    std::error_code error;
    for (int n = 1;; ++n) {
        const std::string name =
            n == 1 ? stem + extension : fmt::format("{}-{}{}", stem, n, extension);
        const std::filesystem::path path = directory / name;
        if (!std::filesystem::exists(std::filesystem::symlink_status(path, error)))
            return path.string();
    }
}

std::string saveText(const std::string& folder, const std::string& requested,
                     const std::string& extension, const std::string& text) {
    const std::string path = freshPath(folder, sanitizedStem(requested, extension), extension);
    util::AtomicFile file(path);
    {
        std::ofstream out(file.temporaryPath(), std::ios::binary);
        out << text;
        out.close();
        if (!out) throw IoError(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
    }
    file.commit();
    return path;
}

}  // namespace qjulia::explore
