// src/anim/manifest.h: the JSON record of a sequence's frames, shared by every shard.
//
// out/shot.manifest.json holds one record per frame: status, file, time, host, shard, scene hash.
// Shards on many hosts update it at once, so every update takes an exclusive flock on a lock file
// beside it, re-reads it, merges its own records in and renames a new version into place: a
// reader always sees a whole manifest, and no writer's records are lost. The frames' files stay
// the ground truth (--resume and --status read them); the manifest is the farm's log.
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace qjulia::anim {

struct FrameRecord {
    int item = 0;
    std::string status;  // queued (by a run that has not finished it), done, failed
    std::string file;
    std::string host;
    std::string shard;  // "I/N"
    std::string sceneHash;
    std::string updated;  // UTC, ISO 8601
    double seconds = 0;   // render and write time
    std::string error;    // for failed
};

struct ManifestInfo {
    std::string scene;    // the scene file
    std::string pattern;  // the output pattern
    int count = 0;        // frames or variants in the sequence
};

// Told what the user should know of an update: that it waits for another run's lock, or that a
// damaged manifest was set aside.
using ManifestNotice = std::function<void(const std::string&)>;

// Merges `records` (replacing any earlier record of the same item). A manifest that cannot be
// parsed is kept beside the new one as PATH.damaged-TIME. Throws IoError when the directory
// cannot be written.
void updateManifest(const std::string& path, const ManifestInfo& info,
                    const std::vector<FrameRecord>& records, const ManifestNotice& notice = {});

// Every record, by item; empty when there is no manifest, or when it cannot be parsed, and then
// `damage` (when given) says why. Throws IoError when something other than a file has its name.
std::map<int, FrameRecord> readManifest(const std::string& path, std::string* damage = nullptr);

// "2026-12-12T10:22:43Z"
std::string utcNow();

}  // namespace qjulia::anim
