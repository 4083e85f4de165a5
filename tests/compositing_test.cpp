// tests/compositing_test.cpp: what a compositor reads from a render: alpha as coverage with
// premultiplied colour, the AOVs filtered over samples, Cryptomatte's ranked mattes decoded as
// its specification says, the camera matrices that map the P AOV back onto the pixels, and
// smooth mesh normals.
#include <OpenImageIO/imageio.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <qjulia/camera.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "src/io/image_writer.h"
#include "src/io/write_request.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"
#include "src/util/cryptomatte.h"
#include "tests/render_support.h"

namespace qjulia {
namespace {

using render::Framebuffer;

// The fractal beside a sphere over a floor square, on a transparent background: edges of three
// objects against each other and against nothing.
const char* kThreeObjects = R"(
[image]
width = 48
height = 36
samples = 9
[camera]
position = [0.0, 1.2, 4.0]
look_at = [0.0, 0.0, 0.0]
[fractal]
name = "julia"
c = [-0.2, 0.6, 0.2, 0.0]
max_iterations = 10
transform = { translate = [-0.7, 0.1, 0.0], scale = 0.7 }
[[object]]
type = "sphere"
center = [0.9, 0.1, 0.0]
radius = 0.5
[[object]]
type = "plane"
point = [0.0, -0.6, 0.0]
size = 3.0
[background]
transparent = true
[output]
aovs = ["cryptomatte"]
)";

Scene sceneOf(const std::string& text, const std::vector<scene::Override>& sets = {}) {
    return scene::parseScene(text, "compositing.toml", sets);
}

std::size_t pixelsOf(const Framebuffer& fb) { return std::size_t(fb.width) * fb.height; }

// `fb`, rendered from `scene`, written as the command line writes it (io::writeRequestFor) to a
// scratch EXR of this name (left in the temporary folder), and opened by OpenImageIO as a
// compositor would.
std::unique_ptr<OIIO::ImageInput> writtenExr(const Scene& scene, const Framebuffer& fb,
                                             const std::string& name) {
    io::WriteRequest request = io::writeRequestFor(scene);
    request.framebuffer = &fb;
    const std::string path = (std::filesystem::temp_directory_path() / name).string();
    io::writeImage(path, request);
    auto in = OIIO::ImageInput::open(path);
    return in;
}

// ---- Alpha and the filtered AOVs --------------------------------------------------------------

TEST(Compositing, TransparentAlphaIsCoverageWithPremultipliedColour) {
    const Scene transparent = sceneOf(kThreeObjects);
    const Framebuffer fb = testing::renderForTest(transparent);
    int edges = 0, empty = 0;
    for (std::size_t p = 0; p < pixelsOf(fb); ++p) {
        const float alpha = fb.rgba[4 * p + 3];
        ASSERT_GE(alpha, 0.0f);
        ASSERT_LE(alpha, 1.0f);
        // The background adds nothing: a pixel nothing covers is transparent black.
        if (alpha == 0) {
            ++empty;
            for (int a = 0; a < 3; ++a) EXPECT_EQ(fb.rgba[4 * p + a], 0.0f) << p;
        }
        // Fractional at the edges: some of the nine samples hit, some did not.
        edges += alpha > 0 && alpha < 1;
    }
    EXPECT_GT(empty, 100);
    EXPECT_GT(edges, 20);

    // Opaque film: alpha 1 everywhere, and the background's colour where nothing is hit.
    const Framebuffer opaque =
        testing::renderForTest(sceneOf(kThreeObjects, {{"background.transparent=false"}}));
    for (std::size_t p = 0; p < pixelsOf(opaque); ++p) {
        ASSERT_EQ(opaque.rgba[4 * p + 3], 1.0f);
        // Premultiplied: the transparent pixel over the background colour is the opaque one
        // (the background here is one flat colour, and nothing mirrors it).
        const Vec3<double> sky = transparent.background.top;
        const float alpha = fb.rgba[4 * p + 3];
        for (int a = 0; a < 3; ++a)
            EXPECT_NEAR(fb.rgba[4 * p + a] + (1 - alpha) * sky[a], opaque.rgba[4 * p + a], 2e-6)
                << "pixel " << p;
    }
}

TEST(Compositing, FogBecomesTransparencySoItFogsTowardANewBackground) {
    const Framebuffer fb =
        testing::renderForTest(sceneOf(kThreeObjects, {{"render.fog=0.5"}, {"image.samples=1"}}));
    int fogged = 0;
    for (std::size_t p = 0; p < pixelsOf(fb); ++p) {
        if (fb.id[p] == 0) continue;
        const double expected = std::exp(-0.5 * fb.depth[p]);
        EXPECT_NEAR(fb.rgba[4 * p + 3], expected, 1e-6) << p;
        fogged += expected < 0.95;
    }
    EXPECT_GT(fogged, 50);
}

TEST(Compositing, NormalsAndAlbedoAreAveragedDepthAndIdAreTheFirstSample) {
    const Scene s = sceneOf(kThreeObjects, {{"background.transparent=false"}});
    const Framebuffer many = testing::renderForTest(s);
    const Framebuffer one = testing::renderForTest(sceneOf(kThreeObjects, {{"image.samples=1"}}));
    int averaged = 0;
    for (std::size_t p = 0; p < pixelsOf(many); ++p) {
        // Unit inside a surface, shorter where the samples' normals disagree or some missed.
        const double n = std::sqrt(double(many.normal[3 * p]) * many.normal[3 * p] +
                                   double(many.normal[3 * p + 1]) * many.normal[3 * p + 1] +
                                   double(many.normal[3 * p + 2]) * many.normal[3 * p + 2]);
        EXPECT_LE(n, 1 + 1e-6);
        averaged += n > 0.05 && n < 0.95;
        // Z and the id come from one sample: a real depth, never a blend of two.
        if (many.id[p] == 0)
            EXPECT_EQ(many.depth[p], util::kMissDepth);
        else
            EXPECT_LT(many.depth[p], 100.0f);
    }
    EXPECT_GT(averaged, 10);
    // One sample per pixel: every filtered AOV is that sample's.
    for (std::size_t p = 0; p < pixelsOf(one); ++p)
        if (one.id[p] != 0) {
            const double n =
                std::hypot(one.normal[3 * p], one.normal[3 * p + 1], one.normal[3 * p + 2]);
            EXPECT_NEAR(n, 1.0, 1e-5) << p;
        }
}

// One sample a pixel is written straight into the framebuffer, except with Cryptomatte, whose
// ranks need the sums: both ways give every other buffer the same bits.
TEST(Compositing, OneSampleStraightToThePixelsIsWhatTheSumsGive) {
    const std::vector<scene::Override> sets = {
        {"image.samples=1"}, {"render.ao_samples=2"}, {"background.transparent=false"}};
    const Framebuffer summed =
        testing::renderForTest(sceneOf(kThreeObjects, sets), {.allAovs = true});
    ASSERT_FALSE(summed.cryptomatte.empty());
    std::vector<scene::Override> direct = sets;
    direct.push_back(
        {R"(output.aovs=["Z","N","P","iterations","steps","albedo","shadow","ao","uv","samples"])"});
    const Framebuffer straight =
        testing::renderForTest(sceneOf(kThreeObjects, direct), {.allAovs = false});
    ASSERT_TRUE(straight.cryptomatte.empty());
    auto bits = [](const util::PixelBuffer& b) {
        std::vector<uint32_t> out(b.size());
        std::memcpy(out.data(), b.data(), b.size() * sizeof(float));
        return out;
    };
    EXPECT_EQ(bits(straight.rgba), bits(summed.rgba));
    EXPECT_EQ(bits(straight.id), bits(summed.id));
    for (const util::AovBuffer& aov : util::kAovBuffers) {
        if (aov.buffer == &Framebuffer::cryptomatte) continue;
        ASSERT_FALSE((straight.*aov.buffer).empty()) << aov.name;
        EXPECT_EQ(bits(straight.*aov.buffer), bits(summed.*aov.buffer)) << aov.name;
    }
    // The scene exercises what is summed: shadowed and occluded hits, and misses.
    int shadowed = 0, occluded = 0, misses = 0;
    for (std::size_t p = 0; p < pixelsOf(straight); ++p) {
        misses += straight.id[p] == 0;
        shadowed += straight.id[p] != 0 && straight.shadow[p] < 0.5f;
        occluded += straight.id[p] != 0 && straight.ao[p] < 1.0f;
    }
    EXPECT_GT(misses, 20);
    EXPECT_GT(shadowed, 20);
    EXPECT_GT(occluded, 20);
}

// ---- Cryptomatte -----------------------------------------------------------------------------

TEST(Cryptomatte, HashesAreTheSpecificationsMurmurHash3) {
    // MurmurHash3_x86_32 test vectors (seed 0), and the specification's own manifest example.
    EXPECT_EQ(util::murmurHash3(""), 0u);
    EXPECT_EQ(util::murmurHash3("hello"), 0x248bfa47u);
    EXPECT_EQ(util::murmurHash3("The quick brown fox jumps over the lazy dog"), 0x2e4ff723u);
    EXPECT_EQ(util::cryptomatteHex(util::cryptomatteId("bunny")), "13851a76");
    // The float never has the exponent of a denormal, an infinity or a NaN.
    for (int k = 0; k < 5000; ++k) {
        const float id = util::cryptomatteId("object" + std::to_string(k));
        EXPECT_TRUE(std::isnormal(id)) << k;
    }
    EXPECT_EQ(util::cryptomatteKey("CryptoObject").size(), 7u);
}

// The specification's decoding: a pixel's coverage of the object with id `id` is the sum of the
// coverages of the ranks that hold it.
float decodedCoverage(const float* ranks, int levels, float id) {
    float coverage = 0;
    for (int r = 0; r < levels; ++r)
        if (ranks[2 * r] == id) coverage += ranks[2 * r + 1];
    return coverage;
}

TEST(Cryptomatte, RankedCoveragesRecoverEachObjectsShare) {
    const Scene s = sceneOf(kThreeObjects);
    const Framebuffer fb = testing::renderForTest(s);
    const int levels = s.output.cryptomatteLevels;
    ASSERT_EQ(fb.cryptomatte.size(), pixelsOf(fb) * 2 * std::size_t(levels));
    const std::map<std::string, float> ids{{"julia", util::cryptomatteId("julia")},
                                           {"sphere1", util::cryptomatteId("sphere1")},
                                           {"plane1", util::cryptomatteId("plane1")}};
    std::map<std::string, double> area;
    for (std::size_t p = 0; p < pixelsOf(fb); ++p) {
        const float* ranks = fb.cryptomatte.data() + p * 2 * levels;
        // Ranked by falling coverage, each id once, zeros after the last.
        double total = 0;
        for (int r = 0; r < levels; ++r) {
            if (r > 0) {
                EXPECT_LE(ranks[2 * r + 1], ranks[2 * r - 1]) << p;
            }
            if (ranks[2 * r + 1] == 0) {
                EXPECT_EQ(ranks[2 * r], 0.0f);
            }
            total += ranks[2 * r + 1];
        }
        // With three objects every id fits the six ranks: the coverages add up to the alpha,
        // which the renderer sums on its own.
        EXPECT_NEAR(total, fb.rgba[4 * p + 3], 1e-6) << "pixel " << p;
        for (const auto& [name, id] : ids) area[name] += decodedCoverage(ranks, levels, id);
    }
    for (const auto& [name, covered] : area) EXPECT_GT(covered, 20.0) << name;

    // Against an independent count: the same image at one sample on a 3x finer grid covers
    // each object with about the same area, in pixels of the coarse image.
    Scene fine =
        sceneOf(kThreeObjects, {{"image.width=144"}, {"image.height=108"}, {"image.samples=1"}});
    const Framebuffer finer = testing::renderForTest(fine);
    std::map<int, double> fineArea;
    for (std::size_t p = 0; p < pixelsOf(finer); ++p) fineArea[int(finer.id[p])] += 1.0 / 9;
    EXPECT_NEAR(area["julia"], fineArea[kFractalId], 0.05 * fineArea[kFractalId]);
    EXPECT_NEAR(area["sphere1"], fineArea[kFirstObjectId], 0.05 * fineArea[kFirstObjectId]);
    EXPECT_NEAR(area["plane1"], fineArea[kFirstObjectId + 1], 0.05 * fineArea[kFirstObjectId + 1]);
}

// The EXR as a compositor opens it: the layers by the specification's names, the metadata, and
// the manifest that names each id.
TEST(Cryptomatte, TheExrCarriesTheLayersAndTheManifest) {
    const Scene s = sceneOf(kThreeObjects);
    const Framebuffer fb = testing::renderForTest(s);
    const auto in = writtenExr(s, fb, "qjulia_cryptomatte.exr");
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& spec = in->spec();
    const std::string key = util::cryptomatteKey("CryptoObject");
    EXPECT_EQ(spec.get_string_attribute("cryptomatte/" + key + "/name"), "CryptoObject");
    EXPECT_EQ(spec.get_string_attribute("cryptomatte/" + key + "/hash"), "MurmurHash3_32");
    EXPECT_EQ(spec.get_string_attribute("cryptomatte/" + key + "/conversion"), "uint32_to_float32");
    const auto manifest =
        nlohmann::json::parse(spec.get_string_attribute("cryptomatte/" + key + "/manifest"));
    ASSERT_EQ(manifest.size(), 3u);
    std::vector<float> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
    for (const auto& [name, hex] : manifest.items()) {
        // The manifest's hex is the bits of the float the pixels hold.
        const uint32_t bits = uint32_t(std::stoul(hex.get<std::string>(), nullptr, 16));
        float id;
        std::memcpy(&id, &bits, 4);
        EXPECT_EQ(id, util::cryptomatteId(name));
        double covered = 0;
        for (int p = 0; p < spec.width * spec.height; ++p)
            for (int layer = 0; layer < 3; ++layer) {
                const std::string base = fmt::format("CryptoObject{:02d}.", layer);
                const float* px = &pixels[std::size_t(p) * spec.nchannels];
                for (const char* pair : {"RG", "BA"}) {
                    const int idChannel = spec.channelindex(base + pair[0]);
                    const int coverage = spec.channelindex(base + pair[1]);
                    ASSERT_GE(idChannel, 0);
                    ASSERT_GE(coverage, 0);
                    if (px[idChannel] == id) covered += px[coverage];
                }
            }
        EXPECT_GT(covered, 20.0) << name;
    }
    EXPECT_EQ(spec.channelindex("CryptoObject03.R"), -1);  // six levels: three layers
}

// ---- The camera ------------------------------------------------------------------------------

// Imath's multVecMatrix: p (a row vector) times m, with the homogeneous divide.
Vec3<double> transform(const std::array<double, 16>& m, const Vec3<double>& p) {
    double out[4];
    for (int c = 0; c < 4; ++c)
        out[c] = p.x * m[std::size_t(c)] + p.y * m[std::size_t(4 + c)] +
                 p.z * m[std::size_t(8 + c)] + m[std::size_t(12 + c)];
    return {out[0] / out[3], out[1] / out[3], out[2] / out[3]};
}

TEST(Compositing, WorldToNdcMapsThePositionAovOntoThePixelCentres) {
    for (const char* projection : {"perspective", "orthographic"}) {
        const Scene s =
            sceneOf(kThreeObjects,
                    {{"image.samples=1"}, {std::string("camera.projection='") + projection + "'"}});
        const Framebuffer fb = testing::renderForTest(s);
        const Camera camera(s.camera, s.image.width, s.image.height);
        const std::array<double, 16> ndc = camera.worldToNdc();
        const std::array<double, 16> view = camera.worldToCamera();
        int checked = 0;
        for (int y = 0; y < fb.height; ++y)
            for (int x = 0; x < fb.width; ++x) {
                const std::size_t p = std::size_t(y) * fb.width + x;
                if (fb.id[p] == 0) continue;
                const Vec3<double> P{fb.position[3 * p], fb.position[3 * p + 1],
                                     fb.position[3 * p + 2]};
                const Vec3<double> n = transform(ndc, P);
                // One unjittered sample: the ray through the pixel's centre, to float's
                // precision of P.
                EXPECT_NEAR(n.x * s.image.width, x + 0.5, 2e-3) << projection << " " << x;
                EXPECT_NEAR(n.y * s.image.height, y + 0.5, 2e-3) << projection << " " << y;
                // Camera space looks down +z: a perspective hit's camera z is its distance
                // along the view axis, which Z (along the ray) is never shorter than.
                const Vec3<double> c = transform(view, P);
                EXPECT_GT(c.z, 0);
                EXPECT_LE(c.z, fb.depth[p] * (1 + 1e-5));
                ++checked;
            }
        EXPECT_GT(checked, 200) << projection;
    }
}

TEST(Compositing, TheExrHeaderHasTheCameraAndTheColourSpace) {
    const Scene s = sceneOf(kThreeObjects, {{"camera.aperture=0.1"}, {"camera.fov=35"}});
    const Framebuffer fb = testing::renderForTest(sceneOf(kThreeObjects, {{"image.samples=1"}}));
    const auto in = writtenExr(s, fb, "qjulia_camera.exr");
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& spec = in->spec();
    const Camera camera(s.camera, s.image.width, s.image.height);
    const OIIO::ParamValue* ndc = spec.find_attribute("worldToNDC", OIIO::TypeMatrix44);
    ASSERT_TRUE(ndc);
    const float* m = static_cast<const float*>(ndc->data());
    for (int k = 0; k < 16; ++k) EXPECT_FLOAT_EQ(m[k], float(camera.worldToNdc()[std::size_t(k)]));
    ASSERT_TRUE(spec.find_attribute("worldToCamera", OIIO::TypeMatrix44));
    EXPECT_FLOAT_EQ(spec.get_float_attribute("qjulia:fov"), 35.0f);
    EXPECT_FLOAT_EQ(spec.get_float_attribute("qjulia:aperture"), 0.1f);
    EXPECT_GT(spec.get_float_attribute("qjulia:focusDistance"), 3.0f);
    // Rec.709 primaries and D65 white, as OpenEXR's default chromaticities.
    const OIIO::ParamValue* chromaticities = spec.find_attribute("chromaticities");
    ASSERT_TRUE(chromaticities);
    const float* c = static_cast<const float*>(chromaticities->data());
    EXPECT_FLOAT_EQ(c[0], 0.64f);
    EXPECT_FLOAT_EQ(c[6], 0.3127f);
}

// ---- Meshes ----------------------------------------------------------------------------------

TEST(Compositing, MeshNormalsFromTheFileShadeSmoothly) {
    // A low sphere (an octahedron's faces split once) with its vertex normals, and the same
    // without: the normals interpolated across a face differ from face to face only gently.
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "qjulia_smooth";
    std::filesystem::create_directories(dir);
    std::string smooth, flat;
    const Vec3<double> corners[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                     {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    for (const auto& v : corners) {
        smooth += fmt::format("v {} {} {}\nvn {} {} {}\n", v.x, v.y, v.z, v.x, v.y, v.z);
        flat += fmt::format("v {} {} {}\n", v.x, v.y, v.z);
    }
    const int faces[8][3] = {{1, 3, 5}, {3, 2, 5}, {2, 4, 5}, {4, 1, 5},
                             {3, 1, 6}, {2, 3, 6}, {4, 2, 6}, {1, 4, 6}};
    for (const auto& f : faces) {
        smooth += fmt::format("f {0}//{0} {1}//{1} {2}//{2}\n", f[0], f[1], f[2]);
        flat += fmt::format("f {} {} {}\n", f[0], f[1], f[2]);
    }
    std::ofstream(dir / "smooth.obj") << smooth;
    std::ofstream(dir / "flat.obj") << flat;
    auto distinctNormals = [&](const char* file) {
        const std::string text = fmt::format(
            "[image]\nwidth = 40\nheight = 40\nsamples = 1\n[camera]\nposition = [1.5, 1.2, 3.0]\n"
            "[fractal]\nc = [0, 0, 0, 0]\nslice = {{ origin = [0, 0, 0, 9] }}\n"
            "[[object]]\ntype = 'mesh'\npath = '{}'\n",
            (dir / file).string());
        const Framebuffer fb = testing::renderForTest(scene::parseScene(text, "m.toml"));
        std::set<std::array<int, 3>> normals;
        for (std::size_t p = 0; p < pixelsOf(fb); ++p)
            if (fb.id[p] == kFirstObjectId)
                normals.insert({int(std::lround(fb.normal[3 * p] * 1000)),
                                int(std::lround(fb.normal[3 * p + 1] * 1000)),
                                int(std::lround(fb.normal[3 * p + 2] * 1000))});
        return normals.size();
    };
    EXPECT_LE(distinctNormals("flat.obj"), 8u);      // one per face seen
    EXPECT_GT(distinctNormals("smooth.obj"), 100u);  // a different one nearly every pixel
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace qjulia
