// src/render/ray_directions.h: many ray directions made unit length at once, in SIMD.
//
// normalize() on one ray is a square root and three divisions in a chain, and the primary rays'
// set-up waited on them. Dividing a vector of rays at once gives the same bits, since square
// roots and divisions round correctly in every lane (the file is compiled without FP
// contraction, so |v|^2 = (x x + y y) + z z as dot() computes it).
#pragma once

#include <qjulia/vec.h>

#include <cstddef>
#include <cstdint>

namespace qjulia::render {

// directions[i] = normalize(directions[i]) for i < count; none may be zero. `target`: a
// Kernel::target value, as the kernels take it.
void normalizeDirections(Vec3<double>* directions, std::size_t count, int64_t target);

}  // namespace qjulia::render
