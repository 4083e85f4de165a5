// qjulia/vec.h: small fixed-size vectors and 3x3 matrices for the maths headers.
//
// Plain aggregates with value semantics, templated on the scalar (float or double). They carry
// only what quaternion.h, rotation.h and the renderer need; there is no expression templating.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace qjulia {

// ---- Vec3 ------------------------------------------------------------------------------------

template <typename T>
struct Vec3 {
    T x{0}, y{0}, z{0};

    constexpr Vec3() = default;
    constexpr Vec3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}

    constexpr T operator[](std::size_t i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr T& operator[](std::size_t i) { return i == 0 ? x : (i == 1 ? y : z); }

    constexpr Vec3 operator+(const Vec3& b) const { return {x + b.x, y + b.y, z + b.z}; }
    constexpr Vec3 operator-(const Vec3& b) const { return {x - b.x, y - b.y, z - b.z}; }
    constexpr Vec3 operator-() const { return {-x, -y, -z}; }
    constexpr Vec3 operator*(T s) const { return {x * s, y * s, z * s}; }
    constexpr Vec3 operator/(T s) const { return {x / s, y / s, z / s}; }
    constexpr Vec3& operator+=(const Vec3& b) { return *this = *this + b; }
    constexpr Vec3& operator-=(const Vec3& b) { return *this = *this - b; }
    constexpr Vec3& operator*=(T s) { return *this = *this * s; }
    constexpr bool operator==(const Vec3&) const = default;
};

template <typename T>
constexpr Vec3<T> operator*(T s, const Vec3<T>& v) {
    return v * s;
}
template <typename T>
constexpr T dot(const Vec3<T>& a, const Vec3<T>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <typename T>
constexpr Vec3<T> cross(const Vec3<T>& a, const Vec3<T>& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <typename T>
constexpr T lengthSquared(const Vec3<T>& v) {
    return dot(v, v);
}
template <typename T>
T length(const Vec3<T>& v) {
    return std::sqrt(lengthSquared(v));
}
// Caller guarantees a non-zero vector; callers that take user input check first.
template <typename T>
Vec3<T> normalize(const Vec3<T>& v) {
    return v / length(v);
}

// ---- Vec4 ------------------------------------------------------------------------------------

template <typename T>
struct Vec4 {
    T x{0}, y{0}, z{0}, w{0};

    constexpr Vec4() = default;
    constexpr Vec4(T x_, T y_, T z_, T w_) : x(x_), y(y_), z(z_), w(w_) {}

    constexpr T operator[](std::size_t i) const {
        return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w));
    }
    constexpr T& operator[](std::size_t i) { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }

    constexpr Vec4 operator+(const Vec4& b) const { return {x + b.x, y + b.y, z + b.z, w + b.w}; }
    constexpr Vec4 operator-(const Vec4& b) const { return {x - b.x, y - b.y, z - b.z, w - b.w}; }
    constexpr Vec4 operator*(T s) const { return {x * s, y * s, z * s, w * s}; }
    constexpr bool operator==(const Vec4&) const = default;
};

template <typename T>
constexpr T dot(const Vec4<T>& a, const Vec4<T>& b) {
    return a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
}

// ---- Mat3 ------------------------------------------------------------------------------------

// Row-major 3x3 matrix acting on column vectors: (M v)_r = sum_c m[r][c] v_c.
template <typename T>
struct Mat3 {
    T m[3][3]{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};

    static constexpr Mat3 identity() { return Mat3{}; }
    static constexpr Mat3 fromRows(const Vec3<T>& r0, const Vec3<T>& r1, const Vec3<T>& r2) {
        Mat3 a;
        for (int c = 0; c < 3; ++c) {
            a.m[0][c] = r0[c];
            a.m[1][c] = r1[c];
            a.m[2][c] = r2[c];
        }
        return a;
    }
    static constexpr Mat3 fromColumns(const Vec3<T>& c0, const Vec3<T>& c1, const Vec3<T>& c2) {
        return fromRows(c0, c1, c2).transposed();
    }

    constexpr T operator()(int r, int c) const { return m[r][c]; }
    constexpr T& operator()(int r, int c) { return m[r][c]; }
    constexpr Vec3<T> row(int r) const { return {m[r][0], m[r][1], m[r][2]}; }
    constexpr Vec3<T> column(int c) const { return {m[0][c], m[1][c], m[2][c]}; }

    constexpr Mat3 transposed() const {
        Mat3 t;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) t.m[r][c] = m[c][r];
        return t;
    }
    constexpr T trace() const { return m[0][0] + m[1][1] + m[2][2]; }
    constexpr T determinant() const {
        return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
               m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    }

    // 27 multiplications and 18 additions: the seed's Table 1 count for composing rotations.
    constexpr Mat3 operator*(const Mat3& b) const {
        Mat3 p;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
                p.m[r][c] = m[r][0] * b.m[0][c] + m[r][1] * b.m[1][c] + m[r][2] * b.m[2][c];
        return p;
    }
    constexpr Vec3<T> operator*(const Vec3<T>& v) const {
        return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
                m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
                m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
    }
    constexpr Mat3 operator+(const Mat3& b) const {
        Mat3 s;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) s.m[r][c] = m[r][c] + b.m[r][c];
        return s;
    }
    constexpr Mat3 operator*(T s) const {
        Mat3 p;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) p.m[r][c] = m[r][c] * s;
        return p;
    }
};

// Largest absolute entry of a - b: the distance used by tests and convergence checks.
template <typename T>
T maxAbsDifference(const Mat3<T>& a, const Mat3<T>& b) {
    T d = 0;
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) d = std::max(d, std::abs(a.m[r][c] - b.m[r][c]));
    return d;
}

// The orthonormal polar factor M (M^T M)^(-1/2) of a nearly orthogonal matrix (seed §5, the
// re-orthonormalisation of a drifting direction-cosine matrix). Computed by the Newton-Schulz
// iteration X <- X (3I - X^T X) / 2, which converges quadratically to exactly that factor when
// ||M^T M - I|| < 1; it stops when a step changes no entry by more than `tolerance`.
template <typename T>
Mat3<T> orthonormalizePolar(const Mat3<T>& drifting,
                            T tolerance = T(16) * std::numeric_limits<T>::epsilon(),
                            int maxSteps = 16) {
    Mat3<T> x = drifting;
    const Mat3<T> threeI = Mat3<T>::identity() * T(3);
    for (int step = 0; step < maxSteps; ++step) {
        const Mat3<T> xtx = x.transposed() * x;
        const Mat3<T> next = (x * (threeI + xtx * T(-1))) * T(0.5);
        const T change = maxAbsDifference(next, x);
        x = next;
        if (change <= tolerance) break;
    }
    return x;
}

}  // namespace qjulia
