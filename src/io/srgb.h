// src/io/srgb.h: linear colour to the 8-bit sRGB of previews, PNG, JPEG and TIFF.
#pragma once

#include <array>
#include <bit>
#include <cstdint>

namespace qjulia::io {

// Narkowicz's fit of the ACES filmic curve: highlights roll off instead of clipping.
float filmic(float x);

// The sRGB transfer curve of a linear value, clamped to [0, 1].
float toSrgb(float linear);

// lround(toSrgb(c) * 255), exactly, without a pow per channel: toSrgb is monotonic, so the byte
// of c is the number of the 255 steps' thresholds at or below c, found from a table by c's
// leading bits. A 1080p preview spent more
// time in pow than libpng spent compressing it.
class SrgbBytes {
  public:
    SrgbBytes();
    uint8_t operator()(float c) const {
        if (!(c > 0)) return 0;  // NaN too
        if (c >= 1) return 255;
        // The byte where c's bucket (its float's top 16 bits) starts, then the at most few
        // steps inside the bucket: exact, and a load and a compare or two per channel.
        int byte = bucketStart_[std::bit_cast<uint32_t>(c) >> 16];
        while (byte < 255 && thresholds_[byte + 1] <= c) ++byte;
        return uint8_t(byte);
    }

  private:
    std::array<float, 256> thresholds_;        // [k]: the least c whose byte is k or more; [0] = 0
    std::array<uint8_t, 0x3f81> bucketStart_;  // by the top 16 bits of a float in (0, 1)
};

// The one table, built on first use.
const SrgbBytes& srgbBytes();

}  // namespace qjulia::io
