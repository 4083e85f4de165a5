// src/render/renderer.h: a Scene becomes linear RGBA and AOV buffers.
//
// The image is split into square tiles (tileSize) spread over threads with tbb::parallel_for. Each
// pixel's result depends only on the scene and the pixel (samples are jittered by a hash of the
// seed and the pixel), so images are bit-identical for any thread count.
#pragma once

#include <qjulia/error.h>
#include <qjulia/kernels.h>
#include <qjulia/scene.h>

#include <atomic>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/util/framebuffer.h"

namespace qjulia::render {

using util::Framebuffer;
using util::PixelBuffer;

// A sub-rectangle of the image, [x0, x1) x [y0, y1).
struct Crop {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int width() const { return x1 - x0; }
    int height() const { return y1 - y0; }
};

// The crop a scene's [image] crop asks for; empty (the whole image) without one.
inline Crop cropOf(const Scene& scene) {
    if (!scene.image.crop) return {};
    const auto& c = *scene.image.crop;
    return {c[0], c[1], c[2], c[3]};
}

struct RenderOptions {
    Kernel kernel = Kernel::automatic();
    Crop crop;  // empty (the default) means the whole image
    // Fill every AOV buffer, not only those the scene's [output] aovs name.
    bool allAovs = false;
    // Fill the buffers of the AOVs the scene's [output] aovs name. Off for files that hold colour
    // alone (io::holdsAovs: PNG, JPEG, TIFF), whose renders fill only RGBA (not even id): a 1080p
    // frame's AOV buffers are tens of megabytes that would be faulted in and written for nothing.
    bool sceneAovs = true;
    // Called after each tile with (tiles done, tiles in all), from any thread.
    std::function<void(int, int)> progress;
    // When it becomes non-zero (a signal handler sets it), the workers stop within a tile's
    // sample pass and the render throws Interrupted.
    const std::atomic<int>* cancel = nullptr;
    // Rows per band for renderBands; 0 picks whole tile rows up to kBandBytes of buffers.
    int bandRows = 0;
    // Primary rays find the fractal through Embree (as user geometry) instead of the wavefront
    // marcher: the same image, for measuring what Embree costs (docs/performance.md).
    bool fractalThroughEmbree = false;
    // Primary rays start where their block's shared cone left them (beams.h). Off, every ray
    // marches from its own entry into the bounding sphere: for tests and for measuring the cones.
    bool primaryCones = true;
};

// Buffer budget of one band: a 16384-pixel-wide poster renders in bands of 64 rows, so memory
// stays O(band x width) for any image size.
constexpr std::size_t kBandBytes = std::size_t(64) << 20;

struct RenderStats {
    double seconds = 0;       // the whole call, setup included
    double setupSeconds = 0;  // before the first pixel: fractals prepared, Embree scene built
    KernelStats kernel;
    std::string kernelName;
    uint64_t pixels = 0, pixelSamples = 0;  // rendered, and the samples they took
};

// Framebuffer bytes per pixel for the scene's AOVs.
std::size_t bytesPerPixel(const Scene& scene, const RenderOptions& options);
// The side of the image's tiles, in pixels. A tile's rays are marched as one wavefront, and at one
// sample a pixel its pixels are the wavefront: 64x64 tiles give the marcher's rounds fewer, fuller
// kernel calls than 32x32 (96 and 128 were no better; docs/performance.md has the figures). With
// several samples a pass already gathers a pixel's samples into the wavefront, and there 64x64
// tiles lost to the imbalance of a small frame's last tiles.
int tileSize(const Scene& scene);
// The rows of each band renderBands renders for a crop of this size.
int bandRows(const Scene& scene, const RenderOptions& options, int cropWidth, int cropHeight);

// Receives the bands of an image in order, top to bottom, on the calling thread: `band` holds
// rows [cropY, cropY + band.height) of the crop, all of its width. The sink may keep the buffers
// (move them out); the next band is allocated afresh.
using BandSink = std::function<void(Framebuffer& band, int cropY)>;

// Renders band after band (tiles of each band in parallel) and hands each to `sink` as it
// completes, so a writer can stream it out. Pixels are the same as renderScene's.
void renderBands(const Scene& scene, const RenderOptions& options, RenderStats& stats,
                 const BandSink& sink);

// The scene's fractal narrowed to float, the precision the renderer marches in.
PreparedFractal<float> prepareFloatFractal(const FractalParams<double>& params);

// The whole crop in one framebuffer.
Framebuffer renderScene(const Scene& scene, const RenderOptions& options, RenderStats& stats);

}  // namespace qjulia::render
