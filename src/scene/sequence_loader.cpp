// src/scene/sequence_loader.cpp: [animation] tracks and [sweep] axes. docs/scene-format.md
// documents both.
#include "src/scene/sequence_loader.h"

#include <fmt/format.h>
#include <qjulia/rotation.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "src/scene/table_reader.h"

namespace qjulia::scene {

using detail::joinNames;
using detail::TableReader;

const std::vector<std::string>& orientationKeys() {
    static const std::vector<std::string> keys{"camera.orientation", "fractal.rotation_4d.left",
                                               "fractal.rotation_4d.right"};
    return keys;
}

namespace {

constexpr int kMaxItems = 1000000;

bool isOrientationKey(const std::string& key) {
    const auto& keys = orientationKeys();
    return std::find(keys.begin(), keys.end(), key) != keys.end();
}

SourceLocation locate(const toml::node& node, const std::string& file) {
    const toml::source_region& r = node.source();
    return {r.path && !r.path->empty() ? *r.path : file, std::max(1, int(r.begin.line)),
            std::max(1, int(r.begin.column))};
}

// ---- Vector keys and their components --------------------------------------------------------

std::vector<double> asVector(const Vec3<double>& v) { return {v.x, v.y, v.z}; }
std::vector<double> asVector(const Quaternion<double>& q) { return {q.w, q.x, q.y, q.z}; }

// The value of a vector-valued scene key in `scene`, or nothing for a key that is not one.
std::optional<std::vector<double>> vectorValue(const Scene& scene, const std::string& key) {
    const CameraDesc& camera = scene.camera;
    const FractalParams<double>& fractal = scene.fractal.params;
    if (key == "camera.position") return asVector(camera.position);
    if (key == "camera.look_at") return asVector(camera.lookAt);
    if (key == "camera.up") return asVector(camera.up);
    if (key == "camera.orientation")
        return asVector(camera.orientation
                            ? *camera.orientation
                            : lookRotation(camera.lookAt - camera.position, camera.up));
    if (key == "fractal.c") return asVector(fractal.c);
    if (key == "fractal.z0") return asVector(fractal.z0);
    if (key == "fractal.slice.origin") return asVector(fractal.slice.origin);
    if (key == "fractal.rotation_4d.left") return asVector(fractal.rotation.left);
    if (key == "fractal.rotation_4d.right") return asVector(fractal.rotation.right);
    if (key == "fractal.material.color") return asVector(scene.fractal.material.color);
    if (key == "background.color" || key == "background.top") return asVector(scene.background.top);
    if (key == "background.bottom") return asVector(scene.background.bottom);
    if (key.rfind("light.", 0) == 0) {
        const std::size_t dot = key.find('.', 6);
        if (dot == std::string::npos) return std::nullopt;
        const std::string index = key.substr(6, dot - 6);
        if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos)
            return std::nullopt;
        const std::size_t i = std::stoul(index);
        if (i >= scene.lights.size()) return std::nullopt;
        const std::string field = key.substr(dot + 1);
        if (field == "direction") return asVector(scene.lights[i].direction);
        if (field == "position") return asVector(scene.lights[i].position);
        if (field == "color") return asVector(scene.lights[i].color);
    }
    return std::nullopt;
}

// The index of component `name` (x, y, z; w, x, y, z for quaternions; r, g, b for colours; or a
// digit) in a vector key of `size` numbers, or -1.
int componentIndex(const std::string& vectorKey, const std::string& name, std::size_t size) {
    static const std::vector<std::string> quaternionNames{"w", "x", "y", "z"};
    static const std::vector<std::string> vectorNames{"x", "y", "z"};
    static const std::vector<std::string> colorNames{"r", "g", "b"};
    const bool isColor =
        vectorKey.ends_with("color") || vectorKey.ends_with("top") || vectorKey.ends_with("bottom");
    const auto& names = size == 4 ? quaternionNames : (isColor ? colorNames : vectorNames);
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) return int(it - names.begin());
    if (name.size() == 1 && name[0] >= '0' && std::size_t(name[0] - '0') < size)
        return name[0] - '0';
    return -1;
}

// "fractal.c.x" -> ("fractal.c", 1) when fractal.c is a vector key.
std::optional<std::pair<std::string, int>> splitComponent(
    const std::map<std::string, std::vector<double>>& vectors, const std::string& key) {
    const std::size_t dot = key.rfind('.');
    if (dot == std::string::npos) return std::nullopt;
    const std::string vector = key.substr(0, dot);
    const auto it = vectors.find(vector);
    if (it == vectors.end()) return std::nullopt;
    const int index = componentIndex(vector, key.substr(dot + 1), it->second.size());
    if (index < 0) return std::nullopt;
    return std::make_pair(vector, index);
}

// Keys the reader wants as integers: interpolated values are rounded for them.
bool isIntegerKey(const std::string& key) {
    static const std::vector<std::string> keys{
        "image.width", "image.height",           "image.samples",
        "image.seed",  "fractal.max_iterations", "render.max_steps"};
    return std::find(keys.begin(), keys.end(), key) != keys.end();
}

std::string tomlNumber(double v) {
    if (v == std::round(v) && std::abs(v) < 9e15) return fmt::format("{}", int64_t(v));
    return fmt::format("{:.17g}", v);
}

std::string tomlValue(const std::string& key, const std::vector<double>& value) {
    if (value.size() == 1) return tomlNumber(isIntegerKey(key) ? std::round(value[0]) : value[0]);
    std::vector<std::string> parts;
    for (double v : value) parts.push_back(tomlNumber(v));
    return fmt::format("[{}]", fmt::join(parts, ", "));
}

// ---- Values in the file ----------------------------------------------------------------------

// A number, or an array of numbers.
std::vector<double> readValue(TableReader& t, const toml::node& node, const std::string& key) {
    if (node.is_array()) {
        const toml::array& a = *node.as_array();
        if (a.size() != 3 && a.size() != 4)
            t.fail(node, key, "expected a number, or an array of 3 or 4 numbers");
        return t.numbers(node, key, a.size());
    }
    if (!node.is_number()) t.fail(node, key, "expected a number, or an array of 3 or 4 numbers");
    const double v =
        node.is_integer() ? double(node.as_integer()->get()) : node.as_floating_point()->get();
    if (!std::isfinite(v)) t.fail(node, key, "must be a finite number (not NaN or infinity)");
    return {v};
}

// ---- [animation] -----------------------------------------------------------------------------

void readTrack(TableReader& t, const std::string& file, Sequence& sequence) {
    AnimatedTrack animated;
    Track& track = animated.track;
    const toml::node* keyNode = t.get("key");
    if (!keyNode) t.failTable("a track needs key = \"scene.key.path\"");
    track.key = t.string("key", "");
    if (track.key.empty()) t.fail(*keyNode, "key", "must name a scene key, e.g. \"fractal.c\"");
    animated.where = locate(*keyNode, file);
    for (const AnimatedTrack& other : sequence.tracks)
        if (other.track.key == track.key)
            t.fail(*keyNode, "key",
                   fmt::format("'{}' already has a track (line {})", track.key, other.where.line));

    const bool orientation = isOrientationKey(track.key);
    const int defaultMode = int(orientation ? Interpolation::Slerp : Interpolation::Linear);
    track.mode = Interpolation(t.choice("interpolation", defaultMode, interpolationNames()));
    if (const toml::node* n = t.node("interpolation")) {
        if (orientation && track.mode != Interpolation::Slerp && track.mode != Interpolation::Step)
            t.fail(*n, "interpolation",
                   "'" + track.key + "' is an orientation: use slerp (squad over 3+ keys) or step");
        if (!orientation && track.mode == Interpolation::Slerp)
            t.fail(*n, "interpolation",
                   "slerp is for the orientation keys (" + joinNames(orientationKeys()) + ")");
    }

    const toml::node* keysNode = t.get("keys");
    if (!keysNode) t.failTable("a track needs keys = [{ frame = 0, value = ... }, ...]");
    const toml::array* keys = keysNode->as_array();
    if (!keys || keys->empty() || !keys->is_array_of_tables())
        t.fail(*keysNode, "keys",
               "expected [{ frame = N, value = ... }, ...] with at least one key");
    for (const toml::node& entry : *keys) {
        TableReader k(*entry.as_table(), t.qualified("keys"), file);
        const toml::node* frameNode = k.node("frame");
        const toml::node* valueNode = k.get("value");
        if (!frameNode || !valueNode) k.failTable("a key needs frame and value");
        Keyframe key;
        key.frame = k.number("frame", 0);
        key.value = readValue(k, *valueNode, "value");
        k.finish();
        if (!track.keys.empty() && !(key.frame > track.keys.back().frame))
            k.fail(*frameNode, "frame", "key frames must increase along the track");
        if (!track.keys.empty() && key.value.size() != track.keys.front().value.size())
            k.fail(*valueNode, "value", "every key of a track needs a value of the same size");
        if (orientation && key.value.size() != 4)
            k.fail(*valueNode, "value", "an orientation is a quaternion [w, x, y, z]");
        if (orientation) {
            const double n = std::sqrt(key.value[0] * key.value[0] + key.value[1] * key.value[1] +
                                       key.value[2] * key.value[2] + key.value[3] * key.value[3]);
            if (!(n > 0)) k.fail(*valueNode, "value", "must be a non-zero quaternion");
        }
        track.keys.push_back(std::move(key));
    }
    t.finish();
    sequence.tracks.push_back(std::move(animated));
}

void readAnimation(TableReader& t, const std::string& file, Sequence& sequence) {
    sequence.frames = t.integer("frames", sequence.frames, 1, kMaxItems);
    sequence.fps = t.positive("fps", sequence.fps);
    if (const toml::node* tracks = t.get("track")) {
        const toml::array* a = tracks->as_array();
        if (!a || !a->is_array_of_tables())
            t.fail(*tracks, "track", "expected [[animation.track]] tables");
        for (std::size_t i = 0; i < a->size(); ++i) {
            TableReader track(*a->get(i)->as_table(), t.qualified("track." + std::to_string(i)),
                              file);
            readTrack(track, file, sequence);
        }
    }
    t.finish();
}

// ---- [sweep] ---------------------------------------------------------------------------------

void readAxis(TableReader& parent, const toml::node& node, const std::string& key,
              const std::string& file, Sequence& sequence) {
    SweepAxis axis;
    axis.key = key;
    axis.where = locate(node, file);
    if (const toml::table* range = node.as_table()) {
        TableReader r(*range, "sweep." + key, file);
        const toml::node* countNode = r.node("count");
        if (!r.node("from") || !r.node("to") || !countNode)
            r.failTable("a range needs from, to and count");
        const double from = r.number("from", 0), to = r.number("to", 0);
        const int count = r.integer("count", 1, 1, kMaxItems);
        r.finish();
        for (int i = 0; i < count; ++i)
            axis.values.push_back({count == 1 ? from : from + (to - from) * i / (count - 1)});
    } else {
        const toml::array& list = *node.as_array();
        if (list.empty()) parent.fail(node, key, "a sweep list needs at least one value");
        for (const toml::node& v : list) axis.values.push_back(readValue(parent, v, key));
        for (const auto& v : axis.values)
            if (v.size() != axis.values.front().size())
                parent.fail(node, key, "every value of a sweep list needs the same size");
    }
    sequence.axes.push_back(std::move(axis));
}

// Dotted keys (fractal.c.x = ...) arrive as nested tables: walk down to the leaves, which are
// lists of values or { from, to, count } ranges.
void readSweepTree(TableReader& t, const toml::table& table, const std::string& prefix,
                   const std::string& file, Sequence& sequence) {
    for (auto&& [name, node] : table) {
        const std::string key =
            prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
        if (prefix.empty() && name.str() == "mode") continue;
        const toml::table* sub = node.as_table();
        const bool isRange =
            sub && (sub->contains("from") || sub->contains("to") || sub->contains("count"));
        if (node.is_array() || isRange)
            readAxis(t, node, key, file, sequence);
        else if (sub)
            readSweepTree(t, *sub, key, file, sequence);
        else
            t.fail(node, key, "expected a list of values or { from = A, to = B, count = N }");
    }
}

void readSweep(TableReader& t, const std::string& file, Sequence& sequence) {
    sequence.isSweep = true;
    sequence.zip = t.choice("mode", 0, {"product", "zip"}) == 1;
    readSweepTree(t, t.raw(), "", file, sequence);
    if (sequence.axes.empty()) t.failTable("a sweep needs at least one key with a list of values");
    // In the order they are written, not toml++'s sorted order.
    std::sort(
        sequence.axes.begin(), sequence.axes.end(), [](const SweepAxis& a, const SweepAxis& b) {
            return std::tie(a.where.line, a.where.column) < std::tie(b.where.line, b.where.column);
        });
    long long total = sequence.zip ? 0 : 1;
    for (const SweepAxis& axis : sequence.axes) {
        const long long n = static_cast<long long>(axis.values.size());
        if (sequence.zip && total != 0 && n != total)
            throw SceneError(
                axis.where.file, axis.where.line, axis.where.column, axis.key,
                fmt::format("zip needs lists of one length: this has {}, the first {}", n, total));
        total = sequence.zip ? n : total * n;
        if (total > kMaxItems)
            throw SceneError(axis.where.file, axis.where.line, axis.where.column, axis.key,
                             fmt::format("the sweep has over {} variants", kMaxItems));
    }
}

// ---- Item values -----------------------------------------------------------------------------

struct ItemValue {
    std::string key;  // the key the value drives (fractal.c.x)
    std::vector<double> value;
    const SourceLocation* where;
};

std::vector<ItemValue> itemValues(const Sequence& s, int item) {
    std::vector<ItemValue> values;
    if (s.isSweep) {
        const std::vector<int> index = s.indices(item);
        for (std::size_t a = 0; a < s.axes.size(); ++a)
            values.push_back({s.axes[a].key, s.axes[a].values[index[a]], &s.axes[a].where});
    } else {
        for (const AnimatedTrack& t : s.tracks)
            values.push_back({t.track.key, evaluate(t.track, item), &t.where});
    }
    return values;
}

// The key an override sets: the vector for a component key.
std::string overriddenKey(const Sequence& s, const std::string& key) {
    const auto component = splitComponent(s.baseVectors, key);
    return component ? component->first : key;
}

}  // namespace

// ---- Sequence --------------------------------------------------------------------------------

int Sequence::count() const {
    if (!isSweep) return frames;
    if (zip) return int(axes.front().values.size());
    int n = 1;
    for (const SweepAxis& a : axes) n *= int(a.values.size());
    return n;
}

std::vector<int> Sequence::shape() const {
    if (!isSweep || zip) return {count()};
    std::vector<int> out;
    for (const SweepAxis& a : axes) out.push_back(int(a.values.size()));
    return out;
}

std::vector<int> Sequence::indices(int item) const {
    if (!isSweep) return {item};
    if (zip) return std::vector<int>(axes.size(), item);
    std::vector<int> out(axes.size());
    for (std::size_t a = axes.size(); a-- > 0;) {
        const int n = int(axes[a].values.size());
        out[a] = item % n;
        item /= n;
    }
    return out;
}

std::string Sequence::label(int item) const {
    if (!isSweep) return fmt::format("frame {}", item);
    std::vector<std::string> parts;
    const std::vector<int> index = indices(item);
    for (std::size_t a = 0; a < axes.size(); ++a) {
        const std::vector<double>& v = axes[a].values[index[a]];
        parts.push_back(v.size() == 1
                            ? fmt::format("{}={:.4g}", axes[a].key, v[0])
                            : fmt::format("{}=[{:.4g}]", axes[a].key, fmt::join(v, ", ")));
    }
    return fmt::format("{}", fmt::join(parts, " "));
}

std::vector<Override> Sequence::overridesFor(int item) const {
    std::vector<Override> out = sets;
    std::map<std::string, std::vector<double>> values;  // components gathered per vector
    std::vector<std::string> order;
    for (const ItemValue& v : itemValues(*this, item)) {
        std::string key = v.key;
        if (const auto component = splitComponent(baseVectors, v.key)) {
            key = component->first;
            if (!values.count(key)) values[key] = baseVectors.at(key);
            values[key][component->second] = v.value[0];
        } else {
            values[key] = v.value;
        }
        if (std::find(order.begin(), order.end(), key) == order.end()) order.push_back(key);
    }
    for (const std::string& key : order) out.push_back({key + "=" + tomlValue(key, values[key])});
    return out;
}

// ---- Reading ---------------------------------------------------------------------------------

Scene sceneFor(const Sequence& sequence, int item) {
    const std::vector<Override> overrides = sequence.overridesFor(item);
    try {
        return parseScene(sequence.text, sequence.path, overrides);
    } catch (const SceneError& e) {
        // An error in an animated value belongs to its track or sweep key, not to "--set".
        if (e.file().rfind("--set ", 0) != 0) throw;
        for (const ItemValue& v : itemValues(sequence, item)) {
            const std::string key = overriddenKey(sequence, v.key);
            const bool matches = e.key() == key || e.key().rfind(key + ".", 0) == 0 ||
                                 key.rfind(e.key() + ".", 0) == 0;
            if (!matches) continue;
            const std::string what = sequence.isSweep ? "sweep variant" : "animation frame";
            throw SceneError(v.where->file, v.where->line, v.where->column, v.key,
                             fmt::format("{} (at {} {}, value {})", e.message(), what, item,
                                         tomlValue(v.key, v.value)));
        }
        throw;
    }
}

Sequence parseSequence(const std::string& text, const std::string& name,
                       const std::vector<Override>& sets, int validateItems) {
    Sequence sequence;
    sequence.path = name;
    sequence.text = text;
    sequence.sets = sets;
    const Scene base = parseScene(text, name, sets);  // the file's own errors first

    toml::table root = toml::parse(text, name);  // parses: parseScene just did
    TableReader top(root, "", name);
    auto animation = top.table("animation");
    auto sweep = top.table("sweep");
    if (animation && sweep)
        sweep->failTable("give [animation] or [sweep], not both: a sweep renders stills");
    if (animation) readAnimation(*animation, name, sequence);
    if (sweep) readSweep(*sweep, name, sequence);

    // Component keys (fractal.c.x) start from the vector's unanimated value.
    std::vector<std::pair<std::string, const SourceLocation*>> keys;
    for (const AnimatedTrack& t : sequence.tracks) keys.push_back({t.track.key, &t.where});
    for (const SweepAxis& a : sequence.axes) keys.push_back({a.key, &a.where});
    for (const auto& [key, where] : keys) {
        const std::size_t dot = key.rfind('.');
        if (dot == std::string::npos) continue;
        const std::string vector = key.substr(0, dot);
        const std::optional<std::vector<double>> value = vectorValue(base, vector);
        if (!value || componentIndex(vector, key.substr(dot + 1), value->size()) < 0) continue;
        sequence.baseVectors[vector] = *value;
    }
    for (const AnimatedTrack& t : sequence.tracks)
        if (splitComponent(sequence.baseVectors, t.track.key) && t.track.keys[0].value.size() != 1)
            throw SceneError(t.where.file, t.where.line, t.where.column, t.track.key,
                             "a component takes a number per key");
    for (const SweepAxis& a : sequence.axes)
        if (splitComponent(sequence.baseVectors, a.key) && a.values[0].size() != 1)
            throw SceneError(a.where.file, a.where.line, a.where.column, a.key,
                             "a component takes a list of numbers");

    // Every item through the full validation, before anything is rendered.
    const int count = sequence.count();
    if (validateItems < 0 || validateItems >= count) {
        for (int item = 0; item < count; ++item) (void)sceneFor(sequence, item);
    } else {
        for (int k = 0; k < validateItems; ++k)
            (void)sceneFor(sequence, validateItems > 1
                                         ? int(int64_t(k) * (count - 1) / (validateItems - 1))
                                         : 0);
    }
    return sequence;
}

Sequence loadSequence(const std::string& path, const std::vector<Override>& sets,
                      int validateItems) {
    return parseSequence(readSceneText(path), path, sets, validateItems);
}

}  // namespace qjulia::scene
