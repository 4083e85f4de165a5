// src/io/jpeg_tiff/module.cpp: libqjulia_jpeg_tiff.so's one exported symbol and the table of
// its entry points, which catch every exception before it can cross into the executable.
#include <algorithm>
#include <exception>
#include <string>

#include "src/io/jpeg_tiff/module_parts.h"

namespace qjulia::io::jpeg_tiff {

namespace {

std::unique_ptr<DisplayImageWriter> openDisplayImage(const DisplayImageSpec& spec,
                                                     std::string* error) {
    try {
        if (spec.format == ImageFormat::Jpeg) return openJpeg(spec);
        if (spec.format == ImageFormat::Tiff) return openTiff(spec);
        *error = "the JPEG and TIFF module writes neither PNG nor EXR";
    } catch (const std::exception& e) {
        *error = e.what();
    }
    return nullptr;
}

// The executable sends only .jpg, .jpeg, .tif and .tiff here (image_reader.cpp).
bool isJpegPath(std::string path) {
    std::transform(path.begin(), path.end(), path.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    const auto endsWith = [&](const char* tail) {
        const std::string t(tail);
        return path.size() >= t.size() && path.compare(path.size() - t.size(), t.size(), t) == 0;
    };
    return endsWith(".jpg") || endsWith(".jpeg");
}

ImageStamp inspect(const std::string& path) {
    try {
        return isJpegPath(path) ? inspectJpeg(path) : inspectTiff(path);
    } catch (const std::exception& e) {
        ImageStamp stamp;
        stamp.problem = e.what();
        return stamp;
    }
}

const JpegTiffModule kModule{kJpegTiffModuleInterface, &openDisplayImage, &inspect};

}  // namespace

}  // namespace qjulia::io::jpeg_tiff

extern "C" __attribute__((visibility("default"))) const qjulia::io::JpegTiffModule*
qjulia_jpeg_tiff_module() {
    return &qjulia::io::jpeg_tiff::kModule;
}
