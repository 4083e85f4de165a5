// src/anim/manifest.cpp
#include "src/anim/manifest.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <qjulia/error.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "src/util/atomic_file.h"
#include "src/util/files.h"

namespace qjulia::anim {

namespace {

using nlohmann::json;

// Holds an exclusive flock on a file for its lifetime. When another process holds it, `notice`
// hears so once before the wait, which can be long on a busy farm.
class FileLock {
  public:
    FileLock(const std::string& path, const ManifestNotice& notice)
        : fd_(::open(path.c_str(), O_RDWR | O_CREAT, 0644)) {
        if (fd_ < 0) throw IoError(fmt::format("cannot open lock file {}", path));
        if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
        if (errno == EWOULDBLOCK && notice)
            notice(fmt::format("waiting for {}, which another run holds", path));
        while (::flock(fd_, LOCK_EX) != 0)
            if (errno != EINTR) throw IoError(fmt::format("cannot lock {}", path));
    }
    ~FileLock() { ::close(fd_); }  // closing releases the lock
    FileLock(const FileLock&) = delete;
    FileLock& operator=(const FileLock&) = delete;

  private:
    int fd_;
};

json toJson(const FrameRecord& r) {
    json j{{"frame", r.item},      {"status", r.status},  {"file", r.file},
           {"host", r.host},       {"shard", r.shard},    {"sceneHash", r.sceneHash},
           {"updated", r.updated}, {"seconds", r.seconds}};
    if (!r.error.empty()) j["error"] = r.error;
    return j;
}

FrameRecord fromJson(const json& j) {
    FrameRecord r;
    r.item = j.at("frame").get<int>();
    r.status = j.value("status", "");
    r.file = j.value("file", "");
    r.host = j.value("host", "");
    r.shard = j.value("shard", "");
    r.sceneHash = j.value("sceneHash", "");
    r.updated = j.value("updated", "");
    r.seconds = j.value("seconds", 0.0);
    r.error = j.value("error", "");
    return r;
}

}  // namespace

std::string utcNow() {
    const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&now, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

std::map<int, FrameRecord> readManifest(const std::string& path, std::string* damage) {
    std::map<int, FrameRecord> records;
    // No manifest yet is an empty one; anything but a file under its name is an error.
    if (const std::string why = util::whyNotARegularFile(path); why == "no such file")
        return records;
    else if (!why.empty())
        throw IoError(fmt::format("cannot read manifest {}: {}", path, why));
    std::ifstream in(path);
    if (!in) throw IoError(fmt::format("cannot read manifest {}: {}", path, std::strerror(errno)));
    try {
        const json manifest = json::parse(in);
        for (const json& frame : manifest.at("frames")) {
            FrameRecord r = fromJson(frame);
            records[r.item] = r;
        }
    } catch (const json::exception& e) {
        records.clear();  // a damaged log is rebuilt from the frames' files
        if (damage) *damage = e.what();
    }
    return records;
}

void updateManifest(const std::string& path, const ManifestInfo& info,
                    const std::vector<FrameRecord>& records, const ManifestNotice& notice) {
    FileLock lock(path + ".lock", notice);
    std::string damage;
    std::map<int, FrameRecord> merged = readManifest(path, &damage);
    if (!damage.empty()) {
        // Kept beside the new one, for whoever wants to see what was in it.
        std::string stamp = utcNow();
        std::replace(stamp.begin(), stamp.end(), ':', '-');
        const std::string kept = path + ".damaged-" + stamp;
        std::error_code error;
        std::filesystem::rename(path, kept, error);
        if (notice)
            notice(error ? fmt::format("{} cannot be read ({}), and is rebuilt", path, damage)
                         : fmt::format("{} cannot be read ({}): kept as {}, and rebuilt", path,
                                       damage, kept));
    }
    for (const FrameRecord& r : records) merged[r.item] = r;

    json frames = json::array();
    for (const auto& [item, record] : merged) frames.push_back(toJson(record));
    const json manifest{{"scene", info.scene},
                        {"pattern", info.pattern},
                        {"count", info.count},
                        {"frames", frames}};

    util::writeFileAtomically(path, manifest.dump(1) + "\n");
}

}  // namespace qjulia::anim
