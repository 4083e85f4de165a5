// src/util/framebuffer.h: the float buffers a render fills and an image file is written from.
//
// The renderer (src/render) fills them and the writers (src/io) read them; neither room knows
// the other, so the buffers live here, below both.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include "src/util/pixel_buffer.h"

namespace qjulia::util {

// Channel-interleaved float buffers over a crop (or a band of it). Buffers of AOVs that were not
// asked for are empty; every other one holds one value (or 3, or 4) per pixel, all written by
// the tiles.
//
// A colour-only render (RenderOptions::sceneAovs off, for files that hold no AOVs) fills RGBA
// alone, and id is empty too.
//
// Filtered over the pixel's samples (averaged, misses counting as 0): RGBA, N, albedo, shadow, ao
// and the Cryptomatte coverages. From the first sample alone, since an average of depths or ids
// is no surface at all: Z, P, id, iterations, steps, uv.
struct Framebuffer {
    int width = 0, height = 0;
    PixelBuffer rgba;         // 4 per pixel, linear, premultiplied (alpha is 1 unless transparent)
    PixelBuffer depth;        // Z: distance along the ray; kMissDepth for misses
    PixelBuffer normal;       // 3 per pixel, world space
    PixelBuffer position;     // 3 per pixel, world space
    PixelBuffer id;           // 0 background, 1 fractal, 2 + i [[object]] i
    PixelBuffer iterations;   // smooth iteration count at the hit
    PixelBuffer steps;        // march steps of the pixel's first sample
    PixelBuffer albedo;       // 3 per pixel: the surface colour before lighting
    PixelBuffer shadow;       // intensity-weighted visibility of the lights, 1 = lit
    PixelBuffer ao;           // ambient occlusion, 1 = open
    PixelBuffer uv;           // 2 per pixel: a mesh's texture coordinates, 0 elsewhere
    PixelBuffer samples;      // the samples the pixel took (adaptive sampling stops early)
    PixelBuffer cryptomatte;  // 2 x levels per pixel: (id hash, coverage) by falling coverage
};

// Z where a ray hits nothing: far, as Blender writes its background, and finite, because tools
// that composite with depth turn an infinity into NaN.
constexpr float kMissDepth = 1e10f;

// The AOVs with a buffer of their own, as the scene names them (qjulia::knownAovs() less `id`,
// which every render but a colour-only one fills), with the floats each holds per pixel; 0 for
// Cryptomatte's, whose size is its levels (aovFloats).
struct AovBuffer {
    std::string_view name;
    PixelBuffer Framebuffer::*buffer;
    int floatsPerPixel;
};
inline constexpr std::array<AovBuffer, 11> kAovBuffers{
    {{"Z", &Framebuffer::depth, 1},
     {"N", &Framebuffer::normal, 3},
     {"P", &Framebuffer::position, 3},
     {"iterations", &Framebuffer::iterations, 1},
     {"steps", &Framebuffer::steps, 1},
     {"albedo", &Framebuffer::albedo, 3},
     {"shadow", &Framebuffer::shadow, 1},
     {"ao", &Framebuffer::ao, 1},
     {"uv", &Framebuffer::uv, 2},
     {"samples", &Framebuffer::samples, 1},
     {"cryptomatte", &Framebuffer::cryptomatte, 0}}};

inline std::size_t aovFloats(const AovBuffer& aov, int cryptomatteLevels) {
    return aov.floatsPerPixel > 0 ? std::size_t(aov.floatsPerPixel)
                                  : 2 * std::size_t(cryptomatteLevels);
}

}  // namespace qjulia::util
