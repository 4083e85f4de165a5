// tests/io_test.cpp: images written by qjulia and read back by OpenImageIO: EXR channels,
// metadata and data windows, display images at 8 and 16 bits, previews, streams in bands, atomic
// writes that leave nothing behind on failure, and the stamps --resume reads. How EXR samples
// become blocks is tests/exr_encoding_test.cpp's.
#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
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

#include "src/io/image_reader.h"
#include "src/io/image_writer.h"
#include "src/io/jpeg_tiff_module.h"
#include "src/io/srgb.h"
#include "tests/io_support.h"

namespace qjulia::io {
namespace {

using testing::emptyFolder;
using testing::requestFor;
using testing::scratch;
using testing::smallFramebuffer;

TEST(ImageWriter, ExrChannelsMetadataAndDataWindow) {
    const util::Framebuffer fb = smallFramebuffer(8, 4);
    WriteRequest r;
    r.framebuffer = &fb;
    r.fullWidth = 32;
    r.fullHeight = 16;
    r.originX = 10;
    r.originY = 6;
    r.aovs = {"Z", "N", "P", "id", "iterations", "steps"};
    r.metadata = {"0.1.0", "0123456789abcdef", "[image]\n", "AVX3", 1.5, false, -1, "", {}, {}};
    const std::string path = scratch("aovs.exr").string();
    writeImage(path, r);

    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec& spec = in->spec();
    const std::vector<std::string> expected{"R",   "G",   "B",          "A",    "Z",
                                            "N.X", "N.Y", "N.Z",        "P.X",  "P.Y",
                                            "P.Z", "id",  "iterations", "steps"};
    std::vector<std::string> names(spec.channelnames.begin(), spec.channelnames.end());
    // OpenEXR stores channels sorted by name; compare as sets.
    std::sort(names.begin(), names.end());
    std::vector<std::string> sortedExpected = expected;
    std::sort(sortedExpected.begin(), sortedExpected.end());
    EXPECT_EQ(names, sortedExpected);
    EXPECT_EQ(spec.x, 10);
    EXPECT_EQ(spec.y, 6);
    EXPECT_EQ(spec.width, 8);
    EXPECT_EQ(spec.full_width, 32);
    EXPECT_EQ(spec.full_height, 16);
    EXPECT_EQ(spec.get_string_attribute("compression"), "zip");
    EXPECT_EQ(spec.get_string_attribute("qjulia:sceneHash"), "0123456789abcdef");
    EXPECT_EQ(spec.get_string_attribute("qjulia:kernel"), "AVX3");
    EXPECT_EQ(spec.get_string_attribute("qjulia:version"), "0.1.0");
    const int r0 = spec.channelindex("R"), z = spec.channelindex("Z");
    EXPECT_EQ(spec.channelformat(r0), OIIO::TypeDesc::HALF);
    EXPECT_EQ(spec.channelformat(z), OIIO::TypeDesc::FLOAT);
    std::vector<float> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
    EXPECT_FLOAT_EQ(pixels[z], 2.0f);
    EXPECT_FLOAT_EQ(pixels[spec.channelindex("iterations")], 7.5f);
    in->close();
}

TEST(ImageWriter, PreviewsAndFormatsByExtension) {
    EXPECT_EQ(formatForPath("a.EXR"), ImageFormat::Exr);
    EXPECT_EQ(formatForPath("a.png"), ImageFormat::Png);
    EXPECT_EQ(formatForPath("a.jpeg"), ImageFormat::Jpeg);
    EXPECT_EQ(formatForPath("a.tif"), ImageFormat::Tiff);
    EXPECT_THROW(formatForPath("a.gif2"), std::invalid_argument);
    const util::Framebuffer fb = smallFramebuffer(4, 4);
    WriteRequest r;
    r.framebuffer = &fb;
    r.fullWidth = r.fullHeight = 4;
    for (const char* name : {"p.png", "p.jpg", "p.tif"}) {
        const std::string path = scratch(name).string();
        writeImage(path, r);
        auto in = OIIO::ImageInput::open(path);
        ASSERT_TRUE(in) << name;
        EXPECT_EQ(in->spec().format, OIIO::TypeDesc::UINT8) << name;
        std::vector<unsigned char> px(std::size_t(16) * in->spec().nchannels);
        ASSERT_TRUE(
            in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::UINT8, px.data()));
        EXPECT_NEAR(px[0], 188, 2) << "linear 0.5 is sRGB 188";
    }
}

// Display images store straight alpha, as PNG and TIFF define it: a premultiplied half-covered
// pixel keeps its colour, at 8 bits and at 16.
TEST(ImageWriter, DisplayImagesAreStraightAlphaAtEightAndSixteenBits) {
    util::Framebuffer fb = smallFramebuffer(4, 2);
    for (int a = 0; a < 3; ++a) fb.rgba[a] = 0.25f;  // pixel 0: colour 0.5 at half coverage
    fb.rgba[3] = 0.5f;
    for (int a = 0; a < 4; ++a) fb.rgba[4 + a] = 0;  // pixel 1: nothing
    WriteRequest r;
    r.framebuffer = &fb;
    r.fullWidth = 4;
    r.fullHeight = 2;
    for (const int depth : {8, 16})
        for (const char* name : {"alpha.png", "alpha.tif"}) {
            r.bitDepth = depth;
            const std::string path = scratch(std::to_string(depth) + name).string();
            writeImage(path, r);
            // The samples as stored: OpenImageIO premultiplies on reading unless asked not to.
            OIIO::ImageSpec config;
            config.attribute("oiio:UnassociatedAlpha", 1);
            auto in = OIIO::ImageInput::open(path, &config);
            ASSERT_TRUE(in) << name;
            EXPECT_EQ(in->spec().format,
                      depth == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16)
                << name;
            std::vector<uint16_t> px(std::size_t(8) * in->spec().nchannels);
            ASSERT_TRUE(
                in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::UINT16, px.data()));
            // Read as 16 bits either way: OpenImageIO widens 8-bit values by 257.
            const double srgbHalf =
                std::lround(toSrgb(0.5f) * (depth == 8 ? 255 : 65535)) * (depth == 8 ? 257 : 1);
            EXPECT_EQ(px[0], srgbHalf) << name << " at " << depth;
            EXPECT_EQ(px[3], depth == 8 ? 128 * 257 : 32768) << name;
            EXPECT_EQ(px[4 + 3], 0) << name;
        }
}

// JPEG and TIFF say what wrote them and carry the stamp where other tools read a description
// (TIFF's tag, JPEG's EXIF block), and a TIFF says its alpha is straight, so that readers that
// premultiply (OpenImageIO does) get the colour back.
TEST(ImageWriter, JpegAndTiffCarrySoftwareStampAndAlphaKind) {
    util::Framebuffer fb = smallFramebuffer(4, 2);
    for (int a = 0; a < 3; ++a) fb.rgba[a] = 0.25f;  // colour 0.5 at half coverage
    fb.rgba[3] = 0.5f;
    WriteRequest r = requestFor(fb);
    r.metadata.version = "9.8.7";
    r.metadata.sceneHash = "0123456789abcdef";
    r.metadata.frame = 41;
    for (const char* name : {"tags.jpg", "tags.tif"}) {
        const std::string path = scratch(name).string();
        writeImage(path, r);
        auto in = OIIO::ImageInput::open(path);
        ASSERT_TRUE(in) << name;
        EXPECT_EQ(in->spec().get_string_attribute("Software"), "qjulia 9.8.7") << name;
        EXPECT_EQ(in->spec().get_string_attribute("ImageDescription"),
                  "qjulia:sceneHash=0123456789abcdef qjulia:frame=41")
            << name;
        if (std::string(name) == "tags.tif") {
            EXPECT_EQ(in->spec().get_int_attribute("tiff:UnassociatedAlpha"), 1);
            float px[4 * 8];
            ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, px));
            // The stored sRGB byte of 0.5, times the stored alpha (128): premultiplied again.
            const double stored = std::lround(toSrgb(0.5f) * 255) / 255.0;
            EXPECT_NEAR(px[0], stored * (128 / 255.0), 1e-6) << "premultiplied on reading";
        }
        const ImageStamp stamp = inspectImage(path);
        EXPECT_TRUE(stamp.complete) << name << ": " << stamp.problem;
        EXPECT_EQ(stamp.sceneHash, "0123456789abcdef") << name;
        EXPECT_EQ(stamp.frame, 41) << name;
    }
}

// Classic TIFF's offsets are 32 bits: a TIFF whose strips could pass 4 GiB is written as
// BigTIFF, and only then, since some readers take classic TIFF alone.
TEST(ImageWriter, BigTiffWhereClassicTiffCouldOverflow) {
    EXPECT_FALSE(needsBigTiff(1920, 1080, 16));
    EXPECT_FALSE(needsBigTiff(23170, 23170, 8));   // 2.1 GB of samples
    EXPECT_TRUE(needsBigTiff(23170, 23170, 16));   // 4.29 GB of samples and deflate's margin
    EXPECT_FALSE(needsBigTiff(32768, 15000, 16));  // 3.9 GB: room for the worst case
    EXPECT_TRUE(needsBigTiff(32768, 16384, 16));   // exactly 4 GiB of samples
    EXPECT_TRUE(needsBigTiff(65535, 65535, 8));    // no overflow in the arithmetic

    // The BigTIFF route itself, on rows small enough for a test, through the module.
    const std::string path = scratch("big.tif").string();
    DisplayImageSpec spec;
    spec.format = ImageFormat::Tiff;
    spec.width = 3;
    spec.height = 70;  // two strips
    spec.bitDepth = 16;
    spec.temporaryPath = path;
    spec.software = "qjulia test";
    spec.sceneHash = "00ff00ff00ff00ff";
    spec.frame = 7;
    spec.bigTiff = true;
    std::vector<uint16_t> rows(std::size_t(spec.width) * spec.height * 4);
    // Opaque, so that OpenImageIO's premultiplying on reading leaves the colour as written.
    for (std::size_t i = 0; i < rows.size(); ++i) rows[i] = i % 4 == 3 ? 65535 : uint16_t(i * 977);
    {
        std::string why;
        auto writer = jpegTiffModule().openDisplayImage(spec, &why);
        ASSERT_TRUE(writer) << why;
        ASSERT_TRUE(
            writer->writeRows(0, spec.height, reinterpret_cast<const unsigned char*>(rows.data())))
            << writer->error();
        ASSERT_TRUE(writer->close()) << writer->error();
    }
    char magic[4] = {};
    std::ifstream(path, std::ios::binary).read(magic, 4);
    EXPECT_EQ(std::string(magic, 4), std::string("II\x2b\0", 4)) << "BigTIFF's version 43";
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().get_string_attribute("Software"), "qjulia test");
    EXPECT_EQ(in->spec().get_int_attribute("tiff:UnassociatedAlpha"), 1);
    std::vector<uint16_t> back(rows.size());
    ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT16, back.data()));
    in->close();
    EXPECT_EQ(back, rows);
    const ImageStamp stamp = inspectImage(path);
    EXPECT_TRUE(stamp.complete) << stamp.problem;
    EXPECT_EQ(stamp.sceneHash, "00ff00ff00ff00ff");
    EXPECT_EQ(stamp.frame, 7);
}

TEST(ImageWriter, FailuresLeaveNothingBehind) {
    const util::Framebuffer fb = smallFramebuffer(4, 4);
    WriteRequest r;
    r.framebuffer = &fb;
    r.fullWidth = r.fullHeight = 4;
    const std::filesystem::path dir = emptyFolder("failures");
    // An existing image is only ever replaced whole.
    const std::filesystem::path keep = dir / "keep.exr";
    writeImage(keep.string(), r);
    const auto size = std::filesystem::file_size(keep);
    EXPECT_THROW(writeImage((dir / "missing" / "x.exr").string(), r), IoError);
    EXPECT_THROW(writeImage(dir.string() + "/", r), std::exception);
    std::filesystem::create_directories(dir / "adir.exr");
    EXPECT_THROW(writeImage((dir / "adir.exr").string(), r), IoError);
    // Only keep.exr and the directory we made: no temporary files.
    int entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
        ++entries;
        EXPECT_TRUE(e.path().filename() == "keep.exr" || e.path().filename() == "adir.exr")
            << e.path();
    }
    EXPECT_EQ(entries, 2);
    EXPECT_EQ(std::filesystem::file_size(keep), size);
}

TEST(ImageStream, BandsMakeTheSameFileAsAWholeWrite) {
    util::Framebuffer fb = smallFramebuffer(8, 10);
    for (std::size_t i = 0; i < fb.rgba.size(); ++i) fb.rgba[i] = float(i % 97) / 97;
    for (std::size_t i = 0; i < fb.depth.size(); ++i) fb.depth[i] = float(i);
    WriteRequest r;
    r.framebuffer = &fb;
    r.fullWidth = 8;
    r.fullHeight = 10;
    r.aovs = {"Z", "N"};
    const std::filesystem::path whole = scratch("whole.exr"), banded = scratch("banded.exr");
    writeImage(whole.string(), r);
    {
        ImageStream stream(banded.string(), r, 8, 10);
        for (int y0 = 0; y0 < 10; y0 += 3) {
            util::Framebuffer band;
            band.width = 8;
            band.height = std::min(3, 10 - y0);
            auto rows = [&](const util::PixelBuffer& v, int channels) {
                return util::PixelBuffer(v.begin() + std::size_t(y0) * 8 * channels,
                                         v.begin() + std::size_t(y0 + band.height) * 8 * channels);
            };
            band.rgba = rows(fb.rgba, 4);
            band.depth = rows(fb.depth, 1);
            band.normal = rows(fb.normal, 3);
            stream.write(band, y0);
        }
        stream.commit();
    }
    auto pixels = [](const std::filesystem::path& path) {
        auto in = OIIO::ImageInput::open(path.string());
        std::vector<float> v(std::size_t(in->spec().image_pixels()) * in->spec().nchannels);
        in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeDesc::FLOAT, v.data());
        return v;
    };
    EXPECT_EQ(pixels(whole), pixels(banded));
}

// A frame of several 64-row slices (64, 64 and 22 rows), every pixel's colour different from its
// neighbours', and a request to write it.
constexpr int kSlicedWidth = 37, kSlicedHeight = 150;
util::Framebuffer slicedFramebuffer() {
    util::Framebuffer fb = smallFramebuffer(kSlicedWidth, kSlicedHeight);
    for (std::size_t p = 0; p < std::size_t(kSlicedWidth) * kSlicedHeight; ++p)
        for (int a = 0; a < 3; ++a) fb.rgba[4 * p + a] = float((p * 3 + a) % 251) / 250;
    return fb;
}

// Writes the request's RGBA through an ImageStream as two bands, rows [0, split) and the rest.
void writeInTwoBands(const std::string& path, const WriteRequest& r, int split) {
    const util::Framebuffer& fb = *r.framebuffer;
    ImageStream stream(path, r, fb.width, fb.height);
    for (const auto& [y0, rows] : {std::pair{0, split}, std::pair{split, fb.height - split}}) {
        util::Framebuffer band;
        band.width = fb.width;
        band.height = rows;
        band.rgba.assign(fb.rgba.begin() + std::size_t(y0) * fb.width * 4,
                         fb.rgba.begin() + std::size_t(y0 + rows) * fb.width * 4);
        stream.write(band, y0);
    }
    stream.commit();
}

// Display images go out in slices of rows, each converted while the one before is encoded: a
// band of several slices, written whole or as two bands, has every pixel where it belongs. (Not
// in the tsan preset: OpenImageIO's reading threads are not instrumented; the next test is.)
TEST(DisplayImage, RowsCrossSlicesInOrder) {
    constexpr int kWidth = kSlicedWidth, kHeight = kSlicedHeight;
    const util::Framebuffer fb = slicedFramebuffer();
    WriteRequest r = requestFor(fb);
    for (const int depth : {8, 16})
        for (const bool banded : {false, true})
            for (const char* name : {"slices.png", "slices.tif"}) {
                SCOPED_TRACE(std::string(name) + (banded ? " in two bands" : " whole") + " at " +
                             std::to_string(depth));
                r.bitDepth = depth;
                const std::string path = scratch(std::to_string(depth) + name).string();
                if (!banded) {
                    writeImage(path, r);
                } else {
                    writeInTwoBands(path, r, 100);
                }
                auto in = OIIO::ImageInput::open(path);
                ASSERT_TRUE(in);
                std::vector<uint16_t> px(std::size_t(kWidth) * kHeight * 4);
                ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::UINT16, px.data()));
                int wrong = 0;
                for (std::size_t p = 0; p < std::size_t(kWidth) * kHeight; ++p)
                    for (int a = 0; a < 3; ++a) {
                        const float c = fb.rgba[4 * p + a];
                        const long expected = depth == 8 ? std::lround(toSrgb(c) * 255) * 257
                                                         : std::lround(toSrgb(c) * 65535);
                        wrong += px[4 * p + a] != expected;
                    }
                EXPECT_EQ(wrong, 0);
            }
}

// A still streams band by band, its header written before its first band: the render time it
// learns at the end goes into the header's qjulia:renderSeconds at commit, and nothing else of
// the file changes (a label that names the attribute is left alone). (Not named ImageStream.*,
// which the tsan preset runs: OpenImageIO reads it back.)
TEST(ExrHeader, RenderSecondsAreFilledInAtCommit) {
    const util::Framebuffer fb = smallFramebuffer(8, 64);
    WriteRequest r = requestFor(fb);
    r.aovs = {"Z"};
    r.metadata.sceneHash = "0011223344556677";
    r.metadata.label = "qjulia:renderSeconds";
    r.metadata.renderSecondsAtCommit = true;
    const std::string path = scratch("seconds.exr").string();
    {
        ImageStream stream(path, r, 8, 64);
        const util::Framebuffer band = smallFramebuffer(8, 32);
        stream.write(band, 0);
        stream.write(band, 32);
        stream.commit(1.25);
    }
    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in);
    EXPECT_EQ(in->spec().get_float_attribute("qjulia:renderSeconds"), 1.25f);
    EXPECT_EQ(in->spec().get_string_attribute("qjulia:label"), "qjulia:renderSeconds");
    EXPECT_EQ(in->spec().get_string_attribute("qjulia:sceneHash"), "0011223344556677");
    const ImageStamp stamp = inspectImage(path);
    EXPECT_TRUE(stamp.complete) << stamp.problem;
    // Without the request, no attribute at all.
    r.metadata.renderSecondsAtCommit = false;
    r.metadata.renderSeconds = -1;
    writeImage(path, r);
    EXPECT_FALSE(OIIO::ImageInput::open(path)->spec().find_attribute("qjulia:renderSeconds"));
}

// The same slices for the tsan preset, which checks the converter task against the encoder:
// PNG alone (libpng, no OpenImageIO threads), whole and in two bands, byte for byte the same.
TEST(ImageStream, PngSlicesAreTheSameWholeOrBanded) {
    const util::Framebuffer fb = slicedFramebuffer();
    WriteRequest r = requestFor(fb);
    auto bytesOf = [](const std::filesystem::path& path) {
        std::ifstream in(path, std::ios::binary);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    for (const int depth : {8, 16}) {
        r.bitDepth = depth;
        const std::filesystem::path whole = scratch("slices-whole.png");
        const std::filesystem::path banded = scratch("slices-banded.png");
        writeImage(whole.string(), r);
        writeInTwoBands(banded.string(), r, 100);
        const std::string a = bytesOf(whole), b = bytesOf(banded);
        EXPECT_EQ(a.substr(0, 4), "\x89PNG") << depth;
        EXPECT_TRUE(a == b) << depth << "-bit: the banded PNG differs from the whole one";
    }
}

TEST(ImageStream, AnAbandonedStreamLeavesNothingAndKeepsTheOldFile) {
    const util::Framebuffer fb = smallFramebuffer(4, 4);
    WriteRequest r;
    r.framebuffer = &fb;
    r.fullWidth = r.fullHeight = 4;
    const std::filesystem::path dir = emptyFolder("abandoned");
    const std::filesystem::path target = dir / "poster.exr";
    writeImage(target.string(), r);
    const auto size = std::filesystem::file_size(target);
    {
        ImageStream stream(target.string(), r, 4, 8);  // half written, then interrupted
        stream.write(fb, 0);
    }
    int entries = 0;
    for (const auto& e : std::filesystem::directory_iterator(dir)) ++entries, (void)e;
    EXPECT_EQ(entries, 1) << "the temporary file is gone";
    EXPECT_EQ(std::filesystem::file_size(target), size) << "the old image is untouched";
}

// What --resume and --status read: each format's qjulia stamp, and a cut file as incomplete.
TEST(ImageReader, StampsOfEveryFormatAndCutFiles) {
    const util::Framebuffer fb = smallFramebuffer(64, 48);
    WriteRequest r;
    r.framebuffer = &fb;
    r.fullWidth = 64;
    r.fullHeight = 48;
    r.aovs = {"Z"};
    r.metadata = {"0.1.0", "00ff00ff00ff00ff", "[image]\n", "AVX2", 0.5, false,
                  7,       "frame 7",          {},          {}};
    const std::filesystem::path dir = emptyFolder("stamps");
    for (const char* name : {"f.exr", "f.png", "f.tif", "f.jpg"}) {
        const std::string path = (dir / name).string();
        writeImage(path, r);
        const ImageStamp stamp = inspectImage(path);
        EXPECT_TRUE(stamp.complete) << name << ": " << stamp.problem;
        EXPECT_EQ(stamp.sceneHash, "00ff00ff00ff00ff") << name;
        EXPECT_EQ(stamp.frame, 7) << name;
        // The first half of the file: opens, or not, but never reads back whole.
        const auto size = std::filesystem::file_size(path);
        std::filesystem::resize_file(path, size / 2);
        const ImageStamp cut = inspectImage(path);
        EXPECT_FALSE(cut.complete) << name;
        EXPECT_FALSE(cut.problem.empty()) << name;
    }
    const ImageStamp missing = inspectImage((dir / "missing.png").string());
    EXPECT_FALSE(missing.complete);
    EXPECT_NE(missing.problem.find("missing.png"), std::string::npos) << missing.problem;
}

// --resume reads whatever file is under a frame's name: a JPEG or TIFF with any of its header
// bytes changed (the EXIF block's offsets and counts, TIFF's directory) is read without a fault,
// and either reads back whole or says why not. Run under AddressSanitizer in CI.
TEST(ImageReader, DamagedJpegAndTiffHeadersAreReadSafely) {
    const util::Framebuffer fb = smallFramebuffer(16, 8);
    WriteRequest r = requestFor(fb);
    r.metadata.version = "0.1.0";
    r.metadata.sceneHash = "00ff00ff00ff00ff";
    r.metadata.frame = 3;
    const std::filesystem::path dir = emptyFolder("damaged");
    std::mt19937 random(11);
    for (const char* name : {"d.jpg", "d.tif"}) {
        const std::string path = (dir / name).string();
        writeImage(path, r);
        std::ifstream in(path, std::ios::binary);
        const std::vector<char> good((std::istreambuf_iterator<char>(in)), {});
        // JPEG: the markers before the image data (SOI, JFIF, EXIF); TIFF: the whole file,
        // whose directory is at its end.
        const std::size_t span = std::string(name) == "d.jpg" ? 140 : good.size();
        ASSERT_GE(good.size(), span);
        int complete = 0;
        for (int c = 0; c < 300; ++c) {
            std::vector<char> bad = good;
            for (int k = 0, n = 1 + int(random() % 4); k < n; ++k)
                bad[random() % span] = char(random());
            std::ofstream(path, std::ios::binary).write(bad.data(), std::streamsize(bad.size()));
            const ImageStamp stamp = inspectImage(path);
            EXPECT_TRUE(stamp.complete || !stamp.problem.empty()) << name << " case " << c;
            complete += stamp.complete;
        }
        EXPECT_GT(complete, 0) << name << ": no damage was harmless: the test reads nothing";
    }
}

// The 8-bit table gives exactly the byte of the formula it replaced, at and around every step.
TEST(SrgbBytes, EqualsTheRoundedCurveEverywhere) {
    const SrgbBytes& table = srgbBytes();
    auto direct = [](float c) { return uint8_t(std::lround(toSrgb(c) * 255)); };
    std::mt19937 random(3);
    for (int i = 0; i < 200000; ++i) {
        const float c = std::uniform_real_distribution<float>(-0.5f, 1.5f)(random);
        ASSERT_EQ(table(c), direct(c)) << c;
        const float small = std::ldexp(c, -int(random() % 20));
        ASSERT_EQ(table(small), direct(small)) << small;
    }
    for (int k = 0; k <= 1024; ++k) {
        const float at = float(k) / 1024;
        for (float c : {at, std::nextafter(at, 0.0f), std::nextafter(at, 2.0f)})
            ASSERT_EQ(table(c), direct(c)) << c;
    }
    EXPECT_EQ(table(std::numeric_limits<float>::quiet_NaN()), 0);
    EXPECT_EQ(table(std::numeric_limits<float>::infinity()), 255);
    EXPECT_EQ(table(-std::numeric_limits<float>::infinity()), 0);
}

}  // namespace
}  // namespace qjulia::io
