// src/io/exr_chunks.h: an EXR written through OpenEXR Core's chunk API, its blocks packed and
// compressed here (no compression, ZIP and ZIPS).
//
// Why not OpenEXR's C++ writer for these: it prepares every ZIP block with two scalar byte loops
// ahead of the deflate, nearly half of the write's CPU time for a still with AOVs, and it takes
// no compressor of ours. Core (exr_write_scanline_chunk) takes blocks as the file holds them, so
// this writer packs the band's lines, transforms and deflates each block (exr_zip_block.h) on
// TBB's threads, and leaves the header and the offset table to Core. OpenEXR 3.1's Core has no
// DWA encoder, so the other compressions stay with the C++ writer (exr_file.cpp).
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "src/util/framebuffer.h"

namespace qjulia::io {

// What the header holds beside the required attributes and the channel list.
struct ExrAttributes {
    std::vector<std::pair<std::string, std::string>> strings;
    std::vector<std::pair<std::string, float>> floats;
    std::vector<std::pair<std::string, int>> ints;
    std::vector<std::pair<std::string, std::array<float, 16>>> matrices;  // row by row
    bool rec709Chromaticities = false;  // Rec.709 primaries, D65 white
};

// One channel of the file and where a band holds it.
struct ExrChannelSource {
    std::string name;
    bool half;  // stored as half from the band's floats (RGBA), else as float
    util::PixelBuffer util::Framebuffer::*buffer;
    int stride, offset;  // floats per pixel in the buffer, and this channel's index among them
};

// Where the crop lies: its data window inside the full image's display window.
struct ExrWindow {
    int fullWidth = 0, fullHeight = 0;
    int originX = 0, originY = 0, width = 0, height = 0;
};

enum class ExrBlocks { None, Zip, Zips };

class ExrChunkWriter {
  public:
    // Writes the header through `file` (the caller's, written from its start). When `header` is
    // not null it receives the header's bytes as written. `threads` bounds the blocks in flight
    // (0: every block on the calling thread). Throws IoError naming `name`.
    ExrChunkWriter(std::FILE* file, const std::string& name, const ExrWindow& window,
                   ExrBlocks blocks, int zipLevel, std::vector<ExrChannelSource> channels,
                   const ExrAttributes& attributes, int threads, std::string* header);
    ~ExrChunkWriter();
    ExrChunkWriter(const ExrChunkWriter&) = delete;
    ExrChunkWriter& operator=(const ExrChunkWriter&) = delete;

    // Rows [y, y + band.height) of the crop, in order from the top. A block that the band ends
    // inside waits for the next band's rows. Between groups of blocks a set `cancel` throws
    // Interrupted.
    void write(const util::Framebuffer& band, int y, const std::atomic<int>* cancel);
    // Writes the offset table; the file is whole once `file` is flushed.
    void finish();

    struct State;

  private:
    std::unique_ptr<State> state_;
};

// The bytes an ExrChunkWriter holds at once, beside the band's own buffers.
std::size_t exrChunkWriterBytes(int width, ExrBlocks blocks,
                                const std::vector<ExrChannelSource>& channels, int threads);

}  // namespace qjulia::io
