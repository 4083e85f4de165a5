// src/io/jpeg_tiff_module.h: the JPEG and TIFF module, what it offers and how it is loaded.
//
// JPEG goes through libjpeg-turbo and TIFF through libtiff, each the format's own library. They
// live in a module, libqjulia_jpeg_tiff.so, opened with dlopen the first time a command writes or
// reads either, because Debian's libtiff brings six more libraries (WebP, Zstandard, LZMA, LERC,
// JBIG, libjpeg) that every other command would otherwise load at start-up. The module is built
// with the executable, by the same compiler, so C++ types cross between the two; exceptions do
// not: every entry point reports a failure through its result.
#pragma once

#include <memory>
#include <string>

#include "src/io/display_image.h"
#include "src/io/image_reader.h"

namespace qjulia::io {

// Bumped whenever JpegTiffModule or the types it passes change: a module from another build is
// refused instead of misread.
constexpr int kJpegTiffModuleInterface = 2;

struct JpegTiffModule {
    int interface = 0;  // kJpegTiffModuleInterface
    // The JPEG (spec.file) or TIFF (spec.temporaryPath) of `spec`, opened for its rows. Null,
    // with *error set, when it cannot be started.
    std::unique_ptr<DisplayImageWriter> (*openDisplayImage)(const DisplayImageSpec& spec,
                                                            std::string* error) = nullptr;
    // A JPEG's or TIFF's stamp (its description), every pixel decoded.
    ImageStamp (*inspect)(const std::string& path) = nullptr;
};

// The module, loaded on the first call. Throws IoError saying where it looked and why it could
// not load it.
const JpegTiffModule& jpegTiffModule();

// Where jpegTiffModule() loads the module from: $QJULIA_JPEG_TIFF_MODULE when set, else beside
// the executable (a build folder), else the installed lib/qjulia folder relative to it.
std::string jpegTiffModulePath();

}  // namespace qjulia::io

// The module's one exported symbol.
extern "C" const qjulia::io::JpegTiffModule* qjulia_jpeg_tiff_module();
