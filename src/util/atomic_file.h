// src/util/atomic_file.h: files that appear under their final name only when complete.
//
// Every file qjulia writes (images, previews, contact sheets, the farm's manifest) grows under a
// temporary name in the same directory and is renamed into place when whole, so a failure or an
// interruption never leaves a partial file under the final name and never replaces the user's
// file with a broken one. rename(2) within one directory is atomic on POSIX file systems, NFS
// included, which is where a farm's shards write.
#pragma once

#include <string>
#include <string_view>

namespace qjulia::util {

// `.name.tmp-HOST-PID-N.ext` beside `path`: unique across the hosts of a farm writing to one
// shared folder and across the threads of a process. The extension stays, since image libraries
// pick the format by it; the leading dot keeps it out of globs such as frame_*.exr.
std::string temporaryPathFor(const std::string& path);

// One file being written: the writer writes temporaryPath(), then commit() renames it to path().
// Destroyed without commit() (an error, an interruption), it removes the temporary file.
class AtomicFile {
  public:
    explicit AtomicFile(std::string path);
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    const std::string& path() const { return path_; }
    const std::string& temporaryPath() const { return temporary_; }

    // Renames the temporary file into place. Throws IoError naming path() when it cannot.
    void commit();
    // Removes the temporary file, if there is one; the final name is left as it was.
    void abandon();

  private:
    std::string path_, temporary_;
    bool done_ = false;
    int slot_ = -1;  // in the registry removeTemporaryFilesNow reads, or -1
};

// Removes every AtomicFile's temporary file that is being written now. Async-signal-safe: for a
// signal handler that must end the process at once (a second SIGINT), so that even then no
// temporary file is left behind.
void removeTemporaryFilesNow() noexcept;

// `contents` as the whole of `path`, atomically. Throws IoError naming `path` and the reason.
void writeFileAtomically(const std::string& path, std::string_view contents);

}  // namespace qjulia::util
