// src/io/jpeg_tiff/jpeg_file.cpp: JPEG written and read through libjpeg-turbo itself.
//
// libjpeg reports errors through its error manager, whose default ends the process; ours
// longjmps back to the setjmp of the call that failed. Every libjpeg call is therefore made from
// jpegCall, whose frame holds nothing with a destructor between its setjmp and the call, and the
// C++ error is raised after the jump, outside libjpeg. libjpeg keeps no metadata of ours, so the
// stamp goes into the EXIF block's ImageDescription beside its Software tag, where other tools
// (exiftool, OpenImageIO) read them too; the small EXIF block is written and read here since
// it is two tags of fixed form.

// jpeglib.h uses size_t and FILE without including their headers.
#include <cstddef>
#include <cstdio>
// clang-format off
#include <jpeglib.h>
// clang-format on

#include <csetjmp>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/io/jpeg_tiff/module_parts.h"

namespace qjulia::io::jpeg_tiff {

namespace {

// libjpeg's error manager, first so that the library's pointer to it is a pointer to this, with
// the jump and the messages kept until the caller raises them.
struct JpegErrors {
    jpeg_error_mgr manager{};
    std::jmp_buf jump{};
    char message[JMSG_LENGTH_MAX] = {};
    char warning[JMSG_LENGTH_MAX] = {};  // the first warning (corrupt or truncated data)
    int warnings = 0;
};

void onError(j_common_ptr info) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    info->err->format_message(info, errors->message);
    std::longjmp(errors->jump, 1);
}

// Level -1 is a warning (a truncated or damaged file decodes with one); above, trace messages.
void onMessage(j_common_ptr info, int level) {
    auto* errors = reinterpret_cast<JpegErrors*>(info->err);
    if (level >= 0) return;
    if (errors->warnings++ == 0) info->err->format_message(info, errors->warning);
}

void attach(JpegErrors& errors) {
    jpeg_std_error(&errors.manager);
    errors.manager.error_exit = onError;
    errors.manager.emit_message = onMessage;
}

// Runs f under libjpeg's error handling: true when it returned normally.
template <typename F>
bool jpegCall(JpegErrors& errors, F&& f) {
    if (setjmp(errors.jump)) return false;
    f();
    return true;
}

// ---- The EXIF block: "Exif\0\0", then a little-endian TIFF header and one directory ---------

constexpr uint16_t kImageDescriptionTag = 0x010e, kSoftwareTag = 0x0131, kAsciiType = 2;
constexpr unsigned char kExifHeader[] = {'E', 'x', 'i', 'f', 0, 0};

std::vector<unsigned char> exifBlock(const std::string& description, const std::string& software) {
    std::vector<unsigned char> block;
    auto put8 = [&](uint32_t v) { block.push_back(uint8_t(v)); };
    auto put16 = [&](uint32_t v) { put8(v), put8(v >> 8); };
    auto put32 = [&](uint32_t v) { put16(v & 0xffff), put16(v >> 16); };
    for (unsigned char c : kExifHeader) put8(c);
    const std::size_t tiff = block.size();  // offsets count from the TIFF header
    put8('I'), put8('I'), put16(42);
    put32(8);  // the directory, right after the header
    const std::string* texts[] = {&description, &software};
    const uint16_t tags[] = {kImageDescriptionTag, kSoftwareTag};  // in ascending order
    put16(2);
    std::vector<std::size_t> offsetAt;  // where each long string's offset goes
    for (int i = 0; i < 2; ++i) {
        const uint32_t count = uint32_t(texts[i]->size() + 1);  // with its NUL
        put16(tags[i]);
        put16(kAsciiType);
        put32(count);
        offsetAt.push_back(block.size());
        // Four bytes or fewer are held in the entry itself; longer, at an offset filled below.
        for (uint32_t k = 0; k < 4; ++k)
            put8(count <= 4 && k < count ? uint8_t(texts[i]->c_str()[k]) : 0);
    }
    put32(0);  // no next directory
    for (int i = 0; i < 2; ++i) {
        if (texts[i]->size() + 1 <= 4) continue;
        const uint32_t offset = uint32_t(block.size() - tiff);
        for (int k = 0; k < 4; ++k) block[offsetAt[i] + k] = uint8_t(offset >> (8 * k));
        for (char c : *texts[i]) put8(uint8_t(c));
        put8(0);
        if ((block.size() - tiff) % 2) put8(0);  // values start on even offsets
    }
    return block;
}

// The ImageDescription of an EXIF block (the APP1 marker's data), or empty. Every offset is
// checked against the block: a damaged file gives no description, never a read past it.
std::string exifDescription(const unsigned char* data, std::size_t size) {
    if (size < sizeof kExifHeader + 8 || std::memcmp(data, kExifHeader, sizeof kExifHeader) != 0)
        return "";
    const unsigned char* tiff = data + sizeof kExifHeader;
    const std::size_t tiffSize = size - sizeof kExifHeader;
    const bool little = tiff[0] == 'I' && tiff[1] == 'I';
    if (!little && !(tiff[0] == 'M' && tiff[1] == 'M')) return "";
    auto get16 = [&](std::size_t at) {
        return little ? uint32_t(tiff[at] | tiff[at + 1] << 8)
                      : uint32_t(tiff[at] << 8 | tiff[at + 1]);
    };
    auto get32 = [&](std::size_t at) {
        return little ? get16(at) | get16(at + 2) << 16 : get16(at) << 16 | get16(at + 2);
    };
    const std::size_t directory = get32(4);
    if (directory + 2 > tiffSize) return "";
    const std::size_t entries = get16(directory);
    for (std::size_t i = 0; i < entries; ++i) {
        const std::size_t entry = directory + 2 + 12 * i;
        if (entry + 12 > tiffSize) return "";
        if (get16(entry) != kImageDescriptionTag || get16(entry + 2) != kAsciiType) continue;
        const std::size_t count = get32(entry + 4);
        const std::size_t at = count <= 4 ? entry + 8 : get32(entry + 8);
        if (at > tiffSize || count > tiffSize - at) return "";
        const char* text = reinterpret_cast<const char*>(tiff + at);
        return std::string(text, strnlen(text, count));
    }
    return "";
}

// ---- Writing ---------------------------------------------------------------------------------

class JpegWriter final : public DisplayImageWriter {
  public:
    JpegErrors errors;
    jpeg_compress_struct info{};  // zeroed: jpeg_destroy_compress is safe before it is created
    std::size_t rowBytes = 0;
    std::string why;

    ~JpegWriter() override { jpeg_destroy_compress(&info); }

    bool writeRows(int, int rows, const unsigned char* pixels) override {
        j_compress_ptr c = &info;
        const std::size_t stride = rowBytes;
        if (jpegCall(errors, [=] {
                for (int r = 0; r < rows; ++r) {
                    JSAMPROW row = const_cast<JSAMPROW>(pixels + std::size_t(r) * stride);
                    jpeg_write_scanlines(c, &row, 1);
                }
            }))
            return true;
        why = errors.message;
        return false;
    }
    bool close() override {
        j_compress_ptr c = &info;
        if (jpegCall(errors, [=] { jpeg_finish_compress(c); })) return true;
        why = errors.message;
        return false;
    }
    std::string error() const override { return why; }
};

}  // namespace

std::unique_ptr<DisplayImageWriter> openJpeg(const DisplayImageSpec& spec) {
    if (!spec.file || spec.channels != 3 || spec.bitDepth != 8)
        throw std::invalid_argument("a JPEG is written as 8-bit RGB rows through a file");
    auto writer = std::make_unique<JpegWriter>();
    writer->rowBytes = std::size_t(spec.width) * 3;
    writer->info.err = &writer->errors.manager;
    attach(writer->errors);
    // Built before libjpeg runs: nothing inside jpegCall may allocate or throw.
    const std::vector<unsigned char> exif =
        exifBlock(stampDescription(spec.sceneHash, spec.frame), spec.software);
    j_compress_ptr c = &writer->info;
    std::FILE* file = spec.file;
    const JDIMENSION width = JDIMENSION(spec.width), height = JDIMENSION(spec.height);
    const JOCTET* exifData = exif.data();
    const unsigned exifSize = unsigned(exif.size());
    if (!jpegCall(writer->errors, [=] {
            jpeg_create_compress(c);
            c->image_width = width;
            c->image_height = height;
            c->input_components = 3;
            c->in_color_space = JCS_RGB;
            jpeg_set_defaults(c);
            // Quality 92 with 4:2:0 chroma: a still's preview, a tenth of its PNG's size.
            jpeg_set_quality(c, 92, TRUE);
            jpeg_stdio_dest(c, file);
            jpeg_start_compress(c, TRUE);
            jpeg_write_marker(c, JPEG_APP0 + 1, exifData, exifSize);
        }))
        throw std::runtime_error(writer->errors.message);
    return writer;
}

// ---- Reading back ----------------------------------------------------------------------------

namespace {

struct JpegReading {
    JpegErrors errors;
    jpeg_decompress_struct info{};
    std::FILE* file = nullptr;
    ~JpegReading() {
        jpeg_destroy_decompress(&info);
        if (file) std::fclose(file);
    }
};

}  // namespace

ImageStamp inspectJpeg(const std::string& path) {
    ImageStamp stamp;
    JpegReading r;
    r.file = std::fopen(path.c_str(), "rb");
    if (!r.file) {
        stamp.problem = "cannot open " + path + ": " + std::strerror(errno);
        return stamp;
    }
    r.info.err = &r.errors.manager;
    attach(r.errors);
    j_decompress_ptr d = &r.info;
    std::FILE* file = r.file;
    if (!jpegCall(r.errors, [=] {
            jpeg_create_decompress(d);
            jpeg_stdio_src(d, file);
            jpeg_save_markers(d, JPEG_APP0 + 1, 0xffff);
            jpeg_read_header(d, TRUE);
            jpeg_start_decompress(d);
        })) {
        stamp.problem = path + ": " + r.errors.message;
        return stamp;
    }
    for (jpeg_saved_marker_ptr m = r.info.marker_list; m; m = m->next)
        if (m->marker == JPEG_APP0 + 1)
            readStampDescription(exifDescription(m->data, m->data_length), stamp);
    // Every row decoded: a truncated file decodes with a warning, which counts as a failure.
    std::vector<JSAMPLE> row(std::size_t(r.info.output_width) * r.info.output_components);
    JSAMPROW rowData = row.data();
    JSAMPARRAY rows = &rowData;
    if (!jpegCall(r.errors, [=] {
            while (d->output_scanline < d->output_height) jpeg_read_scanlines(d, rows, 1);
            jpeg_finish_decompress(d);
        })) {
        stamp.problem = path + ": " + r.errors.message;
        return stamp;
    }
    if (r.errors.warnings > 0) {
        stamp.problem = path + ": " + r.errors.warning;
        return stamp;
    }
    stamp.complete = true;
    return stamp;
}

}  // namespace qjulia::io::jpeg_tiff
