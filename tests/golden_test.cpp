// tests/golden_test.cpp: small renders compared with committed reference EXRs.
//
// The references in tests/golden/ are regenerated only by scripts/update-golden.sh. A render
// passes when at most 1% of its pixels differ from the reference by more than 0.05 in any channel
// (a silhouette pixel that flips from one side to the other), with a mean error below 0.005.
#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <gtest/gtest.h>

#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"
#include "tests/render_support.h"

namespace qjulia {
namespace {

OIIO::ImageBuf toImageBuf(const render::Framebuffer& fb) {
    OIIO::ImageSpec spec(fb.width, fb.height, 4, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf buf(spec);
    buf.set_pixels(OIIO::ROI(0, fb.width, 0, fb.height, 0, 1, 0, 4), OIIO::TypeDesc::FLOAT,
                   fb.rgba.data());
    return buf;
}

class GoldenImage : public ::testing::TestWithParam<const char*> {};

TEST_P(GoldenImage, MatchesTheReference) {
    const std::string name = GetParam();
    const std::string source = QJULIA_SOURCE_DIR;
    const Scene scene = scene::loadScene(source + "/scenes/" + name + ".toml",
                                         {{"image.width=64"}, {"image.height=64"}});
    const render::Framebuffer fb = testing::renderForTest(scene, {.threads = 0, .allAovs = false});
    const OIIO::ImageBuf rendered = toImageBuf(fb);

    OIIO::ImageBuf reference(source + "/tests/golden/" + name + ".exr");
    ASSERT_TRUE(reference.read(0, 0, 0, 4, true, OIIO::TypeDesc::FLOAT)) << reference.geterror();
    ASSERT_EQ(reference.spec().width, 64);
    // (CompareResults::error is set whenever any pixel fails; the tolerance below is ours.)
    const OIIO::ImageBufAlgo::CompareResults result =
        OIIO::ImageBufAlgo::compare(rendered, reference, 0.05f, 0.01f);
    EXPECT_LE(result.nfail, 64 * 64 / 100)
        << "max error " << result.maxerror << " at (" << result.maxx << ", " << result.maxy << ")";
    EXPECT_LT(result.meanerror, 0.005);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GoldenImage,
                         ::testing::Values("default", "julia-cubic", "mandelbrot-4d", "floor-sun",
                                           "mesh-beside", "mirror-floor", "dof-closeup",
                                           "fractal-pair"),
                         [](const auto& info) {
                             std::string n = info.param;
                             for (char& c : n)
                                 if (c == '-') c = '_';
                             return n;
                         });

}  // namespace
}  // namespace qjulia
