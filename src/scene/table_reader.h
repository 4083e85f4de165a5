// src/scene/table_reader.h: reads one TOML table, for the scene and sequence readers.
//
// Private to src/scene/ (TOML stays in this room). The reader remembers which keys were asked
// for, so that finish() reports whatever is left as an unknown key with the closest known one.
#pragma once

#include <qjulia/quaternion.h>
#include <qjulia/vec.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "src/scene/scene_loader.h"

namespace qjulia::scene::detail {

inline std::string joinNames(const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
}

// ---- Reading one table -----------------------------------------------------------------------

// Reads the keys of one table, remembering which it knows, so that whatever is left over is
// reported as unknown with the closest known key.
class TableReader {
  public:
    // `flagOrigins`: what messages call the overrides that flags made (qualified key ->
    // "--crop 0 0 8 8"); the others are "--set <key>".
    TableReader(const toml::table& table, std::string prefix, const std::string& file,
                const std::map<std::string, std::string>* flagOrigins = nullptr)
        : table_(table), prefix_(std::move(prefix)), file_(file), flagOrigins_(flagOrigins) {}

    [[noreturn]] void fail(const toml::node& node, const std::string& key,
                           const std::string& message) const {
        const toml::source_region& r = node.source();
        // Values that --set put in carry no position in the file.
        if (r.begin.line == 0) throw SceneError(overrideName(key), 1, 1, qualified(key), message);
        throw SceneError(file(r), int(r.begin.line), int(r.begin.column), qualified(key), message);
    }
    [[noreturn]] void failTable(const std::string& message) const { fail(table_, "", message); }

    const toml::node* get(const std::string& key) {
        known_.push_back(key);
        return table_.get(key);
    }

    double number(const std::string& key, double fallback) {
        const toml::node* n = get(key);
        return n ? toNumber(*n, key) : fallback;
    }
    // A number that must pass `holds` (else an error saying `requirement`, "must be in [0, 1]");
    // `fallback` when the key is absent.
    template <typename Holds>
    double numberWhere(const std::string& key, double fallback, Holds holds,
                       const std::string& requirement) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        const double v = toNumber(*n, key);
        if (!holds(v)) fail(*n, key, requirement);
        return v;
    }
    // The same for an integer in [lo, hi] that must also pass `holds`.
    template <typename Holds>
    int integerWhere(const std::string& key, int fallback, int64_t lo, int64_t hi, Holds holds,
                     const std::string& requirement) {
        const int v = integer(key, fallback, lo, hi);
        if (const toml::node* n = node(key); n && !holds(v)) fail(*n, key, requirement);
        return v;
    }
    double positive(const std::string& key, double fallback, bool allowZero = false) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        const double v = toNumber(*n, key);
        if (allowZero ? v < 0 : v <= 0) fail(*n, key, allowZero ? "must be >= 0" : "must be > 0");
        return v;
    }
    int integer(const std::string& key, int fallback, int64_t lo, int64_t hi) {
        return int(integer64(key, fallback, lo, std::min<int64_t>(hi, INT32_MAX)));
    }
    // Any integer TOML holds (64-bit), within [lo, hi].
    int64_t integer64(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        if (!n->is_integer()) fail(*n, key, "expected an integer");
        const int64_t v = n->as_integer()->get();
        if (v < lo || v > hi)
            fail(*n, key,
                 "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + ", got " +
                     std::to_string(v));
        return v;
    }
    bool boolean(const std::string& key, bool fallback) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        if (!n->is_boolean()) fail(*n, key, "expected true or false");
        return n->as_boolean()->get();
    }
    std::string string(const std::string& key, const std::string& fallback) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        if (!n->is_string()) fail(*n, key, "expected a string");
        return n->as_string()->get();
    }
    // A file name: a string without NUL, which no file system allows in a path (the system
    // calls would cut the name at it and open another file).
    std::string path(const std::string& key, const std::string& fallback) {
        std::string value = string(key, fallback);
        if (value.find('\0') != std::string::npos)
            fail(*get(key), key, "a path cannot contain a NUL character (\\u0000)");
        return value;
    }
    // One of `choices`, as a string.
    int choice(const std::string& key, int fallback, const std::vector<std::string>& choices) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        if (!n->is_string()) fail(*n, key, "expected one of: " + joinNames(choices));
        const std::string v = n->as_string()->get();
        const auto it = std::find(choices.begin(), choices.end(), v);
        if (it != choices.end()) return int(it - choices.begin());
        const std::string guess = closestMatch(v, choices);
        fail(*n, key,
             "unknown value '" + v + "'; expected one of: " + joinNames(choices) +
                 (guess.empty() ? "" : " (did you mean '" + guess + "'?)"));
    }
    std::vector<double> numbers(const toml::node& n, const std::string& key, std::size_t count) {
        const toml::array* a = n.as_array();
        if (!a || a->size() != count)
            fail(n, key, "expected an array of " + std::to_string(count) + " numbers");
        std::vector<double> out;
        for (const toml::node& e : *a) out.push_back(toNumber(e, key));
        return out;
    }
    Vec3<double> vec3(const std::string& key, const Vec3<double>& fallback) {
        const toml::node* n = get(key);
        if (!n) return fallback;
        const std::vector<double> v = numbers(*n, key, 3);
        return {v[0], v[1], v[2]};
    }
    // A point in the world: each coordinate within ±kMaxCoordinate. Past that the camera's
    // distances overflow when squared, and long before it the kernels' float object space has
    // no precision left.
    static constexpr double kMaxCoordinate = 1e9;
    Vec3<double> point(const std::string& key, const Vec3<double>& fallback) {
        const Vec3<double> v = vec3(key, fallback);
        if (const toml::node* n = table_.get(key);
            n && !(std::abs(v.x) <= kMaxCoordinate && std::abs(v.y) <= kMaxCoordinate &&
                   std::abs(v.z) <= kMaxCoordinate))
            fail(*n, key, "coordinates must be within ±1e9");
        return v;
    }
    // A direction: non-zero.
    Vec3<double> direction(const std::string& key, const Vec3<double>& fallback) {
        const Vec3<double> v = vec3(key, fallback);
        if (const toml::node* n = table_.get(key); n && !(length(v) > 0))
            fail(*n, key, "must be a non-zero vector");
        return v;
    }
    Vec3<double> color(const std::string& key, const Vec3<double>& fallback) {
        const Vec3<double> v = vec3(key, fallback);
        if (const toml::node* n = table_.get(key); n && (v.x < 0 || v.y < 0 || v.z < 0))
            fail(*n, key, "colour components must be >= 0");
        return v;
    }
    Quaternion<double> quaternion(const toml::node& n, const std::string& key) {
        const std::vector<double> v = numbers(n, key, 4);
        return {v[0], v[1], v[2], v[3]};
    }
    Quaternion<double> quaternion(const std::string& key, const Quaternion<double>& fallback) {
        const toml::node* n = get(key);
        return n ? quaternion(*n, key) : fallback;
    }
    // A sub-table (a [section] or an inline table), or nothing.
    std::optional<TableReader> table(const std::string& key) {
        const toml::node* n = get(key);
        if (!n) return std::nullopt;
        if (!n->is_table()) fail(*n, key, "expected a table");
        return TableReader(*n->as_table(), qualified(key), file_, flagOrigins_);
    }
    const toml::node* node(const std::string& key) const { return table_.get(key); }
    const toml::table& raw() const { return table_; }

    // Every key must have been asked for.
    void finish() const {
        for (auto&& [key, value] : table_) {
            const std::string name(key.str());
            if (std::find(known_.begin(), known_.end(), name) != known_.end()) continue;
            const std::string guess = closestMatch(name, known_);
            const toml::source_region& r = key.source();
            const std::string where = r.begin.line == 0 ? overrideName(name) : file(r);
            throw SceneError(where, std::max(1, int(r.begin.line)),
                             std::max(1, int(r.begin.column)), qualified(name),
                             "unknown key" + (guess.empty() ? std::string("; known keys here: " +
                                                                          joinNames(known_))
                                                            : "; did you mean '" + guess + "'?"));
        }
    }

    std::string qualified(const std::string& key) const {
        if (key.empty()) return prefix_;
        return prefix_.empty() ? key : prefix_ + "." + key;
    }

  private:
    double toNumber(const toml::node& n, const std::string& key) const {
        double v;
        if (n.is_integer())
            v = double(n.as_integer()->get());
        else if (n.is_floating_point())
            v = n.as_floating_point()->get();
        else
            fail(n, key, "expected a number");
        if (!std::isfinite(v)) fail(n, key, "must be a finite number (not NaN or infinity)");
        return v;
    }
    std::string overrideName(const std::string& key) const {
        if (flagOrigins_)
            if (auto at = flagOrigins_->find(qualified(key)); at != flagOrigins_->end())
                return at->second;
        return "--set " + qualified(key);
    }
    std::string file(const toml::source_region& r) const {
        return r.path && !r.path->empty() ? *r.path : file_;
    }

    const toml::table& table_;
    std::string prefix_;
    const std::string& file_;
    const std::map<std::string, std::string>* flagOrigins_;
    std::vector<std::string> known_;
};

}  // namespace qjulia::scene::detail
