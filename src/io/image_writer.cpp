// src/io/image_writer.cpp
#include "src/io/image_writer.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "src/io/half_pack.h"
#include "src/util/atomic_file.h"

namespace qjulia::io {

namespace {

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

// Narkowicz's fit of the ACES filmic curve: highlights roll off instead of clipping.
float filmic(float x) {
    x = std::max(x, 0.0f);
    return std::clamp((x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f), 0.0f, 1.0f);
}

float toSrgb(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

void stampSequence(OIIO::ImageSpec& spec, const ImageMetadata& metadata) {
    if (metadata.frame < 0) return;
    spec.attribute("qjulia:frame", metadata.frame);
    if (!metadata.label.empty()) spec.attribute("qjulia:label", metadata.label);
}

// EXR channels: RGBA, then each requested AOV under its conventional names, with the band
// buffer each comes from.
struct Channels {
    std::vector<std::string> names{"R", "G", "B", "A"};
    std::vector<std::pair<util::PixelBuffer util::Framebuffer::*, int>> aovs;
};

Channels exrChannels(const std::vector<std::string>& aovs) {
    using FB = util::Framebuffer;
    Channels c;
    for (const std::string& aov : aovs) {
        if (aov == "Z") c.names.push_back("Z"), c.aovs.push_back({&FB::depth, 1});
        if (aov == "N") {
            for (const char* n : {"N.X", "N.Y", "N.Z"}) c.names.push_back(n);
            c.aovs.push_back({&FB::normal, 3});
        }
        if (aov == "P") {
            for (const char* n : {"P.X", "P.Y", "P.Z"}) c.names.push_back(n);
            c.aovs.push_back({&FB::position, 3});
        }
        if (aov == "id") c.names.push_back("id"), c.aovs.push_back({&FB::id, 1});
        if (aov == "iterations")
            c.names.push_back("iterations"), c.aovs.push_back({&FB::iterations, 1});
        if (aov == "steps") c.names.push_back("steps"), c.aovs.push_back({&FB::steps, 1});
        if (aov == "albedo") {
            for (const char* n : {"albedo.R", "albedo.G", "albedo.B"}) c.names.push_back(n);
            c.aovs.push_back({&FB::albedo, 3});
        }
        if (aov == "shadow") c.names.push_back("shadow"), c.aovs.push_back({&FB::shadow, 1});
        if (aov == "ao") c.names.push_back("ao"), c.aovs.push_back({&FB::ao, 1});
    }
    return c;
}

}  // namespace

// ---- Names -----------------------------------------------------------------------------------

ImageFormat formatForPath(const std::string& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".exr") return ImageFormat::Exr;
    if (ext == ".png") return ImageFormat::Png;
    if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::Jpeg;
    if (ext == ".tif" || ext == ".tiff") return ImageFormat::Tiff;
    throw std::invalid_argument(
        fmt::format("output {}: unknown extension '{}'; use .exr, .png, .jpg, .jpeg, .tif or .tiff",
                    path, ext));
}

std::string hashText(const std::string& text) {
    uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : text) h = (h ^ c) * 0x100000001b3ULL;
    return fmt::format("{:016x}", h);
}

void checkImageSize(const std::string& path, int width, int height) {
    constexpr int kJpegLimit = 65500;
    if (formatForPath(path) == ImageFormat::Jpeg && (width > kJpegLimit || height > kJpegLimit))
        throw UsageError(fmt::format(
            "{}: a JPEG is at most {} pixels wide and high, and this image is {}x{}; write .png, "
            ".tif or .exr instead",
            path, kJpegLimit, width, height));
}

void encodeOnWritingThread() { OIIO::attribute("exr_threads", -1); }

// ---- Streaming -------------------------------------------------------------------------------

struct ImageStream::State {
    // The temporary file, through a stdio buffer of our own size. OpenEXR writes each line block
    // on its own (a scanline when uncompressed): through OpenImageIO's 4 KiB stdio buffer that
    // is hundreds of write calls per frame, and system calls are dear on a VM.
    static constexpr std::size_t kFileBufferBytes = std::size_t(1) << 20;
    FILE* file = nullptr;
    std::unique_ptr<char[]> fileBuffer;  // not zeroed: a small file touches few of its pages
    // A JPEG is encoded into memory and copied to the file at commit(): libjpeg ends the
    // process when a write fails (its default error handler calls exit), so it never writes.
    std::vector<unsigned char> encoded;
    std::unique_ptr<OIIO::Filesystem::IOProxy> proxy;  // after `encoded`, which it may point to
    std::unique_ptr<OIIO::ImageOutput> out;
    Channels channels;
    std::vector<uint16_t> halves;       // one band's RGBA, as half floats
    std::vector<unsigned char> packed;  // one band in the file's channel formats, with AOVs

    ~State() { close(); }  // the FILE before the buffer it writes through

    // Closes everything; false, with errno set, if any of the file's bytes could not be written.
    // A failed flush inside a seek (OpenEXR seeks back to write its offset table) only sets the
    // stream's error flag, which fclose does not report: hence ferror first.
    bool close() {
        out.reset();
        proxy.reset();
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
      width_(width),
      height_(height),
      exposure_(request.exposure),
      filmic_(request.filmic),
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

    file_ = std::make_unique<util::AtomicFile>(path);
    const std::string& temporary = file_->temporaryPath();
    state_->out = OIIO::ImageOutput::create(temporary);
    if (!state_->out) throw IoError(fmt::format("cannot write {}: {}", path, OIIO::geterror()));
    // Through a FILE of our own, whose every write commit() checks: OpenImageIO's PNG writer
    // reports no error when the disk fills, and its file would be renamed over the user's. Not
    // TIFF: libtiff reads back what it wrote, which a write-only stream cannot give; its own
    // errors reach close().
    if (format_ != ImageFormat::Tiff && state_->out->supports("ioproxy")) {
        state_->file = std::fopen(temporary.c_str(), "wb");
        if (!state_->file)
            throw IoError(fmt::format("cannot write {}: {}", path, std::strerror(errno)));
        state_->fileBuffer.reset(new char[State::kFileBufferBytes]);
        std::setvbuf(state_->file, state_->fileBuffer.get(), _IOFBF, State::kFileBufferBytes);
        if (format_ == ImageFormat::Jpeg)
            state_->proxy = std::make_unique<OIIO::Filesystem::IOVecOutput>(state_->encoded);
        else
            state_->proxy = std::make_unique<OIIO::Filesystem::IOFile>(
                state_->file, OIIO::Filesystem::IOProxy::Write);
        state_->out->set_ioproxy(state_->proxy.get());
    }

    OIIO::ImageSpec spec;
    if (format_ == ImageFormat::Exr) {
        state_->channels = exrChannels(request.aovs);
        const std::vector<std::string>& names = state_->channels.names;
        const int channels = int(names.size());
        spec = OIIO::ImageSpec(width, height, channels, OIIO::TypeDesc::FLOAT);
        spec.x = request.originX;
        spec.y = request.originY;
        spec.full_x = 0;
        spec.full_y = 0;
        spec.full_width = request.fullWidth;
        spec.full_height = request.fullHeight;
        spec.channelnames = names;
        spec.alpha_channel = 3;
        const auto z = std::find(names.begin(), names.end(), "Z");
        spec.z_channel = z != names.end() ? int(z - names.begin()) : -1;
        spec.channelformats.assign(channels, OIIO::TypeDesc::FLOAT);
        for (int a = 0; a < 4; ++a) spec.channelformats[a] = OIIO::TypeDesc::HALF;
        spec.attribute("compression", request.compression);
        spec.attribute("Software", "qjulia " + request.metadata.version);
        spec.attribute("qjulia:version", request.metadata.version);
        spec.attribute("qjulia:sceneHash", request.metadata.sceneHash);
        spec.attribute("qjulia:scene", request.metadata.sceneText);
        spec.attribute("qjulia:kernel", request.metadata.kernel);
        if (request.metadata.renderSeconds >= 0)  // streamed images start before it is known
            spec.attribute("qjulia:renderSeconds", float(request.metadata.renderSeconds));
        stampSequence(spec, request.metadata);
    } else {
        const int channels = format_ == ImageFormat::Jpeg ? 3 : 4;
        spec = OIIO::ImageSpec(width, height, channels, OIIO::TypeDesc::UINT8);
        spec.attribute("Software", "qjulia " + request.metadata.version);
        spec.attribute("oiio:ColorSpace", "sRGB");
        // PNG and TIFF keep string metadata too, so --resume can check them.
        spec.attribute("qjulia:sceneHash", request.metadata.sceneHash);
        stampSequence(spec, request.metadata);
        if (format_ == ImageFormat::Jpeg) spec.attribute("CompressionQuality", 92);
    }
    if (!state_->out->open(temporary, spec)) {
        const std::string why = state_->out->geterror();
        abandon();
        throw IoError(fmt::format("cannot write {}: {}", path, why));
    }
}

ImageStream::~ImageStream() {
    if (!committed_) abandon();
}

void ImageStream::abandon() {
    state_->close();
    if (file_) file_->abandon();
}

void ImageStream::write(const util::Framebuffer& band, int y) {
    const std::size_t pixels = std::size_t(band.width) * band.height;
    const int y0 = state_->out->spec().y + y;
    bool ok;
    if (format_ == ImageFormat::Exr) {
        // Packed in the file's own channel formats (half RGBA, then float AOVs): OpenImageIO's
        // generic float-to-half conversion cost more than the ZIP compression.
        const Channels& c = state_->channels;
        state_->halves.resize(4 * pixels);
        floatsToHalves(band.rgba.data(), 4 * pixels, state_->halves.data());
        const void* pixelData = state_->halves.data();
        if (!c.aovs.empty()) {
            const std::size_t pixelBytes =
                4 * sizeof(uint16_t) + (c.names.size() - 4) * sizeof(float);
            state_->packed.resize(pixels * pixelBytes);
            for (std::size_t p = 0; p < pixels; ++p) {
                unsigned char* pixel = state_->packed.data() + p * pixelBytes;
                std::memcpy(pixel, &state_->halves[4 * p], 4 * sizeof(uint16_t));
                unsigned char* aov = pixel + 4 * sizeof(uint16_t);
                for (const auto& [buffer, width] : c.aovs) {
                    std::memcpy(aov, (band.*buffer).data() + p * width, width * sizeof(float));
                    aov += width * sizeof(float);
                }
            }
            pixelData = state_->packed.data();
        }
        ok = state_->out->write_scanlines(y0, y0 + band.height, 0, OIIO::TypeDesc::UNKNOWN,
                                          pixelData);
    } else {
        const int channels = format_ == ImageFormat::Jpeg ? 3 : 4;
        state_->packed.resize(pixels * channels);
        unsigned char* bytes = state_->packed.data();
        for (std::size_t p = 0; p < pixels; ++p) {
            for (int a = 0; a < 3; ++a) {
                const float exposed = band.rgba[4 * p + a] * float(exposure_);
                const float v = toSrgb(filmic_ ? filmic(exposed) : exposed);
                bytes[p * channels + a] = static_cast<unsigned char>(std::lround(v * 255));
            }
            if (channels == 4)
                bytes[p * channels + 3] = static_cast<unsigned char>(
                    std::lround(std::clamp(band.rgba[4 * p + 3], 0.f, 1.f) * 255));
        }
        ok = state_->out->write_scanlines(y0, y0 + band.height, 0, OIIO::TypeDesc::UINT8, bytes);
    }
    if (!ok) throw IoError(fmt::format("cannot write {}: {}", path_, state_->out->geterror()));
}

void ImageStream::commit() {
    if (!state_->out->close())
        throw IoError(fmt::format("cannot write {}: {}", path_, state_->out->geterror()));
    // The encoded JPEG, into the file; close() below reports a failed write.
    if (!state_->encoded.empty() && state_->file)
        (void)std::fwrite(state_->encoded.data(), 1, state_->encoded.size(), state_->file);
    if (!state_->close())
        throw IoError(fmt::format("cannot write {}: {}", path_, std::strerror(errno)));
    file_->commit();
    committed_ = true;
}

void writeImage(const std::string& path, const WriteRequest& request) {
    const util::Framebuffer& fb = *request.framebuffer;
    ImageStream stream(path, request, fb.width, fb.height);
    stream.write(fb, 0);
    stream.commit();
}

}  // namespace qjulia::io
