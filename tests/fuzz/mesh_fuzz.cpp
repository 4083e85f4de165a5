// tests/fuzz/mesh_fuzz.cpp: libFuzzer target for the mesh readers (OBJ and PLY bytes -> a
// triangle mesh). Every input goes through both. A mesh that comes back must index only its own
// vertices, all finite; anything but a MeshError is a bug.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "src/scene/mesh_loader.h"

namespace {

void check(const qjulia::scene::TriangleMesh& mesh) {
    if (mesh.triangles.empty()) std::abort();
    for (const auto& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) std::abort();
    for (const auto& t : mesh.triangles)
        for (uint32_t i : t)
            if (i >= mesh.positions.size()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    try {
        check(qjulia::scene::parseObj(bytes, "fuzz.obj"));
    } catch (const qjulia::qjulia::MeshError&) {
    }
    try {
        check(qjulia::scene::parsePly(bytes, "fuzz.ply"));
    } catch (const qjulia::qjulia::MeshError&) {
    }
    return 0;
}
