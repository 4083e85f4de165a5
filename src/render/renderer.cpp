// src/render/renderer.cpp: bands of tiles over threads; the Embree device and scene of a render.
// What happens inside a tile is tile.cpp's.
#include "src/render/renderer.h"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <qjulia/camera.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <optional>

#include "src/embree/device.h"
#include "src/embree/scene.h"
#include "src/render/marcher.h"
#include "src/render/tile.h"
#include "src/render/tile_scratch.h"
#include "src/util/cryptomatte.h"
#include "src/util/thread_edges.h"

namespace qjulia::render {

namespace {

// ---- Tile jobs -------------------------------------------------------------------------------

// What every tile of a band shares.
struct BandWork {
    const Context* context;
    Framebuffer* fb;
    const RenderOptions* options;
    std::atomic<int>* done;
    int tiles;  // in the whole image, for progress
};

struct TileJob {
    const BandWork* work;
    int x0, y0, x1, y1;
    KernelStats stats;  // this tile's, summed by the caller after the loop
    uint64_t samples;   // the samples its pixels took
};

void runTile(TileJob& job) {
    const BandWork& w = *job.work;
    if (w.options->cancel && w.options->cancel->load()) return;
    // The worker's scratch: owned here, for the thread's lifetime, and passed down to every stage.
    thread_local TileScratch scratch;
    job.samples = renderTile(*w.context, job.x0, job.y0, job.x1, job.y1, *w.fb, job.stats, scratch);
    const int finished = ++*w.done;
    if (w.options->progress) w.options->progress(finished, w.tiles);
}

}  // namespace

// ---- Entry -----------------------------------------------------------------------------------

PreparedFractal<float> prepareFloatFractal(const FractalParams<double>& p) {
    auto narrow = [](const Quaternion<double>& q) {
        return Quaternion<float>{float(q.w), float(q.x), float(q.y), float(q.z)};
    };
    FractalParams<float> f;
    f.formula = p.formula;
    f.power = float(p.power);
    f.c = narrow(p.c);
    f.z0 = narrow(p.z0);
    f.maxIterations = p.maxIterations;
    f.bailout = float(p.bailout);
    f.derivative = p.derivative;
    f.slice.origin = narrow(p.slice.origin);
    for (int i = 0; i < 3; ++i) f.slice.basis[i] = narrow(p.slice.basis[i]);
    f.rotation = {narrow(p.rotation.left), narrow(p.rotation.right)};
    return prepareFractal(f);
}

namespace {

bool wantsAov(const Scene& scene, const RenderOptions& options, std::string_view name) {
    const auto& aovs = scene.output.aovs;
    return options.allAovs ||
           (options.sceneAovs && std::find(aovs.begin(), aovs.end(), name) != aovs.end());
}

}  // namespace

std::size_t bytesPerPixel(const Scene& scene, const RenderOptions& options) {
    std::size_t floats = 4;                                 // RGBA
    if (options.allAovs || options.sceneAovs) floats += 1;  // id
    for (const util::AovBuffer& aov : util::kAovBuffers)
        if (wantsAov(scene, options, aov.name))
            floats += util::aovFloats(aov, scene.output.cryptomatteLevels);
    return floats * sizeof(float);
}

int tileSize(const Scene& scene) { return scene.image.samples == 1 ? 64 : 32; }

int bandRows(const Scene& scene, const RenderOptions& options, int cropWidth, int cropHeight) {
    if (options.bandRows > 0) return std::min(options.bandRows, cropHeight);
    // Whole tile rows up to kBandBytes: one band for ordinary frames, thin bands for posters.
    const std::size_t tile = std::size_t(tileSize(scene));
    const std::size_t rowBytes = std::size_t(cropWidth) * bytesPerPixel(scene, options);
    const std::size_t tileRows = std::max<std::size_t>(1, kBandBytes / (rowBytes * tile));
    return int(std::min<std::size_t>(std::size_t(cropHeight), tileRows * tile));
}

namespace {

// The scene's fractals and, when it needs one, its Embree scene: what every band shares.
struct SceneSetup {
    // [fractal], then the [[object]]s of type "fractal". One whose slice misses its set has
    // nothing to trace and is left out.
    std::vector<std::unique_ptr<FractalInstance>> fractals;
    std::vector<const FractalInstance*> fractalOfId;  // by `id`; null for surfaces
    std::vector<float> matteOfId;                     // Cryptomatte's id of each `id`
    std::optional<embree::Device> device;
    std::optional<embree::Scene> embree;
};

void setUp(const Scene& scene, const RenderOptions& options, SceneSetup& setup) {
    setup.fractalOfId.assign(kFirstObjectId + scene.objects.size(), nullptr);
    setup.matteOfId.assign(kFirstObjectId + scene.objects.size(), 0.0f);
    setup.matteOfId[kFractalId] = util::cryptomatteId(scene.fractal.name);
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
        setup.matteOfId[kFirstObjectId + i] = util::cryptomatteId(scene.objects[i].name);
    auto addFractal = [&](int id, const FractalDesc& desc) {
        auto f = std::make_unique<FractalInstance>(id, setup.fractals.size(), desc,
                                                   scene.render.maxSteps, options.kernel);
        if (f->prepared.bounds.empty) return;  // nothing of it can be hit, shadow or occlude
        setup.fractalOfId[std::size_t(id)] = f.get();
        setup.fractals.push_back(std::move(f));
    };
    addFractal(kFractalId, scene.fractal);
    bool surfaces = false;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        if (scene.objects[i].fractal)
            addFractal(kFirstObjectId + int(i), *scene.objects[i].fractal);
        else
            surfaces = true;
    }
    // Embree only when there is something for it to do: fractals alone are the wavefront
    // marcher's, at no cost (docs/architecture.md, the Embree scene).
    if (!surfaces && !options.fractalThroughEmbree) return;
    std::vector<embree::UserGeometryEntry> objects;
    for (const auto& f : setup.fractals)
        objects.push_back({&f->geometry, unsigned(f->id), f->mask});
    setup.device.emplace();
    setup.embree.emplace(*setup.device, scene.objects, objects);
}

// The band's buffers, `fb.width` x `fb.height`: RGBA, id, and the AOVs the scene asks for (all
// with options.allAovs). Uninitialised (pixel_buffer.h): the tiles write every pixel of each.
void allocateBand(const Scene& scene, const RenderOptions& options, Framebuffer& fb) {
    const std::size_t pixels = std::size_t(fb.width) * fb.height;
    util::resizeUninitialised(fb.rgba, 4 * pixels);
    if (options.allAovs || options.sceneAovs)
        util::resizeUninitialised(fb.id, pixels);
    else
        fb.id.clear();
    for (const util::AovBuffer& aov : util::kAovBuffers) {
        if (wantsAov(scene, options, aov.name))
            util::resizeUninitialised(
                fb.*aov.buffer, util::aovFloats(aov, scene.output.cryptomatteLevels) * pixels);
        else
            (fb.*aov.buffer).clear();
    }
}

// The tiles of one band over TBB's threads. One job per tile, each with its own stats slot. The
// loop body captures nothing: all it reads comes through the jobs, written before the loop (see
// thread_edges.h).
void renderBandTiles(const BandWork& work, const Crop& band, int tile, std::vector<TileJob>& jobs,
                     RenderStats& stats) {
    const int tilesX = (band.width() + tile - 1) / tile;
    const int tilesY = (band.height() + tile - 1) / tile;
    jobs.resize(std::size_t(tilesX) * tilesY);
    for (std::size_t t = 0; t < jobs.size(); ++t) {
        const int tx0 = band.x0 + int(t % tilesX) * tile;
        const int ty0 = band.y0 + int(t / tilesX) * tile;
        jobs[t] = {
            &work,         tx0, ty0, std::min(tx0 + tile, band.x1), std::min(ty0 + tile, band.y1),
            KernelStats{}, 0};
    }
    util::ParallelForEdges::beforeLoop();
    tbb::parallel_for(tbb::blocked_range<TileJob*>(jobs.data(), jobs.data() + jobs.size(), 1),
                      [](const tbb::blocked_range<TileJob*>& r) {
                          util::ParallelForEdges::bodyStarts();
                          for (TileJob* job = r.begin(); job != r.end(); ++job) runTile(*job);
                          util::ParallelForEdges::bodyEnds();
                      });
    util::ParallelForEdges::afterLoop();
    for (const TileJob& job : jobs) {
        stats.kernel += job.stats;
        stats.pixelSamples += job.samples;
    }
    stats.pixels += uint64_t(band.width()) * uint64_t(band.height());
}

}  // namespace

void renderBands(const Scene& scene, const RenderOptions& options, RenderStats& stats,
                 const BandSink& sink) {
    const auto start = std::chrono::steady_clock::now();
    Crop crop = options.crop;
    if (crop.width() <= 0 || crop.height() <= 0)
        crop = {0, 0, scene.image.width, scene.image.height};
    const Camera camera(scene.camera, scene.image.width, scene.image.height);
    SceneSetup setup;
    setUp(scene, options, setup);
    stats.setupSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const int rowsPerBand = bandRows(scene, options, crop.width(), crop.height());
    const int tile = tileSize(scene);
    const int tiles = ((crop.width() + tile - 1) / tile) * ((crop.height() + tile - 1) / tile);
    std::atomic<int> done{0};
    std::vector<TileJob> jobs;
    Framebuffer fb;
    for (int bandY0 = crop.y0; bandY0 < crop.y1; bandY0 += rowsPerBand) {
        const Crop band{crop.x0, bandY0, crop.x1, std::min(bandY0 + rowsPerBand, crop.y1)};
        fb.width = band.width();
        fb.height = band.height();
        allocateBand(scene, options, fb);
        const Context context{scene,
                              camera,
                              setup.fractals,
                              setup.fractalOfId,
                              setup.matteOfId,
                              options.kernel,
                              setup.embree ? &*setup.embree : nullptr,
                              options.fractalThroughEmbree,
                              options.primaryCones,
                              band,
                              options.cancel};
        const BandWork work{&context, &fb, &options, &done, tiles};
        renderBandTiles(work, band, tile, jobs, stats);
        if (options.cancel && options.cancel->load()) throw Interrupted();
        sink(fb, bandY0 - crop.y0);
    }
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats.kernelName =
        kernelName(options.kernel.target == Kernel::kAuto ? bestSimdKernel() : options.kernel);
}

Framebuffer renderScene(const Scene& scene, const RenderOptions& options, RenderStats& stats) {
    RenderOptions whole = options;
    whole.bandRows = std::numeric_limits<int>::max();  // one band: the whole frame
    Framebuffer frame;
    renderBands(scene, whole, stats, [&](Framebuffer& band, int) { frame = std::move(band); });
    return frame;
}

}  // namespace qjulia::render
