// qjulia/rotation.h: unit quaternions as rotations (seed §3 and §5), and rotations of 4D space.
//
// - L_q(v) = q v q* rotates v (eq. 16); q* v q rotates the frame instead (eq. 19).
// - L_{q2}(L_{q1}(v)) = L_{q2 q1}(v) (eq. 18): compose by multiplying, later rotation on the left.
// - q = (cos θ/2, n sin θ/2) rotates by θ about the unit axis n (eq. 15), and its matrix is eq. 14.
// - Euler angles follow eq. 13: R = Rz(θ) Ry(φ) Rx(ψ), so ψ about x is applied first.
// - Any rotation of R^4 is q -> l q r for a pair of unit quaternions (l, r).
//
// All functions expect unit quaternions where they say "rotation"; they do not renormalise.
#pragma once

#include <qjulia/error.h>
#include <qjulia/quaternion.h>
#include <qjulia/vec.h>

#include <cmath>
#include <numbers>
#include <string_view>

namespace qjulia {

// ---- Rotation operator (eqs. 16-19) ----------------------------------------------------------

// L_q(v) = q v q* evaluated as the two full Hamilton products of eq. 16. The reference form.
template <typename T>
Vec3<T> rotateByProducts(const Quaternion<T>& q, const Vec3<T>& v) {
    return (q * Quaternion<T>::pure(v) * conjugate(q)).vector();
}

// L_q(v) without the two full products: with q = (w, u), q v q* = v + w t + u x t where
// t = 2 (u x v). 18 multiplications and 12 additions instead of 32 and 24.
template <typename T>
constexpr Vec3<T> rotate(const Quaternion<T>& q, const Vec3<T>& v) {
    const Vec3<T> u = q.vector();
    const Vec3<T> t = cross(u, v) * T(2);
    return v + t * q.w + cross(u, t);
}

// q* v q (eq. 19): the coordinates of a fixed point seen from a frame rotated by q.
template <typename T>
constexpr Vec3<T> rotateFrame(const Quaternion<T>& q, const Vec3<T>& v) {
    return rotate(conjugate(q), v);
}

// The rotation `first` followed by `second` (eq. 18).
template <typename T>
constexpr Quaternion<T> compose(const Quaternion<T>& second, const Quaternion<T>& first) {
    return second * first;
}

// ---- Axis and angle (eq. 15) -----------------------------------------------------------------

template <typename T>
struct AxisAngle {
    Vec3<T> axis;  // unit length
    T angle;       // radians, in [0, pi]
};

// Throws MathError for a zero axis.
template <typename T>
Quaternion<T> fromAxisAngle(const Vec3<T>& axis, T angle) {
    const T axisLength = length(axis);
    if (!(axisLength > 0)) throw MathError("rotation axis must be non-zero");
    const T half = angle / T(2);
    return {std::cos(half), axis * (std::sin(half) / axisLength)};
}

// The canonical axis-angle form: angle in [0, pi], axis x when the angle is 0.
template <typename T>
AxisAngle<T> toAxisAngle(const Quaternion<T>& rotation) {
    // q and -q are one rotation; the one with w >= 0 has the angle in [0, pi].
    const Quaternion<T> q = rotation.w < 0 ? -rotation : rotation;
    const T sinHalf = std::hypot(q.x, q.y, q.z);
    if (sinHalf == 0) return {{1, 0, 0}, 0};
    return {q.vector() / sinHalf, T(2) * std::atan2(sinHalf, q.w)};
}

// ---- Matrices (eq. 14, Klumpp / Shepperd) ----------------------------------------------------

// Eq. 14 written in the quaternion's components, so that M v = L_q(v).
template <typename T>
constexpr Mat3<T> toMatrix(const Quaternion<T>& q) {
    const T xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    const T xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    const T wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    Mat3<T> m;
    m.m[0][0] = 1 - 2 * (yy + zz);
    m.m[0][1] = 2 * (xy - wz);
    m.m[0][2] = 2 * (xz + wy);
    m.m[1][0] = 2 * (xy + wz);
    m.m[1][1] = 1 - 2 * (xx + zz);
    m.m[1][2] = 2 * (yz - wx);
    m.m[2][0] = 2 * (xz - wy);
    m.m[2][1] = 2 * (yz + wx);
    m.m[2][2] = 1 - 2 * (xx + yy);
    return m;
}

// Singularity-free extraction (Klumpp 1979, the seed's ref. 7, in Shepperd's form): of the four
// quantities 4w^2, 4x^2, 4y^2, 4z^2, take the square root of the largest, which is at least 1,
// and get the others from off-diagonal sums and differences. The trace-only formula divides by
// w, which vanishes at 180°; this one never divides by less than 1. Returns w >= 0.
template <typename T>
Quaternion<T> fromMatrix(const Mat3<T>& r) {
    const T m00 = r.m[0][0], m11 = r.m[1][1], m22 = r.m[2][2];
    const T trace = m00 + m11 + m22;
    Quaternion<T> q;
    if (trace >= m00 && trace >= m11 && trace >= m22) {
        const T s = std::sqrt(T(1) + trace) * T(2);  // 4w
        q = {s / 4, (r.m[2][1] - r.m[1][2]) / s, (r.m[0][2] - r.m[2][0]) / s,
             (r.m[1][0] - r.m[0][1]) / s};
    } else if (m00 >= m11 && m00 >= m22) {
        const T s = std::sqrt(T(1) + m00 - m11 - m22) * T(2);  // 4x
        q = {(r.m[2][1] - r.m[1][2]) / s, s / 4, (r.m[0][1] + r.m[1][0]) / s,
             (r.m[0][2] + r.m[2][0]) / s};
    } else if (m11 >= m22) {
        const T s = std::sqrt(T(1) + m11 - m00 - m22) * T(2);  // 4y
        q = {(r.m[0][2] - r.m[2][0]) / s, (r.m[0][1] + r.m[1][0]) / s, s / 4,
             (r.m[1][2] + r.m[2][1]) / s};
    } else {
        const T s = std::sqrt(T(1) + m22 - m00 - m11) * T(2);  // 4z
        q = {(r.m[1][0] - r.m[0][1]) / s, (r.m[0][2] + r.m[2][0]) / s, (r.m[1][2] + r.m[2][1]) / s,
             s / 4};
    }
    if (q.w < 0) q = -q;
    return normalize(q);
}

// ---- Euler angles (eq. 13) -------------------------------------------------------------------

template <typename T>
struct EulerAngles {
    T psi;    // about x, applied first
    T phi;    // about y
    T theta;  // about z, applied last
    // φ = ±90°: ψ and θ turn about the same axis and only θ - ψ (or θ + ψ) is defined. The
    // canonical answer then has ψ = 0 and all the freedom in θ.
    bool gimbalLock = false;
};

// q = qz(θ) qy(φ) qx(ψ): eq. 13's product of three matrices, as quaternions (eq. 18).
template <typename T>
Quaternion<T> fromEuler(T psi, T phi, T theta) {
    const Quaternion<T> qx{std::cos(psi / 2), std::sin(psi / 2), 0, 0};
    const Quaternion<T> qy{std::cos(phi / 2), 0, std::sin(phi / 2), 0};
    const Quaternion<T> qz{std::cos(theta / 2), 0, 0, std::sin(theta / 2)};
    return qz * qy * qx;
}

template <typename T>
Quaternion<T> fromEuler(const EulerAngles<T>& e) {
    return fromEuler(e.psi, e.phi, e.theta);
}

// Reads eq. 13's matrix: R20 = -sin φ and (R21, R22) = cos φ (sin ψ, cos ψ) give φ and ψ; θ then
// comes from the matrix with ψ undone, R Rx(-ψ) = Rz(θ) Ry(φ), whose (R01, R11) = (-sin θ, cos θ)
// are well conditioned at any φ. (R10, R00) = cos φ (sin θ, cos θ) would lose the digits that
// cos φ lacks, so near the lock the rebuilt rotation would drift.
// Lock is reported when cos φ is below `lockTolerance`: ψ is then set to the canonical 0 and θ
// holds all the freedom. Within the band the rebuilt rotation errs by at most about cos φ, so the
// band is only as wide as the rounding of an exact ±90° rotation needs.
template <typename T>
EulerAngles<T> toEuler(const Quaternion<T>& q,
                       T lockTolerance = std::numeric_limits<T>::epsilon() * T(16)) {
    const Mat3<T> r = toMatrix(q);
    const T cosPhi = std::hypot(r.m[2][1], r.m[2][2]);
    const T phi = std::atan2(-r.m[2][0], cosPhi);
    const bool locked = cosPhi < lockTolerance;
    const T psi = locked ? T(0) : std::atan2(r.m[2][1], r.m[2][2]);
    const T c = std::cos(psi), s = std::sin(psi);
    const T theta = std::atan2(-(c * r.m[0][1] - s * r.m[0][2]), c * r.m[1][1] - s * r.m[1][2]);
    return {psi, phi, theta, locked};
}

// ---- Small-angle increments (eq. 20) -----------------------------------------------------------

// Eq. 13's direction cosine matrix with eq. 20's approximations, cos a = 1 and sin a = a, for an
// incremental rotation by small angles (ψ about x, then φ about y, then θ about z). Fast, and not
// orthogonal: a sequence of them drifts, which orthonormalizePolar (vec.h) repairs.
template <typename T>
Mat3<T> smallAngleMatrix(T psi, T phi, T theta) {
    return Mat3<T>::fromRows({T(1), phi * psi - theta, phi + theta * psi},
                             {theta, theta * phi * psi + T(1), theta * phi - psi},
                             {-phi, psi, T(1)});
}

// The quaternion form of the same increment: eq. 15 with cos(a/2) = 1 and sin(a/2) = a/2 for each
// axis, composed in eq. 13's order. Not unit: a sequence of them drifts in norm, which normalize
// repairs with one division.
template <typename T>
Quaternion<T> smallAngleQuaternion(T psi, T phi, T theta) {
    const Quaternion<T> qx{1, psi / 2, 0, 0}, qy{1, 0, phi / 2, 0}, qz{1, 0, 0, theta / 2};
    return qz * qy * qx;
}

// ---- Look-at orientation ---------------------------------------------------------------------

// The camera convention of the renderer: a right-handed frame that looks down its local -z with
// local +y up. The result maps -z to `forward` and +y to `up` made orthogonal to it. Throws
// MathError when forward is zero or parallel to up.
template <typename T>
Quaternion<T> lookRotation(const Vec3<T>& forward, const Vec3<T>& up) {
    const T forwardLength = length(forward);
    const T upLength = length(up);
    if (!(forwardLength > 0)) throw MathError("look-at: forward direction is zero");
    if (!(upLength > 0)) throw MathError("look-at: up direction is zero");
    const Vec3<T> f = forward / forwardLength;
    const Vec3<T> side = cross(f, up / upLength);
    const T sideLength = length(side);
    if (!(sideLength > T(64) * std::numeric_limits<T>::epsilon()))
        throw MathError("look-at: up is parallel to the view direction");
    const Vec3<T> right = side / sideLength;
    const Vec3<T> trueUp = cross(right, f);
    return fromMatrix(Mat3<T>::fromColumns(right, trueUp, -f));
}

// ---- Rotations of R^4 ------------------------------------------------------------------------

// The six coordinate planes of R^4, whose axes are the quaternion's components (x, y, z, w).
enum class Plane4 { XY, XZ, XW, YZ, YW, ZW };

// Parses "xy", "xz", "xw", "yz", "yw" or "zw"; returns false for anything else.
inline bool parsePlane4(std::string_view name, Plane4& plane) {
    constexpr std::string_view names[] = {"xy", "xz", "xw", "yz", "yw", "zw"};
    for (int i = 0; i < 6; ++i) {
        if (name == names[i]) {
            plane = static_cast<Plane4>(i);
            return true;
        }
    }
    return false;
}

// q -> l q r. Every rotation of R^4 has this form (and (−l, −r) gives the same one).
template <typename T>
struct Rotation4 {
    Quaternion<T> left = Quaternion<T>::one();
    Quaternion<T> right = Quaternion<T>::one();

    constexpr Quaternion<T> apply(const Quaternion<T>& q) const { return left * q * right; }
    constexpr Quaternion<T> applyInverse(const Quaternion<T>& q) const {
        return conjugate(left) * q * conjugate(right);
    }
    // This rotation after `first`.
    constexpr Rotation4 after(const Rotation4& first) const {
        return {left * first.left, first.right * right};
    }
    constexpr Rotation4 inverse() const { return {conjugate(left), conjugate(right)}; }

    // Rotation by `angle` radians in one coordinate plane, turning the plane's first axis toward
    // its second (XW: x toward w). Left and right multiplication by e^{u φ} each turn two
    // orthogonal planes by φ; choosing the signs so the turns add in one plane and cancel in the
    // other leaves a simple rotation by 2φ.
    static Rotation4 inPlane(Plane4 plane, T angle) {
        const T c = std::cos(angle / 2), s = std::sin(angle / 2);
        switch (plane) {
            case Plane4::XY:
                return {{c, 0, 0, s}, {c, 0, 0, -s}};
            case Plane4::XZ:
                return {{c, 0, -s, 0}, {c, 0, s, 0}};
            case Plane4::YZ:
                return {{c, s, 0, 0}, {c, -s, 0, 0}};
            case Plane4::XW:
                return {{c, -s, 0, 0}, {c, -s, 0, 0}};
            case Plane4::YW:
                return {{c, 0, -s, 0}, {c, 0, -s, 0}};
            case Plane4::ZW:
                return {{c, 0, 0, -s}, {c, 0, 0, -s}};
        }
        return {};
    }
};

}  // namespace qjulia
