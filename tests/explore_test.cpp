// tests/explore_test.cpp: qjulia explore's pieces without a server: the token, Host and Origin
// guard, the bounds of a request's scene, meshes confined to the scene's folder, saved names,
// the map of c against the Mandelbrot set's known points, and in-memory PNGs equal to files.
#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>

#include "src/explore/c_plane.h"
#include "src/explore/guard.h"
#include "src/explore/request_scene.h"
#include "src/explore/saves.h"
#include "src/io/image_writer.h"
#include "src/scene/scene_loader.h"

namespace qjulia::explore {
namespace {

std::filesystem::path scratch(const std::string& name) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "qjulia_explore_test" / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// ---- The guard -------------------------------------------------------------------------------

TEST(ExploreGuard, TokensAreRandomHexAndComparedWhole) {
    std::set<std::string> seen;
    for (int i = 0; i < 100; ++i) {
        const std::string token = randomToken();
        ASSERT_EQ(token.size(), 32u);
        EXPECT_EQ(token.find_first_not_of("0123456789abcdef"), std::string::npos);
        seen.insert(token);
    }
    EXPECT_EQ(seen.size(), 100u);
    EXPECT_TRUE(sameToken("abc123", "abc123"));
    EXPECT_FALSE(sameToken("abc123", "abc124"));
    EXPECT_FALSE(sameToken("abc123", "abc12"));
    EXPECT_FALSE(sameToken("", ""));  // no token is never the token
}

TEST(ExploreGuard, BearerAndCookie) {
    EXPECT_EQ(bearerToken("Bearer abc"), "abc");
    EXPECT_EQ(bearerToken("Basic abc"), "");
    EXPECT_EQ(bearerToken(""), "");
    EXPECT_EQ(cookieValue("a=1; qjulia_explore_80=tok; b=2", "qjulia_explore_80"), "tok");
    EXPECT_EQ(cookieValue("qjulia_explore_8=x", "qjulia_explore_80"), "");
    EXPECT_EQ(cookieValue("", "a"), "");
}

TEST(ExploreGuard, HostMustBeTheServerAndOriginItsPage) {
    const auto hosts = allowedHosts("127.0.0.1", 8765, {});
    EXPECT_EQ(hostOrOriginRefusal(hosts, "127.0.0.1:8765", "", false), "");
    EXPECT_EQ(hostOrOriginRefusal(hosts, "LOCALHOST:8765", "", false), "");
    EXPECT_EQ(hostOrOriginRefusal(hosts, "[::1]:8765", "", false), "");
    EXPECT_EQ(hostOrOriginRefusal(hosts, "127.0.0.1:8765", "http://localhost:8765", true), "");
    // DNS rebinding: a foreign name resolved to loopback sends its own Host.
    EXPECT_NE(hostOrOriginRefusal(hosts, "evil.example:8765", "", false), "");
    EXPECT_NE(hostOrOriginRefusal(hosts, "127.0.0.1:8766", "", false), "");
    EXPECT_NE(hostOrOriginRefusal(hosts, "127.0.0.1", "", false), "");
    EXPECT_NE(hostOrOriginRefusal(hosts, "", "", false), "");
    // Cross-site requests send their Origin.
    EXPECT_NE(hostOrOriginRefusal(hosts, "127.0.0.1:8765", "http://evil.example", true), "");
    EXPECT_NE(hostOrOriginRefusal(hosts, "127.0.0.1:8765", "null", true), "");
    EXPECT_NE(hostOrOriginRefusal(hosts, "127.0.0.1:8765", "https://127.0.0.1:8765", true), "");
    // --bind and --allow-host add names.
    const auto wider = allowedHosts("10.1.2.3", 80, {"render-node"});
    EXPECT_EQ(hostOrOriginRefusal(wider, "10.1.2.3:80", "", false), "");
    EXPECT_EQ(hostOrOriginRefusal(wider, "render-node:80", "", false), "");
    EXPECT_NE(hostOrOriginRefusal(allowedHosts("0.0.0.0", 80, {}), "0.0.0.0:80", "", false), "");
}

// ---- Request scenes ----------------------------------------------------------------------------

TEST(ExploreRequests, SizeComesFromTheRequestAndLimitsHold) {
    const std::string folder = scratch("limits").string();
    Limits limits;
    const Scene s = requestScene("[image]\nwidth = 32\n", "request", folder, {100, 50, 3}, limits);
    EXPECT_EQ(s.image.width, 100);
    EXPECT_EQ(s.image.height, 50);
    EXPECT_EQ(s.image.samples, 3);
    EXPECT_NE(s.renderedText.find("width = 100"), std::string::npos);
    auto limitKey = [&](const std::string& text, RequestSize size) {
        try {
            (void)requestScene(text, "request", folder, size, limits);
        } catch (const LimitError& e) {
            return e.key();
        }
        return std::string("none");
    };
    EXPECT_EQ(limitKey("[image]\n", {4000, 4000, 1}), "image.width");
    EXPECT_EQ(limitKey("[image]\nsamples = 2000\n", {}), "image.samples");
    EXPECT_EQ(limitKey("[fractal]\nmax_iterations = 5000\n", {}), "fractal.max_iterations");
    EXPECT_EQ(limitKey("[render]\nmax_steps = 50000\n", {}), "render.max_steps");
    EXPECT_EQ(limitKey("[render]\nao_samples = 500\n", {}), "render.ao_samples");
    EXPECT_EQ(limitKey("[[light]]\nsamples = 500\nangle = 1\n", {}), "light.0.samples");
    EXPECT_EQ(limitKey("[[object]]\ntype = \"fractal\"\nmax_iterations = 5000\n", {}),
              "object.0.max_iterations");
    EXPECT_EQ(limitKey("[image]\n", {3840, 2160, 1024}), "none");
}

TEST(ExploreRequests, SceneErrorsKeepTheirPlace) {
    try {
        (void)requestScene("[image]\n\n[camera]\nfov = 400\n", "request", ".", {}, Limits{});
        FAIL() << "a bad fov passed";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.line(), 4);
        EXPECT_EQ(e.column(), 7);
        EXPECT_EQ(e.key(), "camera.fov");
    }
}

// Meshes come only from the folder, whatever the path says; outside files are not even read.
TEST(ExploreRequests, MeshesOnlyFromTheScenesFolder) {
    const std::filesystem::path root = scratch("meshes");
    const std::filesystem::path folder = root / "scene";
    std::filesystem::create_directories(folder / "sub");
    const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    std::ofstream(folder / "sub" / "inside.obj") << triangle;
    std::ofstream(root / "outside.obj") << "# SECRET\n" << triangle;
    std::filesystem::create_symlink(root / "outside.obj", folder / "sub" / "link.obj");
    auto mesh = [](const std::string& path) {
        return "[[object]]\ntype = \"mesh\"\npath = \"" + path + "\"\n";
    };
    for (const std::string& path :
         {std::string("sub/inside.obj"), (folder / "sub/inside.obj").string(),
          std::string("sub/../sub/inside.obj")})
        EXPECT_NO_THROW((void)requestScene(mesh(path), "request", folder.string(), {}, Limits{}))
            << path;
    for (const std::string& path :
         {std::string("../outside.obj"), (root / "outside.obj").string(),
          std::string("sub/link.obj"), std::string("/etc/passwd"),
          std::string("sub/../../outside.obj"), std::string("../scene-other/x.obj")}) {
        try {
            (void)requestScene(mesh(path), "request", folder.string(), {}, Limits{});
            ADD_FAILURE() << path << " was read";
        } catch (const SceneError& e) {
            EXPECT_EQ(e.key(), "object.0.path") << path;
            EXPECT_EQ(std::string(e.what()).find("SECRET"), std::string::npos);
            EXPECT_NE(std::string(e.what()).find("inside the scene's folder"), std::string::npos);
        }
    }
    // A scene file read by the user (not confined) still reads any path.
    EXPECT_NO_THROW((void)scene::parseScene(mesh((root / "outside.obj").string()),
                                            (folder / "s.toml").string()));
}

// ---- Saved names -------------------------------------------------------------------------------

TEST(ExploreSaves, NamesAreSanitisedAndNeverReplaceAFile) {
    EXPECT_EQ(sanitizedStem("julia", ".toml"), "julia");
    EXPECT_EQ(sanitizedStem("julia.toml", ".toml"), "julia");
    EXPECT_EQ(sanitizedStem("../../etc/passwd", ".toml"), "etc-passwd");
    EXPECT_EQ(sanitizedStem("my view: c=0.3", ".toml"), "my-view-c-0.3");
    EXPECT_EQ(sanitizedStem(".hidden", ".toml"), "hidden");
    EXPECT_EQ(sanitizedStem("", ".toml"), "view");
    EXPECT_EQ(sanitizedStem("/// ..", ".toml"), "view");
    EXPECT_EQ(sanitizedStem(std::string(200, 'a'), ".toml").size(), 64u);
    const std::filesystem::path dir = scratch("saves");
    const std::string first = saveText(dir.string(), "../x", ".toml", "[image]\n");
    const std::string second = saveText(dir.string(), "x", ".toml", "[camera]\n");
    EXPECT_EQ(std::filesystem::path(first), dir / "x.toml");
    EXPECT_EQ(std::filesystem::path(second), dir / "x-2.toml");
    std::ifstream in(first);
    std::string text((std::istreambuf_iterator<char>(in)), {});
    EXPECT_EQ(text, "[image]\n");
    // Only the two files: no temporary left behind.
    EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 2);
}

// ---- The map of c ------------------------------------------------------------------------------

// Points of the complex Mandelbrot set (the wx plane with y = z = 0) known to be inside or
// outside, and the quaternion set's symmetry: c and its conjugate-like turns in x, y, z behave
// alike, since the set depends on c's vector part only through its length.
TEST(ExploreCPlane, MapsTheMandelbrotSet) {
    CPlaneView view;
    view.c = {0, 0, 0, 0};
    view.size = 64;
    view.span = 4;
    view.iterations = 200;
    const util::Framebuffer map = cPlaneImage(view);
    ASSERT_EQ(map.width, 64);
    auto insideAt = [&](double w, double x) {
        const int px = int((w / view.span + 0.5) * view.size);
        const int py = int((0.5 - x / view.span) * view.size);
        const float* p = &map.rgba[4 * (std::size_t(py) * map.width + px)];
        return p[0] < 0.02f && p[1] < 0.02f;
    };
    EXPECT_TRUE(insideAt(0.0, 0.0));    // the centre of the main cardioid
    EXPECT_TRUE(insideAt(-1.0, 0.0));   // the period-2 disc
    EXPECT_TRUE(insideAt(-0.1, 0.65));  // near the top of the cardioid
    EXPECT_FALSE(insideAt(1.0, 0.0));   // right of the cusp
    EXPECT_FALSE(insideAt(-0.5, 1.2));
    EXPECT_FALSE(insideAt(-1.9, 0.9));

    // The plane picks the components: c = (w, 0, y, 0) in plane wy is the same set as
    // (w, x, 0, 0) in plane wx (up to rounding, which moves a few boundary pixels).
    CPlaneView wy = view;
    ASSERT_TRUE(parsePlane("wy", wy.axisA, wy.axisB));
    const util::Framebuffer turned = cPlaneImage(wy);
    int differing = 0;
    for (std::size_t i = 0; i < map.rgba.size(); ++i)
        differing += std::abs(turned.rgba[i] - map.rgba[i]) > 1e-3f;
    EXPECT_LT(differing, int(map.rgba.size() / 100));
    int a = 0, b = 0;
    EXPECT_FALSE(parsePlane("ww", a, b));
    EXPECT_FALSE(parsePlane("xq", a, b));
    EXPECT_FALSE(parsePlane("xyz", a, b));

    const Quaterniond corner = cOfPixel(view, 0, 0);
    EXPECT_DOUBLE_EQ(corner.w, -2);
    EXPECT_DOUBLE_EQ(corner.x, 2);
}

// ---- PNG in memory -----------------------------------------------------------------------------

TEST(ExplorePng, InMemoryPngHasTheFilesPixels) {
    util::Framebuffer fb;
    fb.width = 37;
    fb.height = 11;
    std::mt19937 random(5);
    std::uniform_real_distribution<float> value(-0.2f, 1.3f);
    for (int i = 0; i < fb.width * fb.height * 4; ++i) fb.rgba.push_back(value(random));
    for (int i = 0; i < fb.width * fb.height; ++i)
        fb.rgba[4 * i + 3] = std::clamp(fb.rgba[4 * i + 3], 0.f, 1.f);
    for (int bits : {8, 16}) {
        io::WriteRequest request;
        request.framebuffer = &fb;
        request.bitDepth = bits;
        request.exposure = 1.3;
        request.metadata.sceneText = "[image]\n";
        const std::filesystem::path dir = scratch("png" + std::to_string(bits));
        io::writeImage((dir / "file.png").string(), request);
        std::ofstream(dir / "memory.png", std::ios::binary) << io::encodePng(request);
        std::vector<std::vector<float>> pixels;
        for (const char* name : {"file.png", "memory.png"}) {
            auto in = OIIO::ImageInput::open((dir / name).string());
            ASSERT_TRUE(in) << name;
            EXPECT_EQ(in->spec().format.size() * 8, std::size_t(bits));
            std::vector<float> p(std::size_t(fb.width) * fb.height * 4);
            ASSERT_TRUE(in->read_image(0, 0, 0, 4, OIIO::TypeDesc::FLOAT, p.data()));
            pixels.push_back(p);
        }
        EXPECT_EQ(pixels[0], pixels[1]) << bits << " bits";
    }
}

}  // namespace
}  // namespace qjulia::explore
