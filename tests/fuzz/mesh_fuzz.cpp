// tests/fuzz/mesh_fuzz.cpp: libFuzzer target for the mesh readers (OBJ and PLY bytes -> a
// triangle mesh). Every input goes through both. A mesh that comes back must keep the readers'
// promises (invariants.h: it indexes only its own vertices, all finite); anything but a
// MeshError is a bug.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "src/scene/mesh_loader.h"
#include "tests/fuzz/invariants.h"

namespace {

void keepsItsPromises(const qjulia::TriangleMesh& mesh) {
    qjulia::fuzz::Invariants invariants;
    invariants.mesh(mesh);
    if (!invariants.hold()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    try {
        keepsItsPromises(qjulia::scene::parseObj(bytes, "fuzz.obj"));
    } catch (const qjulia::MeshError&) {
    }
    try {
        keepsItsPromises(qjulia::scene::parsePly(bytes, "fuzz.ply"));
    } catch (const qjulia::MeshError&) {
    }
    return 0;
}
