// src/io/oiio_module.h: the OpenImageIO module, what it offers and how it is loaded.
//
// Debian's OpenImageIO links about 260 shared libraries (OpenCV, GDAL, DCMTK, ffmpeg, ...), and
// loading them took most of a second before main() ran, while a render needs none of them (EXR
// goes through OpenEXR, PNG through libpng, JPEG and TIFF through their own libraries). So what
// uses OpenImageIO, the contact sheets that read a sequence's frames of any format, is built
// into a module, libqjulia_oiio.so, which oiioModule() opens with dlopen the first time a
// command needs it. The module is built with the executable, by the same compiler, so C++ types
// cross between the two; exceptions do not: every entry point reports a failure through its
// result.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace qjulia::io {

// Bumped whenever OiioModule or the types it passes change: a module from another build is
// refused instead of misread.
constexpr int kOiioModuleInterface = 3;

struct SheetCell {
    std::string image;  // a finished frame or variant
    std::string label;  // written under it
};

struct OiioModule {
    int interface = 0;  // kOiioModuleInterface
    // The cells in rows of `columns`, labelled, encoded in the format `path`'s extension names
    // into *encoded. False, with *error set, when an image cannot be read or the sheet encoded.
    bool (*composeContactSheet)(const std::vector<SheetCell>& cells, int columns, double exposure,
                                const std::string& path, std::vector<unsigned char>* encoded,
                                std::string* error) = nullptr;
};

// The module, loaded on the first call. Throws IoError saying where it looked and why it could
// not load it.
const OiioModule& oiioModule();

// Where oiioModule() loads the module from: $QJULIA_OIIO_MODULE when set, else beside the
// executable (a build folder), else the installed lib/qjulia folder relative to it.
std::string oiioModulePath();

// True once oiioModule() has loaded it (for tests that check a command did not).
bool oiioModuleLoaded();

}  // namespace qjulia::io

// The module's one exported symbol.
extern "C" const qjulia::io::OiioModule* qjulia_oiio_module();
