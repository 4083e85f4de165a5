// src/render/march_update.h: one round of the marcher's per-ray update, in SIMD.
//
// After a round's distance estimates, every live ray either goes on (it steps by the estimate,
// or by a quarter threshold near the set; see marcher.h) or leaves the wavefront: it entered the
// set, left its interval, or used up its steps. The rays that go on are compacted to the front
// of the arrays; the others are reported, in order, for the marcher to finish one by one.
//
// Exactly the arithmetic of the scalar loop it replaced, operation for operation (the file is
// compiled without FP contraction), so images are bit-identical with it and for any batch
// position of a ray.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace qjulia::render {

// Entries every array must hold past `count`: the last vector is loaded and stored whole.
constexpr std::size_t kLiveRayPadding = 64;

// What every ray of a march has in common, where it does: a pinhole camera's primary rays share
// their origin and their threshold's base (0), a directional light's shadow rays their direction
// and their threshold's slope (0). A shared quantity is read from here, and its arrays are
// neither read nor compacted: a quarter to a third of the update pass's loads and stores.
struct SharedRayValues {
    bool origin = false, direction = false, epsBase = false, epsSlope = false;
    float o[3] = {}, d[3] = {};
    float base = 0, slope = 0;
};

// The live rays, structure-of-arrays. softness and visibility are used only with a penumbra;
// the arrays of a shared quantity are not used at all.
struct LiveRayArrays {
    float *ox, *oy, *oz, *dx, *dy, *dz;
    float *t, *previous, *tFar, *epsBase, *epsSlope;
    float *softness, *visibility;
    int32_t* steps;   // distance evaluations so far
    uint32_t* index;  // the ray's place in the MarchRequest
    SharedRayValues shared;
};

// A ray that left the wavefront this round.
struct RayExit {
    uint32_t ray;
    int32_t steps;
    float t;         // where the estimate was taken
    float previous;  // the position before
    float next;      // where it would have gone (for rays that left their interval)
    float visibility;
    bool inside;  // the estimate was 0: the ray entered the set
};

// The rays that left the wavefront, structure-of-arrays: advanceLiveRays appends a vector's
// leaving rays at once (a store per ray, over the leaving lanes' bits, mispredicted its loop's
// branch on most vectors). Each array is padded by a vector past `count`.
struct RayExits {
    std::vector<uint32_t> ray;
    std::vector<int32_t> steps;
    std::vector<int32_t> inside;  // nonzero where the estimate was 0
    std::vector<float> t, previous, next, visibility;
    std::size_t count = 0;

    std::size_t size() const { return count; }
    void clear() { count = 0; }
    // Room for n more exits; only ever grows, as the live rays do.
    void reserve(std::size_t n) {
        const std::size_t size = count + n + kLiveRayPadding;
        if (ray.size() >= size) return;
        ray.resize(size), steps.resize(size), inside.resize(size);
        for (auto* v : {&t, &previous, &next, &visibility}) v->resize(size);
    }
    RayExit operator[](std::size_t x) const {
        return {ray[x], steps[x], t[x], previous[x], next[x], visibility[x], inside[x] != 0};
    }
};

// Where the next round evaluates each live ray, o + t d: the kernel's structure-of-arrays input,
// padded like the rays' arrays.
struct Positions {
    float *x, *y, *z;
};

// Advances rays [0, count) by distance[0, count) (padded like the arrays); returns how many go
// on, now at [0, returned), with their next positions, and appends the rest to `exits` (their
// visibility only with a penumbra).
// `target` is the render's Kernel::target: a pinned --kernel runs this pass on the same Highway
// target (Kernel::kScalar on Highway's fallback).
std::size_t advanceLiveRays(const LiveRayArrays& rays, const float* distance, std::size_t count,
                            int maxSteps, bool penumbra, RayExits& exits,
                            const Positions& positions, int64_t target);

// The positions of rays [begin, end): the first round's, and those of rays that join later. The
// same arithmetic as advanceLiveRays', so a ray's position does not depend on which computed it.
void livePositions(const LiveRayArrays& rays, std::size_t begin, std::size_t end,
                   const Positions& positions, int64_t target);

// One bisection step for brackets [lo, hi] whose midpoints' estimates are distance[0, count): each
// keeps its inside half (estimate 0) or its outside half. In SIMD because it is as random as which
// half it is: a branch per bracket mispredicted half the time.
void halveBrackets(const float* distance, std::size_t count, float* lo, float* hi, int64_t target);

}  // namespace qjulia::render
