// tests/exr_encoding_test.cpp: how an EXR's samples become its blocks: RGBA as halves rounded
// as Imath rounds them on every SIMD target, the ZIP transform and its deflate against the
// format's own loops, the chunk writer's blocks across bands, and every compression read back.
#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <hwy/targets.h>
#include <isa-l.h>
#include <libdeflate.h>
#include <zlib.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "src/io/exr_zip_block.h"
#include "src/io/half_pack.h"
#include "src/io/image_writer.h"
#include "src/io/zip_deflate.h"
#include "tests/io_support.h"

namespace qjulia::io {
namespace {

using testing::requestFor;
using testing::scratch;
using testing::smallFramebuffer;

// Floats that halves round awkwardly, then seeded random bit patterns over every exponent.
std::vector<float> awkwardFloats() {
    const float inf = std::numeric_limits<float>::infinity();
    std::vector<float> v{0.0f,         -0.0f,    1.0f,         -1.0f,        inf,
                         -inf,         65504.0f, 65519.996f,   65520.0f,     -65520.0f,
                         1e10f,        -1e-10f,  0x1p-24f,     0x1p-25f,     0x1.8p-25f,
                         0x1p-26f,     0x1p-14f, 0x1.ffcp-15f, 1 + 0x1p-11f, 1 + 0x3p-11f,
                         1 + 0x1p-12f, 0.5f,     0.1f,         1.0f / 3};
    std::mt19937 random(20261216);
    for (int i = 0; i < 20000; ++i) {
        float f = std::bit_cast<float>(uint32_t(random()));
        if (std::isnan(f)) continue;  // NaN payloads are not pixels
        v.push_back(f);
        v.push_back(std::ldexp(std::uniform_real_distribution<float>(-1, 1)(random),
                               int(random() % 40) - 28));  // the halves' own range, and near it
    }
    return v;
}

// The loop over targets is the equivalent of HWY_EXPORT_AND_TEST_P: each target this CPU runs.
TEST(HalfPack, EveryTargetRoundsAsImath) {
    const std::vector<float> in = awkwardFloats();
    std::vector<uint16_t> expected(in.size());
    for (std::size_t i = 0; i < in.size(); ++i) expected[i] = Imath::half(in[i]).bits();
    struct RestoreTargets {
        ~RestoreTargets() { hwy::SetSupportedTargetsForTest(0); }
    } restore;  // even when an assertion returns early
    int targets = 0;
    for (const int64_t target : hwy::SupportedAndGeneratedTargets()) {
        hwy::SetSupportedTargetsForTest(target);
        SCOPED_TRACE(hwy::TargetName(target));
        ++targets;
        // Lengths that end on and off a whole vector.
        for (const std::size_t count : {std::size_t(0), std::size_t(1), std::size_t(15),
                                        std::size_t(16), std::size_t(17), in.size()}) {
            std::vector<uint16_t> out(count + 1, 0xdead);
            floatsToHalves(in.data(), count, out.data());
            for (std::size_t i = 0; i < count; ++i)
                ASSERT_EQ(out[i], expected[i]) << "float " << in[i] << " (" << i << ")";
            EXPECT_EQ(out[count], 0xdead) << "nothing past the end";
        }
    }
    EXPECT_GE(targets, 1);
}

// RGBA is stored as half floats, rounded as Imath rounds, with AOVs beside it or without.
TEST(ImageWriter, RgbaIsStoredAsImathHalves) {
    util::Framebuffer fb = smallFramebuffer(13, 7);
    std::mt19937 random(7);
    for (float& value : fb.rgba)
        value = std::ldexp(std::uniform_real_distribution<float>(0, 1)(random),
                           int(random() % 24) - 16);
    for (const std::vector<std::string>& aovs :
         {std::vector<std::string>{}, std::vector<std::string>{"Z", "N"}}) {
        WriteRequest r;
        r.framebuffer = &fb;
        r.fullWidth = 13;
        r.fullHeight = 7;
        r.aovs = aovs;
        const std::string path = scratch("halves.exr").string();
        writeImage(path, r);
        auto in = OIIO::ImageInput::open(path);
        ASSERT_TRUE(in) << OIIO::geterror();
        EXPECT_EQ(in->spec().channelformat(0), OIIO::TypeDesc::HALF);
        std::vector<uint16_t> stored(fb.rgba.size());
        ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::HALF, stored.data()));
        for (std::size_t i = 0; i < stored.size(); ++i)
            ASSERT_EQ(stored[i], Imath::half(fb.rgba[i]).bits())
                << fb.rgba[i] << " at " << i << ", " << aovs.size() << " AOVs";
        if (!aovs.empty()) {
            util::PixelBuffer depth(fb.depth.size());
            ASSERT_TRUE(in->read_image(0, 0, 4, 5, OIIO::TypeDesc::FLOAT, depth.data()));
            EXPECT_EQ(depth, fb.depth);
        }
    }
}

// Every compression qjulia offers writes a file that reads back: exactly for the lossless ones,
// and for DWA with every AOV exact and only the colour approximate.
TEST(ImageWriter, EveryCompressionReadsBack) {
    util::Framebuffer fb = smallFramebuffer(37, 40);  // more rows than a DWAA block
    std::mt19937 random(11);
    for (float& value : fb.rgba) value = std::uniform_real_distribution<float>(0, 1)(random);
    for (float& value : fb.normal) value = std::uniform_real_distribution<float>(-1, 1)(random);
    WriteRequest r;
    r.framebuffer = &fb;
    r.fullWidth = 37;
    r.fullHeight = 40;
    r.aovs = {"N"};
    for (const char* compression :
         {"none", "rle", "zips", "zip", "zip:1", "zip:9", "piz", "dwaa", "dwab"}) {
        r.compression = compression;
        const std::string path = scratch("compression.exr").string();
        writeImage(path, r);
        auto in = OIIO::ImageInput::open(path);
        ASSERT_TRUE(in) << compression << ": " << OIIO::geterror();
        const OIIO::ImageSpec& spec = in->spec();
        std::string stored = spec.get_string_attribute("compression");
        EXPECT_EQ(stored.substr(0, 3), std::string(compression).substr(0, 3)) << compression;
        std::vector<float> pixels(std::size_t(37) * 40 * spec.nchannels);
        ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
        const bool lossy = stored.rfind("dwa", 0) == 0;
        const int nx = spec.channelindex("N.X"), red = spec.channelindex("R");
        double colourError = 0;
        for (std::size_t p = 0; p < std::size_t(37) * 40; ++p) {
            ASSERT_EQ(pixels[p * spec.nchannels + nx], fb.normal[3 * p]) << compression;
            const float expected = float(Imath::half(fb.rgba[4 * p]));
            colourError = std::max(colourError,
                                   double(std::abs(pixels[p * spec.nchannels + red] - expected)));
            if (!lossy) {
                ASSERT_EQ(pixels[p * spec.nchannels + red], expected) << compression;
            }
        }
        EXPECT_LT(colourError, lossy ? 0.5 : 1e-9) << compression;
    }
}

// EXR's ZIP transform (the file format's byte split and predictor) as OpenEXR's Zip::compress
// writes it, one byte at a time: what the SIMD transform must give, for every length.
std::vector<uint8_t> exrZipTransformByteByByte(const std::vector<uint8_t>& raw) {
    std::vector<uint8_t> t(raw.size());
    if (raw.empty()) return t;
    uint8_t* t1 = t.data();
    uint8_t* t2 = t.data() + (raw.size() + 1) / 2;
    for (std::size_t i = 0; i < raw.size(); ++i) *(i % 2 ? t2++ : t1++) = raw[i];
    int p = t[0];
    for (std::size_t i = 1; i < t.size(); ++i) {
        const int d = int(t[i]) - p + (128 + 256);
        p = t[i];
        t[i] = uint8_t(d);
    }
    return t;
}

TEST(ExrZip, TransformIsTheFormatsByteSplitAndPredictor) {
    std::mt19937 random(20261223);
    std::vector<std::size_t> lengths;
    for (std::size_t n = 0; n <= 300; ++n) lengths.push_back(n);
    for (int i = 0; i < 40; ++i) lengths.push_back(300 + random() % 200000);
    for (const std::size_t n : lengths) {
        std::vector<uint8_t> raw(n);
        // Runs and noise, as line blocks of halves and floats hold.
        for (std::size_t i = 0; i < n; ++i) raw[i] = uint8_t(i % 7 < 3 ? i / 7 : random());
        std::vector<uint8_t> got(n + 1, 0xA5);  // one guard byte past the end
        exrZipTransform(raw.data(), n, got.data());
        ASSERT_EQ(got[n], 0xA5) << n;
        got.resize(n);
        ASSERT_EQ(got, exrZipTransformByteByByte(raw)) << "length " << n;
    }
}

// A block that deflate cannot shrink is stored raw, as OpenEXR stores it; one that it can is a
// zlib stream of the transformed bytes.
TEST(ExrZip, BlocksDeflateOrStayRaw) {
    std::mt19937 random(7);
    std::vector<uint8_t> noise(50000), runs(50000);
    for (uint8_t& b : noise) b = uint8_t(random());
    for (std::size_t i = 0; i < runs.size(); ++i) runs[i] = uint8_t(i / 1000);
    ByteBuffer work, out;
    EXPECT_EQ(exrZipBlock(noise.data(), noise.size(), 4, work, out), 0u);
    const std::size_t size = exrZipBlock(runs.data(), runs.size(), 4, work, out);
    ASSERT_GT(size, 0u);
    EXPECT_LT(size, runs.size() / 10);
    std::vector<uint8_t> back(runs.size());
    uLongf backSize = uLongf(back.size());
    ASSERT_EQ(uncompress(back.data(), &backSize, out.data(), uLong(size)), Z_OK);
    EXPECT_EQ(back, exrZipTransformByteByByte(runs));
}

// The process's compress2 is zip_deflate.cpp's (so EXR's ZIP blocks are): levels 1 to 4 give
// igzip's bytes, 5 to 9 libdeflate's, each what that library gives called directly.
TEST(ZipDeflate, Compress2IsIgzipAtTheFastLevelsAndLibdeflateAbove) {
    EXPECT_EQ(zipDeflater().rfind("ISA-L igzip ", 0), 0u) << zipDeflater();
    std::vector<Bytef> source(300000);
    for (std::size_t i = 0; i < source.size(); ++i)
        source[i] = Bytef(std::bit_cast<uint32_t>(std::sin(float(i) * 0.01f)) >> (8 * (i % 4)));
    std::vector<Bytef> expected(compressBound(uLong(source.size()))), got(expected.size());
    for (int level = 1; level <= 9; ++level) {
        std::size_t expectedSize = 0;
        if (level <= 4) {
            const int igzipLevel = level == 1 ? 1 : 2;
            std::vector<uint8_t> tables(igzipLevel == 1 ? ISAL_DEF_LVL1_DEFAULT
                                                        : ISAL_DEF_LVL2_DEFAULT);
            auto s = std::make_unique<isal_zstream>();
            isal_deflate_stateless_init(s.get());
            s->level = uint32_t(igzipLevel);
            s->level_buf = tables.data();
            s->level_buf_size = uint32_t(tables.size());
            s->gzip_flag = IGZIP_ZLIB;
            s->end_of_stream = 1;
            s->next_in = source.data();
            s->avail_in = uint32_t(source.size());
            s->next_out = expected.data();
            s->avail_out = uint32_t(expected.size());
            ASSERT_EQ(isal_deflate_stateless(s.get()), COMP_OK);
            expectedSize = s->total_out;
        } else {
            libdeflate_compressor* c = libdeflate_alloc_compressor(level);
            expectedSize = libdeflate_zlib_compress(c, source.data(), source.size(),
                                                    expected.data(), expected.size());
            libdeflate_free_compressor(c);
        }
        uLongf gotSize = uLongf(got.size());
        ASSERT_EQ(compress2(got.data(), &gotSize, source.data(), uLong(source.size()), level),
                  Z_OK);
        ASSERT_EQ(gotSize, expectedSize) << "level " << level;
        EXPECT_TRUE(std::equal(got.begin(), got.begin() + long(gotSize), expected.begin()))
            << "level " << level;
    }
}

// What compress2 writes is a zlib stream zlib decodes, at every level, for empty, tiny,
// repetitive and incompressible buffers; a destination too small gets zlib's answer and nothing
// written past it.
TEST(ZipDeflate, ZlibReadsBackWhatCompress2Writes) {
    std::mt19937 random(5);
    for (int trial = 0; trial < 60; ++trial) {
        const std::size_t size = trial == 0 ? 0 : trial == 1 ? 1 : random() % 200000;
        std::vector<Bytef> source(size);
        const int kind = trial % 3;  // incompressible, runs, a float ramp's bytes
        for (std::size_t i = 0; i < size; ++i)
            source[i] = kind == 0 ? Bytef(random())
                        : kind == 1
                            ? Bytef((i / 97) % 5)
                            : Bytef(std::bit_cast<uint32_t>(float(i) * 0.25f) >> (8 * (i % 4)));
        for (int level : {Z_DEFAULT_COMPRESSION, 0, 1, 2, 3, 4, 5, 6, 9}) {
            std::vector<Bytef> packed(compressBound(uLong(size)) + 8, 0xab);
            uLongf packedSize = uLongf(packed.size() - 8);
            ASSERT_EQ(compress2(packed.data(), &packedSize, source.data(), uLong(size), level),
                      Z_OK)
                << size << " bytes at level " << level;
            ASSERT_LE(packedSize, packed.size() - 8);
            for (std::size_t i = packed.size() - 8; i < packed.size(); ++i)
                ASSERT_EQ(packed[i], 0xab);
            std::vector<Bytef> back(size + 1);
            uLongf backSize = uLongf(back.size());
            ASSERT_EQ(uncompress(back.data(), &backSize, packed.data(), packedSize), Z_OK)
                << size << " bytes at level " << level;
            ASSERT_EQ(backSize, size);
            ASSERT_TRUE(std::equal(source.begin(), source.end(), back.begin()));
            if (kind == 0 && size > 1000) {
                std::vector<Bytef> small(size / 2 + 8, 0xcd);
                uLongf smallSize = uLongf(size / 2);
                EXPECT_EQ(compress2(small.data(), &smallSize, source.data(), uLong(size), level),
                          Z_BUF_ERROR);
                for (std::size_t i = size / 2; i < small.size(); ++i) ASSERT_EQ(small[i], 0xcd);
            }
        }
    }
    uLongf size = 64;
    Bytef out[64], in[4] = {1, 2, 3, 4};
    EXPECT_EQ(compress2(out, &size, in, 4, 10), Z_STREAM_ERROR);  // zlib's levels end at 9
}

// A single-part scanline EXR as its offset table finds it: the header, and each line block's row
// count and stored bytes. Reads the file's layout itself, as the format's document gives it.
struct ExrBlock {
    int rows;
    std::string stored;
};
struct ExrLayout {
    std::string header;  // through the null byte that ends the attributes
    std::vector<ExrBlock> blocks;
};
ExrLayout exrLayout(const std::filesystem::path& path, int linesPerBlock) {
    std::ifstream in(path, std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(in)), {});
    std::size_t at = 8;  // magic number and version
    int yMin = 0, yMax = -1;
    for (;;) {
        const std::size_t nameEnd = file.find('\0', at);
        const std::string name = file.substr(at, nameEnd - at);
        if (name.empty()) {
            at = nameEnd + 1;
            break;
        }
        const std::size_t typeEnd = file.find('\0', nameEnd + 1);
        int32_t size = 0;
        std::memcpy(&size, file.data() + typeEnd + 1, 4);
        if (name == "dataWindow") {
            std::memcpy(&yMin, file.data() + typeEnd + 5 + 4, 4);
            std::memcpy(&yMax, file.data() + typeEnd + 5 + 12, 4);
        }
        at = typeEnd + 5 + std::size_t(size);
    }
    ExrLayout layout;
    layout.header = file.substr(0, at);
    const int height = yMax - yMin + 1;
    const int blocks = (height + linesPerBlock - 1) / linesPerBlock;
    for (int b = 0; b < blocks; ++b) {
        uint64_t offset = 0;
        std::memcpy(&offset, file.data() + at + 8 * std::size_t(b), 8);
        int32_t size = 0;
        std::memcpy(&size, file.data() + offset + 4, 4);
        layout.blocks.push_back({std::min(linesPerBlock, height - b * linesPerBlock),
                                 file.substr(offset + 8, std::size_t(size))});
    }
    return layout;
}

// A block's bytes as the format's ZIP transform left them: stored raw where deflate could not
// shrink it, else inflated.
std::string decodedBlock(const ExrBlock& block, std::size_t rawSize) {
    if (block.stored.size() == rawSize) return block.stored;
    std::string raw(rawSize, '\0');
    uLongf size = uLongf(rawSize);
    const int status =
        uncompress(reinterpret_cast<Bytef*>(raw.data()), &size,
                   reinterpret_cast<const Bytef*>(block.stored.data()), uLong(block.stored.size()));
    EXPECT_EQ(status, Z_OK);
    EXPECT_EQ(size, rawSize);
    return raw;
}

// However the renderer cuts a frame into bands, the chunk writer makes the same file: a band may
// end inside a line block, which then waits for the next band's rows. For every compression it
// writes, with noise in the AOVs so that some blocks stay raw: the same header and the same
// blocks, and the file reads back exactly. Byte for byte where the deflater is reproducible:
// igzip's streams (ZIP at levels 1 to 4, ZIPS) for one block can differ from run to run here,
// though they always inflate to the same bytes (docs/architecture.md), libdeflate's cannot.
TEST(ExrChunks, BandsOfAnyHeightMakeTheSameFile) {
    constexpr int kWidth = 37, kHeight = 150;
    util::Framebuffer fb = smallFramebuffer(kWidth, kHeight);
    std::mt19937 random(150);
    // The top half smooth; the bottom half noise in every bit that a half or float keeps (finite
    // values of random sign, exponent and mantissa), which deflate cannot shrink.
    const std::size_t pixels = std::size_t(kWidth) * kHeight, half = pixels / 2;
    auto noise = [&](int maxExponent) {
        const uint32_t exponent = 127 - 14 + uint32_t(random() % uint32_t(14 + maxExponent));
        return std::bit_cast<float>((uint32_t(random()) & 0x807FFFFFu) | (exponent << 23));
    };
    for (std::size_t p = 0; p < pixels; ++p) {
        for (int c = 0; c < 4; ++c)
            fb.rgba[4 * p + c] = p < half ? float(p % 251) / 250 : noise(15);
        fb.depth[p] = p < half ? 3.0f : noise(100);
        for (int c = 0; c < 3; ++c) fb.normal[3 * p + c] = p < half ? 0.25f : noise(100);
    }
    WriteRequest r = requestFor(fb);
    r.aovs = {"Z", "N"};
    auto bytes = [](const std::filesystem::path& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    for (const char* compression : {"zip", "zips", "none", "zip:6"}) {
        SCOPED_TRACE(compression);
        r.compression = compression;
        const std::filesystem::path whole = scratch("chunks-whole.exr");
        writeImage(whole.string(), r);
        // Both kinds of block are in the file: deflated ones and raw ones (compressed or not).
        const int lines =
            std::string(compression).substr(0, 4) == "zip:" || std::string(compression) == "zip"
                ? 16
                : 1;
        const std::size_t rawBlock = std::size_t(lines) * kWidth * (4 * 2 + 4 * 4);
        auto rawSize = [&](const ExrBlock& b) {
            return std::size_t(b.rows) * rawBlock / std::size_t(lines);
        };
        const ExrLayout wholeLayout = exrLayout(whole, lines);
        int rawBlocks = 0, smallerBlocks = 0;
        for (const ExrBlock& b : wholeLayout.blocks) {
            if (b.stored.size() == rawSize(b)) ++rawBlocks;
            if (b.stored.size() < rawSize(b)) ++smallerBlocks;
        }
        EXPECT_GT(rawBlocks, 0);
        if (std::string(compression) == "none")
            EXPECT_EQ(smallerBlocks, 0);
        else
            EXPECT_GT(smallerBlocks, 0);
        for (const int bandRows : {1, 7, 16, 23, 64}) {
            SCOPED_TRACE("bands of " + std::to_string(bandRows));
            const std::filesystem::path banded = scratch("chunks-banded.exr");
            {
                ImageStream stream(banded.string(), r, kWidth, kHeight);
                for (int y0 = 0; y0 < kHeight; y0 += bandRows) {
                    util::Framebuffer band;
                    band.width = kWidth;
                    band.height = std::min(bandRows, kHeight - y0);
                    auto rows = [&](const util::PixelBuffer& v, int channels) {
                        const std::size_t at = std::size_t(y0) * kWidth * channels;
                        return util::PixelBuffer(
                            v.begin() + at,
                            v.begin() + at + std::size_t(band.height) * kWidth * channels);
                    };
                    band.rgba = rows(fb.rgba, 4);
                    band.depth = rows(fb.depth, 1);
                    band.normal = rows(fb.normal, 3);
                    stream.write(band, y0);
                }
                stream.commit();
            }
            const ExrLayout bandedLayout = exrLayout(banded, lines);
            ASSERT_EQ(bandedLayout.header, wholeLayout.header);
            ASSERT_EQ(bandedLayout.blocks.size(), wholeLayout.blocks.size());
            for (std::size_t k = 0; k < wholeLayout.blocks.size(); ++k)
                ASSERT_EQ(decodedBlock(bandedLayout.blocks[k], rawSize(bandedLayout.blocks[k])),
                          decodedBlock(wholeLayout.blocks[k], rawSize(wholeLayout.blocks[k])))
                    << "block " << k;
            const bool reproducibleDeflate =
                std::string(compression) == "none" || std::string(compression) == "zip:6";
            if (reproducibleDeflate) {
                ASSERT_EQ(bytes(banded), bytes(whole));
            }
        }
        auto in = OIIO::ImageInput::open(whole.string());
        ASSERT_TRUE(in) << OIIO::geterror();
        const OIIO::ImageSpec& spec = in->spec();
        std::vector<float> pixels(std::size_t(kWidth) * kHeight * spec.nchannels);
        ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
        const int z = spec.channelindex("Z"), nx = spec.channelindex("N.X"),
                  a = spec.channelindex("A");
        ASSERT_GE(z, 0);
        ASSERT_GE(nx, 0);
        for (std::size_t p = 0; p < std::size_t(kWidth) * kHeight; ++p) {
            ASSERT_EQ(pixels[p * spec.nchannels + z], fb.depth[p]) << p;
            ASSERT_EQ(pixels[p * spec.nchannels + nx], fb.normal[3 * p]) << p;
            ASSERT_EQ(pixels[p * spec.nchannels + a], float(Imath::half(fb.rgba[4 * p + 3]))) << p;
        }
    }
}

}  // namespace
}  // namespace qjulia::io
