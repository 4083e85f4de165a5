// src/io/zip_deflate.cpp: zlib's one-shot compress2, for the whole process, through libdeflate.
//
// Why this file exists: OpenEXR 3.1 (Debian 12's) compresses every ZIP and ZIPS line block, and
// the zlib parts of PXR24 and DWA, with one compress2 call per block, and on a still with AOVs
// that deflate was most of the command's CPU time. libdeflate compresses whole buffers in about
// half zlib's time at the same level and size (OpenEXR 3.2 moved to it for that reason), but
// OpenEXR's OutputFile takes no compressor of ours. So the executable defines compress2: the
// dynamic linker binds OpenEXR's calls to an executable's definition before libz's (ELF symbol
// interposition, as an allocator replaces malloc). The output is a zlib stream, as zlib's is, so
// every reader decodes it; libz's other entry points, libpng's streaming deflate among them, are
// untouched. Levels 1 to 9 mean what they mean to zlib; 0 (stored), other levels and a buffer
// libdeflate will not fit go through zlib's own deflate, so every answer is the one zlib gives.
#include "src/io/zip_deflate.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <libdeflate.h>
#include <zlib.h>

#include <array>
#include <climits>

namespace {

// libdeflate's compressors hold their level's tables and are not shared between threads: one per
// level and thread, made when first used and freed as the thread ends.
struct Compressors {
    std::array<libdeflate_compressor*, 10> byLevel{};
    ~Compressors() {
        for (libdeflate_compressor* c : byLevel) libdeflate_free_compressor(c);
    }
    libdeflate_compressor* at(int level) {
        libdeflate_compressor*& c = byLevel[std::size_t(level)];
        if (!c) c = libdeflate_alloc_compressor(level);
        return c;
    }
};

thread_local Compressors compressors;

// What zlib's compress2 does, through its streaming deflate, for the levels libdeflate is not
// asked to take. Buffers past 4 GiB go in pieces, since z_stream counts in 32 bits.
int compressWithZlib(Bytef* dest, uLongf* destLen, const Bytef* source, uLong sourceLen,
                     int level) {
    z_stream stream{};
    const int init = deflateInit(&stream, level);
    if (init != Z_OK) return init;
    stream.next_in = const_cast<Bytef*>(source);
    stream.next_out = dest;
    uLong inLeft = sourceLen, outLeft = *destLen;
    int status = Z_OK;
    do {
        if (stream.avail_out == 0) {
            stream.avail_out = uInt(outLeft > UINT_MAX ? UINT_MAX : outLeft);
            outLeft -= stream.avail_out;
        }
        if (stream.avail_in == 0) {
            stream.avail_in = uInt(inLeft > UINT_MAX ? UINT_MAX : inLeft);
            inLeft -= stream.avail_in;
        }
        status = deflate(&stream, inLeft ? Z_NO_FLUSH : Z_FINISH);
    } while (status == Z_OK);
    *destLen = stream.total_out;
    deflateEnd(&stream);
    return status == Z_STREAM_END ? Z_OK : status;
}

}  // namespace

extern "C" int compress2(Bytef* dest, uLongf* destLen, const Bytef* source, uLong sourceLen,
                         int level) {
    if (level == Z_DEFAULT_COMPRESSION) level = 6;  // zlib's default
    if (level < 1 || level > 9) return compressWithZlib(dest, destLen, source, sourceLen, level);
    libdeflate_compressor* compressor = compressors.at(level);
    if (!compressor) return Z_MEM_ERROR;
    const std::size_t written =
        libdeflate_zlib_compress(compressor, source, sourceLen, dest, *destLen);
    // libdeflate gives up where its worst case passes the space left, which for incompressible
    // data can be a few bytes more than zlib needs: zlib then decides, as it would have.
    if (written == 0) return compressWithZlib(dest, destLen, source, sourceLen, level);
    *destLen = uLongf(written);
    return Z_OK;
}

namespace qjulia::io {

std::string zipDeflater() {
    if (::dlsym(RTLD_DEFAULT, "compress2") == reinterpret_cast<void*>(&compress2))
        return "libdeflate " LIBDEFLATE_VERSION_STRING;
    return fmt::format("zlib {}", zlibVersion());
}

std::size_t zipDeflaterBytes(int level) {
    if (level == Z_DEFAULT_COMPRESSION) level = 6;
    if (level == 1) return std::size_t(201) << 10;  // measured with mallinfo2
    if (level >= 2 && level <= 9) return std::size_t(656) << 10;
    return std::size_t(268) << 10;  // zlib's deflate state with its default window and memLevel
}

}  // namespace qjulia::io
