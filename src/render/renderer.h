// src/render/renderer.h: a Scene becomes linear RGBA and AOV buffers.
//
// The image is split into 32x32 tiles spread over threads with tbb::parallel_for. Each pixel's
// result depends only on the scene and the pixel (samples are jittered by a hash of the seed and
// the pixel), so images are bit-identical for any thread count.
#pragma once

#include <qjulia/kernels.h>
#include <qjulia/scene.h>

#include <functional>
#include <string>
#include <vector>

namespace qjulia::render {

// A sub-rectangle of the image, [x0, x1) x [y0, y1).
struct Crop {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
};

struct RenderOptions {
    Kernel kernel = Kernel::automatic();
    Crop crop;  // empty (the default) means the whole image
    // Fill every AOV buffer, not only those the scene's [output] aovs name.
    bool allAovs = false;
    // Called after each tile with (tiles done, tiles in all), from any thread.
    std::function<void(int, int)> progress;
};

// Channel-interleaved float buffers over the crop. AOV buffers that were not asked for are
// empty.
struct Framebuffer {
    int width = 0, height = 0;
    std::vector<float> rgba;        // 4 per pixel, linear
    std::vector<float> depth;       // Z: distance along the ray; +inf for misses
    std::vector<float> normal;      // 3 per pixel, world space
    std::vector<float> position;    // 3 per pixel, world space
    std::vector<float> id;          // 0 background, 1 fractal
    std::vector<float> iterations;  // smooth iteration count at the hit
    std::vector<float> steps;       // march steps of the pixel's first sample
};

struct RenderStats {
    double seconds = 0;
    KernelStats kernel;
    std::string kernelName;
};

// The scene's fractal narrowed to float, the precision the renderer marches in.
PreparedFractal<float> prepareFloatFractal(const FractalParams<double>& params);

Framebuffer renderScene(const Scene& scene, const RenderOptions& options, RenderStats& stats);

}  // namespace qjulia::render
