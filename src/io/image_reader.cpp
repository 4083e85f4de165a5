// src/io/image_reader.cpp
#include "src/io/image_reader.h"

#include <qjulia/error.h>

#include <stdexcept>

#include "src/io/exr_file.h"
#include "src/io/image_format.h"
#include "src/io/oiio_module.h"
#include "src/io/png_file.h"

namespace qjulia::io {

ImageStamp inspectImage(const std::string& path) {
    try {
        // EXR and PNG through their own libraries: a farm resuming a sequence of either never
        // loads OpenImageIO.
        const ImageFormat format = formatForPath(path);
        if (format == ImageFormat::Exr) return inspectExr(path);
        if (format == ImageFormat::Png) return inspectPng(path);
        return oiioModule().inspect(path);
    } catch (const std::exception& e) {
        ImageStamp stamp;
        stamp.problem = e.what();
        return stamp;
    }
}

}  // namespace qjulia::io
