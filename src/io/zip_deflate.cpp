// src/io/zip_deflate.cpp: zlib's one-shot compress2, for the whole process, through ISA-L's igzip
// and libdeflate.
//
// Why this file exists: OpenEXR 3.1 (Debian 12's) compresses every ZIP and ZIPS line block, and
// the zlib parts of PXR24 and DWA, with one compress2 call per block, and on a still with AOVs
// that deflate was most of the command's CPU time. OpenEXR's OutputFile takes no compressor of
// ours, so the executable defines compress2: the dynamic linker binds OpenEXR's calls to an
// executable's definition before libz's (ELF symbol interposition, as an allocator replaces
// malloc). The output is a zlib stream, as zlib's is, so every reader decodes it; libz's other
// entry points, libpng's streaming deflate among them, are untouched.
//
// Which deflater takes a level (the figures are in docs/performance.md):
// - 1 to 4, the fast levels and EXR's default of 4: ISA-L's igzip (level 1 for 1, level 2 for
//   2 to 4), hand-written SIMD that deflates EXR's blocks in under half libdeflate's time at
//   level 4, for files 2-10% larger (about zlib level 1's size);
// - 5 to 9: libdeflate at that level, which compresses whole buffers in about half zlib's time
//   at the same level and size (OpenEXR 3.2 moved to it for that reason);
// - 0 (stored), other levels, and a buffer that a library declines for want of space: zlib's
//   own deflate, so every answer is one zlib would accept.
#include "src/io/zip_deflate.h"

#include <dlfcn.h>
#include <fmt/format.h>
#include <isa-l.h>
#include <libdeflate.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <climits>
#include <memory>
#include <vector>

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

// igzip's stream state (82 KiB) and its level's hash tables, per thread as libdeflate's are.
struct Igzip {
    isal_zstream stream;
    std::vector<uint8_t> levelBuffer[3];  // by igzip level; level 0 needs none
};

thread_local std::unique_ptr<Igzip> igzip;

constexpr uint32_t kIgzipLevelBytes[3] = {0, ISAL_DEF_LVL1_DEFAULT, ISAL_DEF_LVL2_DEFAULT};

int igzipLevel(int zlibLevel) { return zlibLevel == 1 ? 1 : 2; }

// Returns false where igzip declines (no room for its output, or a buffer past 4 GiB, which its
// 32-bit counts cannot take): zlib then decides.
bool compressWithIgzip(Bytef* dest, uLongf* destLen, const Bytef* source, uLong sourceLen,
                       int zlibLevel) {
    if (sourceLen > UINT32_MAX) return false;
    if (!igzip) igzip = std::make_unique<Igzip>();
    const int level = igzipLevel(zlibLevel);
    std::vector<uint8_t>& tables = igzip->levelBuffer[level];
    tables.resize(kIgzipLevelBytes[level]);
    isal_zstream& s = igzip->stream;
    isal_deflate_stateless_init(&s);
    s.level = uint32_t(level);
    s.level_buf = tables.data();
    s.level_buf_size = uint32_t(tables.size());
    s.gzip_flag = IGZIP_ZLIB;
    s.end_of_stream = 1;
    s.flush = NO_FLUSH;
    s.next_in = const_cast<uint8_t*>(source);
    s.avail_in = uint32_t(sourceLen);
    s.next_out = dest;
    s.avail_out = uint32_t(std::min<uLongf>(*destLen, UINT32_MAX));
    if (isal_deflate_stateless(&s) != COMP_OK) return false;
    *destLen = s.total_out;
    return true;
}

// What zlib's compress2 does, through its streaming deflate, for the levels neither library is
// asked to take and the buffers they decline. Buffers past 4 GiB go in pieces, since z_stream
// counts in 32 bits.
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
    if (level <= 4) {
        if (compressWithIgzip(dest, destLen, source, sourceLen, level)) return Z_OK;
        return compressWithZlib(dest, destLen, source, sourceLen, level);
    }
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
        return fmt::format("ISA-L igzip {}.{} at levels 1-4, libdeflate {} at 5-9",
                           ISAL_MAJOR_VERSION, ISAL_MINOR_VERSION, LIBDEFLATE_VERSION_STRING);
    return fmt::format("zlib {}", zlibVersion());
}

std::size_t zipDeflaterBytes(int level) {
    if (level == Z_DEFAULT_COMPRESSION) level = 6;
    if (level >= 1 && level <= 4) return sizeof(isal_zstream) + kIgzipLevelBytes[igzipLevel(level)];
    if (level >= 5 && level <= 9) return std::size_t(656) << 10;  // measured with mallinfo2
    return std::size_t(268) << 10;  // zlib's deflate state with its default window and memLevel
}

}  // namespace qjulia::io
