// qjulia/scene.h: what one image is, as plain description structs.
//
// The scene reader (src/scene/) fills these from a TOML file and validates them; the renderer
// (src/render/) builds its own objects from them. Every field has the default that
// docs/scene-format.md documents.
#pragma once

#include <qjulia/fractal.h>
#include <qjulia/quaternion.h>
#include <qjulia/vec.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace qjulia {

// ---- Description structs ---------------------------------------------------------------------

struct ImageDesc {
    int width = 640;
    int height = 360;
    int samples = 1;  // per pixel; > 1 = stratified jittered anti-aliasing
    uint64_t seed = 0;
};

enum class Projection { Perspective, Orthographic };

struct CameraDesc {
    Projection projection = Projection::Perspective;
    Vec3<double> position{0.0, 0.4, 3.2};
    Vec3<double> lookAt{0, 0, 0};
    Vec3<double> up{0, 1, 0};
    std::optional<Quaternion<double>> orientation;  // instead of look_at / up
    double fov = 40;                                // vertical, degrees (perspective)
    double height = 3;                              // view height (orthographic)
};

enum class Coloring { Flat, Trap, Iterations };

struct MaterialDesc {
    Vec3<double> color{0.9, 0.55, 0.3};
    double specular = 0.4;
    double shininess = 40;
    Coloring coloring = Coloring::Trap;
};

struct FractalDesc {
    FractalParams<double> params;  // formula, power, c, z0, iterations, bailout, slice, rotation
    double detail = 1;             // hit threshold in pixel footprints
    MaterialDesc material;
};

enum class LightType { Directional, Point };

struct LightDesc {
    LightType type = LightType::Directional;
    Vec3<double> direction{-0.5, -1.0, -0.6};  // directional: the way the light travels
    Vec3<double> position{2, 3, 2};            // point
    Vec3<double> color{1, 0.97, 0.9};
    double intensity = 3;
    bool shadows = true;
};

struct BackgroundDesc {
    Vec3<double> top{0.05, 0.06, 0.08};
    Vec3<double> bottom{0.05, 0.06, 0.08};
};

struct RenderDesc {
    int maxSteps = 256;     // sphere-tracing steps before a ray is given up
    double fogDensity = 0;  // exp(-density * distance) toward the background colour
    double ambient = 0.08;
    double exposure = 1;  // multiplies linear RGB before the 8-bit previews
};

struct OutputDesc {
    std::string path = "out/render.exr";
    std::vector<std::string> aovs;    // Z, N, P, id, iterations, steps
    std::string compression = "zip";  // EXR: zip, zip:1 .. zip:9, zips, piz, rle, none
};

struct Scene {
    std::string sourcePath;  // the file it came from
    std::string sourceText;  // its text, hashed into the image metadata
    ImageDesc image;
    CameraDesc camera;
    FractalDesc fractal;
    std::vector<LightDesc> lights;
    BackgroundDesc background;
    RenderDesc render;
    OutputDesc output;
};

// The AOV names a scene may ask for, in channel order.
inline const std::vector<std::string>& knownAovs() {
    static const std::vector<std::string> names{"Z", "N", "P", "id", "iterations", "steps"};
    return names;
}

}  // namespace qjulia
