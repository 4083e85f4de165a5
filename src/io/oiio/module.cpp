// src/io/oiio/module.cpp: libqjulia_oiio.so's one exported symbol, the table of its entry points,
// and reading images back. Built without fmt: OpenImageIO bundles its own copy, and two copies
// in one library would clash.
#include <OpenImageIO/imageio.h>
#include <OpenImageIO/oiioversion.h>

#include <cstdlib>
#include <exception>
#include <sstream>
#include <string>

#include "src/io/oiio/module_parts.h"

namespace qjulia::io::oiio {

ImageStamp inspect(const std::string& path) {
    ImageStamp stamp;
    std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(path);
    if (!in) {
        stamp.problem = OIIO::geterror();
        return stamp;
    }
    const OIIO::ImageSpec& spec = in->spec();
    // "qjulia:sceneHash=HEX qjulia:frame=N", the description display_writer.cpp writes.
    std::istringstream description(spec.get_string_attribute("ImageDescription"));
    for (std::string word; description >> word;) {
        const std::size_t equals = word.find('=');
        const std::string key = word.substr(0, equals), value = word.substr(equals + 1);
        if (equals == std::string::npos) continue;
        if (key == "qjulia:sceneHash") stamp.sceneHash = value;
        if (key == "qjulia:frame") stamp.frame = std::atoi(value.c_str());
    }
    std::vector<float> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data())) {
        stamp.problem = in->geterror();
        return stamp;
    }
    stamp.complete = true;
    return stamp;
}

namespace {

// The library loaded, which may be newer than the headers the module was built with.
std::string libraryVersion() {
    const int v = OIIO::openimageio_version();
    return std::to_string(v / 10000) + "." + std::to_string(v / 100 % 100) + "." +
           std::to_string(v % 100);
}

// Nothing may escape into the executable (see oiio_module.h): std::bad_alloc included.
std::unique_ptr<DisplayImageWriter> openDisplayImageCaught(const DisplayImageSpec& spec,
                                                           std::string* error) {
    try {
        return openDisplayImage(spec, error);
    } catch (const std::exception& e) {
        *error = e.what();
        return nullptr;
    }
}

ImageStamp inspectCaught(const std::string& path) {
    try {
        return inspect(path);
    } catch (const std::exception& e) {
        ImageStamp stamp;
        stamp.problem = e.what();
        return stamp;
    }
}

bool composeContactSheetCaught(const std::vector<SheetCell>& cells, int columns, double exposure,
                               const std::string& path, std::vector<unsigned char>* encoded,
                               std::string* error) {
    try {
        return composeContactSheet(cells, columns, exposure, path, encoded, error);
    } catch (const std::exception& e) {
        *error = std::string("contact sheet: ") + e.what();
        return false;
    }
}

const OiioModule kModule{kOiioModuleInterface, &libraryVersion, &openDisplayImageCaught,
                         &inspectCaught, &composeContactSheetCaught};

}  // namespace

}  // namespace qjulia::io::oiio

extern "C" __attribute__((visibility("default"))) const qjulia::io::OiioModule*
qjulia_oiio_module() {
    return &qjulia::io::oiio::kModule;
}
