// src/kernels/gradient_julia.h: the dual-number orbit of quadratic Julia points, in SIMD.
//
// The loop of the exact gradient for the common case (Julia, power 2, scalar derivative, float),
// bit-identical to the reference's Dual3 loop; see gradient_julia.cpp.
#pragma once

#include <qjulia/kernels.h>

#include <cstddef>
#include <cstdint>

namespace qjulia::kernels {

// Per point, where its orbit stopped: |z|^2 and |z'|^2, each as value then d/dx, d/dy, d/dz.
struct JuliaDualOrbit {
    float* r2[4];
    float* derivative2[4];
    uint8_t* escaped;  // 0 when the orbit reached maxIterations inside the bailout
};

// `target`: a Kernel::target value, as the distance kernels take it (Kernel::kScalar runs
// Highway's fallback).
void iterateJuliaDual(int64_t target, const PreparedFractal<float>& fractal, const float* x,
                      const float* y, const float* z, std::size_t count, const JuliaDualOrbit& out);

}  // namespace qjulia::kernels
