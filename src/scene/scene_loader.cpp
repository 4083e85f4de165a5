// src/scene/scene_loader.cpp: the TOML scene reader. docs/scene-format.md documents every key.
#include "src/scene/scene_loader.h"

#include <qjulia/rotation.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "src/scene/mesh_loader.h"
#include "src/scene/table_reader.h"
#include "src/util/files.h"

namespace qjulia::scene {

// ---- Suggestions -----------------------------------------------------------------------------

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = above;
        }
    }
    return row[b.size()];
}

}  // namespace

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates) {
    // A name in the wrong case ("AO" for "ao") is that name, however short: edit distance alone
    // would rank a one-letter name ("Z") as near.
    auto sameIgnoringCase = [&](const std::string& c) {
        return std::equal(word.begin(), word.end(), c.begin(), c.end(), [](char a, char b) {
            return std::tolower(static_cast<unsigned char>(a)) ==
                   std::tolower(static_cast<unsigned char>(b));
        });
    };
    for (const std::string& c : candidates)
        if (sameIgnoringCase(c)) return c;
    std::string best;
    std::size_t bestDistance = std::max<std::size_t>(2, word.size() / 3) + 1;
    for (const std::string& c : candidates) {
        const std::size_t d = editDistance(word, c);
        if (d < bestDistance) {
            bestDistance = d;
            best = c;
        }
    }
    return best;
}

namespace {

using detail::joinNames;
using detail::TableReader;

// ---- Sections --------------------------------------------------------------------------------

void readImage(TableReader& t, ImageDesc& image) {
    image.width = t.integer("width", image.width, 1, 65535);
    image.height = t.integer("height", image.height, 1, 65535);
    image.samples = t.integer("samples", image.samples, 1, 4096);
    image.minSamples = t.integer("min_samples", image.minSamples, 0, 4096);
    if (const toml::node* n = t.node("min_samples"); n && image.minSamples > image.samples)
        t.fail(
            *n, "min_samples",
            "is more than samples (" + std::to_string(image.samples) + "), the most a pixel gets");
    // `samples` alone asks for that many in every pixel; without it a pixel takes what adaptive
    // sampling gives it, up to the default (ImageDesc).
    if (t.node("samples") && !t.node("noise_threshold")) image.noiseThreshold = 0;
    image.noiseThreshold = t.numberWhere(
        "noise_threshold", image.noiseThreshold, [](double v) { return v >= 0 && v <= 1; },
        "must be in [0, 1]; 0 turns adaptive sampling off");
    // Every seed TOML can write: any integer >= 0.
    image.seed = uint64_t(t.integer64("seed", 0, 0, std::numeric_limits<int64_t>::max()));
    if (const toml::node* n = t.get("crop")) {
        const std::vector<double> c = t.numbers(*n, "crop", 4);
        const bool whole = std::all_of(c.begin(), c.end(), [](double v) {
            return v == std::floor(v) && std::abs(v) <= 65535;
        });
        if (!whole) t.fail(*n, "crop", "expected four whole pixel numbers [x0, y0, x1, y1]");
        const std::array<int, 4> box{int(c[0]), int(c[1]), int(c[2]), int(c[3])};
        if (box[0] < 0 || box[1] < 0 || box[2] > image.width || box[3] > image.height ||
            box[0] >= box[2] || box[1] >= box[3])
            t.fail(*n, "crop",
                   "must be [x0, y0, x1, y1] with 0 <= x0 < x1 <= width and 0 <= y0 < y1 <= "
                   "height (" +
                       std::to_string(image.width) + "x" + std::to_string(image.height) + ")");
        image.crop = box;
    }
    t.finish();
}

void readCamera(TableReader& t, CameraDesc& camera) {
    camera.projection =
        Projection(t.choice("projection", int(camera.projection), {"perspective", "orthographic"}));
    camera.position = t.point("position", camera.position);
    camera.lookAt = t.point("look_at", camera.lookAt);
    camera.up = t.direction("up", camera.up);
    if (const toml::node* n = t.get("orientation")) {
        const Quaternion<double> q = t.quaternion(*n, "orientation");
        if (!(norm(q) > 0)) t.fail(*n, "orientation", "must be a non-zero quaternion");
        camera.orientation = normalize(q);
        if (t.node("look_at"))
            t.fail(*n, "orientation", "give either orientation or look_at, not both");
    }
    camera.fov = t.numberWhere(
        "fov", camera.fov, [](double v) { return v > 0 && v < 180; },
        "must be in (0, 180) degrees");
    camera.height = t.positive("height", camera.height);
    camera.aperture = t.positive("aperture", camera.aperture, true);
    camera.focusDistance = t.positive("focus_distance", camera.focusDistance, true);
    if (!camera.orientation) {
        const Vec3<double> forward = camera.lookAt - camera.position;
        if (!(length(forward) > 0)) {
            const toml::node* n = t.node("look_at") ? t.node("look_at") : t.node("position");
            if (n)
                t.fail(*n, n == t.node("look_at") ? "look_at" : "position",
                       "look_at equals position: the view direction is zero");
            t.failTable("look_at equals position: the view direction is zero");
        }
        if (length(cross(normalize(forward), normalize(camera.up))) < 1e-6) {
            if (const toml::node* n = t.node("up"))
                t.fail(*n, "up", "up is parallel to the view direction; pick another up vector");
            t.failTable("up is parallel to the view direction; set camera.up");
        }
    }
    t.finish();
}

const std::vector<std::string>& paletteNames() {
    static const std::vector<std::string> names{"cosine", "fire", "ice", "viridis"};
    return names;
}

// `fractal` materials colour by orbit trap or iteration through a palette; the others may be
// mirrors or checkered.
void readMaterial(TableReader& t, MaterialDesc& m, bool fractal) {
    m.color = t.color("color", m.color);
    m.specular = t.positive("specular", m.specular, true);
    m.shininess = t.positive("shininess", m.shininess);
    if (fractal) {
        m.coloring =
            Coloring(t.choice("coloring", int(m.coloring), {"flat", "trap", "iterations"}));
        if (const toml::node* n = t.node("palette"); n && n->is_array()) {
            t.get("palette");
            const toml::array& stops = *n->as_array();
            if (stops.size() < 2)
                t.fail(*n, "palette", "a custom palette needs at least two [r, g, b] stops");
            m.palette.name = "custom";
            for (const toml::node& stop : stops) {
                const std::vector<double> c = t.numbers(stop, "palette", 3);
                if (c[0] < 0 || c[1] < 0 || c[2] < 0)
                    t.fail(stop, "palette", "colour components must be >= 0");
                m.palette.stops.push_back({c[0], c[1], c[2]});
            }
        } else {
            m.palette.name = paletteNames()[t.choice("palette", 0, paletteNames())];
        }
    } else {
        m.reflectivity = t.numberWhere(
            "reflectivity", m.reflectivity, [](double v) { return v >= 0 && v <= 1; },
            "must be in [0, 1]");
        if (t.node("checker"))
            m.checkerColor = t.color("checker", {0, 0, 0});
        else
            t.get("checker");
        m.checkerSize = t.positive("checker_size", m.checkerSize);
    }
    t.finish();
}

// translate, then a rotation as a quaternion or as axis and degrees, and a uniform scale.
void readTransformKeys(TableReader& t, Transform& transform) {
    transform.translate = t.point("translate", transform.translate);
    const toml::node* quaternion = t.get("rotation");
    const toml::node* axis = t.get("axis");
    const toml::node* degrees = t.get("degrees");
    if (quaternion && (axis || degrees))
        t.fail(*quaternion, "rotation", "give rotation, or axis and degrees, not both");
    if (quaternion) {
        const Quaternion<double> q = t.quaternion(*quaternion, "rotation");
        if (!(norm(q) > 0)) t.fail(*quaternion, "rotation", "must be a non-zero quaternion");
        transform.rotation = normalize(q);
    } else if (axis || degrees) {
        if (!axis) t.fail(*degrees, "degrees", "needs an axis = [x, y, z]");
        const Vec3<double> a = t.direction("axis", {0, 1, 0});
        const double angle = t.number("degrees", 0) * std::numbers::pi / 180;
        transform.rotation = fromAxisAngle(normalize(a), angle);
    }
    transform.scale = t.positive("scale", transform.scale);
}

void readFractal(TableReader& t, FractalDesc& f, bool asObject);

const std::vector<std::string>& objectTypeNames() {
    static const std::vector<std::string> names{"plane", "sphere", "box", "mesh", "fractal"};
    return names;
}

// `name`: what the Cryptomatte manifest calls the object. Any non-empty text; names may repeat
// (objects of one name share a matte, as the specification intends).
std::string readName(TableReader& t, const std::string& fallback) {
    const std::string name = t.string("name", fallback);
    if (name.empty()) t.fail(*t.node("name"), "name", "must not be empty");
    if (name.size() > 256) t.fail(*t.node("name"), "name", "is longer than 256 characters");
    return name;
}

// The mesh file an [[object]]'s path names: relative to the scene file (or the access's folder),
// so scenes and their meshes move together.
std::filesystem::path meshFile(const std::string& path, const std::string& sceneFile,
                               const MeshAccess& access) {
    std::filesystem::path file(path);
    if (file.is_relative())
        file = (access.folder.empty() ? std::filesystem::path(sceneFile).parent_path()
                                      : std::filesystem::path(access.folder)) /
               file;
    return file;
}

// Whether `file`, links followed, lies inside `folder`. weakly_canonical, so that a missing file
// inside the folder is a missing file, and one outside is outside, alike.
bool insideFolder(const std::filesystem::path& file, const std::string& folder) {
    std::error_code error;
    const std::filesystem::path root = std::filesystem::weakly_canonical(
        folder.empty() ? std::filesystem::path(".") : std::filesystem::path(folder), error);
    if (error) return false;
    const std::filesystem::path resolved = std::filesystem::weakly_canonical(file, error);
    if (error) return false;
    const std::filesystem::path relative = resolved.lexically_relative(root);
    return !relative.empty() && *relative.begin() != "..";
}

// `defaultName`: what the object is called without a `name` key ("sphere2").
void readObject(TableReader& t, ObjectDesc& o, const std::string& sceneFile,
                const MeshAccess& access, const std::string& defaultName) {
    o.type = ObjectType(t.choice("type", -1, objectTypeNames()));
    if (int(o.type) < 0)
        t.failTable("every [[object]] needs a type: plane, sphere, box, mesh or fractal");
    o.name = readName(t, defaultName);
    if (o.type == ObjectType::Fractal) {
        auto fractal = std::make_shared<FractalDesc>();
        fractal->name = o.name;
        readFractal(t, *fractal, true);
        o.fractal = std::move(fractal);
        return;
    }
    readTransformKeys(t, o.transform);
    const char* centreKey = o.type == ObjectType::Plane ? "point" : "center";
    o.point = t.point(centreKey, o.point);
    switch (o.type) {
        case ObjectType::Fractal:
            break;  // read above
        case ObjectType::Plane:
            o.normal = t.direction("normal", o.normal);
            o.size = t.positive("size", o.size, true);
            break;
        case ObjectType::Sphere:
            o.radius = t.positive("radius", o.radius);
            break;
        case ObjectType::Box:
            o.extent = t.vec3("size", o.extent);
            if (const toml::node* n = t.node("size");
                n && !(o.extent.x > 0 && o.extent.y > 0 && o.extent.z > 0))
                t.fail(*n, "size", "edge lengths must be > 0");
            break;
        case ObjectType::Mesh: {
            const toml::node* n = t.get("path");
            if (!n) t.failTable("a mesh needs path = \"file.obj\" (or .ply)");
            o.path = t.path("path", "");
            if (o.path.empty())
                t.fail(*n, "path", "is empty: name the mesh file, e.g. \"bunny.obj\"");
            const std::filesystem::path file = meshFile(o.path, sceneFile, access);
            if (access.confined && !insideFolder(file, access.folder))
                t.fail(*n, "path", "a mesh must lie inside the scene's folder");
            try {
                o.mesh = std::make_shared<const TriangleMesh>(loadMesh(file.string()));
            } catch (const MeshError& e) {
                t.fail(*n, "path", std::string("cannot use the mesh: ") + e.what());
            }
            if (o.mesh->triangles.empty())
                t.fail(*n, "path", "the mesh " + file.string() + " has no faces");
            break;
        }
    }
    if (auto material = t.table("material")) readMaterial(*material, o.material, false);
    t.finish();
}

// [fractal], or an [[object]] of type "fractal", whose transform keys are the object's own.
void readFractal(TableReader& t, FractalDesc& f, bool asObject) {
    if (!asObject) f.name = readName(t, f.name);
    FractalParams<double>& p = f.params;
    p.formula = FractalFormula(t.choice("formula", int(p.formula), {"julia", "mandelbrot"}));
    // The renderer marches in float: a power beyond float's range would pass here and fail
    // later, unlocated. 1e6 is far beyond any useful set, and well inside float.
    p.power = t.numberWhere(
        "power", p.power, [](double v) { return v >= 2 && v <= 1e6; },
        "must be a real in [2, 1e6]");
    p.c = t.quaternion("c", p.c);
    p.z0 = t.quaternion("z0", p.z0);
    p.maxIterations = t.integer("max_iterations", p.maxIterations, 1, 100000);
    p.bailout = t.numberWhere(
        "bailout", p.bailout, [](double v) { return v > 1 && v <= 1e6; }, "must be in (1, 1e6]");
    p.derivative =
        DerivativeMode(t.choice("derivative", int(p.derivative), {"quaternion", "scalar"}));
    f.detail = t.positive("detail", f.detail);
    if (auto slice = t.table("slice")) {
        p.slice.origin = slice->quaternion("origin", p.slice.origin);
        if (const toml::node* n = slice->get("basis")) {
            const toml::array* rows = n->as_array();
            if (!rows || rows->size() != 3)
                slice->fail(*n, "basis", "expected three quaternions [[w,x,y,z], [..], [..]]");
            for (int i = 0; i < 3; ++i)
                p.slice.basis[i] = slice->quaternion(*rows->get(i), "basis");
            try {
                (void)orthonormalized(p.slice);
            } catch (const MathError& e) {
                slice->fail(*n, "basis", std::string(e.what()) + ": cannot orthonormalise");
            }
        }
        slice->finish();
    }
    if (auto rotation = t.table("rotation_4d")) {
        const bool byPlane = rotation->node("plane") || rotation->node("degrees");
        const bool byPair = rotation->node("left") || rotation->node("right");
        if (byPlane && byPair) rotation->failTable("give plane/degrees or left/right, not both");
        const int plane =
            rotation->choice("plane", int(Plane4::XW), {"xy", "xz", "xw", "yz", "yw", "zw"});
        const double degrees = rotation->number("degrees", 0);
        p.rotation = Rotation4<double>::inPlane(Plane4(plane), degrees * std::numbers::pi / 180);
        if (byPair) {
            for (const char* side : {"left", "right"}) {
                const toml::node* n = rotation->get(side);
                if (!n) continue;
                const Quaternion<double> q = rotation->quaternion(*n, side);
                if (!(norm(q) > 0)) rotation->fail(*n, side, "must be a non-zero quaternion");
                (std::string(side) == "left" ? p.rotation.left : p.rotation.right) = normalize(q);
            }
        }
        rotation->finish();
    }
    if (auto material = t.table("material")) readMaterial(*material, f.material, true);
    if (asObject) {
        readTransformKeys(t, f.transform);
    } else if (auto transform = t.table("transform")) {
        readTransformKeys(*transform, f.transform);
        transform->finish();
    }
    t.finish();
    if (p.formula == FractalFormula::Mandelbrot && !(norm(p.z0) <= p.bailout)) {
        const toml::node* n = t.node("z0");
        if (n) t.fail(*n, "z0", "lies outside the bailout: every point would escape");
    }
}

void readLight(TableReader& t, LightDesc& light) {
    light.type = LightType(t.choice("type", int(light.type), {"directional", "point"}));
    light.direction = t.direction("direction", light.direction);
    light.position = t.point("position", light.position);
    light.color = t.color("color", light.color);
    light.intensity = t.positive("intensity", light.intensity, true);
    light.shadows = t.boolean("shadows", light.shadows);
    if (light.type == LightType::Point) {
        light.radius = t.positive("radius", light.radius, true);
    } else {
        light.angle = t.numberWhere(
            "angle", light.angle, [](double v) { return v >= 0 && v < 90; },
            "must be in [0, 90) degrees");
    }
    for (const char* wrongKind : {"radius", "angle"})
        if (const toml::node* n = t.get(wrongKind))
            if ((light.type == LightType::Point) == (std::string(wrongKind) == "angle"))
                t.fail(*n, wrongKind,
                       light.type == LightType::Point
                           ? "a point light's size is its radius"
                           : "a directional light's size is its angle, in degrees");
    light.samples = t.integer("samples", light.samples, 1, 1024);
    t.finish();
}

void readBackground(TableReader& t, BackgroundDesc& b) {
    if (t.node("color") && (t.node("top") || t.node("bottom")))
        t.failTable("give color, or top and bottom, not both");
    const Vec3<double> color = t.color("color", b.top);
    b.top = t.color("top", color);
    b.bottom = t.color("bottom", t.node("top") && !t.node("bottom") ? b.top : color);
    b.transparent = t.boolean("transparent", b.transparent);
    t.finish();
}

void readRender(TableReader& t, RenderDesc& r) {
    r.maxSteps = t.integer("max_steps", r.maxSteps, 1, 100000);
    r.fogDensity = t.positive("fog", r.fogDensity, true);
    r.glowColor = t.color("glow", r.glowColor);
    r.glowWidth = t.positive("glow_width", r.glowWidth);
    r.ambient = t.positive("ambient", r.ambient, true);
    r.exposure = t.positive("exposure", r.exposure);
    r.filmic = t.choice("tonemap", 0, {"clamp", "filmic"}) == 1;
    r.aoSamples = t.integer("ao_samples", r.aoSamples, 0, 1024);
    r.aoRadius = t.positive("ao_radius", r.aoRadius);
    t.finish();
}

void readOutput(TableReader& t, OutputDesc& o) {
    o.path = t.path("path", o.path);
    if (o.path.empty()) t.failTable("output.path must not be empty");
    static const std::vector<std::string> compressions{
        "zip",   "zip:1", "zip:2", "zip:3", "zip:4", "zip:5", "zip:6", "zip:7",
        "zip:8", "zip:9", "zips",  "piz",   "rle",   "none",  "dwaa",  "dwab"};
    o.compression = compressions[t.choice("compression", 0, compressions)];
    o.cryptomatteLevels = t.integerWhere(
        "cryptomatte_levels", o.cryptomatteLevels, 2, 16, [](int v) { return v % 2 == 0; },
        "must be even: each layer holds two ranks");
    o.bitDepth = t.integerWhere(
        "bit_depth", o.bitDepth, 8, 16, [](int v) { return v == 8 || v == 16; }, "must be 8 or 16");
    if (const toml::node* n = t.get("aovs")) {
        const toml::array* a = n->as_array();
        if (!a) t.fail(*n, "aovs", "expected an array of names: " + joinNames(knownAovs()));
        for (const toml::node& e : *a) {
            if (!e.is_string()) t.fail(e, "aovs", "expected a name: " + joinNames(knownAovs()));
            const std::string name = e.as_string()->get();
            if (std::find(knownAovs().begin(), knownAovs().end(), name) == knownAovs().end()) {
                const std::string guess = closestMatch(name, knownAovs());
                t.fail(e, "aovs",
                       "unknown AOV '" + name + "'; known: " + joinNames(knownAovs()) +
                           (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
            }
            if (std::find(o.aovs.begin(), o.aovs.end(), name) == o.aovs.end())
                o.aovs.push_back(name);
        }
    }
    t.finish();
}

// ---- Overrides -------------------------------------------------------------------------------

// `--set light.3.intensity=2` may create [[light]] tables up to index 3, beside those the file
// has or without any; no further than 64.
constexpr std::size_t kMaxCreatedElements = 64;

void applyOverride(toml::table& root, const Override& o) {
    const std::string origin = o.origin.empty() ? "--set " + o.assignment : o.origin;
    const std::size_t equals = o.assignment.find('=');
    if (equals == std::string::npos || equals == 0)
        throw SceneError(origin, 1, 1, "", "expected key.path=value");
    const std::string path = o.assignment.substr(0, equals);
    toml::table parsed;
    try {
        parsed = toml::parse("value = " + o.assignment.substr(equals + 1), origin);
    } catch (const toml::parse_error& e) {
        throw SceneError(origin, 1, int(e.source().begin.column) - 8, path,
                         "the value is not valid TOML: " + std::string(e.description()));
    }
    std::vector<std::string> parts;
    std::stringstream stream(path);
    for (std::string part; std::getline(stream, part, '.');) parts.push_back(part);
    toml::node* where = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        if (toml::table* t = where->as_table()) {
            const bool nextIsIndex =
                parts[i + 1].find_first_not_of("0123456789") == std::string::npos;
            if (!t->contains(parts[i])) {
                if (nextIsIndex) {  // light.0.x with no [[light]] yet: the default light, made
                                    // explicit. A handful at most: the index is user input.
                    const std::string& digits = parts[i + 1];
                    const std::size_t index =
                        digits.size() <= 3 ? std::strtoul(digits.c_str(), nullptr, 10) : 1000;
                    if (index >= kMaxCreatedElements)
                        throw SceneError(origin, 1, 1, path,
                                         "no element " + digits + " of '" + parts[i] + "' here");
                    toml::array tables;
                    for (std::size_t k = 0; k <= index; ++k) tables.push_back(toml::table{});
                    t->insert(parts[i], std::move(tables));
                } else {
                    t->insert(parts[i], toml::table{});
                }
            }
            where = t->get(parts[i]);
        } else if (toml::array* a = where->as_array()) {
            // light.0.intensity: an element of an array of tables. One past the file's last
            // creates tables up to it, as for an array the file does not have, and no further.
            const bool digits = !parts[i].empty() && parts[i].size() <= 3 &&
                                parts[i].find_first_not_of("0123456789") == std::string::npos;
            const std::size_t index = digits ? std::strtoul(parts[i].c_str(), nullptr, 10) : 1000;
            if (index >= a->size() && index < kMaxCreatedElements && a->is_array_of_tables())
                while (a->size() <= index) a->push_back(toml::table{});
            if (index >= a->size())
                throw SceneError(origin, 1, 1, path, "no element " + parts[i] + " here");
            where = a->get(index);
        } else {
            throw SceneError(origin, 1, 1, path, "'" + parts[i] + "' is not a table");
        }
    }
    toml::table* parent = where->as_table();
    if (!parent) throw SceneError(origin, 1, 1, path, "the parent of the key is not a table");
    parent->insert_or_assign(parts.back(), *parsed.get("value"));
}

// The scene as rendered: the file's tables with every override applied, in toml++'s form,
// without [animation] and [sweep] (an item's values are among the overrides), and with mesh paths
// made absolute, so that the text renders the same image from wherever it is read.
std::string renderedText(toml::table root, const std::string& sceneFile, const MeshAccess& access) {
    root.erase("animation");
    root.erase("sweep");
    if (toml::array* objects = root["object"].as_array())
        for (toml::node& node : *objects) {
            toml::table* object = node.as_table();
            if (!object || (*object)["type"].value_or(std::string()) != "mesh") continue;
            auto path = (*object)["path"].value<std::string>();
            if (!path || path->empty()) continue;  // readObject says what is wrong with it
            std::error_code error;
            const std::filesystem::path file =
                std::filesystem::absolute(meshFile(*path, sceneFile, access), error);
            if (!error) object->insert_or_assign("path", file.lexically_normal().string());
        }
    std::ostringstream text;
    text << toml::toml_formatter(root) << "\n";
    return text.str();
}

}  // namespace

// ---- Entry points ----------------------------------------------------------------------------

Scene parseScene(const std::string& text, const std::string& name,
                 const std::vector<Override>& overrides, const MeshAccess& meshes) {
    toml::table root;
    try {
        root = toml::parse(text, name);
    } catch (const toml::parse_error& e) {
        throw SceneError(name, int(e.source().begin.line), int(e.source().begin.column), "",
                         std::string(e.description()));
    }
    // An empty file is almost always a mistake (a truncated copy, the wrong path): say so, rather
    // than render the defaults. `[image]` alone is the way to ask for them.
    const bool onlyFlags = std::all_of(overrides.begin(), overrides.end(),
                                       [](const Override& o) { return !o.origin.empty(); });
    if (root.empty() && onlyFlags)
        throw SceneError(name, 1, 1, "",
                         "the scene file is empty: give at least one table, e.g. [image] for the "
                         "defaults (docs/scene-format.md)");
    for (const Override& o : overrides) applyOverride(root, o);

    Scene scene;
    scene.sourcePath = name;
    scene.renderedText = renderedText(root, name, meshes);
    std::map<std::string, std::string> flagOrigins;
    for (const Override& o : overrides)
        if (!o.origin.empty())
            flagOrigins[o.assignment.substr(0, o.assignment.find('='))] = o.origin;
    TableReader top(root, "", name, &flagOrigins);
    if (auto t = top.table("image")) readImage(*t, scene.image);
    if (auto t = top.table("camera")) readCamera(*t, scene.camera);
    if (auto t = top.table("fractal")) readFractal(*t, scene.fractal, false);
    if (const toml::node* lights = top.get("light")) {
        const toml::array* a = lights->as_array();
        if (!a || !a->is_array_of_tables()) top.fail(*lights, "light", "expected [[light]] tables");
        for (std::size_t i = 0; i < a->size(); ++i) {
            TableReader t(*a->get(i)->as_table(), "light." + std::to_string(i), name, &flagOrigins);
            LightDesc light;
            readLight(t, light);
            scene.lights.push_back(light);
        }
    } else {
        scene.lights.push_back(LightDesc{});
    }
    if (const toml::node* objects = top.get("object")) {
        const toml::array* a = objects->as_array();
        if (!a || !a->is_array_of_tables())
            top.fail(*objects, "object", "expected [[object]] tables");
        std::map<std::string, int> ofType{{"fractal", 1}};  // [fractal] is the first
        for (std::size_t i = 0; i < a->size(); ++i) {
            const toml::table& table = *a->get(i)->as_table();
            TableReader t(table, "object." + std::to_string(i), name, &flagOrigins);
            const std::string type = table["type"].value_or(std::string("object"));
            ObjectDesc object;
            readObject(t, object, name, meshes, type + std::to_string(++ofType[type]));
            scene.objects.push_back(std::move(object));
        }
    }
    if (auto t = top.table("background")) readBackground(*t, scene.background);
    if (auto t = top.table("render")) readRender(*t, scene.render);
    if (auto t = top.table("output")) readOutput(*t, scene.output);
    // [animation] and [sweep] belong to the sequence reader (sequence_loader.h); a still of an
    // animated file is its keys' static values.
    top.get("animation");
    top.get("sweep");
    top.finish();
    return scene;
}

std::string sceneAsJson(const std::string& text, const std::string& name) {
    try {
        const toml::table root = toml::parse(text, name);
        std::ostringstream json;
        json << toml::json_formatter(root);
        return json.str();
    } catch (const toml::parse_error& e) {
        throw SceneError(name, int(e.source().begin.line), int(e.source().begin.column), "",
                         std::string(e.description()));
    }
}

std::string tomlString(const std::string& text) {
    std::ostringstream out;
    out << toml::value<std::string>(text);
    return out.str();
}

std::string readSceneText(const std::string& path) {
    if (const std::string why = util::whyNotARegularFile(path); !why.empty())
        throw std::runtime_error("cannot read scene file " + path + ": " + why);
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error("cannot read scene file " + path);
    std::stringstream text;
    text << in.rdbuf();
    if (in.bad()) throw std::runtime_error("cannot read scene file " + path);
    return text.str();
}

Scene loadScene(const std::string& path, const std::vector<Override>& overrides) {
    return parseScene(readSceneText(path), path, overrides);
}

}  // namespace qjulia::scene
