// src/kernels/gradient_orbit.cpp: the orbit of Julia and Mandelbrot points of power 2 and 3 in
// forward-mode dual numbers, in Highway SIMD: the loop of the exact gradient (kernels.cpp,
// evaluateGradient).
//
// For z <- z^p + c (seed eq. 4 for the square, z^3 = z^2 z) with the scalar derivative of Hart,
// Sandin & Kauffman 1989 (Julia: z_0 = q and |z'|^2 <- p^2 |z|^(2p-2) |z'|^2; Mandelbrot:
// z_0 = z0, c = q and |z'| <- p |z|^(p-1) |z'| + 1), every quantity carries its partials with
// respect to the scene point (x, y, z), as Dual3 does in reference.h: (a b)' = a' b + a b',
// sqrt(a)' = a' / (2 sqrt(a)).
// The loop runs each lane until its orbit escapes or reaches maxIterations and records |z|^2 and
// the derivative there, and turns them into DE = 0.25 sqrt(r2 / |z'|^2) ln r2 and its gradient
// as the reference's Dual3 does; ln r2 itself comes from the C library's logf, lane by lane, for
// the reference's bits. (Finishing in Dual3 one point at a time, three divisions and a square
// root in a chain each, was a visible part of a frame.)
//
// The operations are the reference's, one for one and in its order, and the file is compiled
// without FP contraction: the gradient is bit-identical to the scalar dual-number loop, so the
// kernel choice never changes a normal. Shape of Highway's hwy/examples/skeleton.cc.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "src/kernels/gradient_orbit.cpp"
#include "src/kernels/gradient_orbit.h"

#include <cmath>

#include "hwy/foreach_target.h"  // IWYU pragma: keep
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace qjulia::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- Dual numbers of vectors -----------------------------------------------------------------

template <class D>
struct VDual {
    hn::Vec<D> value, d[3];
};

template <class D>
HWY_INLINE VDual<D> Constant(D d, float c) {
    const auto zero = hn::Zero(d);
    return {hn::Set(d, c), {zero, zero, zero}};
}
template <class D>
HWY_INLINE VDual<D> Add(const VDual<D>& a, const VDual<D>& b) {
    return {hn::Add(a.value, b.value),
            {hn::Add(a.d[0], b.d[0]), hn::Add(a.d[1], b.d[1]), hn::Add(a.d[2], b.d[2])}};
}
template <class D>
HWY_INLINE VDual<D> Sub(const VDual<D>& a, const VDual<D>& b) {
    return {hn::Sub(a.value, b.value),
            {hn::Sub(a.d[0], b.d[0]), hn::Sub(a.d[1], b.d[1]), hn::Sub(a.d[2], b.d[2])}};
}
template <class D>
HWY_INLINE VDual<D> Mul(const VDual<D>& a, const VDual<D>& b) {
    VDual<D> r;
    r.value = hn::Mul(a.value, b.value);
    for (int i = 0; i < 3; ++i)
        r.d[i] = hn::Add(hn::Mul(a.d[i], b.value), hn::Mul(a.value, b.d[i]));
    return r;
}
// The reference's sqrt (dual.h): the derivative factor 0.5 / sqrt(a), and 0 where sqrt(a) is.
template <class D>
HWY_INLINE VDual<D> Sqrt(D d, const VDual<D>& a) {
    const auto s = hn::Sqrt(a.value);
    const auto zero = hn::Zero(d);
    const auto factor = hn::IfThenElse(hn::Gt(s, zero), hn::Div(hn::Set(d, 0.5f), s), zero);
    return {s, {hn::Mul(factor, a.d[0]), hn::Mul(factor, a.d[1]), hn::Mul(factor, a.d[2])}};
}
// The reference's a / b (dual.h): q = a 1/b, and (a' - q b') 1/b.
template <class D>
HWY_INLINE VDual<D> Div(D d, const VDual<D>& a, const VDual<D>& b) {
    const auto inverse = hn::Div(hn::Set(d, 1.0f), b.value);
    const auto q = hn::Mul(a.value, inverse);
    VDual<D> r;
    r.value = q;
    for (int i = 0; i < 3; ++i) r.d[i] = hn::Mul(hn::Sub(a.d[i], hn::Mul(q, b.d[i])), inverse);
    return r;
}
template <class D>
HWY_INLINE VDual<D> Select(hn::Mask<D> m, const VDual<D>& a, const VDual<D>& b) {
    return {hn::IfThenElse(m, a.value, b.value),
            {hn::IfThenElse(m, a.d[0], b.d[0]), hn::IfThenElse(m, a.d[1], b.d[1]),
             hn::IfThenElse(m, a.d[2], b.d[2])}};
}

// The quaternion product a b, each component's terms in the reference's order (reference.h).
template <class D>
HWY_INLINE void QuaternionMul(const VDual<D> a[4], const VDual<D> b[4], VDual<D> out[4]) {
    out[0] = Sub(Sub(Sub(Mul(a[0], b[0]), Mul(a[1], b[1])), Mul(a[2], b[2])), Mul(a[3], b[3]));
    out[1] = Sub(Add(Add(Mul(a[0], b[1]), Mul(a[1], b[0])), Mul(a[2], b[3])), Mul(a[3], b[2]));
    out[2] = Add(Add(Sub(Mul(a[0], b[2]), Mul(a[1], b[3])), Mul(a[2], b[0])), Mul(a[3], b[1]));
    out[3] = Add(Sub(Add(Mul(a[0], b[3]), Mul(a[1], b[2])), Mul(a[2], b[1])), Mul(a[3], b[0]));
}

// ---- Per target ------------------------------------------------------------------------------

template <bool kMandelbrot, int kPower>
void IterateDual(const PreparedFractal<float>& f, const float* x, const float* y, const float* z,
                 std::size_t count, float* const* gradient) {
    using D = hn::ScalableTag<float>;
    const D d;
    constexpr std::size_t kMax = HWY_MAX_BYTES / sizeof(float);
    const std::size_t lanes = hn::Lanes(d);
    const Slice<float>& s = f.slice;
    const auto bailoutSquared = hn::Set(d, f.bailoutSquared);
    // Julia's constant c; Mandelbrot's constant is its first iterate z0.
    const Quaternion<float>& fixed = kMandelbrot ? f.params.z0 : f.params.c;
    const VDual<D> constant[4] = {Constant(d, fixed.w), Constant(d, fixed.x), Constant(d, fixed.y),
                                  Constant(d, fixed.z)};
    const VDual<D> one = Constant(d, 1.0f), two = Constant(d, 2.0f), three = Constant(d, 3.0f),
                   four = Constant(d, 4.0f), nine = Constant(d, 9.0f);
    const int maxIterations = f.params.maxIterations;

    for (std::size_t i = 0; i < count; i += lanes) {
        HWY_ALIGN float px[kMax] = {}, py[kMax] = {}, pz[kMax] = {};
        const std::size_t valid = count - i < lanes ? count - i : lanes;
        for (std::size_t j = 0; j < valid; ++j) {
            px[j] = x[i + j];
            py[j] = y[i + j];
            pz[j] = z[i + j];
        }
        // The point as duals: x' = (1, 0, 0), y' = (0, 1, 0), z' = (0, 0, 1).
        VDual<D> p[3];
        for (int a = 0; a < 3; ++a) {
            p[a] = Constant(d, 0.0f);
            p[a].d[a] = hn::Set(d, 1.0f);
        }
        p[0].value = hn::Load(d, px);
        p[1].value = hn::Load(d, py);
        p[2].value = hn::Load(d, pz);
        // q = o + x e1 + y e2 + z e3, left to right as in reference.h: Julia's z_0, Mandelbrot's c.
        VDual<D> q[4];
        const float* origin = &s.origin.w;
        for (int k = 0; k < 4; ++k) {
            const float b[3] = {(&s.basis[0].w)[k], (&s.basis[1].w)[k], (&s.basis[2].w)[k]};
            q[k] = Add(Add(Add(Constant(d, origin[k]), Mul(p[0], Constant(d, b[0]))),
                           Mul(p[1], Constant(d, b[1]))),
                       Mul(p[2], Constant(d, b[2])));
        }
        VDual<D> zq[4], c[4];
        for (int k = 0; k < 4; ++k) {
            zq[k] = kMandelbrot ? constant[k] : q[k];
            c[k] = kMandelbrot ? q[k] : constant[k];
        }
        VDual<D> dr = kMandelbrot ? Constant(d, 0.0f) : one;
        VDual<D> recordR2 = one, recordDr = one;
        auto done = hn::Not(hn::FirstN(d, valid));
        auto escaped = hn::Not(hn::FirstN(d, lanes));  // none
        for (int n = 0;; ++n) {
            const VDual<D> v2 = Add(Add(Mul(zq[1], zq[1]), Mul(zq[2], zq[2])), Mul(zq[3], zq[3]));
            const VDual<D> r2 = Add(Mul(zq[0], zq[0]), v2);
            const auto escapesNow = hn::AndNot(done, hn::Gt(r2.value, bailoutSquared));
            escaped = hn::Or(escaped, escapesNow);
            const auto finishes =
                n == maxIterations ? hn::Not(done) : escapesNow;  // the reference's two breaks
            recordR2 = Select(finishes, r2, recordR2);
            recordDr = Select(finishes, dr, recordDr);
            done = hn::Or(done, finishes);
            if (hn::AllTrue(d, done)) break;
            const VDual<D> twoW = Add(zq[0], zq[0]);
            const VDual<D> z2[4] = {Sub(Mul(zq[0], zq[0]), v2), Mul(twoW, zq[1]), Mul(twoW, zq[2]),
                                    Mul(twoW, zq[3])};
            VDual<D> zp[4];
            if constexpr (kPower == 2) {
                for (int k = 0; k < 4; ++k) zp[k] = z2[k];
                if (kMandelbrot)
                    dr = Mul(Mul(two, Sqrt(d, r2)), dr);
                else
                    dr = Mul(dr, Mul(four, r2));
            } else {  // z^3 = z^2 z
                QuaternionMul(z2, zq, zp);
                if (kMandelbrot)
                    dr = Mul(Mul(three, r2), dr);
                else
                    dr = Mul(dr, Mul(Mul(nine, r2), r2));
            }
            if (kMandelbrot) dr = Add(dr, one);
            for (int k = 0; k < 4; ++k) zq[k] = Add(zp[k], c[k]);
        }
        // The estimate's gradient, in the reference's operations (kernels.cpp's evaluateGradient
        // for the other cases): ln r2 with the C library's logf in each escaped lane.
        const VDual<D> derivativeSquared = kMandelbrot ? Mul(recordDr, recordDr) : recordDr;
        HWY_ALIGN float r2Lanes[kMax], logLanes[kMax] = {};
        hn::Store(recordR2.value, d, r2Lanes);
        uint8_t escapedBytes[8] = {};
        hn::StoreMaskBits(d, escaped, escapedBytes);
        const uint32_t escapedBits = escapedBytes[0] | uint32_t(escapedBytes[1]) << 8;
        for (std::size_t j = 0; j < valid; ++j)
            if (escapedBits >> j & 1) logLanes[j] = std::log(r2Lanes[j]);
        VDual<D> logR2;
        logR2.value = hn::Load(d, logLanes);
        const auto inverseR2 = hn::Div(hn::Set(d, 1.0f), recordR2.value);
        for (int a = 0; a < 3; ++a) logR2.d[a] = hn::Mul(inverseR2, recordR2.d[a]);
        const VDual<D> estimate =
            Mul(Mul(Constant(d, 0.25f), Sqrt(d, Div(d, recordR2, derivativeSquared))), logR2);
        const auto finite = hn::Lt(derivativeSquared.value, hn::Set(d, HUGE_VALF));
        const auto kept = hn::And(escaped, finite);  // elsewhere the reference's Dual(0)
        for (int a = 0; a < 3; ++a) {
            if (!gradient[a]) continue;
            const auto g = hn::IfThenElseZero(kept, estimate.d[a]);
            if (valid == lanes) {
                hn::StoreU(g, d, gradient[a] + i);
            } else {
                HWY_ALIGN float gLanes[kMax];
                hn::Store(g, d, gLanes);
                for (std::size_t j = 0; j < valid; ++j) gradient[a][i + j] = gLanes[j];
            }
        }
    }
}

void DualOrbitGradient(const PreparedFractal<float>& f, const float* x, const float* y,
                       const float* z, std::size_t count, float* const* gradient) {
    const bool mandelbrot = f.params.formula == FractalFormula::Mandelbrot;
    if (f.params.power == 3)
        mandelbrot ? IterateDual<true, 3>(f, x, y, z, count, gradient)
                   : IterateDual<false, 3>(f, x, y, z, count, gradient);
    else
        mandelbrot ? IterateDual<true, 2>(f, x, y, z, count, gradient)
                   : IterateDual<false, 2>(f, x, y, z, count, gradient);
}

}  // namespace qjulia::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

// ---- Dispatch (compiled once) ----------------------------------------------------------------

#if HWY_ONCE
#include "src/kernels/dispatch.h"

namespace qjulia::kernels {

HWY_EXPORT(DualOrbitGradient);

void dualOrbitGradient(int64_t target, const PreparedFractal<float>& fractal, const float* x,
                       const float* y, const float* z, std::size_t count,
                       float* const gradient[3]) {
    QJULIA_DISPATCH(DualOrbitGradient, target)(fractal, x, y, z, count, gradient);
}

}  // namespace qjulia::kernels
#endif  // HWY_ONCE
