// src/io/display_image.h: an 8- or 16-bit sRGB image on its way to a file, and the writer that
// takes its rows (PNG in src/io/png_file.h; JPEG and TIFF in the JPEG and TIFF module).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "src/io/image_format.h"

namespace qjulia::io {

// An sRGB image of 8 or 16 bits a channel (display-referred: exposed, tone-mapped, straight
// alpha) to write: PNG and JPEG through `file`, TIFF by name (libtiff seeks back to write its
// directory, which a write-only stream cannot give it).
struct DisplayImageSpec {
    ImageFormat format = ImageFormat::Png;
    int width = 0, height = 0;
    int channels = 4;  // RGBA; 3 (RGB) for JPEG
    int bitDepth = 8;  // 16: rows of native-endian uint16 (PNG and TIFF)
    std::string temporaryPath;
    std::FILE* file = nullptr;
    std::string software, sceneHash;
    std::string sceneText;  // PNG embeds it (qjulia:scene)
    int frame = -1;         // qjulia:frame, or -1
    std::string label;      // qjulia:label (PNG), or empty
    // PNG: compress for speed over size (explore's frames, sent over loopback or a tunnel
    // many times a second) rather than for files.
    bool fastest = false;
    // TIFF: BigTIFF's 64-bit offsets, for files that could pass classic TIFF's 4 GiB
    // (needsBigTiff). Not always, since some readers take classic TIFF alone.
    bool bigTiff = false;
};

// Whether a TIFF of these rows could pass the 4 GiB that classic TIFF's 32-bit offsets reach:
// its samples, plus deflate's worst case (stored blocks: 5 bytes in 16 KiB, and a stream's
// header and checksum per strip of 64 rows) and a megabyte for the directory and tags.
inline bool needsBigTiff(int width, int height, int bitDepth) {
    const uint64_t samples = uint64_t(width) * uint64_t(height) * 4 * uint64_t(bitDepth / 8);
    const uint64_t strips = (uint64_t(height) + 63) / 64;
    const uint64_t worst = samples + samples / 3276 + strips * 64 + (uint64_t(1) << 20);
    return worst > UINT32_MAX;
}

// Rows go in from the top; close() finishes the file. Each returns false when it fails, and
// error() says why.
class DisplayImageWriter {
  public:
    virtual ~DisplayImageWriter() = default;
    // `pixels`: rows of width x channels samples of bitDepth bits.
    virtual bool writeRows(int y, int rows, const unsigned char* pixels) = 0;
    virtual bool close() = 0;
    virtual std::string error() const = 0;
};

// The description JPEG and TIFF carry the stamp in (they keep no metadata of ours but a
// description): "qjulia:sceneHash=HEX qjulia:frame=N", the frame left out when negative.
inline std::string stampDescription(const std::string& sceneHash, int frame) {
    std::string text = "qjulia:sceneHash=" + sceneHash;
    if (frame >= 0) text += " qjulia:frame=" + std::to_string(frame);
    return text;
}

}  // namespace qjulia::io
