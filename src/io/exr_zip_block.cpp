// src/io/exr_zip_block.cpp: EXR's ZIP block transform in Highway SIMD, in the shape of Highway's
// hwy/examples/skeleton.cc (foreach_target.h, HWY_EXPORT, HWY_DYNAMIC_DISPATCH), and the block's
// deflate.
//
// Why this file exists: OpenEXR 3.1's C++ writer runs the transform (the byte split and the
// predictor, specified by the file format) as two scalar loops over every byte, nearly half of a
// ZIP write's CPU time for a still with AOVs, and OpenEXR takes no transform of ours. The writer
// on OpenEXR Core's chunk API (exr_chunks.h) hands Core blocks compressed here instead.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/io/exr_zip_block.cpp"
#include "src/io/exr_zip_block.h"

#include <zlib.h>

#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace qjulia::io::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- Per target ------------------------------------------------------------------------------

void ExrZipTransform(const uint8_t* raw, std::size_t n, uint8_t* out) {
    if (n == 0) return;
    const hn::ScalableTag<uint8_t> d;
    const std::size_t lanes = hn::Lanes(d);
    // The split: even-indexed bytes to the first (n + 1) / 2, odd-indexed ones after them.
    uint8_t* even = out;
    uint8_t* odd = out + (n + 1) / 2;
    const std::size_t pairs = n / 2;
    std::size_t i = 0;
    for (; i + lanes <= pairs; i += lanes) {
        hn::Vec<decltype(d)> e, o;
        hn::LoadInterleaved2(d, raw + 2 * i, e, o);
        hn::StoreU(e, d, even + i);
        hn::StoreU(o, d, odd + i);
    }
    for (; i < pairs; ++i) {
        even[i] = raw[2 * i];
        odd[i] = raw[2 * i + 1];
    }
    if (n % 2) even[pairs] = raw[n - 1];
    // The predictor, in place from the end: each byte's difference from the one before it, plus
    // 128 (bytes wrap). Going backwards, a vector reads its predecessors before they change.
    const auto bias = hn::Set(d, uint8_t(128));
    std::size_t k = n;
    while (k >= lanes + 1) {
        k -= lanes;
        hn::StoreU(hn::Add(hn::Sub(hn::LoadU(d, out + k), hn::LoadU(d, out + k - 1)), bias), d,
                   out + k);
    }
    for (; k > 1; --k) out[k - 1] = uint8_t(out[k - 1] - out[k - 2] + 128);
}

}  // namespace qjulia::io::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

// ---- Dispatch (compiled once) ----------------------------------------------------------------

#if HWY_ONCE
namespace qjulia::io {

HWY_EXPORT(ExrZipTransform);

void exrZipTransform(const uint8_t* raw, std::size_t n, uint8_t* out) {
    HWY_DYNAMIC_DISPATCH(ExrZipTransform)(raw, n, out);
}

std::size_t exrZipBlockBytes(std::size_t n) { return n + compressBound(uLong(n)); }

std::size_t exrZipBlock(const uint8_t* raw, std::size_t n, int level, ByteBuffer& work,
                        ByteBuffer& out) {
    if (work.size() < n) work.resize(n);
    const uLong bound = compressBound(uLong(n));
    if (out.size() < bound) out.resize(bound);
    exrZipTransform(raw, n, work.data());
    uLongf size = bound;
    // A failed deflate (no memory) leaves the block raw, which is as valid a file.
    if (compress2(out.data(), &size, work.data(), uLong(n), level) != Z_OK) return 0;
    return size < n ? std::size_t(size) : 0;
}

}  // namespace qjulia::io
#endif  // HWY_ONCE
