// src/render/tile.cpp: one tile through the stages of tile.h: primary rays, hits completed with
// normals and albedo (stage 2), the mirror bounce, and the pixels; tracing.h and lighting.h hold
// stages 1 and 3.
#include "src/render/tile.h"

#include <qjulia/rotation.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <span>
#include <tuple>

#include "src/render/beams.h"
#include "src/render/lighting.h"
#include "src/render/pixel_sums.h"
#include "src/render/ray_directions.h"
#include "src/render/shading.h"
#include "src/render/tile_scratch.h"
#include "src/render/tracing.h"

namespace qjulia::render {

namespace {

// ---- Stage 2: normals and albedo -------------------------------------------------------------

// The colour inputs and normals of one fractal's hits, from one kernel call with every output.
void completeFractalHits(const Context& c, const FractalInstance& f, RaySet& r,
                         const std::vector<uint32_t>& hits, KernelStats& stats,
                         StageScratch& scratch) {
    const std::size_t h = hits.size();
    if (h == 0) return;
    auto [hx, hy, hz, de, smooth, trap, gx, gy, gz] =
        std::tie(scratch.hx, scratch.hy, scratch.hz, scratch.de, scratch.smooth, scratch.trap,
                 scratch.gx, scratch.gy, scratch.gz);
    std::vector<int32_t>& iterations = scratch.iterations;
    for (auto* v : {&hx, &hy, &hz, &de, &smooth, &trap, &gx, &gy, &gz}) v->resize(h);
    iterations.resize(h);
    const Transform& transform = f.desc.transform;
    for (std::size_t k = 0; k < h; ++k) {
        const Vec3<double> p = toObject(transform, r.point[hits[k]]);
        hx[k] = float(p.x), hy[k] = float(p.y), hz[k] = float(p.z);
    }
    DistanceOutputs<float> out;
    out.distance = de.data();
    out.iterations = iterations.data();
    out.smoothIterations = smooth.data();
    out.trapMinNorm = trap.data();
    out.gradient[0] = gx.data();
    out.gradient[1] = gy.data();
    out.gradient[2] = gz.data();
    evaluateDistance(f.prepared, hx.data(), hy.data(), hz.data(), h, out, c.kernel, &stats);
    const MaterialDesc& m = f.desc.material;
    const Palette palette(m);
    const int maxIterations = f.desc.params.maxIterations;
    for (std::size_t k = 0; k < h; ++k) {
        const uint32_t i = hits[k];
        const Vec3<double> g{gx[k], gy[k], gz[k]};
        // Inside the set the gradient vanishes (DE = 0): face the viewer.
        r.normal[i] = length(g) > 0 && std::isfinite(length(g))
                          ? rotate(transform.rotation, normalize(g))
                          : -r.direction[i];
        r.smooth[i] = smooth[k];
        if (m.coloring == Coloring::Trap)
            r.albedo[i] = palette(double(trap[k]) * 0.9);
        else if (m.coloring == Coloring::Iterations)
            r.albedo[i] = palette(double(smooth[k]) / (maxIterations + 1) * 2.5);
        else
            r.albedo[i] = m.color;
    }
}

// A mesh hit's normal from its corners' normals (smooth shading), on the side of the geometric
// normal `geometric`, and its texture coordinates; both as the file gives them.
void interpolateMesh(const ObjectDesc& object, const RaySet& r, std::size_t i,
                     Vec3<double>& geometric, std::array<float, 2>& uv) {
    const TriangleMesh& mesh = *object.mesh;
    const auto& corners = mesh.triangles[r.primitive[i]];
    const double u = r.barycentric[i][0], v = r.barycentric[i][1], w = 1 - u - v;
    if (!mesh.normals.empty()) {
        const Vec3<float>&a = mesh.normals[corners[0]], &b = mesh.normals[corners[1]],
              &d = mesh.normals[corners[2]];
        const Vec3<double> local{w * a.x + u * b.x + v * d.x, w * a.y + u * b.y + v * d.y,
                                 w * a.z + u * b.z + v * d.z};
        if (length(local) > 0) {
            Vec3<double> smooth = normalize(rotate(object.transform.rotation, local));
            if (dot(smooth, geometric) < 0) smooth = -smooth;
            geometric = smooth;
        }
    }
    if (!mesh.uvs.empty()) {
        const auto &a = mesh.uvs[corners[0]], &b = mesh.uvs[corners[1]], &d = mesh.uvs[corners[2]];
        for (int k = 0; k < 2; ++k) uv[k] = float(w * a[k] + u * b[k] + v * d[k]);
    }
}

// The half-extent, along each object axis, of the patch of surface that ray i's share of its pixel
// covers: two ray differentials a footprint apart, perpendicular to the ray, carried onto the
// tangent plane at the hit (pbrt's approach). Each of n samples covers 1/sqrt(n) of the pixel
// (no less than an eighth, as pbrt clamps it), since the samples are averaged too. A grazing
// hit is held to fifty footprints: its average is the checker's mean long before that.
Vec3<double> footprintHalfWidth(const Context& c, const RaySet& r, std::size_t i,
                                const Transform& transform) {
    const double share = std::max(0.125, 1 / std::sqrt(double(c.scene.image.samples)));
    const double width = r.footprint(i) * share;
    const Vec3<double>& d = r.direction[i];
    const Vec3<double>& n = r.normal[i];
    const double facing = std::max(std::abs(dot(n, d)), 0.02);
    Vec3<double> a, b;
    orthonormalFrame(d, a, b);
    Vec3<double> half{0, 0, 0};
    for (const Vec3<double>* offset : {&a, &b}) {
        // Moving the ray by `offset` moves its hit on the tangent plane by this much (n faces
        // the ray, so n . d = -facing, and the step is perpendicular to n).
        const Vec3<double> step = (*offset + d * (dot(n, *offset) / facing)) * (0.5 * width);
        const Vec3<double> local = rotateFrame(transform.rotation, step) / transform.scale;
        half += Vec3<double>{std::abs(local.x), std::abs(local.y), std::abs(local.z)};
    }
    return half;
}

void completeHits(const Context& c, RaySet& r, KernelStats& stats, StageScratch& scratch) {
    const std::size_t n = r.size();
    r.point.resize(n);
    r.albedo.assign(n, Color{0, 0, 0});
    r.smooth.assign(n, 0);
    r.uv.assign(n, {0, 0});
    for (std::size_t i = 0; i < n; ++i) {
        if (r.id[i] == 0) continue;
        r.point[i] = r.origin[i] + r.direction[i] * r.t[i];
        if (fractalOf(c, r.id[i])) continue;
        const ObjectDesc& object = c.scene.objects[std::size_t(r.id[i] - kFirstObjectId)];
        Vec3<double> normal = normalize(r.normal[i]);
        const bool backFacing = dot(normal, r.direction[i]) > 0;
        if (object.type == ObjectType::Mesh) interpolateMesh(object, r, i, normal, r.uv[i]);
        r.normal[i] = backFacing ? -normal : normal;
        if (!object.material.checkerColor) {
            r.albedo[i] = object.material.color;
            continue;
        }
        Vec3<double> local = toObject(object.transform, r.point[i]);
        // A plane's hit, exactly on it: Embree's float distance leaves it about 1e-7 off, which
        // flips a cell where the plane runs along a cell boundary (the floor at y = 0).
        if (object.type == ObjectType::Plane) {
            const Vec3<double> n = normalize(object.normal);
            local = local - n * dot(local - object.point, n);
        }
        r.albedo[i] =
            surfaceAlbedo(object.material, local, footprintHalfWidth(c, r, i, object.transform));
    }
    std::vector<uint32_t>& hits = scratch.hits;
    for (const auto& f : c.fractals) {
        hits.clear();
        for (std::size_t i = 0; i < n; ++i)
            if (r.id[i] == f->id) hits.push_back(uint32_t(i));
        completeFractalHits(c, *f, r, hits, stats, scratch);
    }
}

// ---- Stage 3b: one mirror bounce -------------------------------------------------------------

// The bounce is a pass of its own at depth 1: it traces, completes and shades its rays in its own
// stage scratch while `primary` and `shaded` (depth 0's) are still to be read.
void reflect(const Context& c, const RaySet& primary, const std::vector<SampleKey>& keys,
             Shaded& shaded, KernelStats& stats, TileScratch& scratch) {
    if (!c.embree) return;
    RaySet& bounce = scratch.bounce;
    Shaded& bounced = scratch.bounced;
    std::vector<SampleKey>& bounceKeys = scratch.bounceKeys;
    StageScratch& stage = scratch.stages[1];
    bounce.clear();
    bounceKeys.clear();
    for (std::size_t i = 0; i < primary.size(); ++i) {
        if (primary.id[i] == 0) continue;
        if (materialOf(c, primary.id[i]).reflectivity <= 0) continue;
        const Vec3<double>& d = primary.direction[i];
        const Vec3<double>& n = primary.normal[i];
        bounce.add(leavingPoint(c, primary, i, false), d - n * (2 * dot(d, n)),
                   primary.footprint(i), primary.epsSlope[i], uint32_t(bounceKeys.size()));
        assert(primary.owner[i] < keys.size());  // drawsFromSampleKeys covers mirrors
        bounceKeys.push_back(keys[primary.owner[i]]);
    }
    if (bounce.size() == 0) return;
    traceEmbree(c, bounce, embree::kEverythingMask, stats);
    completeHits(c, bounce, stats, stage);
    shade(c, bounce, bounceKeys, bounced, stats, stage, /*transparentFilm=*/false);
    std::size_t k = 0;
    for (std::size_t i = 0; i < primary.size(); ++i) {
        if (primary.id[i] == 0) continue;
        const double reflectivity = materialOf(c, primary.id[i]).reflectivity;
        if (reflectivity <= 0) continue;
        shaded.color[i] = shaded.color[i] * (1 - reflectivity) + bounced.color[k++] * reflectivity;
    }
}

// ---- Primary rays ----------------------------------------------------------------------------

// The rays of one pass, with their keys and image coordinates: sample s of every pixel of the
// tile, ray i for pixel i in raster order; or, with `batch`, ray k for the tile pixel (in raster
// order) batch->pixel[k] and its sample batch->sample[k].
struct SampleBatch {
    std::span<const uint32_t> pixel, sample;
};

void primaryRays(const Context& c, int tx0, int ty0, int tx1, int ty1, int s,
                 const SampleBatch* batch, RaySet& rays, std::vector<SampleKey>& keys,
                 std::vector<int>& rayX, std::vector<int>& rayY) {
    const Scene& scene = c.scene;
    const int samples = scene.image.samples;
    const bool perspective = scene.camera.projection == Projection::Perspective;
    const double pixelSize = c.camera.footprint(1.0);
    const double epsBase = perspective ? 0.0 : pixelSize, epsSlope = perspective ? pixelSize : 0.0;
    const int tileWidth = tx1 - tx0;
    const std::size_t n =
        batch ? batch->pixel.size() : std::size_t(tileWidth) * std::size_t(ty1 - ty0);
    rays.reset(n);
    keys.clear();
    rayX.resize(n);
    rayY.resize(n);
    // One sample through a pinhole, the common case, in a loop of its own: the lens's and the
    // jitter's calls in the same loop made GCC keep each ray on the stack, and reloading it
    // stalled on store forwarding.
    // A pinhole's perspective rays are made unit length together at the end (ray_directions.h).
    const bool normaliseAfter = perspective && !c.camera.hasLens();
    if (samples == 1 && !c.camera.hasLens() && !batch) {
        for (int y = ty0, i = 0; y < ty1; ++y)
            for (int x = tx0; x < tx1; ++x, ++i) {
                const Ray ray = c.camera.rayBeforeNormalising(x + 0.5, y + 0.5);
                rays.set(std::size_t(i), ray.origin, ray.direction, epsBase, epsSlope, uint32_t(i));
                rayX[std::size_t(i)] = x;
                rayY[std::size_t(i)] = y;
            }
        if (drawsFromSampleKeys(c))
            for (int y = ty0; y < ty1; ++y)
                for (int x = tx0; x < tx1; ++x)
                    keys.push_back(SampleKey(scene.image.seed, x, y, s));
        if (normaliseAfter) normalizeDirections(rays.direction.data(), n, c.kernel.target);
        return;
    }
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t p = batch ? batch->pixel[i] : i;
        const int x = tx0 + int(p % std::size_t(tileWidth)),
                  y = ty0 + int(p / std::size_t(tileWidth));
        const SampleKey key(scene.image.seed, x, y, batch ? int(batch->sample[i]) : s);
        // The pixel's samples are its scrambled Sobol points: stratified at every power of
        // two, and well spread in between.
        double dx = 0.5, dy = 0.5;
        if (samples > 1) key.uniform2(kPixelJitter, 0, 1, dx, dy);
        double lensX = 0, lensY = 0;
        if (c.camera.hasLens()) {
            double u, v;
            key.uniform2(kLens, 0, 1, u, v);
            diskPoint(u, v, lensX, lensY);
        }
        // Without a lens, the pinhole ray, normalised with the others below, and not through the
        // lens overload, whose copy the compiler staged on the stack (a store-forwarding stall).
        const Ray ray = c.camera.hasLens() ? c.camera.ray(x + dx, y + dy, lensX, lensY)
                                           : c.camera.rayBeforeNormalising(x + dx, y + dy);
        rays.set(i, ray.origin, ray.direction, epsBase, epsSlope, uint32_t(i));
        keys.push_back(key);
        rayX[i] = x;
        rayY[i] = y;
    }
    if (normaliseAfter) normalizeDirections(rays.direction.data(), n, c.kernel.target);
}

}  // namespace

// ---- One tile --------------------------------------------------------------------------------

uint64_t renderTile(const Context& c, int tx0, int ty0, int tx1, int ty1, Framebuffer& fb,
                    KernelStats& stats, TileScratch& scratch) {
    const Scene& scene = c.scene;
    const int samples = scene.image.samples;
    const int tilePixels = (tx1 - tx0) * (ty1 - ty0);

    RaySet& rays = scratch.rays;
    Shaded& shaded = scratch.shaded;
    std::vector<SampleKey>& keys = scratch.keys;
    std::vector<int>&rayX = scratch.rayX, &rayY = scratch.rayY;
    StageScratch& stage = scratch.stages[0];
    // One sample a pixel (Cryptomatte aside) goes straight into the framebuffer: its sums would
    // be the sample itself, and keeping them was a twentieth of such a frame.
    const bool onlySample = samples == 1 && fb.cryptomatte.empty();
    PixelSums sums{scratch, fb, samples};
    if (!onlySample) sums.clear(std::size_t(tilePixels));

    // The primary rays' cones: the same for every sample, since they bound whole pixels.
    std::vector<PrimaryBeams>& beams = scratch.beams;
    const bool marched = !(c.fractalThroughEmbree && c.embree);
    beams.resize(marched && c.primaryCones ? c.fractals.size() : 0);
    for (std::size_t f = 0; f < beams.size(); ++f)
        beams[f].march(c.camera, scene.image.width, scene.image.height, c.fractals[f]->prepared,
                       c.fractals[f]->desc.transform, c.kernel, tx0, ty0, tx1, ty1, stats);

    // One pass: its primary rays (primaryRays), traced, completed, shaded and summed into their
    // pixels in the order of their samples.
    auto pass = [&](int s, const SampleBatch* batch) {
        primaryRays(c, tx0, ty0, tx1, ty1, s, batch, rays, keys, rayX, rayY);
        if (c.fractalThroughEmbree && c.embree) {
            traceEmbree(c, rays, embree::kEverythingMask, stats);
        } else {
            marchFractals(c, rays, stats, beams, PrimaryPixels{rayX, rayY}, stage);
            if (hasSurfaces(c)) traceEmbree(c, rays, embree::kSurfaceMask, stats);
        }
        completeHits(c, rays, stats, stage);
        shade(c, rays, keys, shaded, stats, stage, scene.background.transparent);
        reflect(c, rays, keys, shaded, stats, scratch);
        const PassPixels pixels{rayX, rayY, c.crop.x0, c.crop.y0};
        if (onlySample) {
            storeOnlySamples(rays, shaded, pixels, fb);
            return;
        }
        for (std::size_t i = 0; i < rays.size(); ++i)
            sums.add(batch ? batch->pixel[i] : i, i, rays, shaded);
        if (!batch && s == 0) storeFirstSamples(rays, pixels, fb);
    };

    // Every pixel takes the first minSamples samples, a pass each.
    const double threshold = scene.image.noiseThreshold;
    const int minSamples = threshold > 0 ? adaptiveMinSamples(scene.image) : samples;
    for (int s = 0; s < minSamples; ++s) {
        if (c.cancel && c.cancel->load(std::memory_order_relaxed)) return 0;
        pass(s, nullptr);
    }
    // Adaptive sampling: at minSamples and at each doubling from there, the pixels whose noise is
    // still above the threshold take as many samples again (up to `samples`). Each pixel's
    // decision rests on its own samples alone, so the image is the same for any tile, band, crop
    // or thread count. A pixel whose samples met different shapes, or one at different angles,
    // takes at least twice the minimum (PixelSums::converged): that is where thin sheets hide.
    // Deciding at doublings stops a pixel where its Sobol points are stratified
    // (at powers of two from a power-of-two minimum), and a pass of several samples of each
    // pixel still sampling keeps the marcher's wavefront full where one sample of a few pixels
    // left it nearly empty.
    std::vector<uint32_t>&batchPixel = scratch.rayPixel, &batchSample = scratch.raySample;
    const std::size_t passRays = 4 * std::size_t(tilePixels);
    for (int taken = minSamples; taken < samples;) {
        const int more = std::min(taken, samples - taken);
        batchPixel.clear();
        batchSample.clear();
        for (std::size_t p = 0; p < std::size_t(tilePixels); ++p) {
            if (sums.converged(p, threshold, 2 * minSamples)) continue;
            for (int k = 0; k < more; ++k) {
                batchPixel.push_back(uint32_t(p));
                batchSample.push_back(uint32_t(taken + k));
            }
        }
        if (batchPixel.empty()) break;
        // In passes of at most passRays rays: a pixel's samples stay in order across them.
        for (std::size_t start = 0; start < batchPixel.size(); start += passRays) {
            if (c.cancel && c.cancel->load(std::memory_order_relaxed)) return 0;
            const std::size_t count = std::min(passRays, batchPixel.size() - start);
            const SampleBatch batch{std::span(batchPixel).subspan(start, count),
                                    std::span(batchSample).subspan(start, count)};
            pass(-1, &batch);
        }
        taken += more;
    }
    if (onlySample) return uint64_t(tilePixels);
    uint64_t samplesTaken = 0;
    for (int y = ty0, p = 0; y < ty1; ++y)
        for (int x = tx0; x < tx1; ++x, ++p) {
            const std::size_t o = std::size_t(y - c.crop.y0) * fb.width + (x - c.crop.x0);
            sums.store(c, std::size_t(p), o, fb);
            samplesTaken += uint64_t(scratch.taken[std::size_t(p)]);
        }
    return samplesTaken;
}

}  // namespace qjulia::render
