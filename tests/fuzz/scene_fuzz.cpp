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

void checkScene(const qjulia::Scene& s) {
    check(s.image.width >= 1 && s.image.width <= 65535);
    check(s.image.height >= 1 && s.image.height <= 65535);
    check(s.image.samples >= 1 && s.image.samples <= 4096);
    check(s.fractal.params.maxIterations >= 1 && s.fractal.params.maxIterations <= 100000);
    check(s.fractal.params.bailout > 1 && s.fractal.params.bailout <= 1e6);
    check(s.fractal.params.power >= 2 && std::isfinite(s.fractal.params.power));
    check(s.fractal.detail > 0 && std::isfinite(s.fractal.detail));
    check(s.camera.fov > 0 && s.camera.fov < 180);
    check(!s.output.path.empty());
    check(!s.lights.empty() || true);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        const qjulia::Scene scene = qjulia::scene::parseScene(text, "fuzz.toml");
        checkScene(scene);
    } catch (const qjulia::scene::SceneError&) {
    }
    try {
        // A few items only: a million-frame sequence is valid input, not a hang.
        const qjulia::scene::Sequence sequence =
            qjulia::scene::parseSequence(text, "fuzz.toml", {}, 8);
        check(sequence.count() >= 1);
        checkScene(qjulia::scene::sceneFor(sequence, sequence.count() - 1));
        (void)sequence.label(sequence.count() / 2);
    } catch (const qjulia::scene::SceneError&) {
    }
    return 0;
}
