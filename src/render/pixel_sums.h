// src/render/pixel_sums.h: a tile's pixels from their samples: the sums of what is filtered,
// Cryptomatte's ranking filter, the noise estimate of adaptive sampling, and what the first
// sample alone gives (src/util/framebuffer.h says which AOV is which).
#pragma once

#include <cstddef>
#include <vector>

#include "src/render/tile.h"
#include "src/render/tile_scratch.h"

namespace qjulia::render {

// The tile's per-pixel sums over samples, kept in the thread's TileScratch, and the id each
// sample hit for Cryptomatte. Only what the framebuffer holds is summed.
struct PixelSums {
    TileScratch& s;
    const Framebuffer& fb;
    int samples;  // the most a pixel takes

    void clear(std::size_t pixels);
    // Pixel p's next sample: ray i of the pass.
    void add(std::size_t p, std::size_t i, const RaySet& rays, const Shaded& shaded);
    // Whether pixel p's mean is good enough: the standard error of its mean luminance, over the
    // square root of that luminance (noise is about as visible as it is large against the square
    // root of the signal, the measure Cycles' threshold is in), at most `threshold`; and, before
    // `shapesFrom` samples, its samples all met the same object (or all missed) with normals
    // alike.
    bool converged(std::size_t p, double threshold, int shapesFrom) const;
    // The averages of pixel p into framebuffer pixel o.
    void store(const Context& c, std::size_t p, std::size_t o, Framebuffer& out) const;

  private:
    void storeMattes(const Context& c, std::size_t p, std::size_t o, Framebuffer& out) const;
};

// Where a pass's rays land: ray i is image pixel (x[i], y[i]), and the framebuffer's pixel 0 is
// image pixel (cropX0, cropY0).
struct PassPixels {
    const std::vector<int>& x;
    const std::vector<int>& y;
    int cropX0, cropY0;
};

// A pass of one sample a pixel, straight into the framebuffer: what PixelSums gives for one
// sample (its averages are the sample's own values, bit for bit), without the sums. Not for
// Cryptomatte, whose ranking needs the sums' ids.
void storeOnlySamples(const RaySet& rays, const Shaded& shaded, const PassPixels& pixels,
                      Framebuffer& fb);

// What each pixel's first sample alone gives, from the first pass (every pixel's sample 0):
// every buffer, misses included, since they are not zeroed beforehand (pixel_buffer.h).
void storeFirstSamples(const RaySet& rays, const PassPixels& pixels, Framebuffer& fb);

}  // namespace qjulia::render
