// tests/robustness_test.cpp: extreme but valid parameters render without NaN or Inf.
//
// Each scene renders at 48x32 with every AOV, is written as an EXR, and every channel of the
// file is scanned. Every channel is finite everywhere; Z is 1e10 where a ray misses (the
// documented convention for depth, util::kMissDepth).
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "src/io/image_writer.h"
#include "src/render/renderer.h"
#include "src/scene/scene_loader.h"
#include "src/util/framebuffer.h"
#include "tests/render_support.h"

namespace qjulia {
namespace {

struct Extreme {
    const char* name;
    const char* toml;
};

const Extreme kExtremes[] = {
    {"c_of_norm_10", "[fractal]\nc = [-6.0, 8.0, 0.0, 0.0]\n"},
    {"c_of_norm_10_in_i", "[fractal]\nc = [0.0, 10.0, 0.0, 0.0]\nmax_iterations = 40\n"},
    {"bailout_1e6", "[fractal]\nbailout = 1e6\nmax_iterations = 30\n"},
    {"power_16", "[fractal]\npower = 16\nc = [-0.2, 0.5, 0.0, 0.0]\n"},
    {"power_16_mandelbrot", "[fractal]\nformula = \"mandelbrot\"\npower = 16\n"},
    {"real_power_2_5", "[fractal]\npower = 2.5\nbailout = 1e6\n"},
    {"camera_inside_the_bounding_sphere",
     "[camera]\nposition = [0.3, 0.2, 0.9]\nlook_at = [0.0, 0.0, 0.0]\n"},
    // c in the main cardioid: 0 is inside the filled set, and so is the camera.
    {"camera_inside_the_set",
     "[camera]\nposition = [0.0, 0.0, 0.0]\nlook_at = [0.0, 0.0, -1.0]\n"
     "[fractal]\nc = [-0.1, 0.1, 0.0, 0.0]\n"},
    {"orthographic_tiny_height",
     "[camera]\nprojection = \"orthographic\"\nheight = 1e-6\nposition = [0.0, 0.0, 3.0]\n"},
    {"orthographic_huge_height",
     "[camera]\nprojection = \"orthographic\"\nheight = 1e4\nposition = [0.0, 0.0, 3.0]\n"},
    {"slice_through_empty_space", "[fractal]\nslice = { origin = [0.0, 0.0, 0.0, 5.0] }\n"},
    {"grazing_fog_and_far_camera",
     "[camera]\nposition = [0.0, 0.0, 1e5]\nfov = 0.01\n[render]\nfog = 0.5\n"},
    {"point_light_at_the_surface",
     "[[light]]\ntype = \"point\"\nposition = [0.0, 0.0, 0.0]\nintensity = 10.0\n"},
    // The Embree scene's extremes.
    {"camera_inside_a_mirror_sphere",
     "[[object]]\ntype = \"sphere\"\ncenter = [0.0, 0.4, 3.2]\nradius = 0.5\n"
     "material = { reflectivity = 1.0 }\n[render]\nao_samples = 4\n"},
    {"plane_through_the_camera",
     "[[object]]\ntype = \"plane\"\npoint = [0.0, 0.4, 3.2]\nnormal = [0.0, 0.0, 1.0]\n"},
    {"huge_sphere_around_everything",
     "[[object]]\ntype = \"sphere\"\nradius = 1e4\n[[light]]\ntype = \"point\"\n"
     "radius = 0.5\nsamples = 4\n"},
    {"tiny_box_and_degenerate_scale",
     "[[object]]\ntype = \"box\"\nsize = [1e-6, 1e-6, 1e-6]\nscale = 1e-3\n"},
    {"fractal_scaled_up_and_down",
     "[fractal]\ntransform = { scale = 1e3, translate = [0.0, 0.0, -3000.0] }\n"
     "[[object]]\ntype = \"fractal\"\nscale = 1e-3\ntranslate = [0.0, 0.0, 2.0]\n"},
    {"wide_lens_focused_at_the_lens", "[camera]\naperture = 10.0\nfocus_distance = 1e-6\n"},
    {"huge_soft_sun_and_occlusion_radius",
     "[[object]]\ntype = \"plane\"\npoint = [0.0, -1.0, 0.0]\n[[light]]\nangle = 89.9\n"
     "samples = 16\n[render]\nao_samples = 8\nao_radius = 1e3\n"},
    {"point_light_inside_a_sphere",
     "[[object]]\ntype = \"sphere\"\ncenter = [2.0, 3.0, 2.0]\nradius = 0.2\n[[light]]\n"
     "type = \"point\"\nposition = [2.0, 3.0, 2.0]\nradius = 0.5\nsamples = 4\n"},
};

// gtest prints the parameter in test listings; by name rather than as bytes.
void PrintTo(const Extreme& extreme, std::ostream* os) { *os << extreme.name; }

class Robustness : public ::testing::TestWithParam<Extreme> {};

TEST_P(Robustness, EveryChannelIsFinite) {
    Scene scene = scene::parseScene(
        std::string("[image]\nwidth = 48\nheight = 32\n") + GetParam().toml, GetParam().name);
    scene.output.aovs = knownAovs();
    const render::Framebuffer fb = testing::renderForTest(scene, {.threads = 0, .allAovs = false});

    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "qjulia_robust";
    std::filesystem::create_directories(dir);
    const std::string path = (dir / (std::string(GetParam().name) + ".exr")).string();
    io::WriteRequest request;
    request.framebuffer = &fb;
    request.fullWidth = fb.width;
    request.fullHeight = fb.height;
    request.aovs = scene.output.aovs;
    io::writeImage(path, request);

    auto in = OIIO::ImageInput::open(path);
    ASSERT_TRUE(in) << OIIO::geterror();
    const OIIO::ImageSpec& spec = in->spec();
    std::vector<float> pixels(std::size_t(spec.width) * spec.height * spec.nchannels);
    ASSERT_TRUE(in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, pixels.data()));
    const int zChannel = spec.channelindex("Z"), idChannel = spec.channelindex("id");
    ASSERT_GE(zChannel, 0);
    ASSERT_GE(idChannel, 0);
    int hits = 0;
    for (int p = 0; p < spec.width * spec.height; ++p) {
        const float* pixel = &pixels[std::size_t(p) * spec.nchannels];
        const bool hit = pixel[idChannel] > 0;  // the fractal or any object
        hits += hit;
        for (int c = 0; c < spec.nchannels; ++c) {
            const float v = pixel[c];
            if (c == zChannel && !hit) {
                ASSERT_EQ(v, util::kMissDepth) << "pixel " << p;
                continue;
            }
            ASSERT_TRUE(std::isfinite(v)) << GetParam().name << ": channel " << spec.channelnames[c]
                                          << " pixel " << p << " is " << v;
        }
    }
    RecordProperty("hits", hits);
}

INSTANTIATE_TEST_SUITE_P(Extremes, Robustness, ::testing::ValuesIn(kExtremes),
                         [](const ::testing::TestParamInfo<Extreme>& info) {
                             return std::string(info.param.name);
                         });

}  // namespace
}  // namespace qjulia
