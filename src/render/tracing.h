// src/render/tracing.h: stage 1 of a tile (tile.h): rays to their nearest hits, the fractals by
// the wavefront marcher and the surfaces by Embree's packets, and occlusion rays through Embree.
#pragma once

#include <cstddef>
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

// Rays i < n (world space, unit directions, each as far as tMax[i]) clipped to fractal f as
// FractalGeometry::clip clips one, a vector at a time: those that reach its bounding sphere go to
// `request`'s origin, direction, tNear and tFar, in object space and in their order, and their
// indices to `marched`. The request's other arrays are left as they are. Primary rays, and the
// shadow rays of a directional light, which share one direction; the shadow rays of a lamp keep
// the one-ray clip (gathering their directions for this made a frame with a lamp, a mesh and a
// transformed fractal slower, and saved little elsewhere).
void clipRaysToFractal(const FractalGeometry& f, const Vec3<double>* origin,
                       const Vec3<double>* direction, const double* tMax, std::size_t n,
                       MarchRequest& request, std::vector<uint32_t>& marched, StageScratch& scratch,
                       int64_t target);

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
