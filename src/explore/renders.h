// src/explore/renders.h: the server's renders: a scene to a PNG, superseded by newer views.
//
// While the user drags, the page asks for frame after frame of one view (its `view` id). A new
// frame makes the one still rendering stale: it is cancelled, and stops within a tile's sample
// pass (RenderOptions::cancel), so the cores go to the frame the user will see. Different views
// (other tabs, other clients) render side by side.
#pragma once

#include <qjulia/scene.h>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

namespace qjulia::explore {

struct RenderedImage {
    std::string png;
    double renderSeconds = 0;  // the whole render, set-up included
    double setupSeconds = 0;   // fractals prepared, Embree's scene built
    double encodeSeconds = 0;  // the PNG
    std::string kernel;
};

class Renders {
  public:
    // `scene` as `qjulia render` writes it to a PNG (the same pixels). `view` names the stream
    // of frames it belongs to (empty: none). Throws Interrupted when a newer frame of the same
    // view or cancelAll() cancels it.
    RenderedImage render(const Scene& scene, const std::string& view);

    // Cancels every render in flight and every later one: the server is stopping.
    void cancelAll();

  private:
    using Flag = std::shared_ptr<std::atomic<int>>;
    Flag begin(const std::string& view);
    void end(const std::string& view, const Flag& flag);

    std::mutex mutex_;
    std::map<std::string, Flag> latestOfView_;
    std::set<Flag> running_;
    bool stopped_ = false;
};

}  // namespace qjulia::explore
