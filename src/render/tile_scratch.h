// src/render/tile_scratch.h: the working memory of a tile's stages, owned by the thread that
// renders the tile and passed down to each stage.
//
// Kept across tiles: reallocating per tile made glibc return pages and fault them in again. It
// is passed, not hidden in thread_local statics (pbrt-v4's ScratchBuffer is the model), so a
// stage that re-enters another can see what it may reuse: the mirror bounce traces, completes
// and shades its rays with the stage scratch of depth 1, while the primary rays' results, from
// depth 0, are still being read.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "src/render/beams.h"
#include "src/render/marcher.h"
#include "src/render/shading.h"

namespace qjulia::render {

// ---- Rays and what they hit ------------------------------------------------------------------

// eps(t) = epsBase + epsSlope t is a ray's pixel footprint at distance t, before the fractal's
// `detail`: the size below which nothing along it can be seen.
struct RaySet {
    std::vector<Vec3<double>> origin, direction;
    std::vector<double> epsBase, epsSlope;
    std::vector<uint32_t> owner;  // the primary ray (and so the pixel sample) it serves
    // Tracing fills these:
    std::vector<double> t;  // +inf for a miss
    std::vector<int> id;    // 0 for a miss, else the `id` AOV's object id
    std::vector<int32_t> steps;
    std::vector<float> openness;       // with a glow: 1 - how near the ray passed a fractal
    std::vector<Vec3<double>> normal;  // unit, facing the ray
    // Embree's triangle and barycentric coordinates of a hit on a surface (traceEmbree).
    std::vector<uint32_t> primitive;
    std::vector<std::array<float, 2>> barycentric;
    // completeHits fills these:
    std::vector<Vec3<double>> point;
    std::vector<Color> albedo;
    std::vector<float> smooth;
    std::vector<std::array<float, 2>> uv;  // a mesh's texture coordinates; 0 elsewhere

    std::size_t size() const { return origin.size(); }
    void clear() {
        for (auto* v : {&origin, &direction, &normal, &point}) v->clear();
        for (auto* v : {&epsBase, &epsSlope, &t}) v->clear();
        owner.clear(), id.clear(), steps.clear(), albedo.clear(), smooth.clear();
        openness.clear(), primitive.clear(), barycentric.clear(), uv.clear();
    }
    void add(const Vec3<double>& o, const Vec3<double>& d, double base, double slope,
             uint32_t ownerRay) {
        origin.push_back(o), direction.push_back(d);
        epsBase.push_back(base), epsSlope.push_back(slope);
        owner.push_back(ownerRay);
        t.push_back(std::numeric_limits<double>::infinity()), id.push_back(0), steps.push_back(0),
            openness.push_back(1);
        normal.push_back({0, 0, 0});
    }
    // n rays to be set(), none traced yet. Filled by index: ten push_backs a primary ray were a
    // visible part of a tile's set-up.
    void reset(std::size_t n) {
        origin.resize(n), direction.resize(n);
        epsBase.resize(n), epsSlope.resize(n), owner.resize(n);
        t.assign(n, std::numeric_limits<double>::infinity()), id.assign(n, 0), steps.assign(n, 0),
            openness.assign(n, 1);
        normal.assign(n, {0, 0, 0});
        point.clear(), albedo.clear(), smooth.clear(), uv.clear();
    }
    void set(std::size_t i, const Vec3<double>& o, const Vec3<double>& d, double base, double slope,
             uint32_t ownerRay) {
        origin[i] = o, direction[i] = d;
        epsBase[i] = base, epsSlope[i] = slope;
        owner[i] = ownerRay;
    }
    double footprint(std::size_t i) const { return epsBase[i] + epsSlope[i] * t[i]; }
};

// Rays toward lights or over the hemisphere: whether anything in `mask` blocks each before
// tFar.
struct OcclusionRays {
    std::vector<Vec3<double>> origin, direction;
    std::vector<double> tFar, epsBase;  // epsBase: the footprint at the origin
    std::vector<unsigned> mask;
    std::vector<uint8_t> blocked;
    void clear() { origin.clear(), direction.clear(), tFar.clear(), epsBase.clear(), mask.clear(); }
    void add(const Vec3<double>& o, const Vec3<double>& d, double t, double eps, unsigned m) {
        origin.push_back(o), direction.push_back(d), tFar.push_back(t), epsBase.push_back(eps);
        mask.push_back(m);
    }
};

// What shading makes of a set of rays.
struct Shaded {
    std::vector<Color> color;   // premultiplied by alpha
    std::vector<float> alpha;   // 1, or with a transparent background the fog's transmittance
    std::vector<float> shadow;  // intensity-weighted light visibility
    std::vector<float> ao;
};

// Where secondary rays leave each hit: for the marcher; for Embree's surfaces (empty when the
// scene has no Embree scene).
struct LeavingPoints {
    std::vector<Vec3<double>> marched, traced;
};

// ---- Scratch ---------------------------------------------------------------------------------

// What one pass of the stages (tracing, completing hits, shading) works in: each stage uses its
// own members, so the stages of one pass never overwrite each other's results.
struct StageScratch {
    // Marching to the fractals: primary rays, shadow rays.
    MarchRequest request;
    MarchResult result;
    std::vector<uint32_t> marched;
    std::vector<int32_t> sharedSteps;  // the cone's steps, per marched primary ray
    std::vector<Vec3<double>> objectOrigin, objectDirection;  // rays in a fractal's object space
    // A directional light's shadow rays before their clip: the lit hits and the rays from them.
    std::vector<uint32_t> lit;
    std::vector<Vec3<double>> shadowOrigin, shadowDirection;
    std::vector<double> shadowDistance;
    // Completing hits: one fractal's hits, its points in object space, the kernel's outputs.
    std::vector<uint32_t> hits;
    std::vector<float> hx, hy, hz, de, smooth, trap, gx, gy, gz;
    std::vector<int32_t> iterations;
    // Shading: where rays leave, each light's visibility, Embree's occlusion rays (ray k serves
    // hit source[k]) and how many were blocked per hit, the fractals' AO probes.
    LeavingPoints from;
    std::vector<std::vector<float>> visibility;
    std::vector<LightCentres> lightCentres;  // one per light
    OcclusionRays occlusion;
    std::vector<uint32_t> source;
    std::vector<int> blocked;
    std::vector<double> tPerObject;  // occlusion rays marched to a fractal: t per object distance
    std::vector<uint32_t> probed;
    std::vector<float> px, py, pz, probeDistance;
};

// How deep a ray's path goes: the primary rays, and one mirror bounce.
constexpr int kPathDepths = 2;

// One thread's memory for whole tiles.
struct TileScratch {
    // The primary rays of one sample of every pixel (ray i is the tile's pixel i, in raster
    // order), their keys, image coordinates and shading, and the pixels' sums over samples.
    RaySet rays;
    Shaded shaded;
    std::vector<SampleKey> keys;
    std::vector<int> rayX, rayY;
    // The pixels' sums over samples (PixelSums in tile.cpp), and with Cryptomatte the id each
    // sample of each pixel hit (pixel p's samples at p * samples).
    std::vector<Color> sum, normalSum, albedoSum;
    std::vector<float> alphaSum, shadowSum, aoSum;
    std::vector<int> sampleIds;
    // Adaptive sampling: each pixel's samples so far, its luminance's sum and sum of squares, the
    // sum of its hits' normals, the id its first sample hit and whether a later one hit another,
    // and the pixel and sample of each primary ray still to take at one doubling.
    std::vector<int> taken;
    std::vector<double> lumaSum, lumaSquares;
    std::vector<Vec3<double>> hitNormalSum;
    std::vector<int> firstId;
    std::vector<uint8_t> mixedIds;
    std::vector<uint32_t> rayPixel, raySample;
    // The primary rays' cones, one per fractal.
    std::vector<PrimaryBeams> beams;
    // The mirror bounce's rays, keys and shading.
    RaySet bounce;
    Shaded bounced;
    std::vector<SampleKey> bounceKeys;
    // The stages' memory at each depth of the path.
    std::array<StageScratch, kPathDepths> stages;
};

}  // namespace qjulia::render
