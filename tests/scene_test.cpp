// tests/scene_test.cpp: the scene reader: defaults, every validation rule, and error locations.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "src/scene/scene_loader.h"

namespace qjulia::scene {
namespace {

// Parses `text` and returns the SceneError it must raise.
SceneError errorOf(const std::string& text, const std::vector<Override>& overrides = {}) {
    try {
        parseScene(text, "test.toml", overrides);
    } catch (const SceneError& e) {
        return e;
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return SceneError("", 0, 0, "", "");
}

TEST(SceneReader, DefaultsForAnEmptyFile) {
    const Scene s = parseScene("[image]\n", "empty.toml");
    EXPECT_EQ(s.image.width, 640);
    EXPECT_EQ(s.image.height, 360);
    EXPECT_EQ(s.image.samples, 16);  // adaptive: 4 to 16 a pixel
    EXPECT_EQ(s.image.noiseThreshold, 0.1);
    EXPECT_EQ(s.fractal.params.formula, FractalFormula::Julia);
    EXPECT_EQ(s.fractal.params.maxIterations, 12);
    ASSERT_EQ(s.lights.size(), 1u);
    EXPECT_EQ(s.output.path, "out/render.exr");
}

// `samples` alone asks for that many in every pixel, as it always has; with noise_threshold, or
// without either, sampling is adaptive.
TEST(SceneReader, SamplesAloneAreUniformAndTheDefaultIsAdaptive) {
    EXPECT_EQ(parseScene("[image]\n", "none.toml").image.noiseThreshold, 0.1);
    const Scene given = parseScene("[image]\nsamples = 64\n", "given.toml");
    EXPECT_EQ(given.image.samples, 64);
    EXPECT_EQ(given.image.noiseThreshold, 0);
    const Scene both = parseScene("[image]\nsamples = 64\nnoise_threshold = 0.02\n", "both.toml");
    EXPECT_EQ(both.image.noiseThreshold, 0.02);
    const Scene overridden = parseScene("[image]\n", "o.toml", {{"image.samples=8"}});
    EXPECT_EQ(overridden.image.samples, 8);
    EXPECT_EQ(overridden.image.noiseThreshold, 0) << "--spp and --set ask as the file does";
    const Scene threshold = parseScene("[image]\nnoise_threshold = 0.05\n", "t.toml");
    EXPECT_EQ(threshold.image.samples, 16);
    EXPECT_EQ(threshold.image.noiseThreshold, 0.05);
}

TEST(SceneReader, ReadsEveryTable) {
    const Scene s = parseScene(R"(
[image]
width = 64
height = 32
samples = 4
seed = 7
[camera]
projection = "orthographic"
position = [0, 0, 5]
height = 2.5
[fractal]
formula = "mandelbrot"
power = 3
c = [0.1, 0.2, 0.3, 0.4]
max_iterations = 20
bailout = 4
derivative = "quaternion"
slice = { origin = [0, 0, 0, 0.1], basis = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }
rotation_4d = { plane = "yw", degrees = 30 }
material = { color = [1, 0, 0], coloring = "iterations" }
[[light]]
type = "point"
position = [1, 2, 3]
shadows = false
[[light]]
direction = [0, -1, 0]
[background]
color = [0.1, 0.2, 0.3]
[render]
max_steps = 99
fog = 0.1
[output]
path = "x.png"
aovs = ["Z", "N"]
)",
                               "all.toml");
    EXPECT_EQ(s.image.samples, 4);
    EXPECT_EQ(s.camera.projection, Projection::Orthographic);
    EXPECT_DOUBLE_EQ(s.camera.height, 2.5);
    EXPECT_EQ(s.fractal.params.formula, FractalFormula::Mandelbrot);
    EXPECT_EQ(s.fractal.params.power, 3);
    EXPECT_EQ(s.fractal.params.derivative, DerivativeMode::Quaternion);
    EXPECT_DOUBLE_EQ(s.fractal.params.slice.origin.z, 0.1);
    EXPECT_EQ(s.fractal.material.coloring, Coloring::Iterations);
    ASSERT_EQ(s.lights.size(), 2u);
    EXPECT_EQ(s.lights[0].type, LightType::Point);
    EXPECT_FALSE(s.lights[0].shadows);
    EXPECT_EQ(s.background.top, s.background.bottom);
    EXPECT_EQ(s.render.maxSteps, 99);
    EXPECT_EQ(s.output.aovs, (std::vector<std::string>{"Z", "N"}));
}

// ---- One test per rule: message and location -------------------------------------------------

TEST(SceneReader, UnknownKeySuggestsTheClosest) {
    const SceneError e = errorOf("[fractal]\nmax_iteration = 3\n");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 1);
    EXPECT_EQ(e.key(), "fractal.max_iteration");
    EXPECT_NE(std::string(e.what()).find("did you mean 'max_iterations'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("test.toml:2:1"), std::string::npos) << e.what();
    // The wrong case names the right key or value, even beside a one-letter name.
    const SceneError aov = errorOf("[output]\naovs = [\"AO\"]\n");
    EXPECT_NE(std::string(aov.what()).find("did you mean 'ao'"), std::string::npos) << aov.what();
    EXPECT_EQ(closestMatch("z", {"N", "Z", "P"}), "Z");
    EXPECT_EQ(closestMatch("Width", {"width", "height"}), "width");
    const SceneError table = errorOf("[camra]\nfov = 3\n");
    EXPECT_NE(std::string(table.what()).find("did you mean 'camera'"), std::string::npos)
        << table.what();
}

TEST(SceneReader, WrongTypeNamesTheValue) {
    const SceneError e = errorOf("[image]\nwidth = \"wide\"\n");
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 9);
    EXPECT_EQ(e.key(), "image.width");
    EXPECT_NE(std::string(e.what()).find("expected an integer"), std::string::npos);
    EXPECT_EQ(errorOf("[fractal]\nc = [1, 2, 3]\n").key(), "fractal.c");
}

TEST(SceneReader, NanAndInfinityAreRejected) {
    EXPECT_NE(std::string(errorOf("[fractal]\nbailout = nan\n").what()).find("finite"),
              std::string::npos);
    EXPECT_NE(std::string(errorOf("[camera]\nfov = inf\n").what()).find("finite"),
              std::string::npos);
    const SceneError e = errorOf("[fractal]\nc = [0, inf, 0, 0]\n");
    EXPECT_EQ(e.key(), "fractal.c");
    EXPECT_EQ(e.line(), 2);
}

TEST(SceneReader, SizesAndSamplesInRange) {
    EXPECT_EQ(errorOf("[image]\nwidth = 0\n").key(), "image.width");
    EXPECT_EQ(errorOf("[image]\nheight = 70000\n").key(), "image.height");
    const SceneError e = errorOf("[image]\nsamples = 0\n");
    EXPECT_EQ(e.key(), "image.samples");
    EXPECT_NE(std::string(e.what()).find("must be in 1..4096"), std::string::npos);
}

TEST(SceneReader, DirectionsMustBeNonZeroAndUpNotParallel) {
    EXPECT_EQ(errorOf("[[light]]\ndirection = [0, 0, 0]\n").key(), "light.0.direction");
    const SceneError up =
        errorOf("[camera]\nposition = [0, 3, 0]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\n");
    EXPECT_EQ(up.key(), "camera.up");
    EXPECT_EQ(up.line(), 4);
    EXPECT_NE(std::string(up.what()).find("parallel"), std::string::npos);
    EXPECT_EQ(errorOf("[camera]\nposition = [1, 1, 1]\nlook_at = [1, 1, 1]\n").key(),
              "camera.look_at");
}

TEST(SceneReader, SliceBasisMustBeOrthonormalisable) {
    const SceneError e =
        errorOf("[fractal]\nslice = { basis = [[1, 0, 0, 0], [2, 0, 0, 0], [0, 0, 1, 0]] }\n");
    EXPECT_EQ(e.key(), "fractal.slice.basis");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("orthonormalise"), std::string::npos);
}

TEST(SceneReader, EnumsSuggestTheClosestValue) {
    const SceneError e = errorOf("[fractal]\nformula = \"julai\"\n");
    EXPECT_EQ(e.key(), "fractal.formula");
    EXPECT_NE(std::string(e.what()).find("did you mean 'julia'"), std::string::npos) << e.what();
    EXPECT_EQ(errorOf("[output]\naovs = [\"Zz\"]\n").key(), "output.aovs");
}

TEST(SceneReader, SyntaxErrorsCarryTheirPosition) {
    const SceneError e = errorOf("[image]\nwidth = = 3\n");
    EXPECT_EQ(e.line(), 2);
    EXPECT_GT(e.column(), 1);
    EXPECT_EQ(errorOf("[image]\nwidth = 1\nwidth = 2\n").line(), 3);  // a duplicate key
}

TEST(SceneReader, OverridesGoThroughTheSameValidation) {
    const Scene s =
        parseScene("[fractal]\nc = [0, 0, 0, 0]\n", "o.toml",
                   {{"fractal.c=[-0.4, 0.6, 0, 0]"}, {"image.width=100"}, {"light.0.intensity=2"}});
    EXPECT_DOUBLE_EQ(s.fractal.params.c.w, -0.4);
    EXPECT_EQ(s.image.width, 100);
    EXPECT_DOUBLE_EQ(s.lights[0].intensity, 2);
    const SceneError fromSet = errorOf("", {{"image.width=0"}});
    EXPECT_EQ(fromSet.key(), "image.width");
    EXPECT_EQ(fromSet.file(), "--set image.width") << fromSet.what();
    EXPECT_NE(std::string(errorOf("", {{"image.widht=3"}}).what()).find("did you mean 'width'"),
              std::string::npos);
    EXPECT_NE(std::string(errorOf("", {{"nonsense"}}).what()).find("key.path=value"),
              std::string::npos);
}

TEST(SceneReader, MissingFileIsAnIoStyleError) {
    EXPECT_THROW(loadScene("/no/such/scene.toml"), std::runtime_error);
    EXPECT_THROW(loadScene("/tmp"), std::runtime_error);
}

// Found by the fuzzer: a numeric key part under a missing table created that many [[tables]].
TEST(SceneReader, OverridesCreateOnlyAFewArrayElements) {
    const Scene s = parseScene("[image]\n", "t.toml", {{"light.2.intensity=5"}});
    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(s.lights[2].intensity, 5);
    const SceneError e = errorOf("[image]\n", {{"light.99999999999.intensity=1"}});
    EXPECT_NE(std::string(e.what()).find("no element 99999999999"), std::string::npos) << e.what();
    // Beside the file's own [[light]]s too, up to the same bound.
    const std::string oneLight = "[[light]]\nintensity = 2.0\n";
    const Scene two = parseScene(oneLight, "t.toml", {{"light.1.intensity=1"}});
    ASSERT_EQ(two.lights.size(), 2u);
    EXPECT_EQ(two.lights[0].intensity, 2);
    EXPECT_EQ(two.lights[1].intensity, 1);
    EXPECT_EQ(parseScene(oneLight, "t.toml", {{"light.63.intensity=1"}}).lights.size(), 64u);
    EXPECT_NE(errorOf(oneLight, {{"light.64.intensity=1"}}).message().find("no element 64"),
              std::string::npos);
}

// image.seed is any integer >= 0 that TOML can write, as documented.
TEST(SceneReader, SeedTakesEveryNonNegativeTomlInteger) {
    EXPECT_EQ(parseScene("[image]\nseed = 9223372036854775807\n", "t.toml").image.seed,
              uint64_t(9223372036854775807ull));
    EXPECT_EQ(parseScene("[image]\nseed = 4294967296\n", "t.toml").image.seed, 4294967296ull);
    EXPECT_EQ(errorOf("[image]\nseed = -1\n").key(), "image.seed");
}

// The renderer marches in float: every power it would refuse is refused here, located.
TEST(SceneReader, PowerIsCheckedAtBothEndsOfItsRange) {
    for (const char* fine : {"2", "2.5", "1e6"})
        EXPECT_NO_THROW(parseScene(std::string("[fractal]\npower = ") + fine + "\n", "t.toml"))
            << fine;
    for (const char* bad : {"1.999", "1000000.5", "1e39", "-3"}) {
        const SceneError e = errorOf(std::string("[fractal]\npower = ") + bad + "\n");
        EXPECT_EQ(e.key(), "fractal.power") << bad;
        EXPECT_EQ(e.line(), 2) << bad;
        EXPECT_EQ(e.message(), "must be a real in [2, 1e6]") << bad;
    }
    EXPECT_EQ(errorOf("[image]\n", {{"fractal.power=1e39"}}).key(), "fractal.power");
}

// ---- Objects, lights, lens and looks ---------------------------------------------------------

TEST(SceneObjects, ReadsEveryKindWithTransformAndMaterial) {
    const std::string dir = ::testing::TempDir() + "/objects";
    std::filesystem::create_directories(dir);
    std::ofstream(dir + "/tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3\n";
    const std::string text = R"(
[[object]]
type = "plane"
point = [0, -1, 0]
normal = [0, 2, 0]
size = 4
material = { color = [0.5, 0.5, 0.5], checker = [0.1, 0.1, 0.1], checker_size = 0.25, reflectivity = 0.3 }
[[object]]
type = "sphere"
center = [1, 2, 3]
radius = 0.5
translate = [0, 1, 0]
rotation = [0, 0, 2, 0]
scale = 2
[[object]]
type = "box"
size = [1, 2, 3]
axis = [0, 0, 1]
degrees = 90
[[object]]
type = "mesh"
path = "tri.obj"
)";
    std::ofstream(dir + "/scene.toml") << text;
    const Scene s = loadScene(dir + "/scene.toml");
    ASSERT_EQ(s.objects.size(), 4u);
    EXPECT_EQ(s.objects[0].type, ObjectType::Plane);
    EXPECT_EQ(s.objects[0].size, 4);
    EXPECT_EQ(s.objects[0].material.reflectivity, 0.3);
    ASSERT_TRUE(s.objects[0].material.checkerColor.has_value());
    EXPECT_EQ(s.objects[0].material.checkerSize, 0.25);
    EXPECT_EQ(s.objects[1].point.z, 3);
    EXPECT_EQ(s.objects[1].transform.scale, 2);
    EXPECT_NEAR(s.objects[1].transform.rotation.y, 1, 1e-12) << "normalised";
    EXPECT_NEAR(s.objects[2].transform.rotation.w, std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(s.objects[2].transform.rotation.z, std::sqrt(0.5), 1e-12);
    ASSERT_TRUE(s.objects[3].mesh);
    EXPECT_EQ(s.objects[3].mesh->triangles.size(), 2u) << "the quad is triangulated";
}

TEST(SceneObjects, RejectsWhatCannotBeRendered) {
    EXPECT_EQ(errorOf("[[object]]\nradius = 1\n").message(),
              "every [[object]] needs a type: plane, sphere, box, mesh or fractal");
    EXPECT_EQ(errorOf("[[object]]\ntype = \"sphere\"\nradius = 0\n").key(), "object.0.radius");
    EXPECT_EQ(errorOf("[[object]]\ntype = \"box\"\nsize = [1, 0, 1]\n").key(), "object.0.size");
    EXPECT_EQ(errorOf("[[object]]\ntype = \"plane\"\nnormal = [0, 0, 0]\n").key(),
              "object.0.normal");
    EXPECT_EQ(errorOf("[[object]]\ntype = \"mesh\"\n").message(),
              "a mesh needs path = \"file.obj\" (or .ply)");
    EXPECT_EQ(
        errorOf("[[object]]\ntype = \"sphere\"\nrotation = [1, 0, 0, 0]\naxis = [0, 1, 0]\n").key(),
        "object.0.rotation");
    EXPECT_EQ(errorOf("[[object]]\ntype = \"sphere\"\ndegrees = 30\n").message(),
              "needs an axis = [x, y, z]");
    const SceneError mirror =
        errorOf("[[object]]\ntype = \"plane\"\nmaterial = { reflectivity = 1.5 }\n");
    EXPECT_EQ(mirror.key(), "object.0.material.reflectivity");
    // Fractal-only and surface-only material keys stay where they mean something.
    EXPECT_EQ(errorOf("[[object]]\ntype = \"plane\"\nmaterial = { palette = \"fire\" }\n").key(),
              "object.0.material.palette");
    EXPECT_EQ(errorOf("[fractal]\nmaterial = { reflectivity = 0.5 }\n").key(),
              "fractal.material.reflectivity");
    EXPECT_EQ(errorOf("[[object]]\ntype = \"mesh\"\npath = \"x.stl\"\n").key(), "object.0.path");
    // An empty path is an error at its key, not a filesystem exception from the scene's text.
    const SceneError empty = errorOf("[[object]]\ntype = \"mesh\"\npath = \"\"\n");
    EXPECT_EQ(empty.key(), "object.0.path");
    EXPECT_EQ(empty.line(), 3);
    EXPECT_NE(std::string(empty.what()).find("is empty"), std::string::npos) << empty.what();
}

TEST(SceneObjects, LightSizesBelongToTheirKind) {
    const Scene s = parseScene(R"(
[[light]]
type = "point"
radius = 0.5
samples = 9
[[light]]
type = "directional"
angle = 2.5
)",
                               "lights.toml");
    EXPECT_EQ(s.lights[0].radius, 0.5);
    EXPECT_EQ(s.lights[0].samples, 9);
    EXPECT_EQ(s.lights[1].angle, 2.5);
    EXPECT_EQ(errorOf("[[light]]\ntype = \"point\"\nangle = 2\n").message(),
              "a point light's size is its radius");
    EXPECT_EQ(errorOf("[[light]]\nradius = 2\n").message(),
              "a directional light's size is its angle, in degrees");
    EXPECT_EQ(errorOf("[[light]]\nangle = 90\n").key(), "light.0.angle");
    EXPECT_EQ(errorOf("[[light]]\nsamples = 0\n").key(), "light.0.samples");
}

TEST(SceneObjects, LensPalettesToneMappingAndOcclusion) {
    const Scene s = parseScene(R"(
[camera]
aperture = 0.1
focus_distance = 2.5
[fractal]
material = { palette = [[0, 0, 0], [1, 0.5, 0], [1, 1, 1]] }
transform = { translate = [1, 0, 0], rotation = [1, 0, 0, 0], scale = 0.5 }
[render]
tonemap = "filmic"
ao_samples = 8
ao_radius = 0.25
)",
                               "look.toml");
    EXPECT_EQ(s.camera.aperture, 0.1);
    EXPECT_EQ(s.camera.focusDistance, 2.5);
    EXPECT_EQ(s.fractal.material.palette.name, "custom");
    EXPECT_EQ(s.fractal.material.palette.stops.size(), 3u);
    EXPECT_EQ(s.fractal.transform.scale, 0.5);
    EXPECT_TRUE(s.render.filmic);
    EXPECT_EQ(s.render.aoSamples, 8);
    EXPECT_EQ(errorOf("[fractal]\nmaterial = { palette = \"fier\" }\n").message(),
              "unknown value 'fier'; expected one of: cosine, fire, ice, viridis (did you mean "
              "'fire'?)");
    EXPECT_EQ(errorOf("[fractal]\nmaterial = { palette = [[1, 1, 1]] }\n").key(),
              "fractal.material.palette");
    EXPECT_EQ(errorOf("[render]\ntonemap = \"aces\"\n").key(), "render.tonemap");
    EXPECT_EQ(errorOf("[fractal]\ntransform = { scale = 0 }\n").key(), "fractal.transform.scale");
    EXPECT_EQ(errorOf("[fractal]\ntransform = { scael = 2 }\n").message(),
              "unknown key; did you mean 'scale'?");
}

// A camera 1e200 away once said "up is parallel to the view direction": its distance overflowed.
TEST(SceneReader, FarPointsAreNamedAsFar) {
    for (const std::string& text :
         {std::string("[camera]\nposition = [0.0, 0.0, 1e200]\n"),
          std::string("[camera]\nlook_at = [-2e9, 0.0, 0.0]\n"),
          std::string("[[light]]\ntype = \"point\"\nposition = [0.0, 1e10, 0.0]\n"),
          std::string("[fractal]\ntransform = { translate = [0.0, 0.0, 1e300] }\n"),
          std::string("[[object]]\ntype = \"sphere\"\ncenter = [1e12, 0.0, 0.0]\n")}) {
        const SceneError e = errorOf(text);
        EXPECT_NE(e.message().find("within ±1e9"), std::string::npos) << e.what();
        EXPECT_GT(e.line(), 0) << e.what();
    }
    EXPECT_NO_THROW(parseScene("[camera]\nposition = [0.0, 0.0, 1e9]\n", "far.toml"));
}

// ---- Every documented range, at both ends -----------------------------------------------------
// The ranges come from docs/scene-format.md itself: each key whose type is "integer A..B",
// "integer ≥ 0", "number in (a, b]" (any brackets), "number > 0" or "number ≥ 0" is tried just
// inside and just outside each end, in the file, and must parse or fail there, at its line and
// key. A reader that drifts from its documentation fails here, and so does a document that
// drifts from its reader.

struct RangeCase {
    std::string section, key, value;  // value as TOML
    bool inside;
};

double docNumber(std::string text) {
    // "10⁶", "10⁻³": the superscript exponents the page uses.
    static const std::vector<std::pair<std::string, std::string>> superscripts{
        {"⁰", "0"}, {"¹", "1"}, {"²", "2"}, {"³", "3"}, {"⁴", "4"}, {"⁵", "5"},
        {"⁶", "6"}, {"⁷", "7"}, {"⁸", "8"}, {"⁹", "9"}, {"⁻", "-"}};
    const std::size_t ten = text.find("10");
    if (ten != std::string::npos && text.size() > ten + 2 && (unsigned char)text[ten + 2] >= 0x80) {
        std::string exponent = text.substr(ten + 2);
        for (const auto& [glyph, digit] : superscripts) {
            for (std::size_t at; (at = exponent.find(glyph)) != std::string::npos;)
                exponent.replace(at, glyph.size(), digit);
        }
        return std::pow(10.0, std::stod(exponent));
    }
    return std::stod(text);
}

std::string tomlNumber(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::ostringstream out;
    out.precision(17);
    out << v;
    std::string s = out.str();
    if (s.find_first_of(".e") == std::string::npos) s += ".0";
    return s;
}

std::vector<RangeCase> documentedRanges() {
    std::ifstream doc(std::string(QJULIA_SOURCE_DIR) + "/docs/scene-format.md");
    std::vector<RangeCase> cases;
    std::string section, line;
    const std::regex heading(R"(^#+ .*`\[{1,2}([a-z]+)\]{1,2}`)");
    const std::regex row(R"(^\| `([a-z_]+)` \| ([^|]+) \|)");
    const std::regex integerRange(R"(^integer (-?\d+)\.\.(\d+)$)");
    const std::regex numberRange(R"(^number in ([\[(])([^,]+), ([^\])]+)([\])])$)");
    std::smatch m;
    while (std::getline(doc, line)) {
        if (line.rfind("### `material`", 0) == 0) {
            section += ".material";
            continue;
        }
        if (line.rfind("### Transforms", 0) == 0) {
            section = "fractal.transform";
            continue;
        }
        if (std::regex_search(line, m, heading)) {
            section = m[1];
            continue;
        }
        if (section == "animation" || section == "sweep" || !std::regex_search(line, m, row))
            continue;
        const std::string key = m[1];
        std::string type = m[2];
        while (!type.empty() && type.back() == ' ') type.pop_back();
        auto add = [&](const std::string& value, bool inside) {
            cases.push_back({section, key, value, inside});
        };
        std::smatch r;
        if (std::regex_match(type, r, integerRange)) {
            const long long low = std::stoll(r[1]), high = std::stoll(r[2]);
            add(std::to_string(low), true), add(std::to_string(high), true);
            add(std::to_string(low - 1), false), add(std::to_string(high + 1), false);
        } else if (type == "integer ≥ 0") {
            add("0", true), add("-1", false);
        } else if (std::regex_match(type, r, numberRange)) {
            const double low = docNumber(r[2]), high = docNumber(r[3]);
            const bool lowOpen = r[1] == "(", highOpen = r[4] == ")";
            const double below = std::nextafter(low, -INFINITY),
                         above = std::nextafter(high, INFINITY);
            add(tomlNumber(lowOpen ? std::nextafter(low, INFINITY) : low), true);
            add(tomlNumber(highOpen ? std::nextafter(high, -INFINITY) : high), true);
            add(tomlNumber(lowOpen ? low : below), false);
            add(tomlNumber(highOpen ? high : above), false);
        } else if (type == "number > 0") {
            add(tomlNumber(std::numeric_limits<double>::denorm_min()), true);
            add("0.0", false), add("-1.0", false);
        } else if (type == "number ≥ 0") {
            add("0.0", true), add(tomlNumber(-std::numeric_limits<double>::denorm_min()), false);
        }
    }
    return cases;
}

// The scene with `key = value` where the section keeps it, on line 3.
std::string sceneWith(const RangeCase& c) {
    const std::string line = c.key + " = " + c.value;
    if (c.section == "fractal.material") return "[fractal]\n\nmaterial = { " + line + " }\n";
    if (c.section == "fractal.transform") return "[fractal]\n\ntransform = { " + line + " }\n";
    if (c.section == "object") return "[[object]]\ntype = \"sphere\"\n" + line + "\n";
    if (c.section == "object.material")
        return "[[object]]\ntype = \"sphere\"\nmaterial = { " + line + " }\n";
    if (c.section == "light")
        return std::string("[[light]]\ntype = ") +
               (c.key == "angle" ? "\"directional\"" : "\"point\"") + "\n" + line + "\n";
    return "[" + c.section + "]\n\n" + line + "\n";
}

TEST(SceneRanges, EveryDocumentedRangeHoldsAtBothEnds) {
    const std::vector<RangeCase> cases = documentedRanges();
    // The page documents about thirty ranged keys; finding few means the page's format changed.
    ASSERT_GE(cases.size(), 80u) << "docs/scene-format.md's ranges were not found";
    std::set<std::string> keys;
    for (const RangeCase& c : cases) {
        keys.insert(c.section + "." + c.key);
        const std::string text = sceneWith(c);
        SCOPED_TRACE(c.section + "." + c.key + " = " + c.value);
        if (c.inside) {
            EXPECT_NO_THROW(parseScene(text, "range.toml")) << text;
            continue;
        }
        try {
            parseScene(text, "range.toml");
            ADD_FAILURE() << "accepted, outside its documented range:\n" << text;
        } catch (const SceneError& e) {
            EXPECT_EQ(e.line(), 3) << e.what();
            EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
        }
    }
    for (const char* key :
         {"image.width", "image.seed", "camera.fov", "fractal.power", "fractal.bailout",
          "fractal.material.specular", "fractal.transform.scale", "object.radius",
          "object.material.reflectivity", "light.angle", "render.max_steps", "render.ao_samples"})
        EXPECT_TRUE(keys.count(key)) << key << " has no documented range";
}

}  // namespace
}  // namespace qjulia::scene

namespace qjulia::scene {
namespace {

// The scene an image embeds reads back to itself: every sample scene, with overrides, mesh
// paths made absolute, [animation] and [sweep] left out (an item's values are overrides).
TEST(SceneReader, TheRenderedTextReadsBackToTheSameScene) {
    const std::filesystem::path scenes = std::filesystem::path(QJULIA_SOURCE_DIR) / "scenes";
    int files = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(scenes)) {
        if (entry.path().extension() != ".toml") continue;
        const Scene first =
            loadScene(entry.path().string(), {{"image.width=123"}, {"fractal.max_iterations=9"}});
        EXPECT_EQ(first.renderedText.find("[animation]"), std::string::npos);
        EXPECT_EQ(first.renderedText.find("[sweep]"), std::string::npos);
        // Read from anywhere else, with no overrides: the same text, so the same scene.
        const Scene again = parseScene(first.renderedText, "/elsewhere/embedded.toml");
        EXPECT_EQ(again.renderedText, first.renderedText) << entry.path();
        EXPECT_EQ(again.image.width, 123);
        EXPECT_EQ(again.fractal.params.maxIterations, 9);
        ASSERT_EQ(again.objects.size(), first.objects.size());
        for (std::size_t i = 0; i < again.objects.size(); ++i)
            if (again.objects[i].mesh) {
                EXPECT_TRUE(std::filesystem::path(again.objects[i].path).is_absolute());
                EXPECT_EQ(again.objects[i].mesh->triangles, first.objects[i].mesh->triangles);
            }
        ++files;
    }
    EXPECT_GE(files, 15);
    // Doubles survive exactly.
    const Scene exact =
        parseScene("[fractal]\nc = [0.1, -0.30000000000000004, 1e-300, 0]\n", "e.toml");
    const Scene back = parseScene(exact.renderedText, "e.toml");
    EXPECT_EQ(back.fractal.params.c, exact.fractal.params.c);
}

TEST(SceneReader, NamesCropTransparencyAndOutputDepths) {
    const Scene s = parseScene(R"(
[fractal]
name = "the set"
[[object]]
type = "sphere"
[[object]]
type = "sphere"
name = "moon"
[[object]]
type = "sphere"
[[object]]
type = "plane"
[[object]]
type = "fractal"
[image]
width = 100
height = 50
crop = [10, 5, 60, 50]
[background]
transparent = true
[output]
cryptomatte_levels = 10
bit_depth = 16
)",
                               "n.toml");
    EXPECT_EQ(s.fractal.name, "the set");
    const std::vector<std::string> names{"sphere1", "moon", "sphere3", "plane1", "fractal2"};
    ASSERT_EQ(s.objects.size(), names.size());
    for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(s.objects[i].name, names[i]);
    EXPECT_EQ(s.objects[4].fractal->name, "fractal2");
    ASSERT_TRUE(s.image.crop);
    EXPECT_EQ(*s.image.crop, (std::array<int, 4>{10, 5, 60, 50}));
    EXPECT_TRUE(s.background.transparent);
    EXPECT_EQ(s.output.cryptomatteLevels, 10);
    EXPECT_EQ(s.output.bitDepth, 16);
    EXPECT_EQ(parseScene("[image]\n", "d.toml").fractal.name, "fractal");

    const SceneError outside = errorOf("[image]\nwidth = 100\ncrop = [0, 0, 101, 10]\n");
    EXPECT_EQ(outside.key(), "image.crop");
    EXPECT_EQ(outside.line(), 3);
    EXPECT_NE(std::string(outside.what()).find("x1 <= width"), std::string::npos);
    EXPECT_EQ(errorOf("[image]\ncrop = [0, 0, 10.5, 10]\n").key(), "image.crop");
    EXPECT_EQ(errorOf("[image]\ncrop = [5, 0, 5, 10]\n").key(), "image.crop");
    EXPECT_EQ(errorOf("[output]\ncryptomatte_levels = 5\n").key(), "output.cryptomatte_levels");
    EXPECT_EQ(errorOf("[image]\nsamples = 4\nmin_samples = 8\n").key(), "image.min_samples");
    EXPECT_EQ(errorOf("[image]\nnoise_threshold = -0.1\n").key(), "image.noise_threshold");
    const Scene adaptive =
        parseScene("[image]\nsamples = 64\nmin_samples = 8\nnoise_threshold = 0.01\n", "a.toml");
    EXPECT_EQ(adaptive.image.minSamples, 8);
    EXPECT_EQ(adaptive.image.noiseThreshold, 0.01);
    EXPECT_EQ(errorOf("[output]\nbit_depth = 12\n").key(), "output.bit_depth");
    EXPECT_EQ(errorOf("[fractal]\nname = \"\"\n").key(), "fractal.name");
    EXPECT_EQ(errorOf("[background]\ntransparent = 1\n").key(), "background.transparent");
    // --crop on the command line names itself in the message.
    const SceneError flag =
        errorOf("[image]\nwidth = 10\n", {{"image.crop=[0, 0, 20, 5]", "--crop 0 0 20 5"}});
    EXPECT_NE(std::string(flag.what()).find("--crop 0 0 20 5"), std::string::npos) << flag.what();
}

}  // namespace
}  // namespace qjulia::scene
