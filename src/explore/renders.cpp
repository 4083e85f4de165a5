// src/explore/renders.cpp
#include "src/explore/renders.h"

#include <qjulia/error.h>
#include <qjulia/kernels.h>

#include <chrono>

#include "src/io/image_writer.h"
#include "src/io/write_request.h"
#include "src/render/renderer.h"

namespace qjulia::explore {

Renders::Flag Renders::begin(const std::string& view) {
    auto flag = std::make_shared<std::atomic<int>>(0);
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_) flag->store(1);
    if (!view.empty()) {
        auto [it, inserted] = latestOfView_.try_emplace(view, flag);
        if (!inserted) {
            it->second->store(1);  // the stale frame stops within a sample pass
            it->second = flag;
        }
    }
    running_.insert(flag);
    return flag;
}

void Renders::end(const std::string& view, const Flag& flag) {
    std::lock_guard<std::mutex> lock(mutex_);
    running_.erase(flag);
    if (auto it = latestOfView_.find(view); it != latestOfView_.end() && it->second == flag)
        latestOfView_.erase(it);
}

void Renders::cancelAll() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    for (const Flag& flag : running_) flag->store(1);
}

RenderedImage Renders::render(const Scene& scene, const std::string& view) {
    const Flag flag = begin(view);
    struct EndGuard {
        Renders* renders;
        const std::string& view;
        const Flag& flag;
        ~EndGuard() { renders->end(view, flag); }
    } endGuard{this, view, flag};
    if (flag->load()) throw Interrupted();

    render::RenderOptions options;
    options.cancel = flag.get();
    options.sceneAovs = false;  // the view is a PNG
    render::RenderStats stats;
    util::Framebuffer framebuffer = render::renderScene(scene, options, stats);
    if (flag->load()) throw Interrupted();

    RenderedImage image;
    image.renderSeconds = stats.seconds;
    image.setupSeconds = stats.setupSeconds;
    image.kernel = stats.kernelName;
    const auto encodeStart = std::chrono::steady_clock::now();
    io::WriteRequest request = io::writeRequestFor(scene);
    request.framebuffer = &framebuffer;
    request.metadata.kernel = stats.kernelName;
    image.png = io::encodePng(request);
    image.encodeSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - encodeStart).count();
    return image;
}

}  // namespace qjulia::explore
