// src/kernels/gradient_orbit.h: the distance estimate's gradient from the dual-number orbit of
// Julia and Mandelbrot points of power 2 and 3, in SIMD.
//
// The exact gradient for the common cases (power 2 or 3, scalar derivative, float, either
// formula), bit-identical to the reference's Dual3 loop; see gradient_orbit.cpp.
#pragma once

#include <qjulia/kernels.h>

#include <cstddef>
#include <cstdint>

namespace qjulia::kernels {

// The gradient of the distance estimate at points i < count into gradient[axis][i], for each
// axis whose array is not null. The fractal's formula and power pick the loop; its power must be
// 2 or 3 and its derivative scalar.
// `target`: a Kernel::target value, as the distance kernels take it (Kernel::kScalar runs
// Highway's fallback).
void dualOrbitGradient(int64_t target, const PreparedFractal<float>& fractal, const float* x,
                       const float* y, const float* z, std::size_t count, float* const gradient[3]);

}  // namespace qjulia::kernels
