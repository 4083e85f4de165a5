// src/util/cryptomatte.cpp
#include "src/util/cryptomatte.h"

#include <fmt/format.h>
#include <murmurhash.h>

#include <algorithm>
#include <cstring>

namespace qjulia::util {

uint32_t murmurHash3(std::string_view text) {
    uint32_t hash = 0;
    lmmh_x86_32(text.data(), unsigned(text.size()), 0, &hash);
    return hash;
}

float cryptomatteId(std::string_view name) {
    const uint32_t hash = murmurHash3(name);
    // The specification's conversion: the exponent clamped to [1, 254], sign and mantissa kept.
    const uint32_t exponent = std::clamp<uint32_t>((hash >> 23) & 0xff, 1, 254);
    const uint32_t bits = (hash & 0x807fffffu) | (exponent << 23);
    float id;
    std::memcpy(&id, &bits, sizeof id);
    return id;
}

std::string cryptomatteHex(float id) {
    uint32_t bits;
    std::memcpy(&bits, &id, sizeof bits);
    return fmt::format("{:08x}", bits);
}

std::string cryptomatteKey(std::string_view layerName) {
    return fmt::format("{:08x}", murmurHash3(layerName)).substr(0, 7);
}

}  // namespace qjulia::util
