// tests/scene_fuzz_test.cpp: the scene and mesh fuzz targets' corpus and regression inputs,
// replayed through the targets' own checks on every test run, so that a fixed finding stays fixed
// without a fuzzing build.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "src/scene/mesh_loader.h"
#include "src/scene/scene_loader.h"
#include "src/scene/sequence_loader.h"
#include "tests/fuzz/invariants.h"

namespace qjulia::scene {
namespace {

// Every fuzz corpus and regression input, through the fuzz targets' own checks: whatever the
// readers accept keeps their promises, and they throw nothing but their own errors.
TEST(SceneFuzz, CorpusAndRegressionsKeepTheReadersPromises) {
    int inputs = 0, scenes = 0, meshes = 0;
    for (const char* folder :
         {"tests/fuzz/corpus/scene", "tests/fuzz/corpus/mesh", "tests/fuzz/regressions"}) {
        for (const auto& entry :
             std::filesystem::directory_iterator(std::string(QJULIA_SOURCE_DIR) + "/" + folder)) {
            std::ifstream in(entry.path(), std::ios::binary);
            std::stringstream bytes;
            bytes << in.rdbuf();
            const std::string text = bytes.str(), name = entry.path().string();
            ++inputs;
            // Under its own path, and under the fuzz target's bare name, which puts the scene's
            // folder (and so a relative mesh path's) in the working directory.
            for (const std::string& as : {name, std::string("fuzz.toml")}) {
                try {
                    fuzz::Invariants invariants;
                    invariants.scene(parseScene(text, as));
                    EXPECT_TRUE(invariants.hold()) << name << ": " << invariants.broken();
                    scenes += as == name;
                } catch (const SceneError&) {
                }
            }
            for (const std::string& as : {name, std::string("fuzz.toml")}) {
                try {
                    const Sequence sequence = parseSequence(text, as, {}, 8);
                    ASSERT_GE(sequence.count(), 1) << name;
                    fuzz::Invariants invariants;
                    invariants.scene(sceneFor(sequence, sequence.count() - 1));
                    EXPECT_TRUE(invariants.hold())
                        << name << " (as a sequence): " << invariants.broken();
                    (void)sequence.label(sequence.count() / 2);
                } catch (const SceneError&) {
                }
            }
            for (auto parse : {parseObj, parsePly}) {
                try {
                    fuzz::Invariants invariants;
                    invariants.mesh(parse(text, name));
                    EXPECT_TRUE(invariants.hold()) << name << ": " << invariants.broken();
                    ++meshes;
                } catch (const MeshError&) {
                }
            }
        }
    }
    // The corpus exercises both readers' accepting paths, not only their errors.
    EXPECT_GT(inputs, 10);
    EXPECT_GT(scenes, 5);
    EXPECT_GT(meshes, 3);
}

// The checks themselves catch what they are for.
TEST(SceneFuzz, InvariantsCatchABrokenPromise) {
    Scene scene;
    fuzz::Invariants fine;
    fine.scene(scene);
    EXPECT_TRUE(fine.hold()) << fine.broken();
    scene.image.width = 0;
    fuzz::Invariants broken;
    broken.scene(scene);
    EXPECT_NE(broken.broken().find("s.image.width >= 1"), std::string::npos) << broken.broken();
    TriangleMesh mesh;
    mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    mesh.triangles = {{0, 1, 3}};
    fuzz::Invariants outOfRange;
    outOfRange.mesh(mesh);
    EXPECT_FALSE(outOfRange.hold());
}

}  // namespace
}  // namespace qjulia::scene
