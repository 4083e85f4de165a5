// src/kernels/dual.h: forward-mode dual numbers with three partial derivatives.
//
// Running the scalar reference iteration on Dual3 instead of T yields the exact gradient of the
// distance estimate with respect to the scene point (x, y, z), for every formula and derivative
// mode, from the same code that computes the estimate itself.
#pragma once

#include <cmath>

namespace qjulia::kernels {

// ---- Dual3 -----------------------------------------------------------------------------------

template <typename T>
struct Dual3 {
    T value{0};
    T d[3]{0, 0, 0};

    constexpr Dual3() = default;
    constexpr Dual3(T v) : value(v) {}  // NOLINT: constants promote implicitly, as in maths
    constexpr Dual3(T v, T dx, T dy, T dz) : value(v), d{dx, dy, dz} {}

    // f(value) with derivative f'(value): the chain rule, once.
    constexpr Dual3 chain(T fValue, T fDerivative) const {
        return {fValue, fDerivative * d[0], fDerivative * d[1], fDerivative * d[2]};
    }

    constexpr Dual3 operator-() const { return {-value, -d[0], -d[1], -d[2]}; }
    constexpr Dual3 operator+(const Dual3& b) const {
        return {value + b.value, d[0] + b.d[0], d[1] + b.d[1], d[2] + b.d[2]};
    }
    constexpr Dual3 operator-(const Dual3& b) const {
        return {value - b.value, d[0] - b.d[0], d[1] - b.d[1], d[2] - b.d[2]};
    }
    constexpr Dual3 operator*(const Dual3& b) const {
        return {value * b.value, d[0] * b.value + value * b.d[0], d[1] * b.value + value * b.d[1],
                d[2] * b.value + value * b.d[2]};
    }
    constexpr Dual3 operator/(const Dual3& b) const {
        const T inv = T(1) / b.value;
        const T q = value * inv;
        return {q, (d[0] - q * b.d[0]) * inv, (d[1] - q * b.d[1]) * inv, (d[2] - q * b.d[2]) * inv};
    }
    constexpr Dual3& operator+=(const Dual3& b) { return *this = *this + b; }
    constexpr Dual3& operator*=(const Dual3& b) { return *this = *this * b; }

    // Branches of the iteration (escape tests, clamps) follow the value alone.
    constexpr bool operator<(const Dual3& b) const { return value < b.value; }
    constexpr bool operator>(const Dual3& b) const { return value > b.value; }
    constexpr bool operator<=(const Dual3& b) const { return value <= b.value; }
    constexpr bool operator==(const Dual3& b) const { return value == b.value; }
};

template <typename T>
constexpr Dual3<T> operator*(T a, const Dual3<T>& b) {
    return Dual3<T>(a) * b;
}
template <typename T>
constexpr Dual3<T> operator+(T a, const Dual3<T>& b) {
    return Dual3<T>(a) + b;
}
template <typename T>
constexpr Dual3<T> operator-(T a, const Dual3<T>& b) {
    return Dual3<T>(a) - b;
}

// ---- Elementary functions --------------------------------------------------------------------

template <typename T>
T valueOf(const Dual3<T>& a) {
    return a.value;
}
template <typename T>
Dual3<T> sqrt(const Dual3<T>& a) {
    const T s = std::sqrt(a.value);
    return a.chain(s, s > 0 ? T(0.5) / s : T(0));
}
template <typename T>
Dual3<T> log(const Dual3<T>& a) {
    return a.chain(std::log(a.value), T(1) / a.value);
}
template <typename T>
Dual3<T> exp(const Dual3<T>& a) {
    const T e = std::exp(a.value);
    return a.chain(e, e);
}
template <typename T>
Dual3<T> cos(const Dual3<T>& a) {
    return a.chain(std::cos(a.value), -std::sin(a.value));
}
template <typename T>
Dual3<T> sin(const Dual3<T>& a) {
    return a.chain(std::sin(a.value), std::cos(a.value));
}
// acos is not differentiable at ±1 (the real axis of the polar form). The derivative is taken as
// 0 there, which is the limit along the axis itself.
template <typename T>
Dual3<T> acos(const Dual3<T>& a) {
    const T s = T(1) - a.value * a.value;
    return a.chain(std::acos(a.value), s > 0 ? T(-1) / std::sqrt(s) : T(0));
}

}  // namespace qjulia::kernels
