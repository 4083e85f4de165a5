// src/util/framebuffer.h: the float buffers a render fills and an image file is written from.
//
// The renderer (src/render) fills them and the writers (src/io) read them; neither room knows
// the other, so the buffers live here, below both.
#pragma once

#include "src/util/pixel_buffer.h"

namespace qjulia::util {

// Channel-interleaved float buffers over a crop (or a band of it). Buffers of AOVs that were not
// asked for are empty; every other one holds one value (or 3, or 4) per pixel, all written by
// the tiles.
struct Framebuffer {
    int width = 0, height = 0;
    PixelBuffer rgba;        // 4 per pixel, linear
    PixelBuffer depth;       // Z: distance along the ray; +inf for misses
    PixelBuffer normal;      // 3 per pixel, world space
    PixelBuffer position;    // 3 per pixel, world space
    PixelBuffer id;          // 0 background, 1 fractal, 2 + i [[object]] i
    PixelBuffer iterations;  // smooth iteration count at the hit
    PixelBuffer steps;       // march steps of the pixel's first sample
    PixelBuffer albedo;      // 3 per pixel: the surface colour before lighting
    PixelBuffer shadow;      // intensity-weighted visibility of the lights, 1 = lit
    PixelBuffer ao;          // ambient occlusion, 1 = open
};

}  // namespace qjulia::util
