// src/io/jpeg_tiff/module_parts.h: the JPEG and TIFF module's entry points, a file per format.
#pragma once

#include "src/io/jpeg_tiff_module.h"

namespace qjulia::io::jpeg_tiff {

// Each throws std::runtime_error with the library's message when it fails; module.cpp turns that
// into the module's results.
std::unique_ptr<DisplayImageWriter> openJpeg(const DisplayImageSpec& spec);
ImageStamp inspectJpeg(const std::string& path);
std::unique_ptr<DisplayImageWriter> openTiff(const DisplayImageSpec& spec);
ImageStamp inspectTiff(const std::string& path);

}  // namespace qjulia::io::jpeg_tiff
