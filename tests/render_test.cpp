// tests/render_test.cpp: the renderer: determinism across thread counts, scalar and SIMD kernels
// agreeing, the thin-sheet graze test, and crops.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include "src/render/marcher.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"

namespace qjulia::render {
namespace {

Scene smallScene() {
    return scene::parseScene(R"(
[image]
width = 48
height = 32
[fractal]
slice = { basis = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }
)",
                             "small.toml");
}

Framebuffer renderWith(const Scene& s, Kernel kernel, int threads) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    RenderOptions options;
    options.kernel = kernel;
    options.allAovs = true;
    RenderStats stats;
    return renderScene(s, options, stats);
}

TEST(Renderer, BitIdenticalAtOneAndTwoThreads) {
    const Scene s = smallScene();
    const Framebuffer one = renderWith(s, Kernel::automatic(), 1);
    const Framebuffer two = renderWith(s, Kernel::automatic(), 2);
    EXPECT_EQ(one.rgba, two.rgba);
    EXPECT_EQ(one.depth, two.depth);
    EXPECT_EQ(one.steps, two.steps);
    int hits = 0;
    for (float id : one.id) hits += id == 1;
    EXPECT_GT(hits, 20) << "the fractal is in view";
    EXPECT_LT(hits, 48 * 32) << "and so is the background";
}

TEST(Renderer, ScalarAndSimdKernelsAgree) {
    const Scene s = smallScene();
    const Framebuffer scalar = renderWith(s, Kernel::scalar(), 2);
    const Framebuffer simd = renderWith(s, Kernel::automatic(), 2);
    int differentIds = 0;
    double worst = 0;
    for (std::size_t p = 0; p < scalar.id.size(); ++p) {
        if (scalar.id[p] != simd.id[p]) {
            ++differentIds;
            continue;
        }
        for (int a = 0; a < 3; ++a)
            worst =
                std::max(worst, double(std::abs(scalar.rgba[4 * p + a] - simd.rgba[4 * p + a])));
    }
    EXPECT_LE(differentIds, 2) << "only pixels within rounding of the silhouette";
    EXPECT_LT(worst, 0.02);
}

TEST(Renderer, CropRendersTheSamePixels) {
    const Scene s = smallScene();
    RenderOptions options;
    RenderStats stats;
    const Framebuffer whole = renderScene(s, options, stats);
    options.crop = {8, 4, 40, 20};
    const Framebuffer part = renderScene(s, options, stats);
    ASSERT_EQ(part.width, 32);
    ASSERT_EQ(part.height, 16);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 32; ++x)
            ASSERT_EQ(part.rgba[4 * (y * 32 + x)], whole.rgba[4 * ((y + 4) * 48 + x + 8)])
                << x << "," << y;
}

TEST(Renderer, BandsRenderTheSamePixels) {
    const Scene s = smallScene();
    RenderOptions options;
    options.allAovs = true;
    RenderStats stats;
    const Framebuffer whole = renderScene(s, options, stats);
    for (const int rows : {32, 13, 1}) {
        options.bandRows = rows;
        std::vector<float> rgba, depth, normal;
        int next = 0;
        renderBands(s, options, stats, [&](Framebuffer& band, int y) {
            ASSERT_EQ(y, next) << "bands arrive in order";
            ASSERT_EQ(band.height, std::min(rows, 32 - y));
            next += band.height;
            rgba.insert(rgba.end(), band.rgba.begin(), band.rgba.end());
            depth.insert(depth.end(), band.depth.begin(), band.depth.end());
            normal.insert(normal.end(), band.normal.begin(), band.normal.end());
        });
        EXPECT_EQ(next, 32);
        EXPECT_EQ(rgba, whole.rgba) << rows << " rows per band";
        EXPECT_EQ(depth, whole.depth) << rows << " rows per band";
        EXPECT_EQ(normal, whole.normal) << rows << " rows per band";
    }
}

TEST(Renderer, BandsStayWithinTheirBudget) {
    Scene s = smallScene();
    s.image.width = 16384;
    s.image.height = 16384;
    s.output.aovs = {"Z", "N", "P"};
    const int rows = bandRows(s, RenderOptions{}, 16384, 16384);
    EXPECT_EQ(rows % 32, 0);
    EXPECT_LE(std::size_t(rows) * 16384 * bytesPerPixel(s, RenderOptions{}), kBandBytes);
    EXPECT_EQ(bandRows(smallScene(), RenderOptions{}, 48, 32), 32) << "small frames: one band";
}

TEST(Renderer, CancelStopsTheWorkers) {
    const Scene s = smallScene();
    std::atomic<int> cancel{2};  // as if SIGINT had arrived before the first tile
    RenderOptions options;
    options.cancel = &cancel;
    RenderStats stats;
    int bands = 0;
    EXPECT_THROW(renderBands(s, options, stats, [&](Framebuffer&, int) { ++bands; }), Interrupted);
    EXPECT_EQ(bands, 0) << "no band reaches the writer after a cancel";
}

TEST(Marcher, HitsASolidSetAndSkipsAGraze) {
    FractalParams<float> params;
    params.c = {0.1f, 0, 0, 0};  // a real c: a solid, nearly round set
    params.slice.basis[0] = Quaternion<float>::one();
    params.slice.basis[1] = Quaternion<float>::i();
    params.slice.basis[2] = Quaternion<float>::j();
    const PreparedFractal<float> f = prepareFractal(params);
    const Marcher marcher(f, 1.0, 512, Kernel::automatic());
    MarchRequest rays;
    // Straight at the centre, and one far off to the side that cannot enter.
    rays.add({0, 0, 3}, {0, 0, -1}, 0, 6, 0, 1e-3);
    rays.add({0, 2.5, 3}, {0, 0, -1}, 0, 6, 0, 1e-3);
    MarchResult result;
    marcher.march(rays, result, nullptr);
    EXPECT_TRUE(result.hit[0]);
    EXPECT_FALSE(result.hit[1]);
    // The hit lies on the set: just inside is inside, a threshold outside is outside.
    std::vector<uint8_t> inside;
    const double t = result.t[0];
    marcher.membership({{0, 0, 3 - (t + 0.01)}, {0, 0, 3 - (t - 0.01)}}, inside, nullptr);
    EXPECT_TRUE(inside[0]);
    EXPECT_FALSE(inside[1]);
}

}  // namespace
}  // namespace qjulia::render
