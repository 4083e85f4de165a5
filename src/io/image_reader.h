// src/io/image_reader.h: what a finished image says about itself, for --resume and --status.
#pragma once

#include <string>

namespace qjulia::io {

struct ImageStamp {
    bool complete = false;  // it opened and every pixel read back
    std::string problem;    // why not, when not
    std::string sceneHash;  // qjulia:sceneHash, or empty
    int frame = -1;         // qjulia:frame, or -1
};

// Opens `path` and reads all of its pixels (a truncated file fails here): EXR through OpenEXR,
// PNG through libpng, JPEG and TIFF through the OpenImageIO module.
ImageStamp inspectImage(const std::string& path);

// The scene as rendered that an EXR (qjulia:scene) or PNG (its qjulia:scene text) of qjulia
// embeds. Throws std::invalid_argument when the image has none or is of another format,
// std::runtime_error naming the file when it cannot be read.
std::string embeddedScene(const std::string& path);

}  // namespace qjulia::io
