// src/io/exr_zip_block.h: one EXR ZIP or ZIPS block, compressed as OpenEXR compresses it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "src/util/pixel_buffer.h"

namespace qjulia::io {

// Bytes that grow without being zeroed (the writer rewrites every byte it uses).
using ByteBuffer = std::vector<uint8_t, util::PixelAllocator<uint8_t>>;

// EXR's transform of a block before deflate, from `raw` into `out` (n bytes each): the bytes
// split into the even-indexed ones and then the odd-indexed ones, and then every byte but the
// first replaced by its difference from the one before it, plus 128, modulo 256. It is what
// OpenEXR's Zip::compress does byte by byte; here it runs in SIMD.
void exrZipTransform(const uint8_t* raw, std::size_t n, uint8_t* out);

// The block as the file holds it, in `out`: the zlib stream of the transformed bytes at `level`
// (through this process's compress2, src/io/zip_deflate.cpp). Returns its size, or 0 when it is no
// smaller than the raw block, which the file then holds as it is (as OpenEXR does: a block as
// long as its raw lines reads as uncompressed). `work` and `out` grow as needed and are reused.
std::size_t exrZipBlock(const uint8_t* raw, std::size_t n, int level, ByteBuffer& work,
                        ByteBuffer& out);

// What exrZipBlock holds at most for a block of n raw bytes, `work` and `out` together.
std::size_t exrZipBlockBytes(std::size_t n);

}  // namespace qjulia::io
