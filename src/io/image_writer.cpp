// src/io/image_writer.cpp
#include "src/io/image_writer.h"

#include <Imath/half.h>
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace qjulia::io {

namespace {

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return std::tolower(c); });
    return ext;
}

float toSrgb(float linear) {
    const float c = std::clamp(linear, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

// A name beside the target that keeps its extension (OpenImageIO picks the format by it) and is
// unique to this process.
std::filesystem::path temporaryBeside(const std::filesystem::path& target) {
    const std::string name = fmt::format(".{}.tmp-{}{}", target.stem().string(), ::getpid(),
                                         target.extension().string());
    return target.parent_path() / name;
}

void writeWith(OIIO::ImageOutput& out, const std::string& path, const OIIO::ImageSpec& spec,
               const void* pixels, OIIO::TypeDesc type) {
    if (!out.open(path, spec))
        throw IoError(fmt::format("cannot write {}: {}", path, out.geterror()));
    const bool ok = out.write_image(type, pixels);
    const std::string writeError = ok ? "" : out.geterror();
    if (!out.close() || !ok)
        throw IoError(fmt::format("cannot write {}: {}", path, ok ? out.geterror() : writeError));
}

void stampSequence(OIIO::ImageSpec& spec, const ImageMetadata& metadata) {
    if (metadata.frame < 0) return;
    spec.attribute("qjulia:frame", metadata.frame);
    if (!metadata.label.empty()) spec.attribute("qjulia:label", metadata.label);
}

}  // namespace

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

void writeImage(const std::string& path, const WriteRequest& request) {
    const render::Framebuffer& fb = *request.framebuffer;
    const ImageFormat format = formatForPath(path);
    const std::filesystem::path target(path);
    const std::filesystem::path directory =
        target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
    std::error_code error;
    if (!std::filesystem::is_directory(directory, error))
        throw IoError(
            fmt::format("cannot write {}: directory {} does not exist", path, directory.string()));
    if (std::filesystem::is_directory(target, error))
        throw IoError(fmt::format("cannot write {}: it is a directory", path));

    const std::filesystem::path temporary = temporaryBeside(target);
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(temporary.string());
    if (!out) throw IoError(fmt::format("cannot write {}: {}", path, OIIO::geterror()));
    const std::size_t pixels = std::size_t(fb.width) * fb.height;

    try {
        if (format == ImageFormat::Exr) {
            // Channels: RGBA, then each requested AOV in its conventional names.
            std::vector<std::string> names{"R", "G", "B", "A"};
            std::vector<std::pair<const std::vector<float>*, int>> sources{{&fb.rgba, 4}};
            for (const std::string& aov : request.aovs) {
                if (aov == "Z") names.push_back("Z"), sources.push_back({&fb.depth, 1});
                if (aov == "N") {
                    for (const char* n : {"N.X", "N.Y", "N.Z"}) names.push_back(n);
                    sources.push_back({&fb.normal, 3});
                }
                if (aov == "P") {
                    for (const char* n : {"P.X", "P.Y", "P.Z"}) names.push_back(n);
                    sources.push_back({&fb.position, 3});
                }
                if (aov == "id") names.push_back("id"), sources.push_back({&fb.id, 1});
                if (aov == "iterations")
                    names.push_back("iterations"), sources.push_back({&fb.iterations, 1});
                if (aov == "steps") names.push_back("steps"), sources.push_back({&fb.steps, 1});
            }
            const int channels = int(names.size());
            // Packed in the file's own channel formats (half RGBA, then float AOVs): OpenImageIO's
            // generic float-to-half conversion cost more than the ZIP compression.
            const std::size_t pixelBytes = 4 * sizeof(Imath::half) + (channels - 4) * sizeof(float);
            std::vector<unsigned char> packed(pixels * pixelBytes);
            for (std::size_t p = 0; p < pixels; ++p) {
                unsigned char* pixel = packed.data() + p * pixelBytes;
                for (int a = 0; a < 4; ++a) {
                    const Imath::half h(fb.rgba[4 * p + a]);
                    std::memcpy(pixel + a * sizeof(Imath::half), &h, sizeof h);
                }
                unsigned char* aov = pixel + 4 * sizeof(Imath::half);
                for (std::size_t s = 1; s < sources.size(); ++s) {
                    const auto& [buffer, width] = sources[s];
                    std::memcpy(aov, buffer->data() + p * width, width * sizeof(float));
                    aov += width * sizeof(float);
                }
            }
            OIIO::ImageSpec spec(fb.width, fb.height, channels, OIIO::TypeDesc::FLOAT);
            spec.x = request.originX;
            spec.y = request.originY;
            spec.full_x = 0;
            spec.full_y = 0;
            spec.full_width = request.fullWidth;
            spec.full_height = request.fullHeight;
            spec.channelnames = names;
            spec.alpha_channel = 3;
            spec.z_channel = std::find(names.begin(), names.end(), "Z") != names.end()
                                 ? int(std::find(names.begin(), names.end(), "Z") - names.begin())
                                 : -1;
            spec.channelformats.assign(channels, OIIO::TypeDesc::FLOAT);
            for (int a = 0; a < 4; ++a) spec.channelformats[a] = OIIO::TypeDesc::HALF;
            spec.attribute("compression", request.compression);
            spec.attribute("Software", "qjulia " + request.metadata.version);
            spec.attribute("qjulia:version", request.metadata.version);
            spec.attribute("qjulia:sceneHash", request.metadata.sceneHash);
            spec.attribute("qjulia:scene", request.metadata.sceneText);
            spec.attribute("qjulia:kernel", request.metadata.kernel);
            spec.attribute("qjulia:renderSeconds", float(request.metadata.renderSeconds));
            stampSequence(spec, request.metadata);
            writeWith(*out, temporary.string(), spec, packed.data(), OIIO::TypeDesc::UNKNOWN);
        } else {
            const bool alpha = format != ImageFormat::Jpeg;
            const int channels = alpha ? 4 : 3;
            std::vector<unsigned char> bytes(pixels * channels);
            for (std::size_t p = 0; p < pixels; ++p) {
                for (int a = 0; a < 3; ++a) {
                    const float v = toSrgb(fb.rgba[4 * p + a] * float(request.exposure));
                    bytes[p * channels + a] = static_cast<unsigned char>(std::lround(v * 255));
                }
                if (alpha)
                    bytes[p * channels + 3] = static_cast<unsigned char>(
                        std::lround(std::clamp(fb.rgba[4 * p + 3], 0.f, 1.f) * 255));
            }
            OIIO::ImageSpec spec(fb.width, fb.height, channels, OIIO::TypeDesc::UINT8);
            spec.attribute("Software", "qjulia " + request.metadata.version);
            spec.attribute("oiio:ColorSpace", "sRGB");
            // PNG and TIFF keep string metadata too, so --resume can check them.
            spec.attribute("qjulia:sceneHash", request.metadata.sceneHash);
            stampSequence(spec, request.metadata);
            if (format == ImageFormat::Jpeg) spec.attribute("CompressionQuality", 92);
            writeWith(*out, temporary.string(), spec, bytes.data(), OIIO::TypeDesc::UINT8);
        }
        out.reset();
        std::filesystem::rename(temporary, target, error);
        if (error) throw IoError(fmt::format("cannot write {}: {}", path, error.message()));
    } catch (...) {
        out.reset();
        std::filesystem::remove(temporary, error);
        throw;
    }
}

}  // namespace qjulia::io
