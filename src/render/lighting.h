// src/render/lighting.h: stage 3 of a tile (tile.h): shading, with each light's visibility (the
// fractals' distance-estimate penumbrae times Embree's shadow rays to points of the light),
// ambient occlusion, fog, glow and the background.
#pragma once

#include <cstddef>
#include <vector>

#include "src/render/shading.h"
#include "src/render/tile.h"
#include "src/render/tile_scratch.h"

namespace qjulia::render {

// Where secondary rays leave a hit. Rays that the marcher follows must clear the fractal's hit
// threshold, four footprints; rays that only Embree's surfaces see need to clear float rounding
// alone (from a fractal hit, four footprints of a small render would carry them visibly past
// a surface's shadow edge).
Vec3<double> leavingPoint(const Context& c, const RaySet& r, std::size_t i, bool marched);

// The colour (premultiplied), alpha, light visibility and ambient occlusion of every ray of r,
// hit or miss, into `out`, with the stage scratch of its depth. `transparentFilm`: the
// background adds nothing (primary rays of a scene with a transparent background), and the
// fog's share of a hit becomes transparency, so that compositing over any background fogs
// toward it.
void shade(const Context& c, const RaySet& r, const std::vector<SampleKey>& keys, Shaded& out,
           KernelStats& stats, StageScratch& scratch, bool transparentFilm);

}  // namespace qjulia::render
