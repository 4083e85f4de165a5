// src/io/image_format.h: which image format a path names, and the limits of each format.
#pragma once

#include <string>

namespace qjulia::io {

enum class ImageFormat { Exr, Png, Jpeg, Tiff };

// By extension, case-insensitively. Throws std::invalid_argument naming the supported extensions
// for anything else.
ImageFormat formatForPath(const std::string& path);

// Whether files of the format store the scene's AOVs: EXR, as extra channels; the others hold
// colour alone.
inline bool holdsAovs(ImageFormat format) { return format == ImageFormat::Exr; }

// Throws UsageError (bad input) when a width x height image cannot be written in the format
// `path` asks for: JPEG stops at 65500 pixels a side (libjpeg's limit).
void checkImageSize(const std::string& path, int width, int height);

// Throws UsageError when `path`'s format cannot hold `bitDepth` bits a channel ([output]
// bit_depth): 16 is for PNG and TIFF; JPEG holds 8, and EXR is half and float whatever it says.
void checkBitDepth(const std::string& path, int bitDepth);

}  // namespace qjulia::io
