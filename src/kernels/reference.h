// src/kernels/reference.h: the scalar reference iteration, the ground truth for every kernel.
//
// For a scene point p: q = o + p.x e1 + p.y e2 + p.z e3 (the slice with the 4D rotation folded
// in), then
//   Julia       z_0 = q,  c = const,  z' ... = 1
//   Mandelbrot  z_0 = z0, c = q,      z'_0 = 0
//   z_{n+1} = z_n^p + c, tested against the bailout before each step (n = 0 .. maxIterations).
// Powers (seed eqs. 4, 10-12):
//   p = 2: z^2 = (w^2 - |v|^2, 2 w v)                    (eq. 4 with p = q)
//   p = 3: z^3 = z^2 z
//   other: z^p = |z|^p (cos pθ, sin pθ v/|v|), θ = acos(w/|z|)   (eq. 12, polar form)
// Derivatives (Hart, Sandin & Kauffman 1989), with m = 1 for Mandelbrot and 0 for Julia:
//   quaternion: z' <- p z^(p-1) z' + m       (p = 2: 2 z z' + m)
//   scalar:     |z'| <- p |z|^(p-1) |z'| + m (Julia tracks |z'|^2, which needs no square root)
// Distance estimate at escape: DE = 0.5 |z| ln|z| / |z'|, or 0 when |z'| overflowed.
//
// The code is templated on the number type so that Dual3 (dual.h) runs it for the gradient.
#pragma once

#include <qjulia/kernels.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "dual.h"

namespace qjulia::kernels {

// ---- Helpers ---------------------------------------------------------------------------------

inline float valueOf(float a) { return a; }
inline double valueOf(double a) { return a; }

template <typename Num>
struct Quat {
    Num w, x, y, z;
};

template <typename Num>
Quat<Num> multiply(const Quat<Num>& a, const Quat<Num>& b) {
    return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

template <typename Num>
Quat<Num> scaled(const Quat<Num>& a, Num s) {
    return {a.w * s, a.x * s, a.y * s, a.z * s};
}

// How the general-power path raises z: exponent e, |z|^2 = r2, |v|^2 = v2. Returns z^e and
// writes |z|^e. Float runs the transcendental part in double (see distance-inl.h's PolarPower for
// why); double and the dual numbers run it in their own type.
template <typename Num, typename T>
Quat<Num> polarPower(const Quat<Num>& z, Num r2, Num v2, T exponent, Num& normPower) {
    using std::acos, std::cos, std::exp, std::log, std::sin, std::sqrt;
    if constexpr (std::is_same_v<Num, float>) {
        double normPowerWide;
        const Quat<double> wide = polarPower(Quat<double>{z.w, z.x, z.y, z.z}, double(r2),
                                             double(v2), double(exponent), normPowerWide);
        normPower = float(normPowerWide);
        return {float(wide.w), float(wide.x), float(wide.y), float(wide.z)};
    }
    if (!(valueOf(r2) > 0)) {
        normPower = Num(T(0));
        return {Num(T(0)), Num(T(0)), Num(T(0)), Num(T(0))};
    }
    const Num r = sqrt(r2);
    Num cosTheta = z.w / r;
    if (valueOf(cosTheta) > T(1)) cosTheta = Num(T(1));
    if (valueOf(cosTheta) < T(-1)) cosTheta = Num(T(-1));
    const Num angle = acos(cosTheta) * Num(exponent);
    normPower = exp(log(r2) * Num(exponent * T(0.5)));
    const Num s = sqrt(v2);
    const Num vectorScale = valueOf(s) > 0 ? normPower * sin(angle) / s : Num(T(0));
    return {normPower * cos(angle), z.x * vectorScale, z.y * vectorScale, z.z * vectorScale};
}

// ---- One point -------------------------------------------------------------------------------

template <typename Num>
struct PointResult {
    Num distance;
    int32_t iterations;
    Num smoothIterations;
    Num trapMinNorm;
    Num trapMinPlane[4];
    int32_t usefulIterations;  // f applications performed
};

template <typename T, typename Num>
PointResult<Num> iteratePoint(const PreparedFractal<T>& f, Num px, Num py, Num pz) {
    using std::abs, std::log, std::log2, std::sqrt;
    const FractalParams<T>& params = f.params;
    const Slice<T>& s = f.slice;
    const Quat<Num> q{
        Num(s.origin.w) + px * Num(s.basis[0].w) + py * Num(s.basis[1].w) + pz * Num(s.basis[2].w),
        Num(s.origin.x) + px * Num(s.basis[0].x) + py * Num(s.basis[1].x) + pz * Num(s.basis[2].x),
        Num(s.origin.y) + px * Num(s.basis[0].y) + py * Num(s.basis[1].y) + pz * Num(s.basis[2].y),
        Num(s.origin.z) + px * Num(s.basis[0].z) + py * Num(s.basis[1].z) + pz * Num(s.basis[2].z)};
    const bool mandelbrot = params.formula == FractalFormula::Mandelbrot;
    const bool quaternionDerivative = params.derivative == DerivativeMode::Quaternion;
    const Num zero(T(0)), one(T(1));
    const Num m = mandelbrot ? one : zero;

    Quat<Num> z = mandelbrot ? Quat<Num>{Num(params.z0.w), Num(params.z0.x), Num(params.z0.y),
                                         Num(params.z0.z)}
                             : q;
    const Quat<Num> c =
        mandelbrot ? q
                   : Quat<Num>{Num(params.c.w), Num(params.c.x), Num(params.c.y), Num(params.c.z)};
    Quat<Num> dz{mandelbrot ? zero : one, zero, zero, zero};
    Num dr = mandelbrot ? zero : one;  // |z'| (Mandelbrot) or |z'|^2 (Julia), scalar mode
    const T p = params.power;
    const int powerKind = p == T(2) ? 2 : (p == T(3) ? 3 : 0);

    PointResult<Num> out{};
    const T inf = std::numeric_limits<T>::infinity();
    T minR2 = inf, minAbs[4] = {inf, inf, inf, inf};
    Num r2 = zero;
    int n = 0;
    bool escaped = false;
    for (;; ++n) {
        const Num v2 = z.x * z.x + z.y * z.y + z.z * z.z;
        r2 = z.w * z.w + v2;
        minR2 = std::min(minR2, valueOf(r2));
        minAbs[0] = std::min(minAbs[0], std::abs(valueOf(z.w)));
        minAbs[1] = std::min(minAbs[1], std::abs(valueOf(z.x)));
        minAbs[2] = std::min(minAbs[2], std::abs(valueOf(z.y)));
        minAbs[3] = std::min(minAbs[3], std::abs(valueOf(z.z)));
        if (valueOf(r2) > f.bailoutSquared) {
            escaped = true;
            break;
        }
        if (n == params.maxIterations) break;

        Quat<Num> zp;  // z^p
        if (powerKind == 2) {
            const Num twoW = z.w + z.w;
            zp = {z.w * z.w - v2, twoW * z.x, twoW * z.y, twoW * z.z};
            if (quaternionDerivative) {
                dz = scaled(multiply(z, dz), Num(T(2)));
            } else if (mandelbrot) {
                dr = Num(T(2)) * sqrt(r2) * dr;
            } else {
                dr = dr * (Num(T(4)) * r2);
            }
        } else if (powerKind == 3) {
            const Num twoW = z.w + z.w;
            const Quat<Num> z2{z.w * z.w - v2, twoW * z.x, twoW * z.y, twoW * z.z};
            zp = multiply(z2, z);
            if (quaternionDerivative) {
                dz = scaled(multiply(z2, dz), Num(T(3)));
            } else if (mandelbrot) {
                dr = Num(T(3)) * r2 * dr;
            } else {
                dr = dr * (Num(T(9)) * r2 * r2);
            }
        } else if (quaternionDerivative) {
            Num normPower;
            const Quat<Num> zpm1 = polarPower(z, r2, v2, p - T(1), normPower);
            zp = multiply(zpm1, z);
            dz = scaled(multiply(zpm1, dz), Num(p));
        } else {
            Num normPower;
            zp = polarPower(z, r2, v2, p, normPower);
            // |z|^(p-1) = |z|^p / |z|; zero when z is.
            if (mandelbrot) {
                const Num ratio = valueOf(r2) > 0 ? normPower / sqrt(r2) : zero;
                dr = Num(p) * ratio * dr;
            } else {
                const Num ratio2 = valueOf(r2) > 0 ? normPower * normPower / r2 : zero;
                dr = dr * (Num(p * p) * ratio2);
            }
        }
        if (quaternionDerivative) {
            dz.w = dz.w + m;
        } else if (mandelbrot) {
            dr = dr + m;
        }
        z = {zp.w + c.w, zp.x + c.x, zp.y + c.y, zp.z + c.z};
    }

    out.iterations = escaped ? n : params.maxIterations + 1;
    out.usefulIterations = n;
    out.trapMinNorm = Num(std::sqrt(minR2));
    for (int i = 0; i < 4; ++i) out.trapMinPlane[i] = Num(minAbs[i]);
    if (!escaped) {
        out.distance = zero;
        out.smoothIterations = Num(T(params.maxIterations + 1));
        return out;
    }
    // 0.5 |z| ln|z| = 0.25 sqrt(r2) ln(r2).
    const Num logR2 = log(r2);
    Num derivativeSquared;
    if (quaternionDerivative)
        derivativeSquared = dz.w * dz.w + dz.x * dz.x + dz.y * dz.y + dz.z * dz.z;
    else
        derivativeSquared = mandelbrot ? dr * dr : dr;
    if (!(valueOf(derivativeSquared) < inf)) {
        out.distance = zero;  // |z'| overflowed: the point is within rounding of the set
    } else {
        out.distance = Num(T(0.25)) * sqrt(r2 / derivativeSquared) * logR2;
    }
    out.smoothIterations =
        Num(T(n + 1)) - Num(f.inverseLog2Power) * Num(log2(valueOf(logR2) * T(0.5) / f.logBailout));
    return out;
}

}  // namespace qjulia::kernels
