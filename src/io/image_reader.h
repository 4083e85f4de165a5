// src/io/image_reader.h: what a finished image says about itself, for --resume and --status.
#pragma once

#include <cstdlib>
#include <sstream>
#include <string>

namespace qjulia::io {

struct ImageStamp {
    bool complete = false;  // it opened and every pixel read back
    std::string problem;    // why not, when not
    std::string sceneHash;  // qjulia:sceneHash, or empty
    int frame = -1;         // qjulia:frame, or -1
};

// The scene hash and frame of a JPEG's or TIFF's description (stampDescription's words), into
// `stamp`; other words are skipped.
inline void readStampDescription(const std::string& description, ImageStamp& stamp) {
    std::istringstream words(description);
    for (std::string word; words >> word;) {
        const std::size_t equals = word.find('=');
        if (equals == std::string::npos) continue;
        const std::string key = word.substr(0, equals), value = word.substr(equals + 1);
        if (key == "qjulia:sceneHash") stamp.sceneHash = value;
        if (key == "qjulia:frame") stamp.frame = std::atoi(value.c_str());
    }
}

// Opens `path` and reads all of its pixels (a truncated file fails here): EXR through OpenEXR,
// PNG through libpng, JPEG and TIFF through the JPEG and TIFF module
// (src/io/jpeg_tiff_module.h).
ImageStamp inspectImage(const std::string& path);

// The scene as rendered that an EXR (qjulia:scene) or PNG (its qjulia:scene text) of qjulia
// embeds. Throws std::invalid_argument when the image has none or is of another format,
// std::runtime_error naming the file when it cannot be read.
std::string embeddedScene(const std::string& path);

}  // namespace qjulia::io
