// tests/render_support.h: one call that renders a scene the way the tests want it.
#pragma once

#include <oneapi/tbb/global_control.h>

#include <optional>

#include "src/render/renderer.h"

namespace qjulia::testing {

struct TestRender {
    int threads = 2;  // 0: TBB's default, every core
    Kernel kernel = Kernel::automatic();
    bool allAovs = true;
    bool fractalThroughEmbree = false;
};

// The whole image in one framebuffer, on `threads` threads.
inline render::Framebuffer renderForTest(const Scene& scene, const TestRender& how = {}) {
    std::optional<tbb::global_control> limit;
    if (how.threads > 0)
        limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(how.threads));
    render::RenderOptions options;
    options.kernel = how.kernel;
    options.allAovs = how.allAovs;
    options.fractalThroughEmbree = how.fractalThroughEmbree;
    render::RenderStats stats;
    return render::renderScene(scene, options, stats);
}

}  // namespace qjulia::testing
