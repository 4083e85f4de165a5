// src/io/image_reader.cpp
#include "src/io/image_reader.h"

#include <fmt/format.h>
#include <qjulia/error.h>

#include <stdexcept>

#include "src/io/exr_file.h"
#include "src/io/image_format.h"
#include "src/io/jpeg_tiff_module.h"
#include "src/io/png_file.h"

namespace qjulia::io {

ImageStamp inspectImage(const std::string& path) {
    try {
        // EXR and PNG through libraries the binary links; JPEG and TIFF through the module.
        const ImageFormat format = formatForPath(path);
        if (format == ImageFormat::Exr) return inspectExr(path);
        if (format == ImageFormat::Png) return inspectPng(path);
        return jpegTiffModule().inspect(path);
    } catch (const std::exception& e) {
        ImageStamp stamp;
        stamp.problem = e.what();
        return stamp;
    }
}

std::string embeddedScene(const std::string& path) {
    const ImageFormat format = formatForPath(path);
    if (format != ImageFormat::Exr && format != ImageFormat::Png)
        throw std::invalid_argument(
            fmt::format("--from {}: only EXR and PNG images carry their scene", path));
    const std::string text = format == ImageFormat::Exr ? exrScene(path) : pngScene(path);
    if (text.empty())
        throw std::invalid_argument(
            fmt::format("--from {}: the image holds no qjulia scene (qjulia:scene)", path));
    return text;
}

}  // namespace qjulia::io
