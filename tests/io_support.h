// tests/io_support.h: the small frame buffers, write requests and scratch paths that the io
// room's tests share.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

#include "src/io/image_writer.h"

namespace qjulia::io::testing {

// An opaque grey frame of w x h, with constant depth, normal, position, id, iterations and steps.
inline util::Framebuffer smallFramebuffer(int w, int h) {
    util::Framebuffer fb;
    fb.width = w;
    fb.height = h;
    const std::size_t n = std::size_t(w) * h;
    fb.rgba.assign(4 * n, 0.5f);
    for (std::size_t p = 0; p < n; ++p) fb.rgba[4 * p + 3] = 1.0f;  // opaque, as renders are
    fb.depth.assign(n, 2.0f);
    fb.normal.assign(3 * n, 0.0f);
    fb.position.assign(3 * n, 1.0f);
    fb.id.assign(n, 1.0f);
    fb.iterations.assign(n, 7.5f);
    fb.steps.assign(n, 12.0f);
    return fb;
}

// A request to write all of `fb` as a whole image.
inline WriteRequest requestFor(const util::Framebuffer& fb) {
    WriteRequest r;
    r.framebuffer = &fb;
    r.fullWidth = fb.width;
    r.fullHeight = fb.height;
    return r;
}

inline std::filesystem::path scratch(const std::string& name) {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "qjulia_io_test";
    std::filesystem::create_directories(dir);
    return dir / name;
}

// A scratch folder emptied for one test.
inline std::filesystem::path emptyFolder(const std::string& name) {
    const std::filesystem::path dir = scratch(name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace qjulia::io::testing
