// src/render/pixel_sums.cpp
#include "src/render/pixel_sums.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace qjulia::render {

void PixelSums::clear(std::size_t pixels) {
    s.sum.assign(pixels, Color{0, 0, 0});
    s.alphaSum.assign(pixels, 0);
    s.taken.assign(pixels, 0);
    s.lumaSum.assign(pixels, 0);
    s.lumaSquares.assign(pixels, 0);
    s.hitNormalSum.assign(pixels, {0, 0, 0});
    s.firstId.assign(pixels, 0);
    s.mixedIds.assign(pixels, 0);
    if (!fb.normal.empty()) s.normalSum.assign(pixels, {0, 0, 0});
    if (!fb.albedo.empty()) s.albedoSum.assign(pixels, Color{0, 0, 0});
    if (!fb.shadow.empty()) s.shadowSum.assign(pixels, 0);
    if (!fb.ao.empty()) s.aoSum.assign(pixels, 0);
    if (!fb.cryptomatte.empty()) s.sampleIds.resize(pixels * std::size_t(samples));
}

void PixelSums::add(std::size_t p, std::size_t i, const RaySet& rays, const Shaded& shaded) {
    const Color& color = shaded.color[i];
    s.sum[p] += color;
    s.alphaSum[p] += shaded.alpha[i];
    const double luma = 0.2126 * color.x + 0.7152 * color.y + 0.0722 * color.z;
    s.lumaSum[p] += luma;
    s.lumaSquares[p] += luma * luma;
    const int sample = s.taken[p]++;
    if (sample == 0) s.firstId[p] = rays.id[i];
    s.mixedIds[p] |= rays.id[i] != s.firstId[p];
    if (rays.id[i] != 0) s.hitNormalSum[p] += rays.normal[i];
    if (!fb.cryptomatte.empty())
        s.sampleIds[p * std::size_t(samples) + std::size_t(sample)] = rays.id[i];
    if (rays.id[i] == 0) return;
    if (!fb.normal.empty()) s.normalSum[p] += rays.normal[i];
    if (!fb.albedo.empty()) s.albedoSum[p] += rays.albedo[i];
    if (!fb.shadow.empty()) s.shadowSum[p] += shaded.shadow[i];
    if (!fb.ao.empty()) s.aoSum[p] += shaded.ao[i];
}

bool PixelSums::converged(std::size_t p, double threshold, int shapesFrom) const {
    const double n = s.taken[p];
    if (n < 2) return false;
    const double mean = s.lumaSum[p] / n;
    const double variance = std::max(0.0, (s.lumaSquares[p] - n * mean * mean) / (n - 1));
    if (!(std::sqrt(variance / n) <= threshold * std::sqrt(std::max(mean, 1e-3)))) return false;
    if (n >= shapesFrom) return true;
    // Samples that agree in brightness but met different shapes, or one surface at different
    // angles (the normals' mean shorter than 0.99: spread over about 8 degrees), say the pixel
    // holds detail they may have missed: a sheet thinner than the pixel whose few samples all
    // fell on one side of it, a speckle.
    if (s.mixedIds[p]) return false;
    return s.firstId[p] == 0 || length(s.hitNormalSum[p]) >= 0.99 * n;
}

void PixelSums::store(const Context& c, std::size_t p, std::size_t o, Framebuffer& out) const {
    const double n = s.taken[p];
    for (int a = 0; a < 3; ++a) out.rgba[4 * o + a] = float(s.sum[p][a] / n);
    out.rgba[4 * o + 3] = float(double(s.alphaSum[p]) / n);
    for (int a = 0; a < 3; ++a) {
        if (!out.normal.empty()) out.normal[3 * o + a] = float(s.normalSum[p][a] / n);
        if (!out.albedo.empty()) out.albedo[3 * o + a] = float(s.albedoSum[p][a] / n);
    }
    if (!out.shadow.empty()) out.shadow[o] = float(double(s.shadowSum[p]) / n);
    if (!out.ao.empty()) out.ao[o] = float(double(s.aoSum[p]) / n);
    if (!out.samples.empty()) out.samples[o] = float(s.taken[p]);
    if (!out.cryptomatte.empty()) storeMattes(c, p, o, out);
}

// Cryptomatte's ranking filter: the pixel's ids by falling coverage (the share of its samples
// that hit each), ties by id so that the order is the same on every run; the background has
// none. Ranks beyond the ids found are zero.
void PixelSums::storeMattes(const Context& c, std::size_t p, std::size_t o,
                            Framebuffer& out) const {
    const int* ids = s.sampleIds.data() + p * std::size_t(samples);
    const int taken = s.taken[p];
    const std::size_t ranks = out.cryptomatte.size() / (2 * std::size_t(out.width) * out.height);
    float* slot = out.cryptomatte.data() + 2 * ranks * o;
    std::fill(slot, slot + 2 * ranks, 0.0f);
    // Few distinct ids per pixel: counting into a short list beats a map.
    std::array<std::pair<int, int>, 16> counts{};  // (-count, id)
    std::size_t distinct = 0;
    for (int k = 0; k < taken; ++k) {
        if (ids[k] == 0) continue;
        std::size_t j = 0;
        while (j < distinct && counts[j].second != ids[k]) ++j;
        if (j == distinct) {
            if (distinct == counts.size()) continue;  // a 17th object in one pixel: unranked
            counts[distinct++] = {0, ids[k]};
        }
        --counts[j].first;
    }
    std::sort(counts.begin(), counts.begin() + distinct);
    for (std::size_t r = 0; r < std::min(ranks, distinct); ++r) {
        slot[2 * r] = c.matteOfId[std::size_t(counts[r].second)];
        slot[2 * r + 1] = float(double(-counts[r].first) / taken);
    }
}

namespace {

// Framebuffer pixel of each ray of a pass, from its image coordinates.
struct PixelOffsets {
    const PassPixels& pixels;
    std::size_t width;
    std::size_t operator()(std::size_t i) const {
        return std::size_t(pixels.y[i] - pixels.cropY0) * width +
               std::size_t(pixels.x[i] - pixels.cropX0);
    }
};

// Each value as a sum from zero gives it: 0 + v (which turns -0 into +0), then float.
template <typename V>
float summed(V v) {
    return float(V(0) + v);
}

}  // namespace

// Buffer by buffer, each a loop over the pass's rays: a pixel at a time, testing every buffer
// and calling per pixel cost more than the stores themselves (docs/performance.md).
void storeOnlySamples(const RaySet& rays, const Shaded& shaded, const PassPixels& pixels,
                      Framebuffer& fb) {
    const std::size_t n = rays.size();
    const PixelOffsets pixelOf{pixels, std::size_t(fb.width)};
    float* rgba = fb.rgba.data();
    for (std::size_t i = 0; i < n; ++i) {
        const std::size_t o = pixelOf(i);
        const Color& color = shaded.color[i];
        for (int a = 0; a < 3; ++a) rgba[4 * o + a] = summed(color[a]);
        rgba[4 * o + 3] = summed(shaded.alpha[i]);
    }
    // A miss adds nothing to the sums of the surface AOVs.
    auto storeHits = [&](util::PixelBuffer& buffer, int channels, auto&& value) {
        if (buffer.empty()) return;
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t o = pixelOf(i);
            const bool hit = rays.id[i] != 0;
            for (int a = 0; a < channels; ++a)
                buffer[std::size_t(channels) * o + a] = hit ? value(i, a) : 0.0f;
        }
    };
    storeHits(fb.normal, 3, [&](std::size_t i, int a) { return summed(rays.normal[i][a]); });
    storeHits(fb.albedo, 3, [&](std::size_t i, int a) { return summed(rays.albedo[i][a]); });
    storeHits(fb.shadow, 1, [&](std::size_t i, int) { return summed(shaded.shadow[i]); });
    storeHits(fb.ao, 1, [&](std::size_t i, int) { return summed(shaded.ao[i]); });
    if (!fb.samples.empty())
        for (std::size_t i = 0; i < n; ++i) fb.samples[pixelOf(i)] = 1.0f;
    storeFirstSamples(rays, pixels, fb);
}

void storeFirstSamples(const RaySet& rays, const PassPixels& pixels, Framebuffer& fb) {
    const std::size_t n = rays.size();
    const PixelOffsets pixelOf{pixels, std::size_t(fb.width)};
    auto store = [&](util::PixelBuffer& buffer, int channels, auto&& value) {
        if (buffer.empty()) return;
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t o = pixelOf(i);
            for (int a = 0; a < channels; ++a)
                buffer[std::size_t(channels) * o + a] = value(i, a, rays.id[i] != 0);
        }
    };
    store(fb.steps, 1, [&](std::size_t i, int, bool) { return float(rays.steps[i]); });
    store(fb.id, 1, [&](std::size_t i, int, bool) { return float(rays.id[i]); });
    store(fb.depth, 1,
          [&](std::size_t i, int, bool hit) { return hit ? float(rays.t[i]) : util::kMissDepth; });
    store(fb.position, 3,
          [&](std::size_t i, int a, bool hit) { return hit ? float(rays.point[i][a]) : 0.0f; });
    store(fb.iterations, 1,
          [&](std::size_t i, int, bool hit) { return hit ? rays.smooth[i] : 0.0f; });
    store(fb.uv, 2, [&](std::size_t i, int a, bool hit) { return hit ? rays.uv[i][a] : 0.0f; });
}

}  // namespace qjulia::render
