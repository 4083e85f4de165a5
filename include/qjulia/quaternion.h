// qjulia/quaternion.h: the quaternion algebra of the seed's §2.
//
// A quaternion q = (q0, q1, q2, q3) = q0 + i q1 + j q2 + k q3 (seed eq. 1) is stored as
// (w, x, y, z). This header holds the algebra: the basis (eq. 2), the Hamilton product (eqs. 3-4),
// addition (eq. 5), conjugate (eq. 7), norm (eq. 8), inverse (eq. 9) and exp / log / powers
// (eqs. 10-12), the last three generalised from unit to arbitrary quaternions.
//
// Rotations built on it (seed §3, §5) are in <qjulia/rotation.h>; SLERP and keyframe splines in
// <qjulia/interpolation.h>. All are header-only and work for float and double.
#pragma once

#include <qjulia/error.h>
#include <qjulia/vec.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <type_traits>

namespace qjulia {

// ---- Quaternion ------------------------------------------------------------------------------

template <typename T>
struct Quaternion {
    T w{0}, x{0}, y{0}, z{0};

    constexpr Quaternion() = default;
    constexpr Quaternion(T w_, T x_, T y_, T z_) : w(w_), x(x_), y(y_), z(z_) {}
    // (q0, w) in the seed's notation: a scalar part and a vector part.
    constexpr Quaternion(T scalar, const Vec3<T>& vector)
        : w(scalar), x(vector.x), y(vector.y), z(vector.z) {}

    // The basis of eq. 2.
    static constexpr Quaternion one() { return {1, 0, 0, 0}; }
    static constexpr Quaternion i() { return {0, 1, 0, 0}; }
    static constexpr Quaternion j() { return {0, 0, 1, 0}; }
    static constexpr Quaternion k() { return {0, 0, 0, 1}; }
    static constexpr Quaternion identity() { return one(); }
    static constexpr Quaternion pure(const Vec3<T>& v) { return {0, v}; }

    constexpr T scalar() const { return w; }
    constexpr Vec3<T> vector() const { return {x, y, z}; }

    // A real quaternion has a zero vector part, a pure one a zero scalar part (seed §2).
    constexpr bool isReal(T tolerance = 0) const {
        return std::abs(x) <= tolerance && std::abs(y) <= tolerance && std::abs(z) <= tolerance;
    }
    constexpr bool isPure(T tolerance = 0) const { return std::abs(w) <= tolerance; }

    constexpr T operator[](int i) const { return i == 0 ? w : (i == 1 ? x : (i == 2 ? y : z)); }

    // Eq. 5 and the vector-space operations.
    constexpr Quaternion operator+(const Quaternion& q) const {
        return {w + q.w, x + q.x, y + q.y, z + q.z};
    }
    constexpr Quaternion operator-(const Quaternion& q) const {
        return {w - q.w, x - q.x, y - q.y, z - q.z};
    }
    constexpr Quaternion operator-() const { return {-w, -x, -y, -z}; }
    constexpr Quaternion operator*(T s) const { return {w * s, x * s, y * s, z * s}; }
    constexpr Quaternion operator/(T s) const { return {w / s, x / s, y / s, z / s}; }

    // Hamilton product, eq. 4: pq = (p0 q0 - v.w, p0 w + q0 v + v x w). 16 multiplications and
    // 12 additions, the seed's Table 1 count.
    constexpr Quaternion operator*(const Quaternion& q) const {
        return {w * q.w - x * q.x - y * q.y - z * q.z, w * q.x + x * q.w + y * q.z - z * q.y,
                w * q.y - x * q.z + y * q.w + z * q.x, w * q.z + x * q.y - y * q.x + z * q.w};
    }

    constexpr Quaternion& operator+=(const Quaternion& q) { return *this = *this + q; }
    constexpr Quaternion& operator-=(const Quaternion& q) { return *this = *this - q; }
    constexpr Quaternion& operator*=(const Quaternion& q) { return *this = *this * q; }
    constexpr Quaternion& operator*=(T s) { return *this = *this * s; }
    constexpr bool operator==(const Quaternion&) const = default;
};

using Quaternionf = Quaternion<float>;
using Quaterniond = Quaternion<double>;

template <typename T>
constexpr Quaternion<T> operator*(T s, const Quaternion<T>& q) {
    return q * s;
}

// ---- Conjugate, norm, inverse (eqs. 7-9) -----------------------------------------------------

template <typename T>
constexpr Quaternion<T> conjugate(const Quaternion<T>& q) {
    return {q.w, -q.x, -q.y, -q.z};
}

template <typename T>
constexpr T dot(const Quaternion<T>& p, const Quaternion<T>& q) {
    return p.w * q.w + p.x * q.x + p.y * q.y + p.z * q.z;
}

// ||q||^2 = q q* (eq. 8).
template <typename T>
constexpr T normSquared(const Quaternion<T>& q) {
    return dot(q, q);
}

template <typename T>
T norm(const Quaternion<T>& q) {
    return std::sqrt(normSquared(q));
}

// ||q|| without overflow or underflow in the squares, for the transcendental functions below.
template <typename T>
T robustNorm(const Quaternion<T>& q) {
    return std::hypot(std::hypot(q.w, q.x), std::hypot(q.y, q.z));
}

template <typename T>
T largestAbsComponent(const Quaternion<T>& q) {
    return std::max({std::abs(q.w), std::abs(q.x), std::abs(q.y), std::abs(q.z)});
}

// q / ||q||. Throws MathError for the zero quaternion, which has no direction. The quaternion is
// first scaled by its largest component, as tryInverse does: a subnormal quaternion's norm
// rounds to a few bits, and dividing by it would leave the result far from unit length.
template <typename T>
Quaternion<T> normalize(const Quaternion<T>& q) {
    const T scale = largestAbsComponent(q);
    if (!(scale > 0)) throw MathError("cannot normalize the zero quaternion");
    const Quaternion<T> p = q / scale;
    return p / robustNorm(p);
}

// q^-1 = q* / ||q||^2 (eq. 9), or nothing when ||q|| = 0. The quaternion is first scaled by its
// largest component so that ||q||^2 neither underflows nor overflows.
template <typename T>
std::optional<Quaternion<T>> tryInverse(const Quaternion<T>& q) {
    const T scale = largestAbsComponent(q);
    if (!(scale > 0)) return std::nullopt;
    const Quaternion<T> p = q / scale;
    return conjugate(p) / (normSquared(p) * scale);
}

template <typename T>
Quaternion<T> inverse(const Quaternion<T>& q) {
    const std::optional<Quaternion<T>> inv = tryInverse(q);
    if (!inv) throw MathError("the zero quaternion has no inverse (seed eq. 9 needs ||q|| != 0)");
    return *inv;
}

// ---- exp, log and powers (eqs. 10-12) --------------------------------------------------------

namespace detail {

// a * b, but 0 whenever b is 0, so that an infinite scale never meets a zero component (inf * 0
// would be NaN, and exp of a large finite quaternion must not produce one).
template <typename T>
constexpr T scaleNonZero(T a, T b) {
    return b == 0 ? T(0) : a * b;
}

// A type with a wider exponent range than T, so that the length of a vector of finite T values
// is finite even when it exceeds T's range (exp and log of huge but finite quaternions).
template <typename T>
using Wider = std::conditional_t<std::is_same_v<T, float>, double, long double>;

// sin(s) / s, with its limit 1 at s = 0. Below the threshold the Taylor series 1 - s^2/6 is exact
// to rounding.
template <typename T>
T sinc(T s) {
    constexpr T threshold = std::numeric_limits<T>::epsilon() > 1e-10 ? T(1e-3) : T(1e-7);
    if (std::abs(s) < threshold) return T(1) - s * s / T(6);
    return std::sin(s) / s;
}

}  // namespace detail

// exp(a + v) = e^a (cos|v|, sin|v| v/|v|), which reduces to eq. 11 for a pure quaternion. The
// v -> 0 limit is e^a (1, v). No NaN for finite input: an overflowing e^a gives infinities only.
template <typename T>
Quaternion<T> exp(const Quaternion<T>& q) {
    using W = detail::Wider<T>;
    const W vectorLength = std::hypot(W(q.x), W(q.y), W(q.z));
    const T scale = std::exp(q.w);
    const T vectorScale = detail::scaleNonZero(scale, T(detail::sinc(vectorLength)));
    return {detail::scaleNonZero(scale, T(std::cos(vectorLength))),
            detail::scaleNonZero(vectorScale, q.x), detail::scaleNonZero(vectorScale, q.y),
            detail::scaleNonZero(vectorScale, q.z)};
}

// log q = (ln||q||, angle * v/|v|) with angle = atan2(|v|, q0) in [0, pi]; eq. 10 for unit q.
// A negative real q has no unique axis: the principal value takes i, so log(-1) = (0, pi, 0, 0).
// log 0 = (-inf, 0, 0, 0).
template <typename T>
Quaternion<T> log(const Quaternion<T>& q) {
    using W = detail::Wider<T>;
    const W vectorLength = std::hypot(W(q.x), W(q.y), W(q.z));
    const T logNorm = T(std::log(std::hypot(W(q.w), vectorLength)));
    if (vectorLength == 0) {
        if (q.w < 0) return {logNorm, std::numbers::pi_v<T>, 0, 0};
        return {logNorm, 0, 0, 0};
    }
    const W angle = std::atan2(vectorLength, W(q.w));
    // angle * (v_i / |v|): dividing first keeps a tiny |v| from overflowing angle / |v|.
    return {logNorm, T(angle * (q.x / vectorLength)), T(angle * (q.y / vectorLength)),
            T(angle * (q.z / vectorLength))};
}

// q^t = exp(t log q) (eq. 12). q^0 = 1 for every q, 0^t = 0 for t > 0.
template <typename T>
Quaternion<T> pow(const Quaternion<T>& q, T t) {
    if (t == 0) return Quaternion<T>::one();
    const Quaternion<T> logQ = log(q);
    return exp(Quaternion<T>{t * logQ.w, detail::scaleNonZero(t, logQ.x),
                             detail::scaleNonZero(t, logQ.y), detail::scaleNonZero(t, logQ.z)});
}

// ---- Comparisons -----------------------------------------------------------------------------

// Largest absolute component of p - q.
template <typename T>
T maxAbsDifference(const Quaternion<T>& p, const Quaternion<T>& q) {
    return largestAbsComponent(p - q);
}

// True when p and q are the same rotation: q and -q describe one rotation (seed §3).
template <typename T>
bool sameRotation(const Quaternion<T>& p, const Quaternion<T>& q, T tolerance) {
    return std::min(maxAbsDifference(p, q), maxAbsDifference(p, -q)) <= tolerance;
}

}  // namespace qjulia
