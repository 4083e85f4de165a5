// src/io/png_file.h: 8- and 16-bit PNG written and read through libpng itself.
//
// PNG is the preview of every render and the usual display output, and going through OpenImageIO
// would load its few hundred libraries for each one (src/io/oiio_module.h); libpng is one. Rows
// are compressed at zlib's fastest level, with libpng's adaptive filters.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "src/io/display_image.h"
#include "src/io/image_reader.h"

namespace qjulia::io {

// One PNG of `spec` (format Png, `file` set), written rows at a time through spec.file, which
// it neither closes nor flushes. Throws IoError naming `name` when libpng fails.
class PngWriter {
  public:
    PngWriter(const std::string& name, const DisplayImageSpec& spec);
    ~PngWriter();
    PngWriter(const PngWriter&) = delete;
    PngWriter& operator=(const PngWriter&) = delete;

    // `rows` rows of width x channels samples (bytes, or native-endian uint16 at 16 bits), in
    // order from the top.
    void writeRows(int rows, const unsigned char* pixels);
    // The image's end; the file is whole once spec.file is flushed without error.
    void finish();

  private:
    struct State;
    std::unique_ptr<State> state_;
};

// Whether `path` opens as a PNG and every row decodes, with its qjulia text chunks.
ImageStamp inspectPng(const std::string& path);

// The scene a PNG of qjulia embeds (its qjulia:scene text); empty when it has none. Throws
// std::runtime_error naming the file when it cannot be read as a PNG.
std::string pngScene(const std::string& path);

}  // namespace qjulia::io
