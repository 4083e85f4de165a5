// src/io/exr_file.h: EXR files written and read through OpenEXR itself.
//
// OpenEXR is the format's own library, a handful of shared libraries where OpenImageIO is
// hundreds (src/io/oiio_module.h). ZIP, ZIPS and uncompressed files go through OpenEXR Core's
// chunk API with blocks made here (exr_chunks.h says why); RLE, PIZ, DWAA and DWAB through its
// C++ writer, which compresses on OpenEXR's thread pool. RGBA is stored as half, every AOV as
// float, straight from the band's buffers, with the qjulia:* attributes and the data window of a
// crop inside the full image's display window.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdio>
#include <memory>
#include <string>

#include "src/io/image_reader.h"
#include "src/io/image_writer.h"

namespace qjulia::io {

// One EXR, written band by band through `file` (the caller's, which it neither closes nor
// flushes). Throws IoError naming `name` when OpenEXR or a write fails.
class ExrWriter {
  public:
    ExrWriter(std::FILE* file, const std::string& name, const WriteRequest& request, int width,
              int height);
    ~ExrWriter();
    ExrWriter(const ExrWriter&) = delete;
    ExrWriter& operator=(const ExrWriter&) = delete;

    // Rows [y, y + band.height) of the crop, in order from the top, in slices of a few line
    // blocks; between them a set `cancel` throws Interrupted.
    void write(const util::Framebuffer& band, int y, const std::atomic<int>* cancel = nullptr);
    // Writes the line offset table, and `renderSeconds` into the header where the request asked
    // for it at commit (ImageMetadata::renderSecondsAtCommit). The file is whole once `file` is
    // flushed without error.
    void finish(double renderSeconds = -1);

  private:
    struct State;
    std::unique_ptr<State> state_;
};

// The bytes an EXR writer holds at once for a width-pixel crop with the request's AOVs, beside the
// band's own buffers: the half RGBA of a band of `bandRows`, and OpenEXR's line buffers (each a
// block of scan lines, raw and compressed, one pair per thread and then some) with each thread's
// deflate compressor.
std::size_t exrWriterBytes(int width, int bandRows, const WriteRequest& request);

// Whether `path` opens as an EXR and every line block reads back, with its qjulia attributes.
ImageStamp inspectExr(const std::string& path);

// The qjulia:scene attribute of an EXR, from its header alone; empty when it has none. Throws
// std::runtime_error naming the file when it cannot be read as an EXR.
std::string exrScene(const std::string& path);

}  // namespace qjulia::io
