// tests/fuzz/scene_fuzz.cpp: libFuzzer target for the scene reader (TOML text -> a validated
// scene, or a sequence of them).
//
// Any input must either parse into scenes that satisfy the reader's documented invariants, or
// raise a SceneError. Anything else (a crash, another exception, a sanitizer report, a hang) is a
// bug. Built with clang behind -DQJULIA_FUZZ=ON (the `fuzz` preset); `make fuzz` runs it.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "src/scene/scene_loader.h"
#include "src/scene/sequence_loader.h"

namespace {

void check(bool condition) {
    if (!condition) std::abort();  // an invariant the reader promises was broken
}

void checkTransform(const qjulia::Transform& t) {
    check(t.scale > 0 && std::isfinite(t.scale));
    check(std::abs(qjulia::norm(t.rotation) - 1) < 1e-9);
}

void checkMaterial(const qjulia::MaterialDesc& m) {
    check(m.reflectivity >= 0 && m.reflectivity <= 1);
    check(m.checkerSize > 0 && m.specular >= 0 && m.shininess > 0);
    check(m.palette.name != "custom" || m.palette.stops.size() >= 2);
}

void checkFractal(const qjulia::FractalDesc& f) {
    check(f.params.maxIterations >= 1 && f.params.maxIterations <= 100000);
    check(f.params.bailout > 1 && f.params.bailout <= 1e6);
    check(f.params.power >= 2 && std::isfinite(f.params.power));
    check(f.detail > 0 && std::isfinite(f.detail));
    checkTransform(f.transform);
    checkMaterial(f.material);
}

void checkScene(const qjulia::Scene& s) {
    check(s.image.width >= 1 && s.image.width <= 65535);
    check(s.image.height >= 1 && s.image.height <= 65535);
    check(s.image.samples >= 1 && s.image.samples <= 4096);
    checkFractal(s.fractal);
    check(s.camera.fov > 0 && s.camera.fov < 180);
    check(s.camera.aperture >= 0 && s.camera.focusDistance >= 0);
    check(!s.output.path.empty());
    for (const qjulia::LightDesc& light : s.lights) {
        check(light.intensity >= 0 && light.radius >= 0);
        check(light.angle >= 0 && light.angle < 90);
        check(light.samples >= 1 && light.samples <= 1024);
    }
    check(s.render.aoSamples >= 0 && s.render.aoSamples <= 1024 && s.render.aoRadius > 0);
    for (const qjulia::ObjectDesc& o : s.objects) {
        if (o.type == qjulia::ObjectType::Fractal) {
            check(o.fractal != nullptr);
            checkFractal(*o.fractal);
            continue;
        }
        checkTransform(o.transform);
        checkMaterial(o.material);
        check(o.radius > 0 && o.size >= 0);
        check(o.extent.x > 0 && o.extent.y > 0 && o.extent.z > 0);
        check(qjulia::length(o.normal) > 0);
        if (o.type == qjulia::ObjectType::Mesh) {
            check(o.mesh && !o.mesh->triangles.empty());
            for (const auto& t : o.mesh->triangles)
                for (uint32_t v : t) check(v < o.mesh->positions.size());
        }
    }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const qjulia::Scene scene = qjulia::scene::parseScene(text, "fuzz.toml");
        checkScene(scene);
    } catch (const qjulia::qjulia::SceneError&) {
    }
    try {
        // A few items only: a million-frame sequence is valid input, not a hang.
        const qjulia::scene::Sequence sequence =
            qjulia::scene::parseSequence(text, "fuzz.toml", {}, 8);
        check(sequence.count() >= 1);
        checkScene(qjulia::scene::sceneFor(sequence, sequence.count() - 1));
        (void)sequence.label(sequence.count() / 2);
    } catch (const qjulia::qjulia::SceneError&) {
    }
    return 0;
}
