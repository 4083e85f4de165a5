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

void storeOnlySample(const RaySet& rays, const Shaded& shaded, std::size_t i, std::size_t o,
                     Framebuffer& fb) {
    // Each value as a sum from zero gives it: 0 + v (which turns -0 into +0), then float.
    auto summed = [](auto v) { return float(decltype(v)(0) + v); };
    const Color& color = shaded.color[i];
    for (int a = 0; a < 3; ++a) fb.rgba[4 * o + a] = summed(color[a]);
    fb.rgba[4 * o + 3] = summed(shaded.alpha[i]);
    // A miss adds nothing to the sums of the surface AOVs.
    const bool hit = rays.id[i] != 0;
    for (int a = 0; a < 3; ++a) {
        if (!fb.normal.empty()) fb.normal[3 * o + a] = hit ? summed(rays.normal[i][a]) : 0.0f;
        if (!fb.albedo.empty()) fb.albedo[3 * o + a] = hit ? summed(rays.albedo[i][a]) : 0.0f;
    }
    if (!fb.shadow.empty()) fb.shadow[o] = hit ? summed(shaded.shadow[i]) : 0.0f;
    if (!fb.ao.empty()) fb.ao[o] = hit ? summed(shaded.ao[i]) : 0.0f;
    if (!fb.samples.empty()) fb.samples[o] = 1.0f;
    storeFirstSample(rays, i, o, fb);
}

void storeFirstSample(const RaySet& rays, std::size_t i, std::size_t o, Framebuffer& fb) {
    const bool hit = rays.id[i] != 0;
    if (!fb.steps.empty()) fb.steps[o] = float(rays.steps[i]);
    if (!fb.id.empty()) fb.id[o] = float(rays.id[i]);
    if (!fb.depth.empty()) fb.depth[o] = hit ? float(rays.t[i]) : util::kMissDepth;
    for (int a = 0; a < 3; ++a)
        if (!fb.position.empty()) fb.position[3 * o + a] = hit ? float(rays.point[i][a]) : 0;
    if (!fb.iterations.empty()) fb.iterations[o] = hit ? rays.smooth[i] : 0;
    for (int a = 0; a < 2; ++a)
        if (!fb.uv.empty()) fb.uv[2 * o + a] = hit ? rays.uv[i][a] : 0;
}

}  // namespace qjulia::render
