// src/explore/stills.cpp
#include "src/explore/stills.h"

#include <qjulia/error.h>
#include <qjulia/kernels.h>

#include <chrono>
#include <memory>
#include <vector>

#include "src/io/image_writer.h"
#include "src/io/write_request.h"
#include "src/render/renderer.h"

namespace qjulia::explore {

Stills::~Stills() {
    cancelAll();
    if (worker_.joinable()) worker_.join();
}

int Stills::start(const Scene& scene, const std::string& path) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (running_)
        throw std::runtime_error("a still is already rendering; wait for it or cancel it");
    if (worker_.joinable()) worker_.join();  // the last one, finished
    auto job = std::make_shared<Job>();
    job->status.state = "rendering";
    job->start = std::chrono::steady_clock::now();
    const int id = nextId_++;
    jobs_[id] = job;
    running_ = job;
    worker_ = std::thread([this, job, scene, path] { run(job, scene, path); });
    return id;
}

void Stills::run(std::shared_ptr<Job> job, Scene scene, std::string path) {
    std::string state = "done", error;
    try {
        render::RenderOptions options;
        options.cancel = &job->cancel;
        options.sceneAovs = io::holdsAovs(io::formatForPath(path));
        options.progress = [&](int done, int total) {
            job->tilesDone = done;
            job->tiles = total;
        };
        io::WriteRequest request = io::writeRequestFor(scene);
        request.cancel = &job->cancel;
        request.metadata.renderSecondsAtCommit = true;
        request.metadata.kernel = kernelName(bestSimdKernel());
        // Band by band into the file, as qjulia render writes a still.
        io::ImageStream file(path, request, scene.image.width, scene.image.height);
        render::RenderStats stats;
        double writeSeconds = 0;
        render::renderBands(scene, options, stats, [&](util::Framebuffer& band, int y) {
            const auto start = std::chrono::steady_clock::now();
            file.write(band, y);
            writeSeconds +=
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        });
        if (job->cancel.load()) throw Interrupted();
        file.commit(stats.seconds - writeSeconds);
    } catch (const Interrupted&) {
        state = "cancelled";
    } catch (const std::exception& e) {
        state = "failed";
        error = e.what();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    job->status.state = state;
    job->status.error = error;
    if (state == "done") job->status.path = path;
    job->status.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - job->start).count();
    running_.reset();
}

bool Stills::status(int id, StillStatus& status) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end()) return false;
    status = it->second->status;
    status.tilesDone = it->second->tilesDone;
    status.tiles = it->second->tiles;
    if (status.state == "rendering")
        status.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second->start)
                .count();
    return true;
}

bool Stills::cancel(int id) {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = jobs_.find(id);
    if (it == jobs_.end()) return false;
    it->second->cancel = 1;
    return true;
}

void Stills::cancelAll() {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [id, job] : jobs_) job->cancel = 1;
}

}  // namespace qjulia::explore
