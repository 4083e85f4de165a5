// tests/test_support.h: seeded random inputs and per-precision tolerances for property tests.
#pragma once

#include <gtest/gtest.h>
#include <qjulia/quaternion.h>
#include <qjulia/vec.h>

#include <cstdint>
#include <random>

namespace qjulia::testing {

// Every property test draws this many cases.
constexpr int kPropertyCases = 10000;

template <typename T>
struct Tolerance;
template <>
struct Tolerance<float> {
    static constexpr float kTight = 2e-5f;  // a few operations
    static constexpr float kLoose = 2e-4f;  // chains of products, transcendental functions
};
template <>
struct Tolerance<double> {
    static constexpr double kTight = 1e-12;
    static constexpr double kLoose = 1e-10;
};

// A seeded generator whose seed every failure message names.
template <typename T>
class Random {
  public:
    explicit Random(uint64_t seed) : seed_(seed), engine_(seed) {}
    uint64_t seed() const { return seed_; }

    T uniform(T lo, T hi) { return std::uniform_real_distribution<T>(lo, hi)(engine_); }
    Quaternion<T> quaternion(T range = 2) {
        return {uniform(-range, range), uniform(-range, range), uniform(-range, range),
                uniform(-range, range)};
    }
    // Uniform on the unit 3-sphere (normalised Gaussian).
    Quaternion<T> unitQuaternion() {
        std::normal_distribution<T> normal;
        Quaternion<T> q{normal(engine_), normal(engine_), normal(engine_), normal(engine_)};
        while (norm(q) < T(1e-3))
            q = {normal(engine_), normal(engine_), normal(engine_), normal(engine_)};
        return normalize(q);
    }
    Vec3<T> vec3(T range = 2) {
        return {uniform(-range, range), uniform(-range, range), uniform(-range, range)};
    }
    Vec3<T> unitVec3() {
        const Quaternion<T> q = unitQuaternion();
        Vec3<T> v = q.vector();
        while (length(v) < T(1e-3)) v = unitQuaternion().vector();
        return normalize(v);
    }

  private:
    uint64_t seed_;
    std::mt19937_64 engine_;
};

template <typename T>
T maxAbsDifference3(const Vec3<T>& a, const Vec3<T>& b) {
    return std::max({std::abs(a.x - b.x), std::abs(a.y - b.y), std::abs(a.z - b.z)});
}

}  // namespace qjulia::testing

// Streams a quaternion into failure messages.
namespace qjulia {
template <typename T>
std::ostream& operator<<(std::ostream& os, const Quaternion<T>& q) {
    return os << "(" << q.w << ", " << q.x << ", " << q.y << ", " << q.z << ")";
}
template <typename T>
std::ostream& operator<<(std::ostream& os, const Vec3<T>& v) {
    return os << "(" << v.x << ", " << v.y << ", " << v.z << ")";
}
}  // namespace qjulia
