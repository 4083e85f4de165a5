// src/io/exr_chunks.cpp
#include "src/io/exr_chunks.h"

#include <OpenEXR/openexr.h>
#include <fmt/format.h>
#include <qjulia/error.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "src/io/exr_zip_block.h"
#include "src/io/half_pack.h"
#include "src/util/thread_edges.h"

namespace qjulia::io {

namespace {

// What the blocks in flight may hold at once, raw and compressed together, as the C++ writer's
// line buffers may (exr_file.cpp).
constexpr std::size_t kBlockBudget = std::size_t(64) << 20;

int linesPerBlock(ExrBlocks blocks) { return blocks == ExrBlocks::Zip ? 16 : 1; }

std::size_t lineBytes(int width, const std::vector<ExrChannelSource>& channels) {
    std::size_t bytes = 0;
    for (const ExrChannelSource& c : channels) bytes += std::size_t(width) * (c.half ? 2 : 4);
    return bytes;
}

// Blocks handed to the threads at once: two per thread, so that blocks of unequal cost balance,
// and no more, since each slot's buffers are fresh pages that the kernel zeroes on first touch;
// fewer where they would pass the budget. One-line blocks go in groups as many lines deep as
// ZIP's.
std::size_t blocksPerGroup(int width, ExrBlocks blocks,
                           const std::vector<ExrChannelSource>& channels, int threads) {
    const std::size_t raw = std::size_t(linesPerBlock(blocks)) * lineBytes(width, channels);
    const std::size_t each = raw + (blocks == ExrBlocks::None ? 0 : exrZipBlockBytes(raw));
    const std::size_t wanted =
        std::size_t(2 * std::max(1, threads)) * std::size_t(16 / linesPerBlock(blocks));
    return std::max<std::size_t>(1,
                                 std::min(wanted, kBlockBudget / std::max<std::size_t>(1, each)));
}

// One block's buffers, reused from group to group.
struct BlockSlot {
    ByteBuffer raw, work, compressed;
    std::vector<uint16_t, util::PixelAllocator<uint16_t>> halves;  // one line's RGBA
    std::size_t rawBytes = 0, compressedBytes = 0;  // compressedBytes 0: the file holds it raw
    int row = 0;                                    // its first row in the crop
};

// Everything a block's packing reads, written before the parallel loop (thread_edges.h).
struct BlockJob {
    const util::Framebuffer* band;
    const std::vector<ExrChannelSource>* channels;
    int bandRow;  // the first of the block's rows that the band holds
    int lines;    // how many of them
    bool whole;   // the block's last line is among them
    BlockSlot* slot;
    ExrBlocks blocks;
    int zipLevel;
};

// Writes line r of the band to `out`, channel by channel in the file's (name) order, as the
// file's lines hold them: little-endian halves and floats, as x86 and Arm store them. The line's
// channels are unaligned in general (a half channel of odd width moves the rest by 2 bytes), so
// every value goes in by memcpy, which compiles to a plain store.
void packLine(const util::Framebuffer& band, int r, const std::vector<ExrChannelSource>& channels,
              std::vector<uint16_t, util::PixelAllocator<uint16_t>>& halves, uint8_t* out) {
    const std::size_t w = std::size_t(band.width);
    bool halvesReady = false;
    for (const ExrChannelSource& c : channels) {
        const std::size_t stride = std::size_t(c.stride), offset = std::size_t(c.offset);
        const float* row = (band.*c.buffer).data() + std::size_t(r) * w * stride;
        if (c.half) {
            if (!halvesReady) {  // every half channel is RGBA's (stride 4)
                halves.resize(4 * w);
                floatsToHalves(row, 4 * w, halves.data());
                halvesReady = true;
            }
            for (std::size_t x = 0; x < w; ++x)
                std::memcpy(out + 2 * x, &halves[4 * x + offset], 2);
            out += 2 * w;
        } else {
            for (std::size_t x = 0; x < w; ++x)
                std::memcpy(out + 4 * x, &row[x * stride + offset], 4);
            out += 4 * w;
        }
    }
}

// Packs the band's share of a block after whatever the slot already holds, and compresses the
// block once it is whole.
void runBlock(const BlockJob& job) {
    BlockSlot& s = *job.slot;
    const std::size_t perLine = lineBytes(job.band->width, *job.channels);
    // Grown, never shrunk: resizing a vector up again zero-fills what it adds.
    const std::size_t needed = s.rawBytes + perLine * std::size_t(job.lines);
    if (s.raw.size() < needed) s.raw.resize(needed);
    for (int l = 0; l < job.lines; ++l)
        packLine(*job.band, job.bandRow + l, *job.channels, s.halves,
                 s.raw.data() + s.rawBytes + perLine * std::size_t(l));
    s.rawBytes += perLine * std::size_t(job.lines);
    s.compressedBytes = 0;
    if (job.whole && job.blocks != ExrBlocks::None)
        s.compressedBytes =
            exrZipBlock(s.raw.data(), s.rawBytes, job.zipLevel, s.work, s.compressed);
}

bool isLongName(const std::string& name) { return name.size() > 31; }

}  // namespace

struct ExrChunkWriter::State {
    std::string name;
    std::FILE* file = nullptr;
    uint64_t position = 0;  // where the next byte goes, as far as Core's writes took it
    int writeErrno = 0;
    std::string coreError;  // Core's first message
    std::string* header = nullptr;
    exr_context_t context = nullptr;
    int part = 0;
    ExrWindow window;
    ExrBlocks blocks = ExrBlocks::Zip;
    int zipLevel = 4;
    int threads = 0;
    std::vector<ExrChannelSource> channels;  // in the file's order
    std::vector<BlockSlot> slots;
    std::vector<BlockJob> jobs;
    // The block that the last band ended inside: its lines so far are in slots[0].
    int pendingLines = 0;

    // A failed write says what the system said, as the other writers do; Core's own errors say
    // which step refused.
    [[noreturn]] void fail(const char* what, exr_result_t result) {
        if (writeErrno)
            throw IoError(fmt::format("cannot write {}: {}", name, std::strerror(writeErrno)));
        const std::string why =
            coreError.empty() ? exr_get_default_error_message(result) : coreError;
        throw IoError(fmt::format("cannot write {}: {}: {}", name, what, why));
    }
    void check(exr_result_t result, const char* what) {
        if (result != EXR_ERR_SUCCESS) fail(what, result);
    }
};

namespace {

int64_t writeBytes(exr_const_context_t, void* user, const void* buffer, uint64_t size,
                   uint64_t offset, exr_stream_error_func_ptr_t error) {
    auto* s = static_cast<ExrChunkWriter::State*>(user);
    if (offset != s->position && ::fseeko(s->file, off_t(offset), SEEK_SET) != 0) {
        s->writeErrno = errno ? errno : EIO;
        return -1;
    }
    s->position = offset;
    if (std::fwrite(buffer, 1, size, s->file) != size) {
        s->writeErrno = errno ? errno : EIO;
        s->position = ~uint64_t(0);  // unknown: the next write seeks
        return -1;
    }
    (void)error;
    s->position += size;
    if (s->header) s->header->append(static_cast<const char*>(buffer), size);
    return int64_t(size);
}

void onCoreError(exr_const_context_t context, exr_result_t, const char* message) {
    void* user = nullptr;
    if (exr_get_user_data(context, &user) != EXR_ERR_SUCCESS || !user) return;
    auto* s = static_cast<ExrChunkWriter::State*>(user);
    if (s->coreError.empty() && message) s->coreError = message;
}

exr_compression_t coreCompression(ExrBlocks blocks) {
    switch (blocks) {
        case ExrBlocks::None:
            return EXR_COMPRESSION_NONE;
        case ExrBlocks::Zips:
            return EXR_COMPRESSION_ZIPS;
        default:
            return EXR_COMPRESSION_ZIP;
    }
}

}  // namespace

ExrChunkWriter::ExrChunkWriter(std::FILE* file, const std::string& name, const ExrWindow& window,
                               ExrBlocks blocks, int zipLevel,
                               std::vector<ExrChannelSource> channels,
                               const ExrAttributes& attributes, int threads, std::string* header)
    : state_(std::make_unique<State>()) {
    State& s = *state_;
    s.name = name;
    s.file = file;
    s.window = window;
    s.blocks = blocks;
    s.zipLevel = zipLevel;
    s.threads = threads;
    // The file's lines hold the channels in the channel list's order, by name.
    std::sort(channels.begin(), channels.end(),
              [](const ExrChannelSource& a, const ExrChannelSource& b) {
                  return std::strcmp(a.name.c_str(), b.name.c_str()) < 0;
              });
    s.channels = std::move(channels);
    s.slots.resize(blocksPerGroup(window.width, blocks, s.channels, threads));

    // With a write function of ours Core opens, renames and deletes no file by name (it does so
    // only for the files it opens itself): the name is for its messages, and the caller's
    // temporary file is the caller's to keep or remove.
    exr_context_initializer_t init = EXR_DEFAULT_CONTEXT_INITIALIZER;
    init.user_data = &s;
    init.write_fn = &writeBytes;
    init.error_handler_fn = &onCoreError;
    s.check(exr_start_write(&s.context, name.c_str(), EXR_WRITE_FILE_DIRECTLY, &init),
            "OpenEXR could not start the file");
    s.check(exr_add_part(s.context, nullptr, EXR_STORAGE_SCANLINE, &s.part), "no part");
    const exr_attr_box2i_t display{{0, 0}, {window.fullWidth - 1, window.fullHeight - 1}};
    const exr_attr_box2i_t data{
        {window.originX, window.originY},
        {window.originX + window.width - 1, window.originY + window.height - 1}};
    const exr_attr_v2f_t center{0.0f, 0.0f};
    s.check(exr_initialize_required_attr(s.context, s.part, &display, &data, 1.0f, &center, 1.0f,
                                         EXR_LINEORDER_INCREASING_Y, coreCompression(blocks)),
            "the required attributes");
    bool longNames = false;
    for (const ExrChannelSource& c : s.channels) {
        longNames = longNames || isLongName(c.name);
        s.check(exr_add_channel(s.context, s.part, c.name.c_str(),
                                c.half ? EXR_PIXEL_HALF : EXR_PIXEL_FLOAT,
                                EXR_PERCEPTUALLY_LOGARITHMIC, 1, 1),
                "a channel");
    }
    for (const auto& [key, value] : attributes.strings) {
        longNames = longNames || isLongName(key);
        s.check(exr_attr_set_string(s.context, s.part, key.c_str(), value.c_str()), "an attribute");
    }
    for (const auto& [key, value] : attributes.floats) {
        longNames = longNames || isLongName(key);
        s.check(exr_attr_set_float(s.context, s.part, key.c_str(), value), "an attribute");
    }
    for (const auto& [key, value] : attributes.ints) {
        longNames = longNames || isLongName(key);
        s.check(exr_attr_set_int(s.context, s.part, key.c_str(), value), "an attribute");
    }
    for (const auto& [key, value] : attributes.matrices) {
        longNames = longNames || isLongName(key);
        exr_attr_m44f_t m;
        std::copy(value.begin(), value.end(), m.m);
        s.check(exr_attr_set_m44f(s.context, s.part, key.c_str(), &m), "an attribute");
    }
    if (attributes.rec709Chromaticities) {
        const exr_attr_chromaticities_t rec709{0.64f, 0.33f, 0.30f,   0.60f,
                                               0.15f, 0.06f, 0.3127f, 0.3290f};
        s.check(exr_attr_set_chromaticities(s.context, s.part, "chromaticities", &rec709),
                "the chromaticities");
    }
    if (longNames) s.check(exr_set_longname_support(s.context, 1), "long names");
    s.header = header;
    s.check(exr_write_header(s.context), "the header");
    s.header = nullptr;
}

ExrChunkWriter::~ExrChunkWriter() {
    // An abandoned file (the caller deletes it) still frees Core's context.
    if (state_->context) exr_finish(&state_->context);
}

void ExrChunkWriter::write(const util::Framebuffer& band, int y, const std::atomic<int>* cancel) {
    State& s = *state_;
    const int L = linesPerBlock(s.blocks);
    int row = y;  // the next of the band's rows to hand out
    const int end = y + band.height;
    while (row < end) {
        if (cancel && cancel->load()) throw Interrupted();
        // A group of blocks: the first may continue the block the last band ended inside.
        s.jobs.clear();
        for (std::size_t k = 0; k < s.slots.size() && row < end; ++k) {
            BlockSlot& slot = s.slots[k];
            const int blockStart = row - (k == 0 ? s.pendingLines : 0);
            const int blockEnd = std::min(blockStart + L, s.window.height);
            const int lines = std::min(blockEnd, end) - row;
            if (k > 0 || s.pendingLines == 0) slot.rawBytes = 0;
            slot.row = blockStart;
            s.jobs.push_back({&band, &s.channels, row - y, lines, row + lines == blockEnd, &slot,
                              s.blocks, s.zipLevel});
            row += lines;
        }
        const BlockJob& last = s.jobs.back();
        const bool lastWhole = last.whole;
        if (s.threads > 0 && s.jobs.size() > 1) {
            util::ParallelForEdges::beforeLoop();
            tbb::parallel_for(
                tbb::blocked_range<BlockJob*>(s.jobs.data(), s.jobs.data() + s.jobs.size(), 1),
                [](const tbb::blocked_range<BlockJob*>& r) {
                    util::ParallelForEdges::bodyStarts();
                    for (BlockJob* job = r.begin(); job != r.end(); ++job) runBlock(*job);
                    util::ParallelForEdges::bodyEnds();
                });
            util::ParallelForEdges::afterLoop();
        } else {
            for (const BlockJob& job : s.jobs) runBlock(job);
        }
        const std::size_t whole = s.jobs.size() - (lastWhole ? 0 : 1);
        for (std::size_t k = 0; k < whole; ++k) {
            const BlockSlot& slot = *s.jobs[k].slot;
            const bool packed = slot.compressedBytes > 0;
            s.check(exr_write_scanline_chunk(s.context, s.part, s.window.originY + slot.row,
                                             packed ? slot.compressed.data() : slot.raw.data(),
                                             packed ? slot.compressedBytes : slot.rawBytes),
                    "a line block");
        }
        s.pendingLines = 0;
        if (!lastWhole) {
            // Carried into the next band, at the front of the next group.
            BlockSlot& carried = *last.slot;
            if (&carried != &s.slots[0]) std::swap(carried, s.slots[0]);
            s.pendingLines = row - s.slots[0].row;
        }
    }
}

void ExrChunkWriter::finish() {
    State& s = *state_;
    const exr_result_t result = exr_finish(&s.context);
    s.context = nullptr;
    s.check(result, "the offset table");
    if (s.writeErrno) s.fail("the offset table", EXR_ERR_WRITE_IO);
}

std::size_t exrChunkWriterBytes(int width, ExrBlocks blocks,
                                const std::vector<ExrChannelSource>& channels, int threads) {
    const std::size_t raw = std::size_t(linesPerBlock(blocks)) * lineBytes(width, channels);
    const std::size_t each = raw + (blocks == ExrBlocks::None ? 0 : exrZipBlockBytes(raw));
    return blocksPerGroup(width, blocks, channels, threads) * each +
           std::size_t(8) * std::size_t(width) * std::size_t(std::max(1, threads));
}

}  // namespace qjulia::io
