// src/io/image_writer.cpp
#include "src/io/image_writer.h"

#include <fmt/format.h>
#include <oneapi/tbb/task_group.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <vector>

#include "src/io/exr_file.h"
#include "src/io/jpeg_tiff_module.h"
#include "src/io/png_file.h"
#include "src/io/srgb.h"
#include "src/util/atomic_file.h"
#include "src/util/thread_edges.h"

namespace qjulia::io {

std::string hashText(const std::string& text) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
    return fmt::format("{:016x}", h);
}

// ---- Streaming -------------------------------------------------------------------------------

namespace {

// The temporary file goes through a stdio buffer of our own size: the encoders write each line
// block on its own (a scanline when uncompressed), and through a 4 KiB stdio buffer that is
// hundreds of write calls per frame, and system calls are dear on a VM.
constexpr std::size_t kFileBufferBytes = std::size_t(1) << 20;

// Rows a display image's band is converted and encoded in, between checks of the cancel flag.
constexpr int kSliceRows = 64;

// The display samples of two slices of rows (encodeInSlices); not zeroed first (a vector's
// resize would be).
struct SliceBuffers {
    std::unique_ptr<unsigned char[]> bytes;
    std::size_t size = 0;
};

}  // namespace

struct ImageStream::State {
    // The temporary file. Every write to it is checked at close(): PNG's encoder reports no
    // error when the disk fills.
    FILE* file = nullptr;
    std::unique_ptr<char[]> fileBuffer;  // not zeroed: a small file touches few of its pages
    std::unique_ptr<ExrWriter> exr;
    std::unique_ptr<PngWriter> png;
    std::unique_ptr<DisplayImageWriter> display;  // JPEG and TIFF
    int channels = 4;                             // of the display image
    int bytesPerSample = 1;                       // 2 at 16 bits
    SliceBuffers slices;                          // of the display image

    ~State() { close(); }  // the FILE before the buffer it writes through

    // Closes everything; false, with errno set, if any of the file's bytes could not be written.
    // A failed flush inside a seek (OpenEXR seeks back to write its offset table) only sets the
    // stream's error flag, which fclose does not report: hence ferror first.
    bool close() {
        exr.reset();
        png.reset();
        display.reset();
        if (!file) return true;
        int error = 0;
        if (std::fflush(file) != 0)
            error = errno;
        else if (std::ferror(file))
            error = errno ? errno : EIO;  // the failed flush's own errno, unless overwritten
        if (std::fclose(file) != 0 && error == 0) error = errno;
        file = nullptr;
        errno = error;
        return error == 0;
    }
};

ImageStream::ImageStream(const std::string& path, const WriteRequest& request, int width,
                         int height)
    : path_(path),
      format_(formatForPath(path)),
      exposure_(request.exposure),
      filmic_(request.filmic),
      cancel_(request.cancel),
      state_(std::make_unique<State>()) {
    const std::filesystem::path target(path);
    const std::filesystem::path directory =
        target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
    std::error_code error;
    if (!std::filesystem::is_directory(directory, error))
        throw IoError(
            fmt::format("cannot write {}: directory {} does not exist", path, directory.string()));
    if (std::filesystem::is_directory(target, error))
        throw IoError(fmt::format("cannot write {}: it is a directory", path));
    // Before the temporary file: a missing module is an error with nothing to clean up.
    const JpegTiffModule* jpegTiff = usesJpegTiffModule(path) ? &jpegTiffModule() : nullptr;

    file_ = std::make_unique<util::AtomicFile>(path);
    const std::string& temporary = file_->temporaryPath();
    // TIFF is written by libtiff itself, by name (see DisplayImageSpec).
    if (format_ != ImageFormat::Tiff) {
        state_->file = std::fopen(temporary.c_str(), "wb");
        if (!state_->file)
            throw IoError(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
        state_->fileBuffer.reset(new char[kFileBufferBytes]);
        std::setvbuf(state_->file, state_->fileBuffer.get(), _IOFBF, kFileBufferBytes);
    }
    try {
        if (format_ == ImageFormat::Exr) {
            state_->exr = std::make_unique<ExrWriter>(state_->file, path, request, width, height);
            return;
        }
        DisplayImageSpec spec;
        spec.format = format_;
        spec.width = width;
        spec.height = height;
        spec.channels = state_->channels = format_ == ImageFormat::Jpeg ? 3 : 4;
        spec.bitDepth = format_ == ImageFormat::Jpeg ? 8 : request.bitDepth;
        state_->bytesPerSample = spec.bitDepth / 8;
        spec.temporaryPath = temporary;
        spec.file = state_->file;
        spec.software = "qjulia " + request.metadata.version;
        spec.sceneHash = request.metadata.sceneHash;
        if (format_ == ImageFormat::Png) spec.sceneText = request.metadata.sceneText;
        spec.frame = request.metadata.frame;
        spec.label = request.metadata.label;
        spec.bigTiff = format_ == ImageFormat::Tiff && needsBigTiff(width, height, spec.bitDepth);
        if (format_ == ImageFormat::Png) {
            state_->png = std::make_unique<PngWriter>(path, spec);
            return;
        }
        std::string why;
        state_->display = jpegTiff->openDisplayImage(spec, &why);
        if (!state_->display) throw IoError(fmt::format("cannot write {}: {}", path, why));
    } catch (...) {
        abandon();
        throw;
    }
}

ImageStream::~ImageStream() {
    if (!committed_) abandon();
}

void ImageStream::abandon() {
    state_->close();
    if (file_) file_->abandon();
}

namespace {

// The display image's samples of a band: exposed, tone-mapped and sRGB-encoded colour with
// straight alpha, as PNG and TIFF define their alpha (the renderer's RGBA is premultiplied;
// JPEG, without alpha, keeps the colour over black). 8 bits through the exact table, 16 through
// the curve itself. Pixels [begin, end) of the band, into out[0, (end - begin) * channels).
template <typename Sample>
void displayPixels(const util::Framebuffer& band, int channels, double exposure, bool useFilmic,
                   std::size_t begin, std::size_t end, Sample* out) {
    const SrgbBytes& srgb = srgbBytes();
    const bool straight = channels == 4;
    out -= begin * channels;
    for (std::size_t p = begin; p < end; ++p) {
        const float alpha = std::clamp(band.rgba[4 * p + 3], 0.f, 1.f);
        const float unpremultiply = straight && alpha > 0 && alpha < 1 ? 1 / alpha : 1;
        for (int a = 0; a < 3; ++a) {
            float c = band.rgba[4 * p + a] * unpremultiply * float(exposure);
            if (useFilmic) c = filmic(c);
            if constexpr (sizeof(Sample) == 1)
                out[p * channels + a] = srgb(c);
            else
                out[p * channels + a] = Sample(std::lround(toSrgb(c) * 65535));
        }
        if (straight) {
            constexpr float top = sizeof(Sample) == 1 ? 255.f : 65535.f;
            out[p * channels + 3] = Sample(std::lround(alpha * top));
        }
    }
}

// A band's display samples, converted and handed to `encode(row, rows, bytes)` in slices of
// kSliceRows rows through two buffers: while this thread encodes one slice (zlib's stream and
// libjpeg's are serial), a task converts the next into the other buffer, so the conversion
// hides behind the encoding on another core, and no buffer of the whole band's bytes is
// faulted in. The cancel flag is read between slices.
template <typename Encode>
void encodeInSlices(const util::Framebuffer& band, int channels, int bytesPerSample,
                    double exposure, bool useFilmic, SliceBuffers& buffers,
                    const std::atomic<int>* cancel, Encode&& encode) {
    const std::size_t rowBytes = std::size_t(band.width) * channels * bytesPerSample;
    const std::size_t sliceBytes = rowBytes * std::size_t(std::min(kSliceRows, band.height));
    const std::size_t bytes = (band.height > kSliceRows ? 2 : 1) * sliceBytes;
    if (buffers.size < bytes) {
        buffers.bytes.reset(new unsigned char[bytes]);
        buffers.size = bytes;
    }
    unsigned char* const slices[2] = {buffers.bytes.get(), buffers.bytes.get() + sliceBytes};
    auto convert = [&](int row, unsigned char* to) {
        const std::size_t begin = std::size_t(row) * band.width;
        const std::size_t end = std::size_t(std::min(row + kSliceRows, band.height)) * band.width;
        if (bytesPerSample == 1)
            displayPixels(band, channels, exposure, useFilmic, begin, end, to);
        else
            displayPixels(band, channels, exposure, useFilmic, begin, end,
                          reinterpret_cast<uint16_t*>(to));
    };
    // Its destructor waits for a conversion still running when the encoder throws.
    tbb::task_group next;
    convert(0, slices[0]);
    for (int row = 0, current = 0; row < band.height; row += kSliceRows, current ^= 1) {
        if (cancel && cancel->load()) throw Interrupted();
        const int rows = std::min(kSliceRows, band.height - row);
        const bool more = row + rows < band.height;
        if (more) {
            // Deferred, so that the task's copy of its closure is made before the edge that
            // ThreadSanitizer is told of (thread_edges.h).
            tbb::task_handle task = next.defer([&convert, row, rows, to = slices[current ^ 1]] {
                util::ParallelForEdges::bodyStarts();
                convert(row + rows, to);
                util::ParallelForEdges::bodyEnds();
            });
            util::ParallelForEdges::beforeLoop();
            next.run(std::move(task));
        }
        encode(row, rows, static_cast<const unsigned char*>(slices[current]));
        if (more) {
            next.wait();
            util::ParallelForEdges::afterLoop();
        }
    }
}

}  // namespace

void ImageStream::write(const util::Framebuffer& band, int y) {
    if (state_->exr) return state_->exr->write(band, y, cancel_);
    encodeInSlices(band, state_->channels, state_->bytesPerSample, exposure_, filmic_,
                   state_->slices, cancel_, [&](int row, int rows, const unsigned char* slice) {
                       if (state_->png) return state_->png->writeRows(rows, slice);
                       errno = 0;
                       if (!state_->display->writeRows(y + row, rows, slice)) throw displayError();
                   });
}

// The module's message, and the system's reason where a write set one: libtiff's own says
// "Write error at scanline 160", not that the disk is full.
IoError ImageStream::displayError() const {
    const int error = errno;
    std::string why = state_->display->error();
    if (error != 0) why += fmt::format(" ({})", std::strerror(error));
    return IoError(fmt::format("cannot write {}: {}", path_, why));
}

void ImageStream::commit(double renderSeconds) {
    if (state_->exr) {
        state_->exr->finish(renderSeconds);
    } else if (state_->png) {
        state_->png->finish();
    } else {
        errno = 0;
        if (!state_->display->close()) throw displayError();
    }
    if (!state_->close())
        throw IoError(fmt::format("cannot write {}: {}", path_, std::strerror(errno)));
    file_->commit();
    committed_ = true;
}

std::size_t streamBytes(const std::string& path, const WriteRequest& request, int width,
                        int bandRows) {
    const std::size_t sampleBytes = request.bitDepth == 16 ? 2 : 1;
    // A display image's slice buffers (encodeInSlices), at most 4 samples a pixel: two, or
    // one for bands of a slice or less.
    const std::size_t slices = std::size_t(bandRows > kSliceRows ? 2 : 1) * std::size_t(width) *
                               std::size_t(std::min(kSliceRows, bandRows)) * 4 * sampleBytes;
    switch (formatForPath(path)) {
        case ImageFormat::Exr:
            return kFileBufferBytes + exrWriterBytes(width, bandRows, request);
        case ImageFormat::Png:
            return kFileBufferBytes + slices;
        // libjpeg's rows of 16 lines, their chroma and its coefficient blocks.
        case ImageFormat::Jpeg:
            return kFileBufferBytes + slices + std::size_t(width) * 16 * 3 * 4;
        case ImageFormat::Tiff:
            // Our strip and libtiff's encoded one, and its buffers.
            return slices + std::size_t(width) * 64 * 4 * sampleBytes * 2 + (std::size_t(1) << 20);
    }
    return 0;
}

bool usesJpegTiffModule(const std::string& path) {
    const ImageFormat format = formatForPath(path);
    return format == ImageFormat::Jpeg || format == ImageFormat::Tiff;
}

void writeImage(const std::string& path, const WriteRequest& request) {
    const util::Framebuffer& fb = *request.framebuffer;
    ImageStream stream(path, request, fb.width, fb.height);
    stream.write(fb, 0);
    stream.commit();
}

std::string encodePng(const WriteRequest& request) {
    const util::Framebuffer& fb = *request.framebuffer;
    char* data = nullptr;
    std::size_t size = 0;
    // open_memstream: the PNG encoder writes through a FILE, and this one grows in memory.
    std::FILE* memory = ::open_memstream(&data, &size);
    if (!memory) throw IoError(fmt::format("cannot encode a PNG: {}", std::strerror(errno)));
    auto release = [&] {
        if (memory) std::fclose(memory);
        std::free(data);
    };
    try {
        DisplayImageSpec spec;
        spec.width = fb.width;
        spec.height = fb.height;
        spec.bitDepth = request.bitDepth;
        spec.file = memory;
        spec.software = "qjulia " + request.metadata.version;
        spec.sceneHash = request.metadata.sceneHash;
        spec.sceneText = request.metadata.sceneText;
        spec.fastest = true;
        PngWriter png("the PNG reply", spec);
        SliceBuffers buffers;
        encodeInSlices(fb, 4, request.bitDepth == 16 ? 2 : 1, request.exposure, request.filmic,
                       buffers, nullptr, [&](int, int rows, const unsigned char* slice) {
                           png.writeRows(rows, slice);
                       });
        png.finish();
    } catch (...) {
        release();
        throw;
    }
    const bool failed = std::fclose(memory) != 0;
    memory = nullptr;
    std::string encoded = failed ? std::string() : std::string(data, size);
    release();
    if (failed) throw IoError("cannot encode a PNG: out of memory");
    return encoded;
}

}  // namespace qjulia::io
