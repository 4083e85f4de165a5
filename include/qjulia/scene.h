// qjulia/scene.h: what one image is, as plain description structs.
//
// The scene reader (src/scene/) fills these from a TOML file and validates them; the renderer
// (src/render/) builds its own objects from them. Every field has the default that
// docs/scene-format.md documents.
#pragma once

#include <qjulia/fractal.h>
#include <qjulia/quaternion.h>
#include <qjulia/rotation.h>
#include <qjulia/vec.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace qjulia {

// ---- Description structs ---------------------------------------------------------------------

struct ImageDesc {
    int width = 640;
    int height = 360;
    int samples = 16;  // per pixel: the most a pixel gets; > 1 = anti-aliasing
    // Adaptive sampling, in Cycles' terms: a pixel stops once the estimated error of its mean
    // falls to noiseThreshold, after at least minSamples (0: a sixteenth of samples, at least 4).
    // noiseThreshold 0 gives every pixel `samples`. By default a pixel takes 4 to 16 samples; a
    // scene file that gives `samples` without `noise_threshold` gets `samples` in every pixel.
    int minSamples = 0;
    double noiseThreshold = 0.1;
    uint64_t seed = 0;
    // Render only [x0, x1) x [y0, y1) of the image (the EXR's data window); none = all of it.
    std::optional<std::array<int, 4>> crop;
};

// The fewest samples a pixel takes under adaptive sampling: minSamples, or by default a sixteenth
// of samples and at least 4; never more than samples.
inline int adaptiveMinSamples(const ImageDesc& image) {
    const int fewest = image.minSamples > 0 ? image.minSamples : std::max(4, image.samples / 16);
    return std::min(fewest, image.samples);
}

enum class Projection { Perspective, Orthographic };

struct CameraDesc {
    Projection projection = Projection::Perspective;
    Vec3<double> position{0.0, 0.4, 3.2};
    Vec3<double> lookAt{0, 0, 0};
    Vec3<double> up{0, 1, 0};
    std::optional<Quaternion<double>> orientation;  // instead of look_at / up
    double fov = 40;                                // vertical, degrees (perspective)
    double height = 3;                              // view height (orthographic)
    double aperture = 0;                            // thin-lens diameter; 0 = pinhole
    double focusDistance = 0;                       // along the view axis; 0 = to look_at
};

// Object to world: p -> rotation (scale p) + translate. Uniform scale keeps distance estimates
// exact (they scale by the same factor) and normals unchanged.
struct Transform {
    Vec3<double> translate{0, 0, 0};
    Quaternion<double> rotation{1, 0, 0, 0};  // unit
    double scale = 1;

    bool isIdentity() const {
        return translate == Vec3<double>{0, 0, 0} && rotation == Quaternion<double>{1, 0, 0, 0} &&
               scale == 1;
    }
};

// The object-to-world map of a transform and its inverse. The identity is the common case
// (every [fractal]), and skipping its rotation and division leaves a point exactly as it is.
// Inline: the renderer maps every primary and shadow ray.
inline Vec3<double> toWorld(const Transform& t, const Vec3<double>& p) {
    if (t.isIdentity()) return p;
    return rotate(t.rotation, p * t.scale) + t.translate;
}
inline Vec3<double> toObject(const Transform& t, const Vec3<double>& p) {
    if (t.isIdentity()) return p;
    return rotateFrame(t.rotation, p - t.translate) / t.scale;
}

enum class Coloring { Flat, Trap, Iterations };

// Colour stops spread evenly over [0, 1] and repeated: a palette is cyclic, so orbit traps and
// iteration counts beyond 1 wrap around smoothly. Empty = the built-in cosine palette.
struct PaletteDesc {
    std::string name = "cosine";  // cosine, fire, ice, viridis, or "custom" for `stops`
    std::vector<Vec3<double>> stops;
};

struct MaterialDesc {
    Vec3<double> color{0.9, 0.55, 0.3};
    double specular = 0.4;
    double shininess = 40;
    Coloring coloring = Coloring::Trap;  // fractals only
    PaletteDesc palette;                 // fractals only
    double reflectivity = 0;             // one mirror bounce; planes, boxes, spheres and meshes
    // A 3D checker of `checkerSize` cells in object space, alternating color and checkerColor.
    std::optional<Vec3<double>> checkerColor;
    double checkerSize = 1;
};

struct FractalDesc {
    std::string name = "fractal";  // the Cryptomatte matte's name
    FractalParams<double> params;  // formula, power, c, z0, iterations, bailout, slice, rotation
    double detail = 1;             // hit threshold in pixel footprints
    MaterialDesc material;
    Transform transform;  // where the fractal's object space sits in the world
};

// ---- More objects ([[object]]): surfaces traced by Embree, and further fractals -------------

// Normals and texture coordinates are per vertex, as the file gives them (empty when it gives
// none): a triangle interpolates those of its corners.
struct TriangleMesh {
    std::vector<Vec3<float>> positions;
    std::vector<Vec3<float>> normals;       // unit; empty, or one per position
    std::vector<std::array<float, 2>> uvs;  // empty, or one per position
    std::vector<std::array<uint32_t, 3>> triangles;
};

enum class ObjectType { Plane, Sphere, Box, Mesh, Fractal };

struct ObjectDesc {
    ObjectType type = ObjectType::Plane;
    std::string name;  // the Cryptomatte matte's name; the reader gives "sphere1" and so on
    Transform transform;
    MaterialDesc material;
    // Plane, in object space: through `point`, facing `normal`; size > 0 makes it a size x size
    // square centred on the point.
    Vec3<double> point{0, 0, 0};
    Vec3<double> normal{0, 1, 0};
    double size = 0;
    // Sphere: centre `point`, radius. Box: centre `point`, edge lengths `extent`.
    double radius = 1;
    Vec3<double> extent{1, 1, 1};
    // Mesh: the file (as written in the scene) and its triangles, read with the scene.
    std::string path;
    std::shared_ptr<const TriangleMesh> mesh;
    // Fractal: one more fractal, with its own transform and material (those above are unused).
    std::shared_ptr<const FractalDesc> fractal;
};

enum class LightType { Directional, Point };

struct LightDesc {
    LightType type = LightType::Directional;
    Vec3<double> direction{-0.5, -1.0, -0.6};  // directional: the way the light travels
    Vec3<double> position{2, 3, 2};            // point
    Vec3<double> color{1, 0.97, 0.9};
    double intensity = 3;
    bool shadows = true;
    // Soft shadows: the light is a disc of `radius` (point) or subtends `angle` degrees
    // (directional). Surfaces sample it with `samples` shadow rays; the fractal's penumbra
    // follows from the same angular size.
    double radius = 0;
    double angle = 0;
    int samples = 1;
};

struct BackgroundDesc {
    Vec3<double> top{0.05, 0.06, 0.08};
    Vec3<double> bottom{0.05, 0.06, 0.08};
    // Transparent film: the background adds nothing to the primary rays, alpha is the coverage
    // by geometry, and RGBA is premultiplied. Reflections still see the background.
    bool transparent = false;
};

struct RenderDesc {
    int maxSteps = 256;     // sphere-tracing steps before a ray is given up
    double fogDensity = 0;  // exp(-density * distance) toward the background colour
    // A glow around the fractals for rays that miss them: strongest where a ray passed closest
    // (in angle, DE / t) and gone beyond glowWidth. Black = off.
    Vec3<double> glowColor{0, 0, 0};
    double glowWidth = 0.02;
    double ambient = 0.08;
    double exposure = 1;  // multiplies linear RGB before the 8-bit previews
    bool filmic = false;  // tone curve for the 8-bit previews (the EXR stays linear)
    // Ambient occlusion: hemisphere rays of this length (and, on the fractal, distance-estimate
    // probes along the normal). 0 samples = off.
    int aoSamples = 0;
    double aoRadius = 0.5;
};

struct OutputDesc {
    std::string path = "out/render.exr";
    std::vector<std::string> aovs;    // knownAovs()
    std::string compression = "zip";  // EXR: zip, zip:1 .. zip:9, zips, piz, rle, none
    int cryptomatteLevels = 6;        // ID/coverage ranks in the Cryptomatte layer (2 a layer)
    int bitDepth = 8;                 // PNG and TIFF: 8 or 16 bits a channel
};

struct Scene {
    std::string sourcePath;  // the file it came from
    // The scene as rendered, every override applied, as TOML that reads back to this scene: what
    // an image embeds (and hashes), and what `qjulia render --from` renders again.
    std::string renderedText;
    ImageDesc image;
    CameraDesc camera;
    FractalDesc fractal;
    std::vector<ObjectDesc> objects;
    std::vector<LightDesc> lights;
    BackgroundDesc background;
    RenderDesc render;
    OutputDesc output;
};

// The AOV names a scene may ask for, in channel order.
inline const std::vector<std::string>& knownAovs() {
    static const std::vector<std::string> names{"Z",          "N",     "P",       "id",
                                                "iterations", "steps", "albedo",  "shadow",
                                                "ao",         "uv",    "samples", "cryptomatte"};
    return names;
}

// The `id` AOV: 0 for the background, 1 for the fractal, 2 + i for [[object]] number i.
constexpr int kFractalId = 1;
constexpr int kFirstObjectId = 2;

}  // namespace qjulia
