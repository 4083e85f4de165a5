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

// ---- The registry of temporary files -------------------------------------------------------

namespace {

// A fixed table a signal handler can read without allocating or locking: each slot is free,
// being filled, or holds the path of a temporary file that may exist. More files at once than
// slots are still written atomically; only a second signal could then leave one behind.
constexpr int kSlots = 64;
enum SlotState : int { kFree = 0, kFilling = 1, kLive = 2 };
struct Slot {
    std::atomic<int> state{kFree};
    char path[4096] = {};
};
// Constant-initialised, so zero pages of .bss until a file is written: a constructor at start-up
// wrote every slot's state and faulted in 64 pages before main.
constinit Slot slots[kSlots];
static_assert(std::atomic<int>::is_always_lock_free, "read from a signal handler");

int registerTemporary(const std::string& path) {
    if (path.size() >= sizeof slots[0].path) return -1;
    for (int i = 0; i < kSlots; ++i) {
        int expected = kFree;
        if (!slots[i].state.compare_exchange_strong(expected, kFilling)) continue;
        std::memcpy(slots[i].path, path.c_str(), path.size() + 1);
        slots[i].state.store(kLive, std::memory_order_release);
        return i;
    }
    return -1;
}

void unregisterTemporary(int slot) {
    if (slot >= 0) slots[slot].state.store(kFree, std::memory_order_release);
}

}  // namespace

void removeTemporaryFilesNow() noexcept {
    for (Slot& slot : slots)
        if (slot.state.load(std::memory_order_acquire) == kLive) ::unlink(slot.path);
}

// ---- Atomic files --------------------------------------------------------------------------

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
    : path_(std::move(path)),
      temporary_(temporaryPathFor(path_)),
      slot_(registerTemporary(temporary_)) {}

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
    unregisterTemporary(slot_);
    slot_ = -1;
}

void AtomicFile::abandon() {
    std::error_code ignored;
    std::filesystem::remove(temporary_, ignored);
    done_ = true;
    unregisterTemporary(slot_);
    slot_ = -1;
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
