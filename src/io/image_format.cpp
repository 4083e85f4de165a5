// src/io/image_format.cpp
#include "src/io/image_format.h"

#include <fmt/format.h>
#include <qjulia/error.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace qjulia::io {

ImageFormat formatForPath(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    if (ext == ".exr") return ImageFormat::Exr;
    if (ext == ".png") return ImageFormat::Png;
    if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::Jpeg;
    if (ext == ".tif" || ext == ".tiff") return ImageFormat::Tiff;
    throw std::invalid_argument(
        fmt::format("output {}: unknown extension '{}'; use .exr, .png, .jpg, .jpeg, .tif or .tiff",
                    path, ext));
}

void checkImageSize(const std::string& path, int width, int height) {
    constexpr int kJpegLimit = 65500;
    if (formatForPath(path) == ImageFormat::Jpeg && (width > kJpegLimit || height > kJpegLimit))
        throw UsageError(fmt::format(
            "{}: a JPEG is at most {} pixels wide and high, and this image is {}x{}; write .png, "
            ".tif or .exr instead",
            path, kJpegLimit, width, height));
}

void checkBitDepth(const std::string& path, int bitDepth) {
    if (bitDepth == 16 && formatForPath(path) == ImageFormat::Jpeg)
        throw UsageError(fmt::format(
            "{}: a JPEG holds 8 bits a channel, and output.bit_depth is 16; write .png or .tif",
            path));
}

}  // namespace qjulia::io
