// src/io/exr_file.cpp
#include "src/io/exr_file.h"

#include <OpenEXR/Iex.h>
#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFloatAttribute.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfIO.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfIntAttribute.h>
#include <OpenEXR/ImfMatrixAttribute.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <fmt/format.h>
#include <qjulia/error.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cstring>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "src/io/exr_chunks.h"
#include "src/io/half_pack.h"
#include "src/io/zip_deflate.h"
#include "src/util/cryptomatte.h"
#include "src/util/pixel_buffer.h"

namespace qjulia::io {

namespace {

std::atomic<bool> encodeOnCaller{false};

// What OpenEXR's line buffers may hold at once, raw and compressed together. A still at 1080p
// with every AOV fits a pair per core many times over; a poster 65535 pixels wide gets fewer
// threads rather than hundreds of megabytes of blocks.
constexpr std::size_t kLineBufferBudget = std::size_t(64) << 20;

struct CompressionChoice {
    Imf::Compression method = Imf::ZIP_COMPRESSION;
    int zipLevel = 4;
};

CompressionChoice compressionFor(const std::string& name) {
    CompressionChoice c;
    if (name == "none")
        c.method = Imf::NO_COMPRESSION;
    else if (name == "rle")
        c.method = Imf::RLE_COMPRESSION;
    else if (name == "zips")
        c.method = Imf::ZIPS_COMPRESSION;
    else if (name == "piz")
        c.method = Imf::PIZ_COMPRESSION;
    else if (name == "dwaa")
        c.method = Imf::DWAA_COMPRESSION;
    else if (name == "dwab")
        c.method = Imf::DWAB_COMPRESSION;
    else if (name.rfind("zip:", 0) == 0 && name.size() == 5 && name[4] >= '1' && name[4] <= '9')
        c.zipLevel = name[4] - '0';
    else if (name != "zip")
        throw IoError(fmt::format("unknown EXR compression '{}'", name));
    return c;
}

// What each encoding thread's deflate compressor holds, for the methods that deflate.
std::size_t deflaterBytes(const CompressionChoice& c) {
    const bool deflates = c.method == Imf::ZIP_COMPRESSION || c.method == Imf::ZIPS_COMPRESSION ||
                          c.method == Imf::DWAA_COMPRESSION || c.method == Imf::DWAB_COMPRESSION;
    return deflates ? zipDeflaterBytes(c.zipLevel) : 0;
}

// Scan lines per block, as OpenEXR's compressors group them.
int linesPerBlock(Imf::Compression method) {
    switch (method) {
        case Imf::ZIP_COMPRESSION:
            return 16;
        case Imf::PIZ_COMPRESSION:
            return 32;
        case Imf::DWAA_COMPRESSION:
            return 32;
        case Imf::DWAB_COMPRESSION:
            return 256;
        default:
            return 1;
    }
}

// EXR channels: RGBA, then each requested AOV under its conventional names, with the band
// buffer each comes from and its place in that buffer's pixels.
struct AovChannel {
    std::string name;
    util::PixelBuffer util::Framebuffer::*buffer;
    int stride, offset;  // floats per pixel, and this channel's index among them
};

// The Cryptomatte layer's name, as Blender and Arnold call an object layer.
constexpr const char* kCryptoLayer = "CryptoObject";

// Channel names per AOV: 3-vectors as .X/.Y/.Z or .R/.G/.B, uv as .U/.V, and Cryptomatte's
// ranks as CryptoObject00.R (rank 0's id), .G (its coverage), .B, .A (rank 1's), then
// CryptoObject01 and on, as its specification lays them out.
std::vector<AovChannel> aovChannels(const std::vector<std::string>& aovs, int cryptomatteLevels) {
    std::vector<AovChannel> c;
    for (const std::string& aov : aovs) {
        if (aov == "id") {
            c.push_back({"id", &util::Framebuffer::id, 1, 0});
            continue;
        }
        const auto* entry = std::find_if(util::kAovBuffers.begin(), util::kAovBuffers.end(),
                                         [&](const util::AovBuffer& b) { return b.name == aov; });
        if (entry == util::kAovBuffers.end()) continue;
        const int floats = int(util::aovFloats(*entry, cryptomatteLevels));
        const char* suffixes = aov == "N" || aov == "P" ? "XYZ" : aov == "uv" ? "UV" : "RGBA";
        for (int i = 0; i < floats; ++i) {
            std::string name;
            if (aov == "cryptomatte")
                name = fmt::format("{}{:02d}.{}", kCryptoLayer, i / 4, "RGBA"[i % 4]);
            else if (floats == 1)
                name = aov;
            else
                name = fmt::format("{}.{}", aov, suffixes[i]);
            c.push_back({name, entry->buffer, floats, i});
        }
    }
    return c;
}

// qjulia:renderSeconds as OpenEXR's header holds it: the name, the type, the value's size (4,
// little-endian), then the float itself.
constexpr char kRenderSecondsAttribute[] = "qjulia:renderSeconds";
const std::string kRenderSecondsField =
    std::string(kRenderSecondsAttribute) + std::string("\0float\0\4\0\0\0", 11);

std::array<float, 16> matrix(const std::array<double, 16>& m) {
    std::array<float, 16> out;
    for (std::size_t i = 0; i < 16; ++i) out[i] = float(m[i]);
    return out;
}

// The header's attributes beyond the required ones and the channels, for either writer: the
// qjulia:* metadata, and what compositors read (OpenEXR's camera matrices and chromaticities, the
// lens in ours, and Cryptomatte's layer description with its manifest).
ExrAttributes exrAttributes(const WriteRequest& request) {
    ExrAttributes a;
    const ImageMetadata& m = request.metadata;
    a.strings.emplace_back("software", "qjulia " + m.version);
    a.strings.emplace_back("qjulia:version", m.version);
    a.strings.emplace_back("qjulia:sceneHash", m.sceneHash);
    a.strings.emplace_back("qjulia:scene", m.sceneText);
    a.strings.emplace_back("qjulia:kernel", m.kernel);
    if (m.renderSeconds >= 0 || m.renderSecondsAtCommit)  // at commit: -1 until finish()
        a.floats.emplace_back(kRenderSecondsAttribute,
                              m.renderSecondsAtCommit ? -1.f : float(m.renderSeconds));
    if (m.frame >= 0) a.ints.emplace_back("qjulia:frame", m.frame);
    if (!m.label.empty()) a.strings.emplace_back("qjulia:label", m.label);
    // Linear Rec.709 primaries with a D65 white point: what the renderer's RGB is.
    a.rec709Chromaticities = true;
    if (const auto& camera = m.camera) {
        a.matrices.emplace_back("worldToCamera", matrix(camera->worldToCamera));
        a.matrices.emplace_back("worldToNDC", matrix(camera->worldToNdc));
        a.strings.emplace_back("qjulia:projection",
                               camera->orthographic ? "orthographic" : "perspective");
        if (camera->orthographic)
            a.floats.emplace_back("qjulia:viewHeight", float(camera->viewHeight));
        else
            a.floats.emplace_back("qjulia:fov", float(camera->fov));
        a.floats.emplace_back("qjulia:aperture", float(camera->aperture));
        a.floats.emplace_back("qjulia:focusDistance", float(camera->focusDistance));
    }
    if (std::find(request.aovs.begin(), request.aovs.end(), "cryptomatte") == request.aovs.end())
        return a;
    nlohmann::ordered_json manifest = nlohmann::ordered_json::object();
    for (const std::string& name : m.matteNames)
        manifest[name] = util::cryptomatteHex(util::cryptomatteId(name));
    const std::string prefix = "cryptomatte/" + util::cryptomatteKey(kCryptoLayer) + "/";
    a.strings.emplace_back(prefix + "name", kCryptoLayer);
    a.strings.emplace_back(prefix + "hash", "MurmurHash3_32");
    a.strings.emplace_back(prefix + "conversion", "uint32_to_float32");
    a.strings.emplace_back(prefix + "manifest", manifest.dump());
    return a;
}

// The same attributes in the C++ writer's header.
void addAttributes(Imf::Header& header, const ExrAttributes& a) {
    for (const auto& [key, value] : a.strings) header.insert(key, Imf::StringAttribute(value));
    for (const auto& [key, value] : a.floats) header.insert(key, Imf::FloatAttribute(value));
    for (const auto& [key, value] : a.ints) header.insert(key, Imf::IntAttribute(value));
    for (const auto& [key, value] : a.matrices) {
        Imath::M44f m;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) m[r][c] = value[std::size_t(4 * r + c)];
        header.insert(key, Imf::M44fAttribute(m));
    }
    if (a.rec709Chromaticities) Imf::addChromaticities(header, Imf::Chromaticities());
}

// The blocks the chunk writer (exr_chunks.h) takes, or none for the C++ writer's compressions.
std::optional<ExrBlocks> chunkBlocks(Imf::Compression method) {
    switch (method) {
        case Imf::NO_COMPRESSION:
            return ExrBlocks::None;
        case Imf::ZIP_COMPRESSION:
            return ExrBlocks::Zip;
        case Imf::ZIPS_COMPRESSION:
            return ExrBlocks::Zips;
        default:
            return std::nullopt;
    }
}

// Every channel of the file and where a band holds it: RGBA as half, the AOVs as float.
std::vector<ExrChannelSource> channelSources(const std::vector<AovChannel>& aovs) {
    std::vector<ExrChannelSource> c;
    const char* rgba[] = {"R", "G", "B", "A"};
    for (int i = 0; i < 4; ++i) c.push_back({rgba[i], true, &util::Framebuffer::rgba, 4, i});
    for (const AovChannel& a : aovs) c.push_back({a.name, false, a.buffer, a.stride, a.offset});
    return c;
}

std::size_t fileBytesPerPixel(const std::vector<std::string>& aovs, int cryptomatteLevels) {
    return 4 * sizeof(uint16_t) + aovChannels(aovs, cryptomatteLevels).size() * sizeof(float);
}

// The threads that compress a crop this wide (OpenEXR's, or the chunk writer's groups of two
// blocks per thread): one per core, fewer when the line buffers (two per thread, each a block raw
// plus the compressor's two working copies) would pass the budget, and none (compressing on the
// caller) when asked to.
int exrThreads(int width, const std::vector<std::string>& aovs, int cryptomatteLevels,
               Imf::Compression method) {
    if (encodeOnCaller.load()) return 0;
    const std::size_t block = std::size_t(linesPerBlock(method)) * std::size_t(width) *
                              fileBytesPerPixel(aovs, cryptomatteLevels);
    const std::size_t fit = kLineBufferBudget / std::max<std::size_t>(1, 2 * 3 * block);
    const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
    return int(std::min(fit, cores));
}

// The caller's FILE as an OpenEXR stream. A failed write or seek throws (OpenEXR passes it up
// through writePixels) and is remembered: OutputFile's destructor writes the offset table and
// swallows what that throws, so finish() asks.
class StdioOutput final : public Imf::OStream {
  public:
    StdioOutput(std::FILE* file, const std::string& name)
        : Imf::OStream(name.c_str()), file_(file) {}
    void write(const char c[], int n) override {
        if (record_) record_->append(c, std::size_t(n));
        if (std::fwrite(c, 1, std::size_t(n), file_) != std::size_t(n)) fail();
    }
    // While set, every byte written is also appended to *bytes: the header, as OpenEXR writes it.
    void record(std::string* bytes) { record_ = bytes; }
    // Overwrites the bytes at `offset` and goes back to the end.
    void overwrite(uint64_t offset, const char* bytes, std::size_t n) {
        seekp(offset);
        if (std::fwrite(bytes, 1, n, file_) != n) fail();
        if (::fseeko(file_, 0, SEEK_END) != 0) fail();
    }
    uint64_t tellp() override {
        const off_t at = ::ftello(file_);
        if (at < 0) fail();
        return uint64_t(at);
    }
    void seekp(uint64_t pos) override {
        if (::fseeko(file_, off_t(pos), SEEK_SET) != 0) fail();
    }
    int error() const { return error_; }

  private:
    [[noreturn]] void fail() {
        error_ = errno ? errno : EIO;
        throw Iex::IoExc(std::strerror(error_));
    }
    std::FILE* file_;
    std::string* record_ = nullptr;
    int error_ = 0;
};

}  // namespace

void encodeOnWritingThread(bool on) { encodeOnCaller.store(on); }

struct ExrWriter::State {
    std::string name;
    std::FILE* file = nullptr;
    // ZIP, ZIPS and uncompressed files go through OpenEXR Core with blocks of ours
    // (exr_chunks.h); the other compressions through OpenEXR's C++ writer.
    std::unique_ptr<ExrChunkWriter> chunks;
    std::unique_ptr<StdioOutput> stream;
    std::unique_ptr<Imf::OutputFile> out;
    std::vector<AovChannel> aovs;
    Imf::Compression compression = Imf::ZIP_COMPRESSION;
    int threads = 0;
    // The C++ writer's band of RGBA as halves: allocated unzeroed and in huge pages
    // (pixel_buffer.h), since zeroing it or faulting it in 4 KiB at a time cost more than
    // converting into it.
    std::vector<uint16_t, util::PixelAllocator<uint16_t>> halves;
    Imath::Box2i dataWindow;
    // Where qjulia:renderSeconds's value lies in the file, when it is filled in at finish().
    std::optional<uint64_t> renderSecondsOffset;
};

ExrWriter::ExrWriter(std::FILE* file, const std::string& name, const WriteRequest& request,
                     int width, int height)
    : state_(std::make_unique<State>()) {
    State& s = *state_;
    s.name = name;
    s.file = file;
    s.aovs = aovChannels(request.aovs, request.cryptomatteLevels);
    const CompressionChoice compression = compressionFor(request.compression);
    s.dataWindow = Imath::Box2i({request.originX, request.originY},
                                {request.originX + width - 1, request.originY + height - 1});
    const ExrAttributes attributes = exrAttributes(request);
    const int threads =
        exrThreads(width, request.aovs, request.cryptomatteLevels, compression.method);
    s.compression = compression.method;
    s.threads = threads;
    // The header as written says where the -1 went, so that finish() can write the render time
    // over it.
    const bool atCommit = request.metadata.renderSecondsAtCommit;
    std::string written;
    if (const std::optional<ExrBlocks> blocks = chunkBlocks(compression.method)) {
        const ExrWindow window{
            request.fullWidth, request.fullHeight, request.originX, request.originY, width, height};
        s.chunks = std::make_unique<ExrChunkWriter>(
            file, name, window, *blocks, compression.zipLevel, channelSources(s.aovs), attributes,
            threads, atCommit ? &written : nullptr);
    } else {
        Imf::Header header(Imath::Box2i({0, 0}, {request.fullWidth - 1, request.fullHeight - 1}),
                           s.dataWindow);
        header.compression() = compression.method;
        header.zipCompressionLevel() = compression.zipLevel;
        for (const ExrChannelSource& c : channelSources(s.aovs))
            header.channels().insert(c.name, Imf::Channel(c.half ? Imf::HALF : Imf::FLOAT));
        addAttributes(header, attributes);
        if (threads > 0) {
            static std::once_flag pool;
            std::call_once(pool, [] {
                Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
            });
        }
        s.stream = std::make_unique<StdioOutput>(file, name);
        // OpenEXR writes the header (its attributes in name order) as the file opens.
        if (atCommit) s.stream->record(&written);
        try {
            s.out = std::make_unique<Imf::OutputFile>(*s.stream, header, threads);
        } catch (const std::exception& e) {
            throw IoError(fmt::format("cannot write {}: {}", name, e.what()));
        }
        s.stream->record(nullptr);
    }
    if (atCommit) {
        const std::size_t at = written.find(kRenderSecondsField);
        if (at == std::string::npos)
            throw IoError(fmt::format("cannot write {}: OpenEXR wrote no {} field", name,
                                      kRenderSecondsAttribute));
        s.renderSecondsOffset = at + kRenderSecondsField.size();
    }
}

ExrWriter::~ExrWriter() = default;

void ExrWriter::write(const util::Framebuffer& band, int y, const std::atomic<int>* cancel) {
    State& s = *state_;
    if (s.chunks) return s.chunks->write(band, y, cancel);
    const std::size_t pixels = std::size_t(band.width) * band.height;
    if (s.halves.size() < 4 * pixels) s.halves.resize(4 * pixels);
    floatsToHalves(band.rgba.data(), 4 * pixels, s.halves.data());
    // The band's rows as OpenEXR addresses them: data-window coordinates.
    const Imath::V2i origin(s.dataWindow.min.x, s.dataWindow.min.y + y);
    Imf::FrameBuffer frame;
    const char* rgba[] = {"R", "G", "B", "A"};
    for (int c = 0; c < 4; ++c)
        frame.insert(rgba[c], Imf::Slice::Make(Imf::HALF, s.halves.data() + c, origin, band.width,
                                               band.height, 4 * sizeof(uint16_t)));
    for (const AovChannel& c : s.aovs)
        frame.insert(c.name, Imf::Slice::Make(Imf::FLOAT, (band.*c.buffer).data() + c.offset,
                                              origin, band.width, band.height,
                                              std::size_t(c.stride) * sizeof(float)));
    // Slices of four line blocks per thread: enough to keep OpenEXR's pool busy, few enough that
    // an interruption waits for tens of milliseconds, not for the band.
    const int slice = 4 * linesPerBlock(s.compression) * std::max(1, s.threads);
    try {
        s.out->setFrameBuffer(frame);
        for (int row = 0; row < band.height; row += slice) {
            if (cancel && cancel->load()) throw Interrupted();
            s.out->writePixels(std::min(slice, band.height - row));
        }
    } catch (const Interrupted&) {
        throw;
    } catch (const std::exception& e) {
        throw IoError(fmt::format("cannot write {}: {}", s.name, e.what()));
    }
}

void ExrWriter::finish(double renderSeconds) {
    State& s = *state_;
    try {
        if (s.chunks)
            s.chunks->finish();
        else
            s.out.reset();  // writes the offset table
        if (s.renderSecondsOffset) {
            // EXR is little-endian, as Imf::Xdr writes a float.
            const uint32_t bits = std::bit_cast<uint32_t>(float(renderSeconds));
            const char bytes[4] = {char(bits), char(bits >> 8), char(bits >> 16), char(bits >> 24)};
            if (::fseeko(s.file, off_t(*s.renderSecondsOffset), SEEK_SET) != 0 ||
                std::fwrite(bytes, 1, sizeof bytes, s.file) != sizeof bytes ||
                ::fseeko(s.file, 0, SEEK_END) != 0)
                throw IoError(fmt::format("cannot write {}: {}", s.name, std::strerror(errno)));
        }
    } catch (const IoError&) {
        throw;
    } catch (const std::exception& e) {
        throw IoError(fmt::format("cannot write {}: {}", s.name, e.what()));
    }
    if (const int error = s.stream ? s.stream->error() : 0)
        throw IoError(fmt::format("cannot write {}: {}", s.name, std::strerror(error)));
}

std::size_t exrWriterBytes(int width, int bandRows, const WriteRequest& request) {
    const CompressionChoice compression = compressionFor(request.compression);
    const Imf::Compression method = compression.method;
    const int threads = exrThreads(width, request.aovs, request.cryptomatteLevels, method);
    const std::size_t deflaters = std::size_t(std::max(1, threads)) * deflaterBytes(compression);
    if (const std::optional<ExrBlocks> blocks = chunkBlocks(method))
        return exrChunkWriterBytes(
                   width, *blocks,
                   channelSources(aovChannels(request.aovs, request.cryptomatteLevels)), threads) +
               deflaters;
    const std::size_t block = std::size_t(linesPerBlock(method)) * std::size_t(width) *
                              fileBytesPerPixel(request.aovs, request.cryptomatteLevels);
    const std::size_t lineBuffers = std::max(1, 2 * threads);
    return std::size_t(bandRows) * std::size_t(width) * 4 * sizeof(uint16_t) +
           lineBuffers * 3 * block + deflaters;
}

std::string exrScene(const std::string& path) {
    try {
        Imf::InputFile in(path.c_str());
        if (auto* scene = in.header().findTypedAttribute<Imf::StringAttribute>("qjulia:scene"))
            return scene->value();
        return "";
    } catch (const std::exception& e) {
        throw std::runtime_error(fmt::format("cannot read {}: {}", path, e.what()));
    }
}

ImageStamp inspectExr(const std::string& path) {
    ImageStamp stamp;
    try {
        Imf::InputFile in(path.c_str());
        const Imf::Header& header = in.header();
        if (auto* hash = header.findTypedAttribute<Imf::StringAttribute>("qjulia:sceneHash"))
            stamp.sceneHash = hash->value();
        if (auto* frame = header.findTypedAttribute<Imf::IntAttribute>("qjulia:frame"))
            stamp.frame = frame->value();
        // Every line block read back, a few rows at a time into one channel: a truncated or
        // damaged file fails here.
        const Imath::Box2i window = header.dataWindow();
        const int width = window.max.x - window.min.x + 1;
        if (header.channels().begin() == header.channels().end()) {
            stamp.complete = true;  // nothing to read
            return stamp;
        }
        const char* channel = header.channels().begin().name();
        constexpr int kRows = 64;
        std::vector<float> rows(std::size_t(width) * kRows);
        for (int y = window.min.y; y <= window.max.y; y += kRows) {
            const int count = std::min(kRows, window.max.y - y + 1);
            Imf::FrameBuffer frame;
            frame.insert(channel, Imf::Slice::Make(Imf::FLOAT, rows.data(), {window.min.x, y},
                                                   width, count, sizeof(float)));
            in.setFrameBuffer(frame);
            in.readPixels(y, y + count - 1);
        }
        stamp.complete = true;
    } catch (const std::exception& e) {
        stamp.problem = e.what();
    }
    return stamp;
}

}  // namespace qjulia::io
