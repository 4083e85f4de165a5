// qjulia/fractal.h: what a quaternion fractal is, as the kernels and the renderer see it.
//
// A scene point p in R^3 maps into R^4 through a slice, q = o + p.x e1 + p.y e2 + p.z e3, then
// through an optional 4D rotation q -> l q r. The formula then iterates from there:
// - Julia:       z_0 = q,  z <- z^p + c      (c fixed)
// - Mandelbrot:  z_0 = z0, z <- z^p + q      (c is the point itself)
// The seed's quaternion Julia set (§5) is the Julia formula on the pure-quaternion slice.
#pragma once

#include <qjulia/quaternion.h>
#include <qjulia/rotation.h>
#include <qjulia/vec.h>

namespace qjulia {

// ---- Description -----------------------------------------------------------------------------

enum class FractalFormula { Julia, Mandelbrot };

// How the derivative z' that the distance estimate divides by is tracked.
enum class DerivativeMode {
    // The quaternion recurrence, e.g. z' <- 2 z z' (+1 for Mandelbrot) for z^2.
    Quaternion,
    // Its norm only: since |pq| = |p||q|, |z'| <- p |z|^(p-1) |z'| (+1 for Mandelbrot). For Julia
    // sets this is exactly |z'| of the quaternion recurrence at about half the work; for the
    // Mandelbrot set it is an upper bound, so the estimate is smaller (still safe).
    Scalar,
};

// The hyperplane of R^4 that a 3D scene point lives on: q = origin + x e1 + y e2 + z e3.
// The default is the seed's pure-quaternion slice q = x i + y j + z k.
template <typename T>
struct Slice {
    Quaternion<T> origin{0, 0, 0, 0};
    Quaternion<T> basis[3] = {Quaternion<T>::i(), Quaternion<T>::j(), Quaternion<T>::k()};

    // The slice q = x + y i + z j: the complex plane times the j axis. For z^2 + c with a
    // complex c (or the Mandelbrot set's z_0 on it) no orbit gets a k component.
    static Slice classic() {
        Slice s;
        s.basis[0] = Quaternion<T>::one();
        s.basis[1] = Quaternion<T>::i();
        s.basis[2] = Quaternion<T>::j();
        return s;
    }

    Quaternion<T> map(const Vec3<T>& p) const {
        return origin + basis[0] * p.x + basis[1] * p.y + basis[2] * p.z;
    }
};

template <typename T>
struct FractalParams {
    FractalFormula formula = FractalFormula::Julia;
    T power = 2;                       // real, >= 2; 2 and 3 use exact products
    Quaternion<T> c{-0.2, 0.8, 0, 0};  // Julia constant
    Quaternion<T> z0{0, 0, 0, 0};      // Mandelbrot start
    int maxIterations = 12;
    T bailout = 2;  // escape radius: iterate while |z| <= bailout
    DerivativeMode derivative = DerivativeMode::Scalar;
    Slice<T> slice;
    Rotation4<T> rotation;  // applied after the slice: q -> l q r
};

// ---- Derived quantities ----------------------------------------------------------------------

// Gram-Schmidt on the slice basis. Throws MathError when the three vectors are not linearly
// independent (to `tolerance` relative to their lengths).
template <typename T>
Slice<T> orthonormalized(const Slice<T>& slice, T tolerance = T(1e-6)) {
    Slice<T> out = slice;
    for (int i = 0; i < 3; ++i) {
        Quaternion<T> e = slice.basis[i];
        const T originalLength = norm(e);
        if (!(originalLength > 0)) throw MathError("slice basis vector is zero");
        for (int j = 0; j < i; ++j) e = e - out.basis[j] * dot(out.basis[j], e);
        const T remaining = norm(e);
        if (!(remaining > tolerance * originalLength))
            throw MathError("slice basis vectors are linearly dependent");
        out.basis[i] = e / remaining;
    }
    return out;
}

// The slice with the 4D rotation folded in: q -> l q r is linear, so l (o + sum p_i e_i) r =
// (l o r) + sum p_i (l e_i r). The kernels only ever see this combined affine map.
template <typename T>
Slice<T> worldSlice(const FractalParams<T>& params) {
    Slice<T> s;
    s.origin = params.rotation.apply(params.slice.origin);
    for (int i = 0; i < 3; ++i) s.basis[i] = params.rotation.apply(params.slice.basis[i]);
    return s;
}

// The escape radius of z <- z^p + c: the root R >= 1 of R^p = R + |c|. For |z| > R,
// |z^p + c| >= |z|^p - |c| > |z|, and the gap |z|^p - |c| - |z| grows with |z|, so the orbit
// escapes. (The classic bound max(2, |c|) for p = 2 is looser: 2 against 1.54 at |c| = 0.82.)
// Newton's method from above converges monotonically because R^p - R - |c| is convex.
template <typename T>
T escapeRadius(T power, T cNorm) {
    T r = std::max(T(2), cNorm + T(1));
    for (int step = 0; step < 64; ++step) {
        const T value = std::pow(r, power) - r - cNorm;
        const T slope = power * std::pow(r, power - T(1)) - T(1);
        const T next = r - value / slope;
        if (!(next < r)) break;
        r = next;
    }
    return r;
}

// Radius of a 4D ball that holds every point the iteration calls inside.
// - Julia: outside R = escapeRadius(p, |c|) every orbit escapes; and z_0 = q itself is tested
//   against the bailout, so nothing outside min(R, bailout) is inside.
// - Mandelbrot, z0 = 0: for |q| > R = 2^(1/(p-1)), z_1 = q and |z^p + q| >= |z|^p - |z| > |z|
//   from there on, so the orbit escapes.
// - Mandelbrot, z0 != 0, M = max(|z0|, 2^(1/(p-1))): for |q| > max(2 M^p, 2 * 4^(1/(p-1))),
//   |z_1| > |q|/2 and |z_2| > |q|, after which the Julia argument applies. And |z_1| <= bailout
//   needs |q| <= bailout + |z0|^p.
template <typename T>
T boundingRadius4(const FractalParams<T>& params) {
    const T p = params.power;
    if (params.formula == FractalFormula::Julia)
        return std::min(escapeRadius(p, norm(params.c)), params.bailout);
    const T unitEscape = std::pow(T(2), T(1) / (p - T(1)));
    const T startNorm = norm(params.z0);
    if (startNorm == 0) return unitEscape;
    const T m = std::max(startNorm, unitEscape);
    const T reach = std::max(T(2) * std::pow(m, p), T(2) * std::pow(T(4), T(1) / (p - T(1))));
    return std::min(reach, params.bailout + std::pow(startNorm, p));
}

template <typename T>
struct BoundingSphere {
    Vec3<T> center;
    T radius = 0;
    bool empty = true;  // the slice misses the 4D ball altogether
};

// The 3D ball of scene points whose slice image lies in the 4D bounding ball. With an orthonormal
// slice basis, |q(p)|^2 = d^2 + |p - p0|^2, where p0 is the point nearest the 4D origin and d its
// distance from it.
template <typename T>
BoundingSphere<T> boundingSphere(const FractalParams<T>& params) {
    const Slice<T> s = worldSlice(params);
    const Vec3<T> p0{-dot(s.origin, s.basis[0]), -dot(s.origin, s.basis[1]),
                     -dot(s.origin, s.basis[2])};
    const T offsetSquared = normSquared(s.map(p0));
    const T radius = boundingRadius4(params);
    BoundingSphere<T> sphere;
    sphere.center = p0;
    if (offsetSquared >= radius * radius) return sphere;
    sphere.radius = std::sqrt(radius * radius - offsetSquared);
    sphere.empty = false;
    return sphere;
}

}  // namespace qjulia
