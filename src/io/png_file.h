// src/io/png_file.h: 8-bit PNG written and read through libpng itself.
//
// PNG is the preview of every render and the usual 8-bit output, and going through OpenImageIO
// would load its few hundred libraries for each one (src/io/oiio_module.h); libpng is one. Rows
// are compressed at zlib's fastest level, with libpng's adaptive filters.
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "src/io/image_reader.h"
#include "src/io/oiio_module.h"

namespace qjulia::io {

// One PNG of `spec` (format Png, `file` set), written rows at a time through spec.file, which
// it neither closes nor flushes. Throws IoError naming `name` when libpng fails.
class PngWriter {
  public:
    PngWriter(const std::string& name, const EightBitImageSpec& spec);
    ~PngWriter();
    PngWriter(const PngWriter&) = delete;
    PngWriter& operator=(const PngWriter&) = delete;

    // `rows` rows of width x channels bytes, in order from the top.
    void writeRows(int rows, const unsigned char* pixels);
    // The image's end; the file is whole once spec.file is flushed without error.
    void finish();

  private:
    struct State;
    std::unique_ptr<State> state_;
};

// Whether `path` opens as a PNG and every row decodes, with its qjulia text chunks.
ImageStamp inspectPng(const std::string& path);

}  // namespace qjulia::io
