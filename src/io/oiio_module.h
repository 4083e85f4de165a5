// src/io/oiio_module.h: the OpenImageIO module, what it offers and how it is loaded.
//
// Debian's OpenImageIO links about 260 shared libraries (OpenCV, GDAL, DCMTK, ffmpeg, ...), and
// loading them took most of a second before main() ran, while a render that writes EXR (through
// OpenEXR) needs none of them. So everything that uses OpenImageIO (JPEG and TIFF,
// reading those back, contact sheets) is built into a module, libqjulia_oiio.so, which
// oiioModule() opens with dlopen the first time a command needs it. The module is built with
// the executable, by the same compiler, so C++ types cross between the two; exceptions do not:
// every entry point reports a failure through its result.
#pragma once

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "src/io/image_format.h"
#include "src/io/image_reader.h"

namespace qjulia::io {

// Bumped whenever OiioModule or the types it passes change: a module from another build is
// refused instead of misread.
constexpr int kOiioModuleInterface = 2;

// An sRGB image of 8 or 16 bits a channel (display-referred: exposed, tone-mapped, straight
// alpha) to write: PNG through `file`, JPEG into `memory` (libjpeg ends the process
// when a write fails, so it never writes a file itself), TIFF by name (libtiff reads back what
// it wrote, which a write-only stream cannot give it).
struct DisplayImageSpec {
    ImageFormat format = ImageFormat::Png;
    int width = 0, height = 0;
    int channels = 4;  // RGBA; 3 (RGB) for JPEG
    int bitDepth = 8;  // 16: rows of native-endian uint16 (PNG and TIFF)
    std::string temporaryPath;
    std::FILE* file = nullptr;
    std::vector<unsigned char>* memory = nullptr;
    std::string software, sceneHash;
    std::string sceneText;  // PNG embeds it (qjulia:scene)
    int frame = -1;         // qjulia:frame, or -1
    std::string label;      // qjulia:label, or empty
    // PNG: compress for speed over size (explore's frames, sent over loopback or a tunnel
    // many times a second) rather than for files.
    bool fastest = false;
};

// Rows go in from the top; close() finishes the file. Each returns false when it fails, and
// error() says why.
class DisplayImageWriter {
  public:
    virtual ~DisplayImageWriter() = default;
    // `pixels`: rows of width x channels samples of bitDepth bits.
    virtual bool writeRows(int y, int rows, const unsigned char* pixels) = 0;
    virtual bool close() = 0;
    virtual std::string error() const = 0;
};

struct SheetCell {
    std::string image;  // a finished frame or variant
    std::string label;  // written under it
};

struct OiioModule {
    int interface = 0;  // kOiioModuleInterface
    // "2.4.7"
    std::string (*libraryVersion)() = nullptr;
    // Null, with *error set, when the file cannot be opened.
    std::unique_ptr<DisplayImageWriter> (*openDisplayImage)(const DisplayImageSpec& spec,
                                                            std::string* error) = nullptr;
    // What an image of any format says about itself, every pixel read back.
    ImageStamp (*inspect)(const std::string& path) = nullptr;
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
