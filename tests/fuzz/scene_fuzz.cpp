// tests/fuzz/scene_fuzz.cpp: libFuzzer target for the scene reader (TOML text -> a validated
// scene, or a sequence of them).
//
// Any input must either parse into scenes that keep the reader's promises (invariants.h), or
// raise a SceneError. Anything else (a crash, another exception, a sanitizer report, a hang) is a
// bug. Built with clang behind -DQJULIA_FUZZ=ON (the `fuzz` preset); `make fuzz` runs it.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "src/scene/scene_loader.h"
#include "src/scene/sequence_loader.h"
#include "tests/fuzz/invariants.h"

namespace {

void keepsItsPromises(const qjulia::Scene& scene) {
    qjulia::fuzz::Invariants invariants;
    invariants.scene(scene);
    if (!invariants.hold()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        keepsItsPromises(qjulia::scene::parseScene(text, "fuzz.toml"));
    } catch (const qjulia::SceneError&) {
    }
    try {
        // A few items only: a million-frame sequence is valid input, not a hang.
        const qjulia::scene::Sequence sequence =
            qjulia::scene::parseSequence(text, "fuzz.toml", {}, 8);
        if (sequence.count() < 1) std::abort();
        keepsItsPromises(qjulia::scene::sceneFor(sequence, sequence.count() - 1));
        (void)sequence.label(sequence.count() / 2);
    } catch (const qjulia::SceneError&) {
    }
    return 0;
}
