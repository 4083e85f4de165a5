// tests/lighting_test.cpp: the fractal among Embree's surfaces, by pixel probes of small renders:
// shadows both ways, penumbrae that widen with the light's size, ambient occlusion, the mirror
// bounce, the thin lens, and determinism with all of them on.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

#include <cmath>

#include "src/render/marcher.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"
#include "tests/render_support.h"

namespace qjulia::render {
namespace {

// ---- Helpers ---------------------------------------------------------------------------------

Framebuffer render(const Scene& s, int threads = 2, bool throughEmbree = false) {
    return testing::renderForTest(s, {.threads = threads, .fractalThroughEmbree = throughEmbree});
}

Vec3<double> aovVector(const render::PixelBuffer& v, std::size_t p) {
    return {v[3 * p], v[3 * p + 1], v[3 * p + 2]};
}

// The classic set on the slice x + yi + zj, seen from above and in front.
const char* kFractal = R"(
[image]
width = 64
height = 64
samples = 1
[camera]
position = [0.0, 3.0, 3.0]
look_at = [0.0, -0.4, 0.0]
fov = 50.0
[fractal]
slice = { basis = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }
)";

// Whether the straight path from p toward `toLight` meets the set, by the marcher itself.
bool fractalBlocks(const Scene& scene, const Vec3<double>& p, const Vec3<double>& toLight) {
    const PreparedFractal<float> fractal = prepareFloatFractal(scene.fractal.params);
    const Marcher marcher(fractal, 1, 512, Kernel::automatic());
    const BoundingSphere<float>& b = fractal.bounds;
    double t0, t1;
    if (!clipToSphere(p, toLight, {b.center.x, b.center.y, b.center.z}, b.radius * 1.001, t0, t1))
        return false;
    MarchRequest request;
    request.add(p, toLight, t0, t1, 1e-3, 0);
    MarchResult result;
    marcher.march(request, result, nullptr);
    return result.hit[0];
}

// ---- Shadows both ways -----------------------------------------------------------------------

TEST(Shadows, TheFractalDarkensTheFloorWhereItBlocksTheLight) {
    const Scene scene = scene::parseScene(std::string(kFractal) + R"(
[[object]]
type = "plane"
point = [0.0, -1.3, 0.0]
[[light]]
type = "directional"
direction = [1.0, -1.0, 0.0]
)",
                                          "floor.toml");
    const Framebuffer fb = render(scene);
    const Vec3<double> toLight = normalize(Vec3<double>{-1, 1, 0});
    int floor = 0, shadowed = 0, agree = 0;
    for (std::size_t p = 0; p < fb.id.size(); ++p) {
        if (fb.id[p] != kFirstObjectId) continue;
        ++floor;
        const Vec3<double> point = aovVector(fb.position, p) + Vec3<double>{0, 1e-3, 0};
        const bool blocked = fractalBlocks(scene, point, toLight);
        shadowed += blocked;
        agree += blocked == (fb.shadow[p] < 0.5f);
    }
    EXPECT_GT(floor, 500);
    EXPECT_GT(shadowed, 40) << "the probe scene should put the set's shadow in view";
    EXPECT_GE(agree, floor - floor / 50) << "shadow AOV and independent probes disagree";
}

TEST(Shadows, ASphereBetweenLightAndFractalDarkensTheFractal) {
    const std::string withoutSphere = std::string(kFractal) + R"(
[[light]]
type = "directional"
direction = [0.0, -1.0, 0.0]
)";
    const std::string withSphere = withoutSphere + R"(
[[object]]
type = "sphere"
center = [0.3, 2.2, 0.0]
radius = 0.45
)";
    const Framebuffer open = render(scene::parseScene(withoutSphere, "open.toml"));
    const Framebuffer covered = render(scene::parseScene(withSphere, "covered.toml"));
    int underSphere = 0, darkened = 0, litBefore = 0, elsewhereChanged = 0;
    for (std::size_t p = 0; p < covered.id.size(); ++p) {
        if (covered.id[p] != kFractalId) continue;
        const Vec3<double> point = aovVector(covered.position, p);
        const double dx = point.x - 0.3, dz = point.z;
        if (dx * dx + dz * dz < 0.4 * 0.4) {  // well inside the sphere's vertical shadow
            ++underSphere;
            darkened += covered.shadow[p] == 0;
            litBefore += open.shadow[p] > 0;
        } else if (dx * dx + dz * dz > 0.5 * 0.5 && covered.shadow[p] != open.shadow[p]) {
            ++elsewhereChanged;
        }
    }
    EXPECT_GT(underSphere, 30);
    EXPECT_EQ(darkened, underSphere);
    EXPECT_GT(litBefore, underSphere / 3) << "without the sphere much of it was lit";
    EXPECT_EQ(elsewhereChanged, 0) << "outside the sphere's shadow nothing changes";
}

// Pixels in a penumbra: neither fully lit nor fully shadowed.
int penumbraPixels(const Framebuffer& fb, int id) {
    int n = 0;
    for (std::size_t p = 0; p < fb.id.size(); ++p)
        n += fb.id[p] == id && fb.shadow[p] > 0.02f && fb.shadow[p] < 0.98f;
    return n;
}

TEST(Shadows, PenumbraeWidenWithTheLightsSizeForFractalAndSurfaces) {
    // The floor receives the fractal's shadow (distance-estimate penumbra) and a box's (sampled
    // shadow rays); both must soften as the sun grows from a point to 10 degrees.
    auto scene = [](double angle) {
        return scene::parseScene(std::string(kFractal) + R"(
[[object]]
type = "plane"
point = [0.0, -1.3, 0.0]
[[object]]
type = "box"
center = [-1.6, -0.9, -0.6]
size = [0.5, 0.8, 0.5]
[[light]]
type = "directional"
direction = [1.0, -1.0, 0.0]
samples = 16
angle = )" + std::to_string(angle) + "\n",
                                 "sun.toml");
    };
    const Framebuffer hard = render(scene(0));
    const Framebuffer soft = render(scene(10));
    EXPECT_EQ(penumbraPixels(hard, kFirstObjectId), 0);
    // Split the floor's penumbra by its caster: the box's shadow falls at x > -1.6.
    int fractalPenumbra = 0, boxPenumbra = 0;
    for (std::size_t p = 0; p < soft.id.size(); ++p) {
        if (soft.id[p] != kFirstObjectId || !(soft.shadow[p] > 0.02f && soft.shadow[p] < 0.98f))
            continue;
        (soft.position[3 * p] < -1.2 && soft.position[3 * p + 2] < -0.2 ? boxPenumbra
                                                                        : fractalPenumbra)++;
    }
    EXPECT_GT(fractalPenumbra, 20);
    EXPECT_GT(boxPenumbra, 5);
}

TEST(Shadows, TwoFractalsEachKeepTheirIdAndOneShadowsTheOther) {
    // [fractal] on the left; an [[object]] fractal, the cubic set, on the right; light from the
    // right, so the second darkens the first.
    const std::string left = R"(
[image]
width = 80
height = 48
samples = 1
[camera]
position = [0.0, 0.5, 5.0]
fov = 45.0
[fractal]
slice = { basis = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }
transform = { translate = [-1.3, 0.0, 0.0] }
[[light]]
type = "directional"
direction = [-1.0, -0.1, 0.0]
)";
    const std::string both = left + R"(
[[object]]
type = "fractal"
power = 3
c = [-0.1, 0.6, 0.2, 0.0]
slice = { basis = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }
translate = [1.1, 0.0, 0.0]
scale = 1.1
)";
    const Framebuffer alone = render(scene::parseScene(left, "left.toml"));
    const Framebuffer pair = render(scene::parseScene(both, "both.toml"));
    int first = 0, second = 0, darkened = 0, brightened = 0;
    for (std::size_t p = 0; p < pair.id.size(); ++p) {
        first += pair.id[p] == kFractalId;
        second += pair.id[p] == kFirstObjectId;
        if (pair.id[p] == kFractalId && alone.id[p] == kFractalId) {
            darkened += pair.shadow[p] < alone.shadow[p];
            brightened += pair.shadow[p] > alone.shadow[p];
        }
    }
    EXPECT_GT(first, 100);
    EXPECT_GT(second, 100);
    EXPECT_GT(darkened, 20) << "the right fractal shadows the left one";
    EXPECT_EQ(brightened, 0);
}

// ---- Ambient occlusion, reflection, lens -----------------------------------------------------

TEST(AmbientOcclusion, DarkensTheFloorBesideTheFractalAndNotFarAway) {
    const Scene scene = scene::parseScene(std::string(kFractal) + R"(
[[object]]
type = "plane"
point = [0.0, -1.0, 0.0]
[render]
ao_samples = 16
ao_radius = 0.6
)",
                                          "ao.toml");
    const Framebuffer fb = render(scene);
    double nearSum = 0, farSum = 0;
    int nearCount = 0, farCount = 0, fractalOccluded = 0;
    for (std::size_t p = 0; p < fb.id.size(); ++p) {
        if (fb.id[p] == kFractalId) fractalOccluded += fb.ao[p] < 1;
        if (fb.id[p] != kFirstObjectId) continue;
        const Vec3<double> q = aovVector(fb.position, p);
        const double r = std::hypot(q.x, q.z);
        if (r > 3) farSum += fb.ao[p], ++farCount;
        if (r < 1.3) nearSum += fb.ao[p], ++nearCount;
    }
    ASSERT_GT(nearCount, 10);
    ASSERT_GT(farCount, 10);
    EXPECT_GT(farSum / farCount, 0.99) << "open floor, far from everything";
    EXPECT_LT(nearSum / nearCount, farSum / farCount - 0.05);
    EXPECT_GT(fractalOccluded, 50) << "the distance-estimate probes find the set's crevices";
}

TEST(Reflection, AMirrorFloorShowsTheFractal) {
    const std::string base = std::string(kFractal) + R"(
[[object]]
type = "plane"
point = [0.0, -1.3, 0.0]
material = { color = [0.1, 0.1, 0.1], reflectivity = REFLECTIVITY }
[background]
color = [0.0, 0.0, 0.0]
[[light]]
type = "directional"
direction = [0.0, -1.0, -1.0]
shadows = false
)";
    auto with = [&](const char* r) {
        std::string text = base;
        text.replace(text.find("REFLECTIVITY"), 12, r);
        return render(scene::parseScene(text, "mirror.toml"));
    };
    const Framebuffer matte = with("0.0"), mirror = with("0.8");
    // Floor pixels whose mirrored ray meets the fractal pick up its colour; the rest turn toward
    // the black sky.
    int brighter = 0;
    for (std::size_t p = 0; p < matte.id.size(); ++p)
        if (matte.id[p] == kFirstObjectId && mirror.rgba[4 * p] > matte.rgba[4 * p] + 0.02f)
            ++brighter;
    EXPECT_GT(brighter, 30);
}

// The mirror bounce re-enters tracing, hit completion and shading (with soft shadows through
// Embree and ambient occlusion) while the primary rays' results are still to be mixed in. Each
// depth has its own scratch, so a pixel's colour is the same whether it shares its tile with
// every other pixel or renders alone, as a one-pixel crop, after other scenes have used the
// thread's scratch.
TEST(Reflection, TheBounceReEntersShadingAndSharesNothingWithItsCaller) {
    const Scene scene = scene::parseScene(std::string(kFractal) + R"(
[[object]]
type = "plane"
point = [0.0, -1.3, 0.0]
material = { color = [0.2, 0.1, 0.1], reflectivity = 0.6 }
[[object]]
type = "sphere"
center = [1.2, -0.9, 0.6]
radius = 0.4
material = { color = [0.2, 0.5, 0.9], reflectivity = 0.3 }
[[light]]
type = "directional"
direction = [-0.3, -1.0, -0.6]
angle = 6.0
samples = 4
[render]
ao_samples = 3
)",
                                          "mirror.toml");
    const Framebuffer whole = render(scene, 1);
    // The other scenes' renders leave the thread's scratch full of their own rays.
    (void)render(scene::parseScene(kFractal, "other.toml"), 1);
    int mirrored = 0;
    for (int y = 0; y < 64; y += 3)
        for (int x = 0; x < 64; x += 3) {
            const std::size_t p = std::size_t(y) * 64 + x;
            if (whole.id[p] < kFirstObjectId) continue;  // only the mirrors
            ++mirrored;
            tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
            RenderOptions options;
            options.crop = {x, y, x + 1, y + 1};
            RenderStats stats;
            const Framebuffer alone = renderScene(scene, options, stats);
            for (int a = 0; a < 4; ++a)
                ASSERT_EQ(alone.rgba[a], whole.rgba[4 * p + a]) << "pixel " << x << ", " << y;
        }
    EXPECT_GT(mirrored, 40);
}

TEST(Glow, LightsTheBackgroundNearTheSilhouetteOnly) {
    const Framebuffer plain = render(scene::parseScene(kFractal, "plain.toml"));
    const Framebuffer glowing =
        render(scene::parseScene(kFractal, "glow.toml", {{"render.glow=[1.0, 0.0, 0.0]"}}));
    int glowingMisses = 0, changedHits = 0;
    for (std::size_t p = 0; p < plain.id.size(); ++p) {
        const float added = glowing.rgba[4 * p] - plain.rgba[4 * p];
        if (plain.id[p] == 0) glowingMisses += added > 0.05f;
        if (plain.id[p] != 0) changedHits += added != 0;
        EXPECT_EQ(glowing.rgba[4 * p + 1], plain.rgba[4 * p + 1]) << "red only";
    }
    EXPECT_GT(glowingMisses, 20);
    EXPECT_EQ(changedHits, 0) << "the glow is for rays that miss";
    EXPECT_EQ(glowing.rgba[0], plain.rgba[0]) << "a corner, far from the set, does not glow";
}

TEST(ThinLens, BlursWhatIsOffTheFocusPlaneOnly) {
    // Mean gradient of the image: sharp at aperture 0, softer with a wide lens focused far away.
    auto sharpness = [](const Framebuffer& fb) {
        double sum = 0;
        for (int y = 0; y < fb.height; ++y)
            for (int x = 1; x < fb.width; ++x) {
                const std::size_t p = std::size_t(y) * fb.width + x;
                sum += std::abs(fb.rgba[4 * p + 1] - fb.rgba[4 * (p - 1) + 1]);
            }
        return sum;
    };
    const Framebuffer sharp =
        render(scene::parseScene(kFractal, "pinhole.toml", {{"image.samples=16"}}));
    const Framebuffer blurred = render(scene::parseScene(
        kFractal, "lens.toml",
        {{"image.samples=16"}, {"camera.aperture=0.3"}, {"camera.focus_distance=12.0"}}));
    const Framebuffer focused = render(scene::parseScene(
        kFractal, "focused.toml",
        {{"image.samples=16"}, {"camera.aperture=0.3"}}));  // on look_at, inside the set
    EXPECT_LT(sharpness(blurred), 0.8 * sharpness(sharp));
    EXPECT_GT(sharpness(focused), sharpness(blurred));
}

// ---- Speckles on thin sheets ------------------------------------------------------------------

// The fractal's pixels, in a crop of floor-sun where its sheets are thinner than a pixel, whose
// brightness at 4 samples is off that of a 32-sample render by more than a fifth of the display
// range, while at most two of their eight neighbours are off so: isolated outliers, the speckles
// that sparkle as the view moves. Tone mapping is off, so luminance is linear.
int isolatedOutliers(const Framebuffer& image, const Framebuffer& converged) {
    const int w = image.width, h = image.height;
    auto luminance = [](const Framebuffer& f, int p) {
        return 0.2126 * f.rgba[4 * p] + 0.7152 * f.rgba[4 * p + 1] + 0.0722 * f.rgba[4 * p + 2];
    };
    // As the eye sees it: the sRGB-encoded luminance, off by more than a fifth of the range.
    auto display = [](double linear) {
        linear = std::clamp(linear, 0.0, 1.0);
        return linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
    };
    std::vector<char> off(std::size_t(w) * h, 0);
    for (int p = 0; p < w * h; ++p) {
        if (image.id[p] != 1 || converged.id[p] != 1) continue;
        off[p] = std::abs(display(luminance(image, p)) - display(luminance(converged, p))) > 0.2;
    }
    int isolated = 0;
    for (int y = 1; y < h - 1; ++y)
        for (int x = 1; x < w - 1; ++x) {
            if (!off[y * w + x]) continue;
            int neighbours = 0;
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) neighbours += off[(y + dy) * w + x + dx];
            isolated += neighbours - 1 <= 2;
        }
    return isolated;
}

TEST(Lighting, FewSpecklesOnThinSheets) {
    const std::string file = std::string(QJULIA_SOURCE_DIR) + "/scenes/floor-sun.toml";
    const std::vector<scene::Override> crop{{"image.width=480"},
                                            {"image.height=270"},
                                            {"image.crop=[170, 70, 310, 170]"},
                                            {"render.tonemap=\"clamp\""},
                                            {"render.exposure=1.0"}};
    auto withSamples = [&](int samples, const char* threshold = "0") {
        std::vector<scene::Override> o = crop;
        o.push_back({"image.samples=" + std::to_string(samples)});
        o.push_back({std::string("image.noise_threshold=") + threshold});
        const Scene scene = scene::loadScene(file, o);
        RenderOptions options;
        options.allAovs = true;
        options.crop = cropOf(scene);
        RenderStats stats;
        return renderScene(scene, options, stats);
    };
    const Framebuffer image = withSamples(4), converged = withSamples(32);
    // The default sampling (a scene without `samples`): adaptive, 4 to 16 a pixel.
    const Framebuffer adaptive = withSamples(16, "0.1");
    int fractalPixels = 0;
    for (float id : converged.id) fractalPixels += id == 1;
    const int speckles = isolatedOutliers(image, converged);
    const int adaptiveSpeckles = isolatedOutliers(adaptive, converged);
    std::printf("speckles: %d at 4 samples, %d sampled by default, of %d fractal pixels\n",
                speckles, adaptiveSpeckles, fractalPixels);
    EXPECT_GT(fractalPixels, 5000);
    // Four samples a pixel leave 2.0%: guarded, with some room for the SIMD targets' rounding,
    // against a sampler or shading change that adds speckles. Adaptive sampling gives the pixels
    // whose samples met sheets at different angles at least 8 samples, and leaves about a tenth
    // of them (docs/performance.md, "Speckles on thin sheets").
    EXPECT_LE(speckles, fractalPixels / 40);
    EXPECT_LE(adaptiveSpeckles, fractalPixels / 200);
}

// ---- Determinism and the two ways to the fractal ---------------------------------------------

TEST(Lighting, BitIdenticalAtOneAndTwoThreadsWithEverythingOn) {
    const Scene scene = scene::loadScene(
        std::string(QJULIA_SOURCE_DIR) + "/scenes/floor-sun.toml",
        {{"image.width=48"}, {"image.height=32"}, {"camera.aperture=0.05"}, {"image.samples=2"}});
    const Framebuffer one = render(scene, 1), two = render(scene, 2);
    EXPECT_EQ(one.rgba, two.rgba);
    EXPECT_EQ(one.shadow, two.shadow);
    EXPECT_EQ(one.ao, two.ao);
    EXPECT_EQ(one.id, two.id);
}

TEST(Lighting, AnObjectNoRayMeetsChangesNoPixel) {
    // With an object in the scene every primary and shadow ray also goes through Embree; where
    // none meets it, the merge by depth must leave the fractal's image bit for bit as it was.
    Scene alone = scene::parseScene(kFractal, "alone.toml");
    Scene withSphere = alone;
    ObjectDesc sphere;
    sphere.type = ObjectType::Sphere;
    sphere.point = {0, -50, 0};
    sphere.radius = 0.1;
    withSphere.objects.push_back(sphere);
    const Framebuffer a = render(alone), b = render(withSphere);
    EXPECT_EQ(a.rgba, b.rgba);
    EXPECT_EQ(a.depth, b.depth);
    EXPECT_EQ(a.id, b.id);
}

TEST(Lighting, PrimaryRaysThroughEmbreeGiveTheMarchersImage) {
    const Scene scene =
        scene::loadScene(std::string(QJULIA_SOURCE_DIR) + "/scenes/mesh-beside.toml",
                         {{"image.width=64"}, {"image.height=36"}});
    const Framebuffer marched = render(scene, 2, false), traced = render(scene, 2, true);
    int differentIds = 0;
    for (std::size_t p = 0; p < marched.id.size(); ++p)
        differentIds += marched.id[p] != traced.id[p];
    EXPECT_LE(differentIds, int(marched.id.size()) / 100);
}

}  // namespace
}  // namespace qjulia::render
