// src/io/srgb.cpp
#include "src/io/srgb.h"

#include <algorithm>
#include <bit>
#include <cmath>

namespace qjulia::io {

float filmic(float x) {
    x = std::max(x, 0.0f);
    return std::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

float toSrgb(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

SrgbBytes::SrgbBytes() {
    // Bisection over the bit patterns of the floats in [0, 1], which order as the floats do.
    auto byteOf = [](float c) { return std::lround(toSrgb(c) * 255); };
    thresholds_[0] = 0;
    for (int k = 1; k < 256; ++k) {
        uint32_t low = 0, high = std::bit_cast<uint32_t>(1.0f);  // byteOf(high) >= k
        while (low < high) {
            const uint32_t mid = low + (high - low) / 2;
            if (byteOf(std::bit_cast<float>(mid)) >= k)
                high = mid;
            else
                low = mid + 1;
        }
        thresholds_[k] = std::bit_cast<float>(low);
    }
    for (uint32_t bucket = 0; bucket < bucketStart_.size(); ++bucket) {
        const float start = std::bit_cast<float>(bucket << 16);
        int byte = 0;
        while (byte < 255 && thresholds_[byte + 1] <= start) ++byte;
        bucketStart_[bucket] = uint8_t(byte);
    }
}

const SrgbBytes& srgbBytes() {
    static const SrgbBytes table;
    return table;
}

}  // namespace qjulia::io
