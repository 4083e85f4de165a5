// src/util/cryptomatte.h: the names of Cryptomatte mattes as the specification hashes them.
//
// Cryptomatte (Psyop's open standard, read by Nuke, Blender, Natron and Fusion) stores, for each
// pixel, the ids of the objects it sees ranked by coverage. An id is the 32-bit MurmurHash3 of the
// object's name (Debian's libmurmurhash), its bits reinterpreted as a float with the exponent
// kept away from denormals, infinities and NaN. The renderer writes the floats; the EXR's
// manifest maps each name to the same float's bits in hex.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace qjulia::util {

// MurmurHash3_x86_32 of `text` with seed 0.
uint32_t murmurHash3(std::string_view text);

// The float a pixel stores for the object called `name` ("uint32_to_float32").
float cryptomatteId(std::string_view name);

// An id's bits as the manifest writes them: eight lowercase hex digits.
std::string cryptomatteHex(float id);

// The metadata key of a Cryptomatte layer: the first seven hex digits of its name's hash.
std::string cryptomatteKey(std::string_view layerName);

}  // namespace qjulia::util
