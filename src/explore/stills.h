// src/explore/stills.h: full-quality stills the page asks for, rendered in the background.
//
// The page's "Render" button: the view at its full size and samples, written into the save
// folder (a temporary name, then renamed, as `qjulia render` writes), while the page polls the
// job's progress. One still renders at a time; the server's previews go on beside it.
#pragma once

#include <qjulia/scene.h>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace qjulia::explore {

struct StillStatus {
    std::string state;  // "rendering", "done", "failed" or "cancelled"
    int tilesDone = 0, tiles = 0;
    double seconds = 0;
    std::string path;   // the file, once done
    std::string error;  // when failed
};

class Stills {
  public:
    ~Stills();  // cancels and waits for the one rendering

    // Starts rendering `scene` to `path` and returns the job's id; throws std::runtime_error
    // when a still is already rendering.
    int start(const Scene& scene, const std::string& path);
    // false when there is no such job.
    bool status(int id, StillStatus& status);
    bool cancel(int id);
    void cancelAll();

  private:
    struct Job {
        StillStatus status;
        std::atomic<int> cancel{0};
        std::atomic<int> tilesDone{0}, tiles{0};
        std::chrono::steady_clock::time_point start;
    };
    void run(std::shared_ptr<Job> job, Scene scene, std::string path);

    std::mutex mutex_;
    std::map<int, std::shared_ptr<Job>> jobs_;
    std::shared_ptr<Job> running_;
    std::thread worker_;
    int nextId_ = 1;
};

}  // namespace qjulia::explore
