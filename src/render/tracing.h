// src/render/tracing.h: stage 1 of a tile (tile.h): rays to their nearest hits, the fractals by
// the wavefront marcher and the surfaces by Embree's packets, and occlusion rays through Embree.
#pragma once

#include <cstdint>
#include <vector>

#include "src/render/beams.h"
#include "src/render/tile.h"
#include "src/render/tile_scratch.h"

namespace qjulia::render {

// Where each primary ray's pixel is, for its block's cone (beams.h): ray i is pixel (x[i], y[i])
// of the image. Kept as coordinates: a division per ray to recover them from a tile index was a
// visible part of the per-ray set-up.
struct PrimaryPixels {
    const std::vector<int>& x;
    const std::vector<int>& y;
};

// The fractals by the wavefront marcher, each in its object space, for rays that have not hit
// anything nearer yet. With cones (one PrimaryBeams per fractal), each ray starts where its
// block's cone left it.
void marchFractals(const Context& c, RaySet& r, KernelStats& stats,
                   const std::vector<PrimaryBeams>& beams, const PrimaryPixels& pixels,
                   StageScratch& scratch);

// Nearest hits through Embree for everything in `mask`, closer than what each ray hit already.
void traceEmbree(const Context& c, RaySet& r, unsigned mask, KernelStats& stats);

// Whether anything in each ray's mask blocks it before its tFar, into rays.blocked.
// surfacesOnly: every ray's mask is kSurfaceMask, so a packet that cannot reach a surface is open.
void occludedEmbree(const Context& c, OcclusionRays& rays, bool surfacesOnly, KernelStats& stats);

// For each of n hits, how many of its occlusion rays (ray k serves hit source[k]) were blocked;
// 0 for a hit that cast none (its rays could not reach anything: Scene::mayReach).
void countBlockedRays(const OcclusionRays& rays, const std::vector<uint32_t>& source, std::size_t n,
                      std::vector<int>& blocked);

}  // namespace qjulia::render
