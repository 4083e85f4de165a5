// tests/fuzz/invariants.h: what the scene and mesh readers promise of everything they accept.
//
// Shared by the libFuzzer targets, which abort on a broken promise, and by the test suite, which
// replays the fuzz corpus and every regression input through the same checks.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>

#include "src/scene/mesh_loader.h"
#include "src/scene/scene_loader.h"

namespace qjulia::fuzz {

// Collects the first invariant that does not hold, as its source text.
class Invariants {
  public:
    const std::string& broken() const { return broken_; }
    bool hold() const { return broken_.empty(); }

    void scene(const Scene& s);
    void mesh(const TriangleMesh& mesh);

  private:
    void require(bool condition, const char* what) {
        if (!condition && broken_.empty()) broken_ = what;
    }
    void transform(const Transform& t);
    void material(const MaterialDesc& m);
    void fractal(const FractalDesc& f);

    std::string broken_;
};

#define QJULIA_REQUIRE(condition) require((condition), #condition)

inline void Invariants::transform(const Transform& t) {
    QJULIA_REQUIRE(t.scale > 0 && std::isfinite(t.scale));
    QJULIA_REQUIRE(std::abs(norm(t.rotation) - 1) < 1e-9);
}

inline void Invariants::material(const MaterialDesc& m) {
    QJULIA_REQUIRE(m.reflectivity >= 0 && m.reflectivity <= 1);
    QJULIA_REQUIRE(m.checkerSize > 0 && m.specular >= 0 && m.shininess > 0);
    QJULIA_REQUIRE(m.palette.name != "custom" || m.palette.stops.size() >= 2);
}

inline void Invariants::fractal(const FractalDesc& f) {
    QJULIA_REQUIRE(f.params.maxIterations >= 1 && f.params.maxIterations <= 100000);
    QJULIA_REQUIRE(f.params.bailout > 1 && f.params.bailout <= 1e6);
    QJULIA_REQUIRE(f.params.power >= 2 && std::isfinite(f.params.power));
    QJULIA_REQUIRE(f.detail > 0 && std::isfinite(f.detail));
    transform(f.transform);
    material(f.material);
}

inline void Invariants::scene(const Scene& s) {
    QJULIA_REQUIRE(s.image.width >= 1 && s.image.width <= 65535);
    QJULIA_REQUIRE(s.image.height >= 1 && s.image.height <= 65535);
    QJULIA_REQUIRE(s.image.samples >= 1 && s.image.samples <= 4096);
    fractal(s.fractal);
    QJULIA_REQUIRE(s.camera.fov > 0 && s.camera.fov < 180);
    QJULIA_REQUIRE(s.camera.aperture >= 0 && s.camera.focusDistance >= 0);
    QJULIA_REQUIRE(!s.output.path.empty());
    for (const LightDesc& light : s.lights) {
        QJULIA_REQUIRE(light.intensity >= 0 && light.radius >= 0);
        QJULIA_REQUIRE(light.angle >= 0 && light.angle < 90);
        QJULIA_REQUIRE(light.samples >= 1 && light.samples <= 1024);
    }
    QJULIA_REQUIRE(s.render.aoSamples >= 0 && s.render.aoSamples <= 1024 && s.render.aoRadius > 0);
    for (const ObjectDesc& o : s.objects) {
        if (o.type == ObjectType::Fractal) {
            QJULIA_REQUIRE(o.fractal != nullptr);
            if (o.fractal) fractal(*o.fractal);
            continue;
        }
        transform(o.transform);
        material(o.material);
        QJULIA_REQUIRE(o.radius > 0 && o.size >= 0);
        QJULIA_REQUIRE(o.extent.x > 0 && o.extent.y > 0 && o.extent.z > 0);
        QJULIA_REQUIRE(length(o.normal) > 0);
        if (o.type == ObjectType::Mesh) {
            QJULIA_REQUIRE(o.mesh != nullptr);
            if (o.mesh) mesh(*o.mesh);
        }
    }
}

// A mesh indexes only its own vertices, all finite, and has at least one triangle; normals and
// texture coordinates are absent or one per vertex, normals unit or zero, all finite.
inline void Invariants::mesh(const TriangleMesh& m) {
    QJULIA_REQUIRE(!m.triangles.empty());
    for (const auto& p : m.positions)
        QJULIA_REQUIRE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
    QJULIA_REQUIRE(m.normals.empty() || m.normals.size() == m.positions.size());
    QJULIA_REQUIRE(m.uvs.empty() || m.uvs.size() == m.positions.size());
    for (const auto& n : m.normals) {
        const double l = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
        QJULIA_REQUIRE(l == 0 || std::abs(l - 1) < 1e-5);
    }
    for (const auto& uv : m.uvs) QJULIA_REQUIRE(std::isfinite(uv[0]) && std::isfinite(uv[1]));
    for (const auto& t : m.triangles)
        for (uint32_t i : t) QJULIA_REQUIRE(i < m.positions.size());
}

#undef QJULIA_REQUIRE

}  // namespace qjulia::fuzz
