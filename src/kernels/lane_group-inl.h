// src/kernels/lane_group-inl.h: one vector of orbits and its step, z <- z^p + c with the
// derivative and the escape test, for the distance-estimate kernel (distance-inl.h).
//
// The maths is reference.h's (seed eq. 4 for the Hamilton product, eqs. 10-12 for the polar
// power, Hart, Sandin & Kauffman 1989 for the derivative); this file holds how a vector of lanes
// carries it: which state each lane keeps, and how a finished lane's record stays in place while
// the rest of its vector iterates on.
//
// Per-target include guard, as Highway's skeleton-inl.h.
#if defined(QJULIA_KERNELS_LANE_GROUP_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef QJULIA_KERNELS_LANE_GROUP_INL_H_
#undef QJULIA_KERNELS_LANE_GROUP_INL_H_
#else
#define QJULIA_KERNELS_LANE_GROUP_INL_H_
#endif

#include <qjulia/kernels.h>

#include <cstddef>
#include <limits>

#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"
#include "src/kernels/masked-inl.h"

HWY_BEFORE_NAMESPACE();
namespace qjulia::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- Compile-time configuration --------------------------------------------------------------

// Where the deferred factor 4 of Config::kDeferredFour pays: on AVX2 its periodic rescale
// branch cost more than the multiply it saves.
constexpr bool kDeferredFourTarget = HWY_TARGET == HWY_AVX3 || HWY_TARGET == HWY_AVX3_DL;

// kPower: 2 or 3 for the exact products, 0 for the general polar form.
// kNoK: z^2 + c with a scalar z' whose orbits all have a k component of 0 (OrbitsAvoidK).
// kPlanarC: a Julia z^2 + c with a scalar z' whose c lies in the w, i plane (PlanarJuliaConstant).
template <bool kMandelbrot_, int kPower_, bool kQuaternionDerivative_, bool kTraps_,
          bool kNoK_ = false, bool kPlanarC_ = false>
struct Config {
    // A scalar |z'| (one vector) stays frozen in finished lanes, so it is its own record: a blend
    // per step either way, but one live vector fewer per group, and four groups' state is more
    // than AVX-512's 32 registers. A quaternion z' (four vectors) leaves a record of |z'|^2.
    static constexpr bool kFrozenDerivative = !kQuaternionDerivative_;
    // Julia z^2 + c tracks |z'|^2 <- 4 |z|^2 |z'|^2 as |z'|^2 / 4^n: one multiply per step
    // instead of two, in a loop bound by its multiplies. Scaling by a power of two is exact, so
    // the record times 4^n is bit for bit the reference's product. Every 16 steps the live lanes
    // take back 4^16, which keeps the scaled value within 2^30 of the true one (no early
    // underflow), and Finish multiplies by the 4^(n mod 16) that is left.
    static constexpr bool kDeferredFour =
        kPower_ == 2 && !kMandelbrot_ && !kQuaternionDerivative_ && kDeferredFourTarget;
    // Refill the lane groups two at a time (RunChunk) where a step is cheap enough, and orbits
    // short enough, that a mispredicted refill costs more than the lanes a pair leaves idle.
    static constexpr bool kPairedRefills = !kQuaternionDerivative_;
    // |z|^2 in Test as (z0^2 + z1^2) + (z2^2 + z3^2), two chains of two and an add, shorter than
    // four chained multiply-adds on the path from one step's z to the next. It pays where that
    // path bounds the step, z^2 with a scalar |z'|, and costs where the step is bound by its
    // multiplies, as with a quaternion z' or z^3, which keep the chain of four
    // (docs/performance.md).
    static constexpr bool kPairwiseNorm = kPower_ == 2 && !kQuaternionDerivative_;
    // Steps in two forms, the common one and the special ones (NextEvent), where that pays:
    // Julia sets 1-8% faster (the standard case most); Mandelbrot's per-lane c already spills
    // four groups' state, and two copies of its step made it 5% slower, so each of its steps
    // tests for both events.
    static constexpr bool kCommonSteps = !kMandelbrot_;
    // Where neither the slice's points nor the formula's fixed quaternion (Julia's c,
    // Mandelbrot's z_0) have a k component, z's k stays 0 through z^2 + c (its update is
    // 2 w k + 0), so a step computes three components instead of four: one multiply-add fewer in
    // the update and one multiply in |z|^2, and four groups' z (and Mandelbrot's per-lane c)
    // take 4 registers fewer each. The classic slice w + x i + y j is the common case. The
    // results are bit for bit those of the four-component step: k is +-0 there, its square +0,
    // and x + +0 == x for the non-negative partial sums of |z|^2.
    static constexpr bool kNoK = kNoK_;
    static_assert(!kNoK || (kPower_ == 2 && !kQuaternionDerivative_));
    static constexpr int kComponents = kNoK ? 3 : 4;
    // Where Julia's c has no j and k parts (c = a + b i, the classic choice, the standard case's
    // and the default scene's), z's j and k update as 2 w z_j and 2 w z_k: products, not
    // multiply-adds of c_j = c_k = 0. The same instructions, but the two broadcasts of c_j and
    // c_k no longer take a register each; four groups' state is more than AVX-512's 32
    // registers, and GCC spilled two |z'|^2 fewer for them (docs/performance.md). The results
    // are bit for bit the multiply-adds': 2 w z_j + 0 rounds as 2 w z_j does, and differs only
    // where the product is -0, whose sign no output reads (z_j enters only squared, or as |z_j|
    // in the traps).
    static constexpr bool kPlanarC = kPlanarC_;
    static_assert(!kPlanarC || (!kMandelbrot_ && kPower_ == 2 && !kQuaternionDerivative_));
    static constexpr bool kMandelbrot = kMandelbrot_;
    static constexpr int kPower = kPower_;
    static constexpr bool kQuaternionDerivative = kQuaternionDerivative_;
    static constexpr bool kTraps = kTraps_;
};

// ---- Uniform constants, broadcast once -------------------------------------------------------

template <class D>
struct Constants {
    using T = hn::TFromD<D>;
    using V = hn::Vec<D>;
    // Only what the stepping uses: a call is often a few points (the renderer's march rounds), and
    // building this was a visible part of it. The slice map's and Finish's constants are set where
    // they are needed (MapToSlice, Finish).
    V c[4];   // Julia constant
    V z0[4];  // Mandelbrot start
    T exponent, exponentMinusOne;
    V bailoutSquared, power, powerSquared;
    T stayThreshold[2];  // a lane stays live while |z|^2 <= this; [1] on the last step
    size_t maxIterations;
    V zero, one, two, three, four, nine, infinity;
    V fourToThe16;  // kDeferredFour's periodic rescale

    Constants(D d, const PreparedFractal<T>& f) {
        for (int i = 0; i < 4; ++i) {
            c[i] = hn::Set(d, f.params.c[i]);
            z0[i] = hn::Set(d, f.params.z0[i]);
        }
        const T p = f.params.power;
        bailoutSquared = hn::Set(d, f.bailoutSquared);
        stayThreshold[0] = f.bailoutSquared;
        stayThreshold[1] = T(-1);
        exponent = p;
        exponentMinusOne = p - T(1);
        power = hn::Set(d, p);
        powerSquared = hn::Set(d, p * p);
        maxIterations = size_t(f.params.maxIterations);
        zero = hn::Zero(d);
        one = hn::Set(d, T(1));
        two = hn::Set(d, T(2));
        three = hn::Set(d, T(3));
        four = hn::Set(d, T(4));
        nine = hn::Set(d, T(9));
        fourToThe16 = hn::Set(d, T(4294967296.0));
        infinity = hn::Set(d, std::numeric_limits<T>::infinity());
    }
};

// ---- One vector of lanes ---------------------------------------------------------------------

template <class D>
struct LaneGroup {
    using V = hn::Vec<D>;
    V z[4];
    // |z|^2 of the current z, from its escape test; frozen once the lane finishes, so that it is
    // also the lane's record (a finished lane's z iterates on into garbage, which r2 then
    // ignores). The next step reads it for the derivative and for w^2 - |v|^2 = 2 w w - |z|^2:
    // keeping |v|^2 instead cost the step one more FMA to rebuild |z|^2, and a separate record
    // one more register per group, of which four groups have none to spare.
    V r2;
    V c[4];     // per-lane c (Mandelbrot only)
    V dz[4];    // z' (quaternion mode); dz[0] alone is |z'| or |z'|^2 in scalar mode
    V trap[5];  // min |z|^2, min |w|, |x|, |y|, |z|
    // n, the updates the lane's point has had: counted while it is live, so that it is the
    // lane's record as it finishes (exact in T up to 10^7).
    V iterations;
    size_t steps;  // the group's updates since its lanes were filled: the same for every lane
    // The first count of updates after `steps` whose step is not the common one (NextEvent).
    size_t nextEvent;
    // What finished lanes left behind, until they are written out.
    V recordDerivative2;  // only with a quaternion z' (kFrozenDerivative)
    V recordTrap[5];
    hn::Mask<D> live;  // lanes whose point is still iterating
    size_t first;      // the stream index of lane 0's point
};

// |z'|^2 in each mode.
template <class C, class D>
HWY_INLINE hn::Vec<D> DerivativeSquared(const LaneGroup<D>& g) {
    if constexpr (C::kQuaternionDerivative) {
        return hn::MulAdd(
            g.dz[3], g.dz[3],
            hn::MulAdd(g.dz[2], g.dz[2], hn::MulAdd(g.dz[1], g.dz[1], hn::Mul(g.dz[0], g.dz[0]))));
    } else if constexpr (C::kMandelbrot) {
        return hn::Mul(g.dz[0], g.dz[0]);
    } else {
        return g.dz[0];
    }
}

// Hamilton product (seed eq. 4) of vectors of quaternions.
template <class V>
HWY_INLINE void Multiply(const V a[4], const V b[4], V out[4]) {
    const V w = hn::NegMulAdd(
        a[3], b[3], hn::NegMulAdd(a[2], b[2], hn::MulSub(a[0], b[0], hn::Mul(a[1], b[1]))));
    const V x = hn::NegMulAdd(a[3], b[2],
                              hn::MulAdd(a[2], b[3], hn::MulAdd(a[0], b[1], hn::Mul(a[1], b[0]))));
    const V y = hn::MulAdd(a[3], b[1],
                           hn::MulAdd(a[2], b[0], hn::NegMulAdd(a[1], b[3], hn::Mul(a[0], b[2]))));
    const V z = hn::MulAdd(a[3], b[0],
                           hn::NegMulAdd(a[2], b[1], hn::MulAdd(a[1], b[2], hn::Mul(a[0], b[3]))));
    out[0] = w;
    out[1] = x;
    out[2] = y;
    out[3] = z;
}

// z^e in polar form (reference.h's polarPower); writes |z|^e.
template <class D>
HWY_INLINE void PolarPowerCore(D d, const hn::Vec<D> z[4], hn::Vec<D> r2, hn::Vec<D> v2,
                               hn::TFromD<D> exponent, hn::Vec<D> out[4], hn::Vec<D>& normPower) {
    using T = hn::TFromD<D>;
    using V = hn::Vec<D>;
    const V zero = hn::Zero(d), one = hn::Set(d, T(1));
    const auto nonZero = hn::Gt(r2, zero);
    const V r = hn::Sqrt(r2);
    const V safeR = hn::IfThenElse(nonZero, r, one);
    const V cosTheta = hn::Min(hn::Max(hn::Div(z[0], safeR), hn::Neg(one)), one);
    const V angle = hn::Mul(hn::Acos(d, cosTheta), hn::Set(d, exponent));
    const V safeR2 = hn::IfThenElse(nonZero, r2, one);
    normPower = hn::IfThenElseZero(
        nonZero, hn::Exp(d, hn::Mul(hn::Log(d, safeR2), hn::Set(d, exponent * T(0.5)))));
    const V s = hn::Sqrt(v2);
    const auto vectorNonZero = hn::Gt(s, zero);
    const V vectorScale = hn::IfThenElseZero(
        vectorNonZero,
        hn::Div(hn::Mul(normPower, hn::Sin(d, angle)), hn::IfThenElse(vectorNonZero, s, one)));
    out[0] = hn::Mul(normPower, hn::Cos(d, angle));
    out[1] = hn::Mul(z[1], vectorScale);
    out[2] = hn::Mul(z[2], vectorScale);
    out[3] = hn::Mul(z[3], vectorScale);
}

// The polar power, with the transcendental part in double for float lanes. Near the surface an
// orbit amplifies every rounding error by |z'|; a few ulps from float exp/log/acos would leave
// the distance estimate 1e-3 off there, while double keeps it within float rounding. The scalar
// reference does the same (reference.h), so both are as exact as float arithmetic allows.
template <class D>
HWY_INLINE void PolarPower(D d, const hn::Vec<D> z[4], hn::Vec<D> r2, hn::Vec<D> v2,
                           hn::TFromD<D> exponent, hn::Vec<D> out[4], hn::Vec<D>& normPower) {
    using T = hn::TFromD<D>;
    if constexpr (sizeof(T) == 8) {
        PolarPowerCore(d, z, r2, v2, exponent, out, normPower);
    } else {
#if HWY_TARGET == HWY_SCALAR
        // One lane: promote it whole (there are no halves).
        const hn::Rebind<double, D> dd;
        using VD = hn::Vec<decltype(dd)>;
        const VD zd[4] = {hn::PromoteTo(dd, z[0]), hn::PromoteTo(dd, z[1]), hn::PromoteTo(dd, z[2]),
                          hn::PromoteTo(dd, z[3])};
        VD outd[4], normd;
        PolarPowerCore(dd, zd, hn::PromoteTo(dd, r2), hn::PromoteTo(dd, v2), double(exponent), outd,
                       normd);
        for (int i = 0; i < 4; ++i) out[i] = hn::DemoteTo(d, outd[i]);
        normPower = hn::DemoteTo(d, normd);
#else
        const hn::Half<D> dh;
        const hn::Rebind<double, decltype(dh)> dd;
        using VD = hn::Vec<decltype(dd)>;
        auto half = [&](bool upper, hn::Vec<D> v) {
            return hn::PromoteTo(dd, upper ? hn::UpperHalf(dh, v) : hn::LowerHalf(dh, v));
        };
        VD result[2][4], norms[2];
        for (int h = 0; h < 2; ++h) {
            const VD zd[4] = {half(h, z[0]), half(h, z[1]), half(h, z[2]), half(h, z[3])};
            PolarPowerCore(dd, zd, half(h, r2), half(h, v2), double(exponent), result[h], norms[h]);
        }
        for (int i = 0; i < 4; ++i)
            out[i] = hn::Combine(d, hn::DemoteTo(dh, result[1][i]), hn::DemoteTo(dh, result[0][i]));
        normPower = hn::Combine(d, hn::DemoteTo(dh, norms[1]), hn::DemoteTo(dh, norms[0]));
#endif
    }
}

// |v|^2 of z's vector part.
template <class V>
HWY_INLINE V VectorNormSquared(const V z[4]) {
    return hn::MulAdd(z[3], z[3], hn::MulAdd(z[2], z[2], hn::Mul(z[1], z[1])));
}

// The escape test of every lane of g on its current z: a lane stays live while |z|^2 is within
// the bailout and the group has steps left. Lanes that finish keep their records in place
// (|z|^2, |z'| and n are frozen; a quaternion z' and the traps leave records here); they iterate
// on harmlessly until the whole group is refilled. Whether a lane escaped is told later by its
// recorded |z|^2 against the bailout. `threshold` is the bailout's square, or on the group's last
// step -1, which no |z|^2 is within: the iteration limit folded into the compare.
template <class C, class D>
HWY_INLINE void Test(LaneGroup<D>& g, hn::Vec<D> threshold) {
    using V = hn::Vec<D>;
    const auto live = g.live;
    // |z|^2 into the live lanes. AVX-512 merges it there in each operation, others blend once.
    if constexpr (C::kPairwiseNorm) {
        const V low = hn::MulAdd(g.z[0], g.z[0], hn::Mul(g.z[1], g.z[1]));
        // kNoK: z2^2 as a multiply-add of 0, which rounds as the product does (z2^2 + 0 is z2^2
        // for z2^2 >= 0), and which no compiler fuses with the add below: a plain product would
        // let GCC's FP contraction make z0^2 + z1^2 + z2^2 one multiply-add on the targets whose
        // add is unmasked, and round differently from the four-component step.
        const V high = C::kNoK ? hn::MulAdd(g.z[2], g.z[2], hn::Zero(hn::DFromV<V>()))
                               : hn::MulAdd(g.z[2], g.z[2], hn::Mul(g.z[3], g.z[3]));
        if constexpr (kMaskedNative<V>) {
            g.r2 = AddWhere(live, low, high, g.r2);
        } else {
            g.r2 = hn::IfThenElse(live, hn::Add(low, high), g.r2);
        }
    } else if constexpr (kMaskedNative<V>) {
        g.r2 = MulWhere(live, g.z[1], g.z[1], g.r2);
        g.r2 = MulAddWhere(live, g.z[2], g.z[2], g.r2);
        g.r2 = MulAddWhere(live, g.z[3], g.z[3], g.r2);
        g.r2 = MulAddWhere(live, g.z[0], g.z[0], g.r2);
    } else {
        g.r2 = hn::IfThenElse(live, hn::MulAdd(g.z[0], g.z[0], VectorNormSquared(g.z)), g.r2);
    }
    if constexpr (C::kTraps) {
        g.trap[0] = hn::Min(g.trap[0], g.r2);
        for (int i = 0; i < 4; ++i) g.trap[i + 1] = hn::Min(g.trap[i + 1], hn::Abs(g.z[i]));
    }
    // Unmasked: a finished lane cannot pass again. One that escaped keeps its |z|^2, above the
    // bailout's square; an empty one was filled with infinity (Refill); and the lanes that the
    // last step retires within the bailout are stepped no more, since a group that has taken
    // its last step is all done and is refilled before it steps again (a pair's two groups are
    // filled together and take their last steps together). The live lanes' old mask is then dead
    // here, so its register is free for the new one: the masked compare had GCC keep both and
    // copy masks through general registers on every step.
    g.live = hn::Le(g.r2, threshold);
    if constexpr (!C::kFrozenDerivative || C::kTraps) {
        const auto newlyDone = hn::AndNot(g.live, live);
        if constexpr (!C::kFrozenDerivative)
            g.recordDerivative2 =
                hn::IfThenElse(newlyDone, DerivativeSquared<C>(g), g.recordDerivative2);
        if constexpr (C::kTraps) {
            for (int i = 0; i < 5; ++i)
                g.recordTrap[i] = hn::IfThenElse(newlyDone, g.trap[i], g.recordTrap[i]);
        }
    }
}

// The threshold of Test after `steps` updates (Constants::stayThreshold).
template <class D>
HWY_INLINE hn::Vec<D> ThresholdAfter(D d, const Constants<D>& k, size_t steps) {
    return hn::Set(d, k.stayThreshold[steps == k.maxIterations]);
}

// The first count of updates after `steps` whose step is special: the group's last one (its
// threshold is -1), or with kDeferredFour one that takes 4^16 back. Every other step compares
// with the bailout in a register and tests no counter: looking the threshold up and testing for
// the rescale on every step took six of a step's 27 or so instructions (docs/performance.md).
template <class C, class D>
HWY_INLINE size_t NextEvent(const Constants<D>& k, size_t steps) {
    size_t next = k.maxIterations;
    if constexpr (C::kDeferredFour) next = HWY_MIN(next, (steps / 16 + 1) * 16);
    return next;
}

// One step of every lane of g: z <- z^p + c and the derivative, then the escape test of the new
// z. Updating first means a group stops on the step that finds its last escape, instead of
// paying one more update after it (z_0 is tested when the lanes are filled).
// kSpecial: the step that brings the group to g.nextEvent updates (StepGroup picks it).
template <class C, bool kSpecial, class D>
HWY_INLINE void Step(D d, const Constants<D>& k, LaneGroup<D>& g) {
    using V = hn::Vec<D>;
    const V r2 = g.r2;
    const V* c = C::kMandelbrot ? g.c : k.c;
    const V derivativeBefore = g.dz[0];
    V zp[4];
    if constexpr (C::kPower == 2) {
        const V twoW = hn::Add(g.z[0], g.z[0]);
        if constexpr (C::kQuaternionDerivative) {
            V product[4];
            Multiply(g.z, g.dz, product);
            for (int i = 0; i < 4; ++i) g.dz[i] = hn::Mul(product[i], k.two);
        } else if constexpr (C::kMandelbrot) {
            g.dz[0] = hn::Mul(hn::Mul(k.two, hn::Sqrt(r2)), g.dz[0]);
        } else if constexpr (!C::kDeferredFour) {
            g.dz[0] = hn::Mul(g.dz[0], hn::Mul(k.four, r2));
        } else {
            const auto live = g.live;
            g.dz[0] = MulWhere(live, g.dz[0], r2, g.dz[0]);
            // Live lanes have had g.steps + 1 updates after this one: 16 of them take 4^16 back.
            if constexpr (kSpecial) {
                if (((g.steps + 1) & 15) == 0)
                    g.dz[0] = MulWhere(live, g.dz[0], k.fourToThe16, g.dz[0]);
            }
        }
        zp[0] = hn::MulAdd(twoW, g.z[0], hn::Sub(c[0], r2));
        zp[1] = hn::MulAdd(twoW, g.z[1], c[1]);
        for (int i = 2; i < C::kComponents; ++i)
            zp[i] = C::kPlanarC ? hn::Mul(twoW, g.z[i]) : hn::MulAdd(twoW, g.z[i], c[i]);
        for (int i = 0; i < C::kComponents; ++i) g.z[i] = zp[i];  // kNoK: z[3] stays 0
    } else {
        if constexpr (C::kPower == 3) {
            const V twoW = hn::Add(g.z[0], g.z[0]);
            const V z2[4] = {hn::MulSub(twoW, g.z[0], r2), hn::Mul(twoW, g.z[1]),
                             hn::Mul(twoW, g.z[2]), hn::Mul(twoW, g.z[3])};
            Multiply(z2, g.z, zp);
            if constexpr (C::kQuaternionDerivative) {
                V product[4];
                Multiply(z2, g.dz, product);
                for (int i = 0; i < 4; ++i) g.dz[i] = hn::Mul(product[i], k.three);
            } else if constexpr (C::kMandelbrot) {
                g.dz[0] = hn::Mul(hn::Mul(k.three, r2), g.dz[0]);
            } else {
                g.dz[0] = hn::Mul(g.dz[0], hn::Mul(hn::Mul(k.nine, r2), r2));
            }
        } else if constexpr (C::kQuaternionDerivative) {
            V zpm1[4];
            V normPower;
            PolarPower(d, g.z, r2, VectorNormSquared(g.z), k.exponentMinusOne, zpm1, normPower);
            Multiply(zpm1, g.z, zp);
            V product[4];
            Multiply(zpm1, g.dz, product);
            for (int i = 0; i < 4; ++i) g.dz[i] = hn::Mul(product[i], k.power);
        } else {
            V normPower;
            PolarPower(d, g.z, r2, VectorNormSquared(g.z), k.exponent, zp, normPower);
            const auto nonZero = hn::Gt(r2, k.zero);
            if constexpr (C::kMandelbrot) {
                const V ratio = hn::IfThenElseZero(
                    nonZero, hn::Div(normPower, hn::Sqrt(hn::IfThenElse(nonZero, r2, k.one))));
                g.dz[0] = hn::Mul(hn::Mul(k.power, ratio), g.dz[0]);
            } else {
                const V ratio2 = hn::IfThenElseZero(
                    nonZero,
                    hn::Div(hn::Mul(normPower, normPower), hn::IfThenElse(nonZero, r2, k.one)));
                g.dz[0] = hn::Mul(g.dz[0], hn::Mul(k.powerSquared, ratio2));
            }
        }
        for (int i = 0; i < 4; ++i) g.z[i] = hn::Add(zp[i], c[i]);
    }
    if constexpr (C::kMandelbrot) g.dz[0] = hn::Add(g.dz[0], k.one);
    if constexpr (C::kFrozenDerivative && !C::kDeferredFour)
        g.dz[0] = hn::IfThenElse(g.live, g.dz[0], derivativeBefore);
    // Counted in the live lanes only: a finished lane's count stays its record, with no per-lane
    // step counter to compare.
    g.iterations = AddWhere(g.live, g.iterations, k.one, g.iterations);
    g.steps += 1;
    if constexpr (kSpecial) {
        if constexpr (C::kCommonSteps) g.nextEvent = NextEvent<C>(k, g.steps);
        Test<C>(g, ThresholdAfter(d, k, g.steps));
    } else {
        Test<C>(g, k.bailoutSquared);
    }
}

// One step of g, the common one or, when it reaches g.nextEvent, the special one. The branch is
// taken once in 16 steps at most, and predicted.
template <class C, class D>
HWY_INLINE void StepGroup(D d, const Constants<D>& k, LaneGroup<D>& g) {
    if constexpr (!C::kCommonSteps) {
        Step<C, true>(d, k, g);  // every step tests for both events
    } else if (HWY_UNLIKELY(g.steps + 1 == g.nextEvent)) {
        Step<C, true>(d, k, g);
    } else {
        Step<C, false>(d, k, g);
    }
}

}  // namespace qjulia::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard
