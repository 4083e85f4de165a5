// src/io/image_format.h: which image format a path names, and the limits of each format.
#pragma once

#include <string>

namespace qjulia::io {

enum class ImageFormat { Exr, Png, Jpeg, Tiff };

// By extension, case-insensitively. Throws std::invalid_argument naming the supported extensions
// for anything else.
ImageFormat formatForPath(const std::string& path);

// Throws UsageError (bad input) when a width x height image cannot be written in the format
// `path` asks for: JPEG stops at 65500 pixels a side (libjpeg's limit).
void checkImageSize(const std::string& path, int width, int height);

}  // namespace qjulia::io
