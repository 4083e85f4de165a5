// tests/render_test.cpp: the renderer: determinism across thread counts, scalar and SIMD kernels
// agreeing, crops and bands, cancelling, ray directions, sample patterns, adaptive sampling and
// filtered textures. The marcher's tests are in marcher_test.cpp.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "src/render/fractal_geometry.h"
#include "src/render/ray_directions.h"
#include "src/render/renderer.h"
#include "src/render/shading.h"
#include "src/render/sphere_clip.h"
#include "src/scene/scene_loader.h"
#include "tests/render_support.h"

namespace qjulia::render {
namespace {

Scene smallScene() {
    return scene::parseScene(R"(
[image]
width = 48
height = 32
samples = 1
[fractal]
slice = { basis = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }
)",
                             "small.toml");
}

Framebuffer renderWith(const Scene& s, Kernel kernel, int threads) {
    return testing::renderForTest(s, {.threads = threads, .kernel = kernel});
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
        PixelBuffer rgba, depth, normal;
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

// A file that holds colour alone (PNG, JPEG, TIFF) gets a render without the scene's AOVs: the
// same colour, no AOV buffers (nor ids), and a smaller memory estimate.
TEST(Renderer, ColourOnlyRendersFillNoAovs) {
    Scene s = smallScene();
    s.output.aovs = {"Z", "N", "P", "iterations", "steps", "albedo", "shadow", "samples"};
    RenderOptions withAovs, colourOnly;
    colourOnly.sceneAovs = false;
    RenderStats stats;
    const Framebuffer full = renderScene(s, withAovs, stats);
    const Framebuffer colour = renderScene(s, colourOnly, stats);
    ASSERT_FALSE(full.depth.empty());
    ASSERT_FALSE(full.albedo.empty());
    EXPECT_EQ(colour.rgba, full.rgba);
    EXPECT_TRUE(colour.id.empty());
    for (const util::AovBuffer& aov : util::kAovBuffers)
        EXPECT_TRUE((colour.*aov.buffer).empty()) << aov.name;
    EXPECT_EQ(bytesPerPixel(s, colourOnly), 4 * sizeof(float)) << "RGBA alone";
    EXPECT_GT(bytesPerPixel(s, withAovs), bytesPerPixel(s, colourOnly));
    colourOnly.allAovs = true;  // all of them still means all
    EXPECT_FALSE(renderScene(s, colourOnly, stats).normal.empty());
}

TEST(Renderer, BandsStayWithinTheirBudget) {
    Scene s = smallScene();
    s.image.width = 16384;
    s.image.height = 16384;
    s.output.aovs = {"Z", "N", "P"};
    const int rows = bandRows(s, RenderOptions{}, 16384, 16384);
    EXPECT_EQ(rows % tileSize(s), 0);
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

}  // namespace
}  // namespace qjulia::render

namespace qjulia::render {
namespace {

// ---- Ray directions --------------------------------------------------------------------------

// The primary rays' directions, made unit length a vector at a time, are normalize()'s bits on
// every target, for lengths from tiny to large and counts that end in partial vectors.
TEST(RayDirections, SimdNormalisationIsNormalizeBitForBit) {
    std::vector<Kernel> kernels{Kernel::automatic(), Kernel::scalar()};
    for (Kernel k : availableSimdKernels()) kernels.push_back(k);
    std::mt19937 random(77);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), exponent(-12.0, 12.0);
    for (std::size_t n : {0u, 1u, 3u, 7u, 8u, 9u, 33u, 1000u}) {
        std::vector<Vec3<double>> raw(n);
        for (Vec3<double>& v : raw) {
            const double scale = std::exp2(exponent(random));
            do {
                v = Vec3<double>{unit(random), unit(random), unit(random)} * scale;
            } while (lengthSquared(v) == 0);
        }
        for (Kernel k : kernels) {
            std::vector<Vec3<double>> directions = raw;
            normalizeDirections(directions.data(), n, k.target);
            for (std::size_t i = 0; i < n; ++i) {
                const Vec3<double> expected = normalize(raw[i]);
                for (int a = 0; a < 3; ++a)
                    ASSERT_EQ(std::bit_cast<uint64_t>(directions[i][a]),
                              std::bit_cast<uint64_t>(expected[a]))
                        << kernelName(k) << ", " << n << " rays, ray " << i << " axis " << a;
            }
        }
    }
}

// ---- Sphere clipping -------------------------------------------------------------------------

// Rays clipped to a sphere a vector at a time keep exactly the rays, in order, and the bits of
// clipToSphere followed by clipToFractal's limit on t1, on every target: rays that miss, graze,
// start inside or stop short of the sphere, over counts that end in partial vectors.
TEST(SphereClip, SimdClipIsClipToSphereBitForBit) {
    std::vector<Kernel> kernels{Kernel::automatic(), Kernel::scalar()};
    for (Kernel k : availableSimdKernels()) kernels.push_back(k);
    std::mt19937 random(78);
    std::uniform_real_distribution<double> unit(-1.0, 1.0), reachDraw(0.0, 8.0);
    const Vec3<double> centre{0.25, -0.5, 0.125};
    const double radius = 1.5 * kSphereMargin;
    std::size_t keptSomewhere = 0, droppedSomewhere = 0;
    // Rays from all around, and rays from inside without an end (a lit surface's shadow rays),
    // every one of which reaches the sphere: whole vectors of them are kept at once.
    for (bool fromInside : {false, true})
        for (std::size_t n : {0u, 1u, 3u, 7u, 8u, 9u, 33u, 1000u})
            for (double scale : {1.0, 0.5, 3.0}) {
                std::vector<Vec3<double>> origin(n), direction(n);
                std::vector<double> reach(n);
                for (std::size_t i = 0; i < n; ++i) {
                    const Vec3<double> offset{unit(random), unit(random), unit(random)};
                    origin[i] = centre + offset * (fromInside ? 0.8 : 4.0);
                    // Some rays aim at the centre, so that most reach the sphere.
                    const Vec3<double> aim =
                        i % 3 == 0 && !fromInside
                            ? centre - origin[i]
                            : Vec3<double>{unit(random), unit(random), unit(random)};
                    direction[i] = normalize(lengthSquared(aim) > 0 ? aim : Vec3<double>{0, 0, 1});
                    reach[i] = fromInside || i % 5 == 0 ? std::numeric_limits<double>::infinity()
                               : i % 7 == 0             ? 0.0
                                                        : reachDraw(random);
                }
                for (Kernel k : kernels) {
                    std::vector<Vec3<double>> outOrigin(n), outDirection(n);
                    std::vector<double> t0(n), t1(n);
                    std::vector<uint32_t> ray(n);
                    const std::size_t kept = clipRaysToSphere(
                        origin.data(), direction.data(), reach.data(), n, centre, radius, scale,
                        {outOrigin.data(), outDirection.data(), t0.data(), t1.data(), ray.data()},
                        k.target);
                    std::size_t expected = 0;
                    for (std::size_t i = 0; i < n; ++i) {
                        double entry, exit;
                        if (!clipToSphere(origin[i], direction[i], centre, radius, entry, exit))
                            continue;
                        exit = std::min(exit, reach[i] / scale);
                        if (!(exit > entry)) continue;
                        const std::string where = kernelName(k) + ", " + std::to_string(n) +
                                                  " rays, ray " + std::to_string(i);
                        ASSERT_LT(expected, kept) << where;
                        ASSERT_EQ(ray[expected], i) << where;
                        EXPECT_EQ(std::bit_cast<uint64_t>(t0[expected]),
                                  std::bit_cast<uint64_t>(entry))
                            << where;
                        EXPECT_EQ(std::bit_cast<uint64_t>(t1[expected]),
                                  std::bit_cast<uint64_t>(exit))
                            << where;
                        EXPECT_EQ(outOrigin[expected], origin[i]) << where;
                        EXPECT_EQ(outDirection[expected], direction[i]) << where;
                        ++expected;
                    }
                    EXPECT_EQ(kept, expected) << kernelName(k) << ", " << n << " rays";
                    if (fromInside) {
                        EXPECT_EQ(kept, n) << kernelName(k) << ", " << n << " rays";
                    }
                    keptSomewhere += kept, droppedSomewhere += n - kept;
                }
            }
    EXPECT_GT(keptSomewhere, 0u);
    EXPECT_GT(droppedSomewhere, 0u);
}

// ---- Sample patterns -------------------------------------------------------------------------

// The first 2^m draws of any pixel and use put one point in every elementary interval of area
// 2^-m (the (0, 2)-sequence property, which Owen scrambling keeps), for many seeded pixels, uses
// and draw counts, and the draws of one pixel sample depend on nothing else.
TEST(SamplePattern, ScrambledSobolStratifiesEveryPowerOfTwo) {
    for (int pixel = 0; pixel < 40; ++pixel)
        for (const uint32_t purpose : {uint32_t(kPixelJitter), uint32_t(kLight + 3)})
            for (const int m : {2, 4, 7, 10}) {
                const uint32_t n = 1u << m;
                // n draws as 2^m samples of one, or 2^(m-1) samples of two.
                for (const uint32_t perSample : {1u, 2u}) {
                    std::vector<std::pair<double, double>> points;
                    for (uint32_t k = 0; k < n; ++k) {
                        double u, v;
                        SampleKey(99, pixel, 3 * pixel, int(k / perSample))
                            .uniform2(purpose, k % perSample, perSample, u, v);
                        ASSERT_GE(u, 0.0);
                        ASSERT_LT(u, 1.0);
                        points.push_back({u, v});
                    }
                    for (int a = 0; a <= m; ++a) {
                        const uint32_t columns = 1u << a, rows = n / columns;
                        std::vector<int> count(n, 0);
                        for (const auto& [u, v] : points)
                            ++count[uint32_t(u * columns) * rows + uint32_t(v * rows)];
                        for (uint32_t cell = 0; cell < n; ++cell)
                            ASSERT_EQ(count[cell], 1) << "pixel " << pixel << " m " << m << " a "
                                                      << a << " per sample " << perSample;
                    }
                }
            }
    // Different pixels and uses scramble differently.
    double u1, v1, u2, v2, u3, v3;
    SampleKey(99, 1, 2, 0).uniform2(kLens, 0, 1, u1, v1);
    SampleKey(99, 2, 1, 0).uniform2(kLens, 0, 1, u2, v2);
    SampleKey(99, 1, 2, 0).uniform2(kAmbientOcclusion, 0, 1, u3, v3);
    EXPECT_NE(u1, u2);
    EXPECT_NE(u1, u3);
}

// ---- Adaptive sampling -----------------------------------------------------------------------

// A soft shadow on a floor: flat areas settle at the fewest samples, the penumbra and the edges
// take more, and the pixels are the same on any thread count and in any crop.
TEST(AdaptiveSampling, NoisyPixelsTakeMoreAndTheImageIsDeterministic) {
    const Scene s = scene::parseScene(R"(
[image]
width = 48
height = 32
samples = 64
min_samples = 8
noise_threshold = 0.005
[camera]
position = [0.0, 2.0, 3.0]
look_at = [0.0, -0.3, 0.0]
[fractal]
c = [-0.2, 0.6, 0.2, 0.0]
max_iterations = 8
[[object]]
type = "plane"
point = [0.0, -1.0, 0.0]
[[light]]
type = "point"
position = [1.5, 3.0, 1.0]
radius = 0.6
samples = 2
[output]
aovs = ["samples"]
)",
                                      "adaptive.toml");
    const Framebuffer two = testing::renderForTest(s, {.threads = 2});
    const Framebuffer one = testing::renderForTest(s, {.threads = 1});
    RenderOptions options;
    options.allAovs = true;
    options.crop = {5, 3, 37, 29};
    RenderStats stats;
    const Framebuffer part = renderScene(s, options, stats);
    int fewest = 0, most = 0;
    for (std::size_t p = 0; p < std::size_t(two.width) * two.height; ++p) {
        ASSERT_EQ(two.rgba[4 * p], one.rgba[4 * p]) << p;
        ASSERT_EQ(two.samples[p], one.samples[p]) << p;
        ASSERT_GE(two.samples[p], 8.0f);
        ASSERT_LE(two.samples[p], 64.0f);
        fewest += two.samples[p] == 8;
        most += two.samples[p] > 32;
    }
    for (int y = 0; y < part.height; ++y)
        for (int x = 0; x < part.width; ++x) {
            const std::size_t p = std::size_t(y) * part.width + x;
            const std::size_t q = std::size_t(y + 3) * two.width + x + 5;
            ASSERT_EQ(part.rgba[4 * p + 1], two.rgba[4 * q + 1]) << x << "," << y;
            ASSERT_EQ(part.samples[p], two.samples[q]) << x << "," << y;
        }
    EXPECT_GT(fewest, 1000);  // the sky and the open floor
    EXPECT_GT(most, 10);      // penumbrae and edges
    // Off, every pixel takes every sample.
    const Framebuffer uniform = testing::renderForTest(
        scene::parseScene("[image]\nwidth = 8\nheight = 8\nsamples = 5\n", "u.toml"));
    for (float n : uniform.samples) EXPECT_EQ(n, 5.0f);
}

// Samples that agree in brightness may still have missed a sheet thinner than the pixel: a pixel
// whose samples met different shapes, or one surface at different angles, takes at least twice
// the minimum, however low its noise. With a threshold nothing fails, every pixel stops at 4 or 8.
TEST(AdaptiveSampling, PixelsOverEdgesAndCreasesTakeTwiceTheMinimum) {
    const Scene s = scene::parseScene(R"(
[image]
width = 64
height = 48
samples = 32
min_samples = 4
noise_threshold = 1.0
[camera]
position = [0.2, 0.9, 2.6]
look_at = [0.0, -0.1, 0.0]
fov = 40.0
[fractal]
c = [-0.2, 0.8, 0.0, 0.0]
max_iterations = 12
slice = { basis = [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]] }
transform = { axis = [1.0, 0.0, 0.0], degrees = 90.0 }
[background]
transparent = true
[output]
aovs = ["samples"]
)",
                                      "edges.toml");
    const Framebuffer fb = testing::renderForTest(s, {.threads = 2});
    int edges = 0, flat = 0, creased = 0;
    for (std::size_t p = 0; p < std::size_t(fb.width) * fb.height; ++p) {
        const float alpha = fb.rgba[4 * p + 3], taken = fb.samples[p];
        ASSERT_TRUE(taken == 4 || taken == 8) << p << ": " << taken;
        if (alpha > 0 && alpha < 1) {  // some samples hit the set and some missed
            ASSERT_EQ(taken, 8) << p;
            ++edges;
        }
        flat += taken == 4;
        creased += alpha == 1 && taken == 8;  // all hit, at different angles
    }
    EXPECT_GT(edges, 100);
    EXPECT_GT(flat, 800);  // the background, and the set's smooth faces
    EXPECT_GT(creased, 500);
}

TEST(AdaptiveSampling, TheFewestSamplesDefaultToASixteenth) {
    ImageDesc image;
    image.samples = 256;
    EXPECT_EQ(adaptiveMinSamples(image), 16);
    image.samples = 16;
    EXPECT_EQ(adaptiveMinSamples(image), 4);
    image.samples = 2;
    EXPECT_EQ(adaptiveMinSamples(image), 2);
    image.minSamples = 1;
    EXPECT_EQ(adaptiveMinSamples(image), 1);
}

// ---- Filtered textures -----------------------------------------------------------------------

// The box-filtered square wave is the mean of the wave over its box, by brute-force integration,
// over many seeded boxes of every size, and the wave itself for a box of no width.
TEST(FilteredChecker, SquareWaveIsTheMeanOverItsBox) {
    std::mt19937 random(7);
    std::uniform_real_distribution<double> where(-50, 50), size(0, 3);
    for (int k = 0; k < 2000; ++k) {
        const double x = where(random), w = k % 10 == 0 ? 0 : size(random);
        if (w == 0) {
            EXPECT_EQ(filteredSquareWave(x, 0), (long(std::floor(x)) & 1) ? -1.0 : 1.0);
            continue;
        }
        constexpr int kSteps = 20000;
        double sum = 0;
        for (int s = 0; s < kSteps; ++s) {
            const double t = x - w + 2 * w * (s + 0.5) / kSteps;
            sum += (long(std::floor(t)) & 1) ? -1.0 : 1.0;
        }
        EXPECT_NEAR(filteredSquareWave(x, w), sum / kSteps, 2e-4) << x << " " << w;
    }
}

// A checkered floor running to the horizon: at one sample a pixel, the filtered checker is close
// to a 256-sample render where the cells are far smaller than a pixel, where the point-sampled
// checker turns to moire (its error there is measured in docs/performance.md).
TEST(FilteredChecker, NoMoireTowardTheHorizonAtOneSample) {
    const char* floor = R"(
[image]
width = 96
height = 48
samples = 1
[camera]
position = [0.0, 0.6, 4.0]
look_at = [0.0, 0.35, -20.0]
fov = 40.0
[[object]]
type = "plane"
material = { color = [0.9, 0.9, 0.9], checker = [0.1, 0.1, 0.1], checker_size = 0.5 }
[[light]]
shadows = false
)";
    const Scene one = scene::parseScene(floor, "floor.toml");
    const Scene many = scene::parseScene(floor, "floor.toml", {{"image.samples=256"}});
    const Framebuffer a = testing::renderForTest(one), b = testing::renderForTest(many);
    // Where a cell is a quarter of a pixel or less (beyond 12 units), the image is the cells'
    // mean: flat, and the 256-sample render's value, where point samples would pick black or
    // white at random. (Not the row at the horizon, whose pixels are partly sky.)
    double squared = 0, sum = 0, sumSquares = 0, refSum = 0;
    int pixels = 0;
    for (std::size_t p = std::size_t(a.width); p < std::size_t(a.width) * a.height; ++p) {
        if (a.id[p] != kFirstObjectId || b.depth[p] < 12) continue;
        if (b.id[p - std::size_t(a.width)] != kFirstObjectId) continue;
        const double e = double(a.rgba[4 * p]) - b.rgba[4 * p];
        squared += e * e;
        sum += a.rgba[4 * p];
        sumSquares += double(a.rgba[4 * p]) * a.rgba[4 * p];
        refSum += b.rgba[4 * p];
        ++pixels;
    }
    ASSERT_GT(pixels, 150);
    const double mean = sum / pixels;
    // The reference's own noise (256 samples of nearly black-or-white cells) is about 0.02.
    EXPECT_LT(std::sqrt(squared / pixels), 0.04);
    EXPECT_NEAR(mean, refSum / pixels, 0.01);
    EXPECT_LT(std::sqrt(std::max(0.0, sumSquares / pixels - mean * mean)), 0.01);
}

}  // namespace
}  // namespace qjulia::render
