// src/io/zip_deflate.h: which library compresses the process's one-shot zlib buffers, EXR's ZIP
// line blocks among them (src/io/zip_deflate.cpp says why it is ISA-L's igzip and libdeflate).
#pragma once

#include <cstddef>
#include <string>

namespace qjulia::io {

// "ISA-L igzip 2.30 at levels 1-4, libdeflate 1.14 at 5-9" when this process's compress2 is the
// one in zip_deflate.cpp, as the dynamic linker binds it for an executable linked with the io
// room, or "zlib 1.2.13" when it is zlib's.
std::string zipDeflater();

// What one thread's compressor for `level` holds, as igzip, libdeflate 1.14 or zlib (for the
// levels it keeps) allocates it; a thread keeps it for every later block.
std::size_t zipDeflaterBytes(int level);

}  // namespace qjulia::io
