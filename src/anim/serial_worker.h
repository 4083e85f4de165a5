// src/anim/serial_worker.h: one background thread running tasks in order.
//
// `animate` writes frame f (EXR encoding, the manifest) here while frame f+1 renders, so file
// output stays off the critical path of a sequence. Tasks catch their own errors.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace qjulia::anim {

class SerialWorker {
  public:
    SerialWorker() : thread_([this] { run(); }) {}
    ~SerialWorker() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stopping_ = true;
        }
        changed_.notify_all();
        thread_.join();  // runs whatever is still queued first
    }
    SerialWorker(const SerialWorker&) = delete;
    SerialWorker& operator=(const SerialWorker&) = delete;

    void submit(std::function<void()> task) {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            tasks_.push_back(std::move(task));
            ++unfinished_;
        }
        changed_.notify_all();
    }

    // Blocks until at most `count` submitted tasks are unfinished (queued or running).
    void waitUntilAtMost(std::size_t count) {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return unfinished_ <= count; });
    }
    void drain() { waitUntilAtMost(0); }

  private:
    void run() {
        std::unique_lock<std::mutex> lock(mutex_);
        for (;;) {
            changed_.wait(lock, [&] { return stopping_ || !tasks_.empty(); });
            if (tasks_.empty()) return;  // stopping, and nothing left
            std::function<void()> task = std::move(tasks_.front());
            tasks_.pop_front();
            lock.unlock();
            task();
            lock.lock();
            --unfinished_;
            changed_.notify_all();
        }
    }

    std::mutex mutex_;
    std::condition_variable changed_;
    std::deque<std::function<void()>> tasks_;
    std::size_t unfinished_ = 0;
    bool stopping_ = false;
    std::thread thread_;  // last: it starts once the members above exist
};

}  // namespace qjulia::anim
