// src/io/jpeg_tiff_module.cpp: finding and opening libqjulia_jpeg_tiff.so on first use.
#include "src/io/jpeg_tiff_module.h"

#include "src/util/module_loader.h"

namespace qjulia::io {

std::string jpegTiffModulePath() {
    return util::modulePath("libqjulia_jpeg_tiff.so", "QJULIA_JPEG_TIFF_MODULE");
}

const JpegTiffModule& jpegTiffModule() {
    const util::ModuleNames names{"qjulia_jpeg_tiff_module", "JPEG and TIFF module",
                                  "JPEG and TIFF images need",
                                  "EXR and PNG need no module; set QJULIA_JPEG_TIFF_MODULE to "
                                  "the module's path if it is elsewhere"};
    return util::openModuleOnce<JpegTiffModule>(jpegTiffModulePath(), names,
                                                kJpegTiffModuleInterface);
}

}  // namespace qjulia::io
