// src/render/tile.h: what one tile of the image needs, and the function that renders it.
//
// A tile's rays move through it in stages, each over all of the tile's rays at once:
//   1. primary rays (jittered, through the thin lens) are sphere-traced to the fractal by the
//      wavefront marcher, and then offered to Embree's surfaces with tfar = the fractal's hit
//      (or, with RenderOptions::fractalThroughEmbree, sent to Embree alone, the fractal as user
//      geometry);
//   2. hits get their normals and albedo: the fractal's from one kernel call with gradients,
//      the surfaces' from Embree's geometric normal and their material;
//   3. shading: per light, the fractal's distance-estimate penumbra times the fraction of
//      Embree shadow rays to points of the light that reach it; ambient occlusion; one mirror
//      bounce for reflective surfaces, whose rays go through Embree with the fractal in it.
#pragma once

#include <qjulia/camera.h>
#include <qjulia/kernels.h>
#include <qjulia/scene.h>

#include <atomic>

#include "src/embree/scene.h"
#include "src/render/marcher.h"
#include "src/render/renderer.h"

namespace qjulia::render {

struct Context {
    const Scene& scene;
    const Camera& camera;
    const PreparedFractal<float>& fractal;  // object space
    const Marcher& marcher;
    Kernel kernel;
    const embree::Scene* embree;  // null when the scene has no [[object]]s
    bool fractalThroughEmbree;
    Crop crop;  // the pixels `fb` holds: the band being rendered
    const std::atomic<int>* cancel;
};

void renderTile(const Context& c, int tx0, int ty0, int tx1, int ty1, Framebuffer& fb,
                KernelStats& stats);

}  // namespace qjulia::render
