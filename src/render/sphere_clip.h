// src/render/sphere_clip.h: many rays clipped to one bounding sphere at once, in SIMD.
//
// clipToSphere on one ray is a square root and a division in a chain, and marching a tile's
// primary rays to a fractal waited on them ray by ray. A vector of rays at once gives the same
// bits, since square roots and divisions round correctly in every lane and the file is compiled
// without FP contraction: the arithmetic is clipToSphere's and clipToFractal's, operation for
// operation.
#pragma once

#include <qjulia/vec.h>

#include <cstddef>
#include <cstdint>

namespace qjulia::render {

// Where the rays that reach the sphere go, in their input order; each array has room for all
// the input's rays.
struct ClippedRays {
    Vec3<double>* origin;
    Vec3<double>* direction;
    double *t0, *t1;
    uint32_t* ray;  // the ray's index in the input
};

// For rays i < count, o + t d with d unit: clipToSphere(origin[i], direction[i], centre, radius)
// with t1 then limited to tMax[i] / scale, as clipToFractal does with rays already in object
// space. Writes those with t1 > t0 to `out` and returns how many there are. `target`: a
// Kernel::target value, as the kernels take it.
std::size_t clipRaysToSphere(const Vec3<double>* origin, const Vec3<double>* direction,
                             const double* tMax, std::size_t count, const Vec3<double>& centre,
                             double radius, double scale, const ClippedRays& out, int64_t target);

}  // namespace qjulia::render
