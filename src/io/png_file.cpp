// src/io/png_file.cpp
//
// libpng reports errors by longjmp to the setjmp of the call that failed. Every libpng call is
// therefore made from a small function whose frame holds nothing with a destructor between its
// setjmp and the call (pngCall), and the C++ error is raised after the jump, outside libpng.
#include "src/io/png_file.h"

#include <fmt/format.h>
#include <png.h>
#include <qjulia/error.h>
#include <zlib.h>

#include <bit>
#include <csetjmp>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace qjulia::io {

namespace {

// libpng's message of the failure, kept until the caller raises it.
struct PngErrors {
    char message[256] = {};
};

void onError(png_structp png, png_const_charp message) {
    auto* errors = static_cast<PngErrors*>(png_get_error_ptr(png));
    std::snprintf(errors->message, sizeof errors->message, "%s", message);
    png_longjmp(png, 1);
}

void onWarning(png_structp, png_const_charp) {}

void writeToFile(png_structp png, png_bytep data, png_size_t length) {
    // A short write leaves the FILE's error flag set, which the caller's close reports.
    (void)std::fwrite(data, 1, length, static_cast<std::FILE*>(png_get_io_ptr(png)));
}

void flushNothing(png_structp) {}

// Runs f under png's error handling: true when it returned normally.
template <typename F>
bool pngCall(png_structp png, F&& f) {
    if (setjmp(png_jmpbuf(png))) return false;
    f();
    return true;
}

}  // namespace

struct PngWriter::State {
    std::string name;
    PngErrors errors;
    png_structp png = nullptr;
    png_infop info = nullptr;
    int width = 0, channels = 4, bytesPerSample = 1;

    ~State() {
        if (png) png_destroy_write_struct(&png, &info);
    }
    [[noreturn]] void fail() const {
        throw IoError(fmt::format("cannot write {}: {}", name, errors.message));
    }
};

PngWriter::PngWriter(const std::string& name, const DisplayImageSpec& spec)
    : state_(std::make_unique<State>()) {
    State& s = *state_;
    s.name = name;
    s.width = spec.width;
    s.channels = spec.channels;
    s.bytesPerSample = spec.bitDepth / 8;
    s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &s.errors, onError, onWarning);
    if (!s.png) throw IoError(fmt::format("cannot write {}: libpng could not start", name));
    s.info = png_create_info_struct(s.png);
    if (!s.info) throw IoError(fmt::format("cannot write {}: out of memory", name));

    // The text chunks, built before libpng runs: none of it may throw inside pngCall.
    const std::string frame = spec.frame >= 0 ? std::to_string(spec.frame) : std::string();
    std::vector<std::pair<const char*, const std::string*>> texts{
        {"Software", &spec.software}, {"qjulia:sceneHash", &spec.sceneHash}};
    if (spec.frame >= 0) texts.push_back({"qjulia:frame", &frame});
    if (!spec.label.empty()) texts.push_back({"qjulia:label", &spec.label});
    // The scene as rendered, zlib-compressed (zTXt), for `qjulia render --from`.
    if (!spec.sceneText.empty()) texts.push_back({"qjulia:scene", &spec.sceneText});
    std::vector<png_text> chunks(texts.size());
    for (std::size_t i = 0; i < texts.size(); ++i) {
        chunks[i].compression = texts[i].second == &spec.sceneText ? PNG_TEXT_COMPRESSION_zTXt
                                                                   : PNG_TEXT_COMPRESSION_NONE;
        chunks[i].key = const_cast<char*>(texts[i].first);
        chunks[i].text = const_cast<char*>(texts[i].second->c_str());
        chunks[i].text_length = texts[i].second->size();
    }
    png_structp png = s.png;
    png_infop info = s.info;
    std::FILE* file = spec.file;
    const int colour = spec.channels == 4 ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB;
    png_textp text = chunks.data();
    const int textCount = int(chunks.size());
    const png_uint_32 width = png_uint_32(spec.width), height = png_uint_32(spec.height);
    const int depth = spec.bitDepth;
    const bool fastest = spec.fastest;
    if (!pngCall(png, [=] {
            png_set_write_fn(png, file, writeToFile, flushNothing);
            png_set_compression_level(png, 1);
            png_set_filter(png, 0, PNG_FILTER_UP);
            if (fastest) {
                png_set_compression_strategy(png, Z_RLE);
                png_set_filter(png, 0, PNG_FILTER_SUB);
            }
            png_set_IHDR(png, info, width, height, depth, colour, PNG_INTERLACE_NONE,
                         PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
            png_set_sRGB_gAMA_and_cHRM(png, info, PNG_sRGB_INTENT_PERCEPTUAL);
            png_set_text(png, info, text, textCount);
            png_write_info(png, info);
            // PNG's 16-bit samples are big-endian; ours are the machine's.
            if (depth == 16 && std::endian::native == std::endian::little) png_set_swap(png);
        }))
        s.fail();
}

PngWriter::~PngWriter() = default;

void PngWriter::writeRows(int rows, const unsigned char* pixels) {
    State& s = *state_;
    png_structp png = s.png;
    const std::size_t rowBytes = std::size_t(s.width) * s.channels * s.bytesPerSample;
    if (!pngCall(png, [=] {
            for (int r = 0; r < rows; ++r)
                png_write_row(png, const_cast<png_bytep>(pixels + std::size_t(r) * rowBytes));
        }))
        s.fail();
}

void PngWriter::finish() {
    State& s = *state_;
    png_structp png = s.png;
    png_infop info = s.info;
    if (!pngCall(png, [=] { png_write_end(png, info); })) s.fail();
}

namespace {

struct PngReading {
    PngErrors errors;
    png_structp png = nullptr;
    png_infop info = nullptr;
    std::FILE* file = nullptr;
    ~PngReading() {
        if (png) png_destroy_read_struct(&png, &info, nullptr);
        if (file) std::fclose(file);
    }
};

}  // namespace

std::string pngScene(const std::string& path) {
    PngReading r;
    r.file = std::fopen(path.c_str(), "rb");
    if (!r.file)
        throw std::runtime_error(fmt::format("cannot read {}: {}", path, std::strerror(errno)));
    r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r.errors, onError, onWarning);
    if (r.png) r.info = png_create_info_struct(r.png);
    if (!r.info) throw std::runtime_error(fmt::format("cannot read {}: out of memory", path));
    png_structp png = r.png;
    png_infop info = r.info;
    std::FILE* file = r.file;
    png_textp text = nullptr;
    int textCount = 0;
    // The scene's chunk comes before the image data: the header is all that is read.
    if (!pngCall(png, [&] {
            png_init_io(png, file);
            png_read_info(png, info);
            png_get_text(png, info, &text, &textCount);
        }))
        throw std::runtime_error(fmt::format("cannot read {}: {}", path, r.errors.message));
    for (int i = 0; i < textCount; ++i)
        if (std::strcmp(text[i].key, "qjulia:scene") == 0)
            return std::string(text[i].text, text[i].text_length);
    return "";
}

ImageStamp inspectPng(const std::string& path) {
    ImageStamp stamp;
    PngReading r;
    r.file = std::fopen(path.c_str(), "rb");
    if (!r.file) {
        stamp.problem = fmt::format("cannot open {}: {}", path, std::strerror(errno));
        return stamp;
    }
    r.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r.errors, onError, onWarning);
    if (r.png) r.info = png_create_info_struct(r.png);
    if (!r.info) {
        stamp.problem = "libpng could not start";
        return stamp;
    }
    png_structp png = r.png;
    png_infop info = r.info;
    std::FILE* file = r.file;
    png_textp text = nullptr;
    int textCount = 0;
    png_uint_32 height = 0;
    png_size_t rowBytes = 0;
    int passes = 1;
    if (!pngCall(png, [&] {
            png_init_io(png, file);
            png_read_info(png, info);
            png_get_text(png, info, &text, &textCount);
            height = png_get_image_height(png, info);
            passes = png_set_interlace_handling(png);
            png_read_update_info(png, info);
            rowBytes = png_get_rowbytes(png, info);
        })) {
        stamp.problem = fmt::format("{}: {}", path, r.errors.message);
        return stamp;
    }
    for (int i = 0; i < textCount; ++i) {
        const std::string key = text[i].key, value(text[i].text, text[i].text_length);
        if (key == "qjulia:sceneHash") stamp.sceneHash = value;
        if (key == "qjulia:frame") stamp.frame = std::atoi(value.c_str());
    }
    // Every row decoded, and the end of the image found: a truncated file fails here.
    std::vector<unsigned char> row(rowBytes);
    png_bytep rowData = row.data();
    if (!pngCall(png, [&] {
            for (int pass = 0; pass < passes; ++pass)
                for (png_uint_32 y = 0; y < height; ++y) png_read_row(png, rowData, nullptr);
            png_read_end(png, nullptr);
        })) {
        stamp.problem = fmt::format("{}: {}", path, r.errors.message);
        return stamp;
    }
    stamp.complete = true;
    return stamp;
}

}  // namespace qjulia::io
