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
#include <memory>
#include <vector>

#include "src/embree/scene.h"
#include "src/render/fractal_geometry.h"
#include "src/render/marcher.h"
#include "src/render/renderer.h"

namespace qjulia::render {

// One fractal of the scene: [fractal] (id 1) or an [[object]] of type "fractal" (its object id).
// Not movable: the marcher and the Embree geometry point into it.
struct FractalInstance {
    FractalInstance(int id, std::size_t index, const FractalDesc& desc, int maxSteps, Kernel kernel)
        : id(id),
          desc(desc),
          prepared(prepareFloatFractal(desc.params)),
          marcher(prepared, desc.detail, maxSteps, kernel),
          geometry(marcher, prepared.bounds, desc.transform),
          mask(embree::userGeometryMask(unsigned(index))) {}
    FractalInstance(const FractalInstance&) = delete;
    FractalInstance& operator=(const FractalInstance&) = delete;

    int id;
    const FractalDesc& desc;
    PreparedFractal<float> prepared;  // object space
    Marcher marcher;
    FractalGeometry geometry;  // in the Embree scene, with the fractal's ray mask
    unsigned mask;
};

struct Context {
    const Scene& scene;
    const Camera& camera;
    const std::vector<std::unique_ptr<FractalInstance>>& fractals;  // those the slice does not miss
    const std::vector<const FractalInstance*>& fractalOfId;         // by `id`; null for surfaces
    const std::vector<float>& matteOfId;  // Cryptomatte's id float by `id`; 0 for the background
    Kernel kernel;
    const embree::Scene* embree;  // null when the scene has no [[object]]s
    bool fractalThroughEmbree;
    bool primaryCones;
    Crop crop;  // the pixels `fb` holds: the band being rendered
    const std::atomic<int>* cancel;
};

// The fractal with object id `id`, or null for a surface or the background.
inline const FractalInstance* fractalOf(const Context& c, int id) {
    return std::size_t(id) < c.fractalOfId.size() ? c.fractalOfId[std::size_t(id)] : nullptr;
}
// The material of what id `id` is (not the background).
inline const MaterialDesc& materialOf(const Context& c, int id) {
    if (const FractalInstance* f = fractalOf(c, id)) return f->desc.material;
    return c.scene.objects[std::size_t(id - kFirstObjectId)].material;
}
inline bool hasSurfaces(const Context& c) { return c.embree && c.embree->hasSurfaces(); }

// Whether shading draws random numbers from the primary rays' SampleKeys (shading.h): a soft
// light's shadow rays, ambient occlusion's rays, and a mirror's bounce, which is shaded again with
// its primary ray's key. Only then does a pass at one sample through a pinhole make the keys: at
// 1080p they were 3% of the default scene's frame, which draws none.
inline bool drawsFromSampleKeys(const Context& c) {
    if (c.scene.render.aoSamples > 0) return true;
    for (const LightDesc& light : c.scene.lights)
        if (light.radius > 0 || light.angle > 0) return true;
    for (const auto& f : c.fractals)
        if (f->desc.material.reflectivity > 0) return true;
    for (const ObjectDesc& object : c.scene.objects)
        if (object.material.reflectivity > 0) return true;
    return false;
}

struct TileScratch;  // tile_scratch.h

// Renders pixels [tx0, tx1) x [ty0, ty1) into fb (whose pixels are c.crop's) with the calling
// thread's scratch, which holds nothing across calls that the tile reads. Returns the samples
// its pixels took (fewer than samples x pixels under adaptive sampling, 0 if cancelled).
uint64_t renderTile(const Context& c, int tx0, int ty0, int tx1, int ty1, Framebuffer& fb,
                    KernelStats& stats, TileScratch& scratch);

}  // namespace qjulia::render
