// src/io/half_pack.h: floats to IEEE half floats, many at a time, for the EXR writer's RGBA.
#pragma once

#include <cstddef>
#include <cstdint>

namespace qjulia::io {

// out[i] = the bits of Imath::half(in[i]): rounded to nearest, ties to even, with subnormals,
// overflow to infinity, and signed zeros as Imath gives them. Where the CPU converts in hardware
// (F16C: x86 AVX2 and up) it does so many at a time; elsewhere it is Imath's own conversion.
void floatsToHalves(const float* in, std::size_t count, uint16_t* out);

}  // namespace qjulia::io
