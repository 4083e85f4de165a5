// src/io/jpeg_tiff/tiff_file.cpp: TIFF written and read through libtiff itself.
//
// Each file's errors go to a handler of its own (libtiff 4.5's TIFFOpenOptions), which keeps the
// message for the caller instead of printing it. Rows are gathered into strips of kStripRows and
// each strip is encoded whole, so that libtiff deflates it in one call (through libdeflate where
// libtiff was built with it) rather than row by row through zlib's stream.
#include <tiffio.h>

#include <algorithm>
#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "src/io/jpeg_tiff/module_parts.h"

namespace qjulia::io::jpeg_tiff {

namespace {

constexpr int kStripRows = 64;
// Deflate's fastest level with the horizontal predictor, as PNG is written (docs/performance.md).
constexpr int kZipLevel = 1;

struct TiffErrors {
    std::string message;  // the first error: the cause, before what followed from it
};

int onError(TIFF*, void* user, const char* module, const char* format, va_list arguments) {
    auto* errors = static_cast<TiffErrors*>(user);
    if (!errors->message.empty()) return 1;
    char text[512];
    std::vsnprintf(text, sizeof text, format, arguments);
    errors->message = module && *module ? std::string(module) + ": " + text : std::string(text);
    return 1;  // handled: libtiff's global handler (stderr) is not called
}

int onWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

TIFF* openTiffFile(const std::string& path, const char* mode, TiffErrors& errors) {
    TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
    if (!options) throw std::bad_alloc();
    TIFFOpenOptionsSetErrorHandlerExtR(options, onError, &errors);
    TIFFOpenOptionsSetWarningHandlerExtR(options, onWarning, &errors);
    TIFF* tiff = TIFFOpenExt(path.c_str(), mode, options);
    TIFFOpenOptionsFree(options);
    return tiff;
}

class TiffWriter final : public DisplayImageWriter {
  public:
    std::unique_ptr<TiffErrors> errors = std::make_unique<TiffErrors>();  // libtiff holds it
    TIFF* tiff = nullptr;
    std::vector<unsigned char> strip;
    std::size_t rowBytes = 0;
    int rowsInStrip = 0;
    uint32_t nextStrip = 0;
    std::string why;

    ~TiffWriter() override {
        if (tiff) TIFFClose(tiff);
    }

    bool writeRows(int, int rows, const unsigned char* pixels) override {
        for (int r = 0; r < rows; ++r) {
            std::memcpy(strip.data() + std::size_t(rowsInStrip) * rowBytes,
                        pixels + std::size_t(r) * rowBytes, rowBytes);
            if (++rowsInStrip == kStripRows && !flushStrip()) return false;
        }
        return true;
    }
    bool close() override {
        if (!flushStrip()) return false;
        // The directory, written last; TIFFClose itself reports nothing.
        const bool ok = TIFFFlush(tiff) == 1;
        if (!ok) why = failure();
        TIFFClose(tiff);
        tiff = nullptr;
        return ok;
    }
    std::string error() const override { return why; }
    std::string failure() const {
        return errors->message.empty() ? "libtiff could not write the file" : errors->message;
    }

  private:
    bool flushStrip() {
        if (rowsInStrip == 0) return true;
        // libtiff's predictor rewrites the strip in place: it is ours, refilled next.
        const tmsize_t bytes = tmsize_t(std::size_t(rowsInStrip) * rowBytes);
        if (TIFFWriteEncodedStrip(tiff, nextStrip++, strip.data(), bytes) != bytes) {
            why = failure();
            return false;
        }
        rowsInStrip = 0;
        return true;
    }
};

}  // namespace

std::unique_ptr<DisplayImageWriter> openTiff(const DisplayImageSpec& spec) {
    if (spec.channels != 4 || (spec.bitDepth != 8 && spec.bitDepth != 16))
        throw std::invalid_argument("a TIFF is written as 8- or 16-bit RGBA rows");
    auto writer = std::make_unique<TiffWriter>();
    writer->rowBytes = std::size_t(spec.width) * 4 * (spec.bitDepth / 8);
    writer->strip.resize(writer->rowBytes * kStripRows);
    TIFF* tiff = writer->tiff =
        openTiffFile(spec.temporaryPath, spec.bigTiff ? "w8" : "w", *writer->errors);
    if (!tiff) throw std::runtime_error(writer->failure());
    // The renderer's alpha, divided out of the colour (image_writer.cpp): unassociated.
    uint16_t extraSamples[] = {EXTRASAMPLE_UNASSALPHA};
    const std::string description = stampDescription(spec.sceneHash, spec.frame);
    const bool ok = TIFFSetField(tiff, TIFFTAG_IMAGEWIDTH, uint32_t(spec.width)) &&
                    TIFFSetField(tiff, TIFFTAG_IMAGELENGTH, uint32_t(spec.height)) &&
                    TIFFSetField(tiff, TIFFTAG_BITSPERSAMPLE, uint16_t(spec.bitDepth)) &&
                    TIFFSetField(tiff, TIFFTAG_SAMPLESPERPIXEL, uint16_t(4)) &&
                    TIFFSetField(tiff, TIFFTAG_EXTRASAMPLES, uint16_t(1), extraSamples) &&
                    TIFFSetField(tiff, TIFFTAG_SAMPLEFORMAT, uint16_t(SAMPLEFORMAT_UINT)) &&
                    TIFFSetField(tiff, TIFFTAG_PHOTOMETRIC, uint16_t(PHOTOMETRIC_RGB)) &&
                    TIFFSetField(tiff, TIFFTAG_PLANARCONFIG, uint16_t(PLANARCONFIG_CONTIG)) &&
                    TIFFSetField(tiff, TIFFTAG_ORIENTATION, uint16_t(ORIENTATION_TOPLEFT)) &&
                    TIFFSetField(tiff, TIFFTAG_ROWSPERSTRIP, uint32_t(kStripRows)) &&
                    TIFFSetField(tiff, TIFFTAG_COMPRESSION, uint16_t(COMPRESSION_ADOBE_DEFLATE)) &&
                    TIFFSetField(tiff, TIFFTAG_PREDICTOR, uint16_t(PREDICTOR_HORIZONTAL)) &&
                    TIFFSetField(tiff, TIFFTAG_ZIPQUALITY, kZipLevel) &&
                    TIFFSetField(tiff, TIFFTAG_SOFTWARE, spec.software.c_str()) &&
                    TIFFSetField(tiff, TIFFTAG_IMAGEDESCRIPTION, description.c_str());
    if (!ok) throw std::runtime_error(writer->failure());
    return writer;
}

ImageStamp inspectTiff(const std::string& path) {
    ImageStamp stamp;
    TiffErrors errors;
    TIFF* tiff = openTiffFile(path, "r", errors);
    if (!tiff) {
        stamp.problem =
            errors.message.empty() ? "cannot open " + path : path + ": " + errors.message;
        return stamp;
    }
    char* description = nullptr;
    if (TIFFGetField(tiff, TIFFTAG_IMAGEDESCRIPTION, &description) && description)
        readStampDescription(description, stamp);
    // Every strip decoded: a cut file fails in the strip it cuts, if its directory survived.
    std::vector<unsigned char> strip(std::size_t(std::max<tmsize_t>(TIFFStripSize(tiff), 1)));
    const uint32_t strips = TIFFNumberOfStrips(tiff);
    bool complete = strips > 0 && !TIFFIsTiled(tiff);
    for (uint32_t s = 0; complete && s < strips; ++s)
        complete = TIFFReadEncodedStrip(tiff, s, strip.data(), tmsize_t(strip.size())) >= 0;
    TIFFClose(tiff);
    if (!complete) {
        stamp.problem =
            path + ": " + (errors.message.empty() ? "its strips do not decode" : errors.message);
        return stamp;
    }
    stamp.complete = true;
    return stamp;
}

}  // namespace qjulia::io::jpeg_tiff
