// src/kernels/gradient_orbit.h: the dual-number orbit of Julia and Mandelbrot points of power 2
// and 3, in SIMD.
//
// The loop of the exact gradient for the common cases (power 2 or 3, scalar derivative, float,
// either formula), bit-identical to the reference's Dual3 loop; see gradient_orbit.cpp.
#pragma once

#include <qjulia/kernels.h>

#include <cstddef>
#include <cstdint>

namespace qjulia::kernels {

// Per point, where its orbit stopped: |z|^2 and the scalar derivative's recurrence (|z'|^2 for
// Julia, |z'| for Mandelbrot, as reference.h keeps them), each as value then d/dx, d/dy, d/dz.
struct DualOrbit {
    float* r2[4];
    float* derivative[4];
    uint8_t* escaped;  // 0 when the orbit reached maxIterations inside the bailout
};

// The fractal's formula and power pick the loop; its power must be 2 or 3 and its derivative
// scalar.
// `target`: a Kernel::target value, as the distance kernels take it (Kernel::kScalar runs
// Highway's fallback).
void iterateDualOrbit(int64_t target, const PreparedFractal<float>& fractal, const float* x,
                      const float* y, const float* z, std::size_t count, const DualOrbit& out);

}  // namespace qjulia::kernels
