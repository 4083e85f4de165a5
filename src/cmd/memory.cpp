// src/cmd/memory.cpp
#include "src/cmd/memory.h"

#include <fmt/format.h>
#include <oneapi/tbb/global_control.h>
#include <unistd.h>

#include <cmath>
#include <stdexcept>

#include "src/io/image_writer.h"
#include "src/io/write_request.h"

namespace qjulia::cmd {

std::size_t parseByteSize(const std::string& text) {
    std::size_t used = 0;
    double value = 0;
    try {
        value = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    std::string suffix = text.substr(used);
    if (!suffix.empty() && (suffix.back() == 'B' || suffix.back() == 'b')) suffix.pop_back();
    if (!suffix.empty() && (suffix.back() == 'i')) suffix.pop_back();
    double scale = 1;
    if (suffix == "K" || suffix == "k")
        scale = 1024.0;
    else if (suffix == "M" || suffix == "m")
        scale = 1024.0 * 1024;
    else if (suffix == "G" || suffix == "g")
        scale = 1024.0 * 1024 * 1024;
    else if (suffix == "T" || suffix == "t")
        scale = 1024.0 * 1024 * 1024 * 1024;
    else if (!suffix.empty())
        used = 0;
    if (used == 0 || !(value > 0) || !std::isfinite(value * scale))
        throw std::invalid_argument(
            fmt::format("--memory-limit {}: expected a size such as 512M, 8G or 1.5G", text));
    // Past 2^64 bytes the conversion to size_t is undefined (it gave 0): too large is bad input.
    constexpr double kAddressable = 18446744073709551616.0;  // 2^64
    if (value * scale >= kAddressable)
        throw std::invalid_argument(
            fmt::format("--memory-limit {}: more than can be addressed; at most 16777215T", text));
    return std::size_t(value * scale);
}

std::size_t defaultMemoryLimit() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGESIZE);
    if (pages <= 0 || pageSize <= 0) return std::size_t(8) << 30;
    return std::size_t(double(pages) * double(pageSize) * 0.75);
}

int workerThreads(int requested) {
    return requested > 0 ? requested
                         : int(tbb::global_control::active_value(
                               tbb::global_control::max_allowed_parallelism));
}

double plannedBytes(const Scene& scene, const render::RenderOptions& options, int width,
                    int bandRows, int bandsHeld, const std::vector<std::string>& outputs,
                    int threads) {
    // Measured (docs/reliability.md): a 64x48 render peaks at 12-19 MiB, all of it the binary,
    // its libraries, oneTBB's and Embree's arenas; a thread's stack and tile scratch are well
    // under 2 MiB; Embree's BVH and our copy of a mesh take about 150 bytes a triangle.
    constexpr double kProcessBytes = 24.0 * (1 << 20), kThreadBytes = 2.0 * (1 << 20);
    constexpr double kTriangleBytes = 160, kVertexBytes = 12, kUvBytes = 8;
    double bytes = kProcessBytes + double(threads) * kThreadBytes;
    bytes += double(bandsHeld) * double(bandRows) * width * render::bytesPerPixel(scene, options);
    for (const ObjectDesc& object : scene.objects)
        if (object.mesh)
            bytes +=
                double(object.mesh->triangles.size()) * kTriangleBytes +
                double(object.mesh->positions.size() + object.mesh->normals.size()) * kVertexBytes +
                double(object.mesh->uvs.size()) * kUvBytes;
    io::WriteRequest request = io::writeRequestFor(scene);
    bool module = false;
    for (const std::string& path : outputs) {
        bytes += double(io::streamBytes(path, request, width, bandRows));
        module = module || io::usesJpegTiffModule(path);
    }
    if (module) bytes += double(io::kJpegTiffModuleBytes);
    return bytes;
}

std::string formatBytes(double bytes) {
    const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
    int u = 0;
    while (bytes >= 1024 && u < 4) bytes /= 1024, ++u;
    return u == 0 ? fmt::format("{:.0f} bytes", bytes) : fmt::format("{:.1f} {}", bytes, units[u]);
}

}  // namespace qjulia::cmd
