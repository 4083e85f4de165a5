// src/io/zip_deflate.h: which library compresses the process's one-shot zlib buffers, EXR's ZIP
// line blocks among them (src/io/zip_deflate.cpp says why it is libdeflate).
#pragma once

#include <cstddef>
#include <string>

namespace qjulia::io {

// "libdeflate 1.14" when this process's compress2 is the one in zip_deflate.cpp, as the dynamic
// linker binds it for an executable linked with the io room, or "zlib 1.2.13" when it is zlib's.
std::string zipDeflater();

// What one thread's compressor for `level` holds, as libdeflate 1.14 (or zlib, for the levels it
// keeps) allocates it; a thread keeps it for every later block.
std::size_t zipDeflaterBytes(int level);

}  // namespace qjulia::io
