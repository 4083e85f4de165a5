// tests/interpolation_test.cpp: SLERP (seed eqs. 21-22) and squad keyframe splines.
#include <qjulia/interpolation.h>
#include <qjulia/rotation.h>

#include <cmath>

#include "test_support.h"

namespace qjulia {
namespace {

using testing::kPropertyCases;
using testing::Random;
using testing::Tolerance;

template <typename T>
class InterpolationTest : public ::testing::Test {};
using Precisions = ::testing::Types<float, double>;
TYPED_TEST_SUITE(InterpolationTest, Precisions);

// The rotation angle between two unit quaternions (the geodesic distance, doubled).
template <typename T>
T angleBetween(const Quaternion<T>& a, const Quaternion<T>& b) {
    return T(2) * std::acos(std::min(T(1), std::abs(dot(a, b))));
}

TYPED_TEST(InterpolationTest, EndpointsAndUnitNorm) {
    using T = TypeParam;
    Random<T> rng(701);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> a = rng.unitQuaternion(), b = rng.unitQuaternion();
        const T tol = Tolerance<T>::kLoose;
        ASSERT_LE(maxAbsDifference(slerp(a, b, T(0)), a), tol) << "seed " << rng.seed() << " " << n;
        ASSERT_TRUE(sameRotation(slerp(a, b, T(1)), b, tol)) << "case " << n;
        const T u = rng.uniform(0, 1);
        ASSERT_NEAR(norm(slerp(a, b, u)), T(1), tol) << "case " << n << " u " << u;
        ASSERT_NEAR(norm(slerpByPower(a, b, u)), T(1), tol) << "case " << n;
    }
}

// Eq. 21 and eq. 22 are the same curve.
TYPED_TEST(InterpolationTest, PowerFormEqualsClosedForm) {
    using T = TypeParam;
    Random<T> rng(702);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> a = rng.unitQuaternion(), b = rng.unitQuaternion();
        const T u = rng.uniform(0, 1);
        ASSERT_LE(maxAbsDifference(slerpByPower(a, b, u), slerp(a, b, u)), Tolerance<T>::kLoose * 8)
            << "seed " << rng.seed() << " case " << n << " a=" << a << " b=" << b << " u=" << u;
    }
}

// Equal steps in u turn through equal angles, and the total is the arc between the keys.
TYPED_TEST(InterpolationTest, ConstantAngularSpeed) {
    using T = TypeParam;
    Random<T> rng(703);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> a = rng.unitQuaternion(), b = rng.unitQuaternion();
        const T total = angleBetween(a, b);
        if (total < T(0.05)) continue;
        constexpr int kSteps = 10;
        Quaternion<T> previous = a;
        for (int s = 1; s <= kSteps; ++s) {
            const Quaternion<T> current = slerp(a, b, T(s) / kSteps);
            ASSERT_NEAR(angleBetween(previous, current), total / kSteps,
                        T(2e-3) * total + Tolerance<T>::kLoose * 10)
                << "seed " << rng.seed() << " case " << n << " step " << s;
            previous = current;
        }
    }
}

TYPED_TEST(InterpolationTest, TakesTheShortestArc) {
    using T = TypeParam;
    Random<T> rng(704);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> a = rng.unitQuaternion();
        Quaternion<T> b = rng.unitQuaternion();
        if (dot(a, b) > 0) b = -b;  // b is on the far hemisphere: the long way round as given
        const T arc = angleBetween(a, b);
        const Quaternion<T> mid = slerp(a, b, T(0.5));
        ASSERT_NEAR(angleBetween(a, mid), arc / 2, Tolerance<T>::kLoose * 40) << "case " << n;
        ASSERT_GE(dot(a, mid), T(0));
    }
}

TYPED_TEST(InterpolationTest, TinyAndOppositeArcsStayFinite) {
    using T = TypeParam;
    const Quaternion<T> a = fromAxisAngle(Vec3<T>{0, 0, 1}, T(0.3));
    const Quaternion<T> nearA = fromAxisAngle(Vec3<T>{0, 0, 1}, T(0.3) + T(1e-6));
    for (T u : {T(0), T(0.25), T(0.5), T(1)}) {
        const Quaternion<T> s = slerp(a, nearA, u);
        EXPECT_TRUE(std::isfinite(s.w) && std::isfinite(s.z)) << u;
        EXPECT_NEAR(norm(s), T(1), Tolerance<T>::kTight * 4);
        EXPECT_LE(maxAbsDifference(s, a), T(1e-5));
        const Quaternion<T> same = slerp(a, a, u);
        EXPECT_LE(maxAbsDifference(same, a), Tolerance<T>::kTight * 4);
        // Exactly opposite as given (-a): the same rotation, slerp stays put.
        EXPECT_TRUE(sameRotation(slerp(a, -a, u), a, Tolerance<T>::kTight * 4));
        // slerpNoFlip through the antipode: a deterministic half turn of the 3-sphere.
        const Quaternion<T> through = slerpNoFlip(a, -a, u);
        EXPECT_TRUE(std::isfinite(through.w) && std::isfinite(through.x));
        EXPECT_NEAR(norm(through), T(1), Tolerance<T>::kTight * 8);
    }
}

// ---- Squad -----------------------------------------------------------------------------------

TYPED_TEST(InterpolationTest, SplinePassesThroughKeysSmoothly) {
    using T = TypeParam;
    Random<T> rng(705);
    // 2,000 splines of 5 keys: 10,000 keys, each checked.
    for (int trial = 0; trial < kPropertyCases / 5; ++trial) {
        std::vector<T> times;
        std::vector<Quaternion<T>> keys;
        for (int k = 0; k < 5; ++k) {
            times.push_back(T(k) * 10);
            // Keys near each other, as animation keys are; one with a flipped sign.
            const Quaternion<T> key = fromAxisAngle(rng.unitVec3(), rng.uniform(0, 1.2));
            keys.push_back(k == 2 ? -key : key);
        }
        const QuaternionSpline<T> spline(times, keys);
        const T tol = Tolerance<T>::kLoose * 10;
        for (int k = 0; k < 5; ++k)
            ASSERT_TRUE(sameRotation(spline.evaluate(times[k]), keys[k], tol))
                << "trial " << trial << " key " << k;
        // Continuity: no jumps anywhere, including across keys; unit norm throughout.
        const T h = T(0.01);
        for (T t = 0; t < 40; t += T(0.37)) {
            const Quaternion<T> a = spline.evaluate(t), b = spline.evaluate(t + h);
            ASSERT_NEAR(norm(a), T(1), tol);
            ASSERT_LT(angleBetween(a, b), T(0.05)) << "trial " << trial << " t " << t;
        }
        // C1 at interior keys: the angular velocity just before and after key 2 agree.
        const Quaternion<T> before = spline.evaluate(20 - h), at = spline.evaluate(20),
                            after = spline.evaluate(20 + h);
        const Quaternion<T> velocityIn = log(conjugate(before) * at);
        const Quaternion<T> velocityOut = log(conjugate(at) * after);
        ASSERT_LE(maxAbsDifference(velocityIn, velocityOut), T(2e-3) + tol * 100)
            << "trial " << trial;
    }
    EXPECT_THROW(QuaternionSpline<T>({0, 0}, {Quaternion<T>::one(), Quaternion<T>::one()}),
                 MathError);
    EXPECT_THROW(QuaternionSpline<T>({0}, {}), MathError);
    const QuaternionSpline<T> single({5}, {Quaternion<T>::i()});
    EXPECT_EQ(single.evaluate(-1), Quaternion<T>::i());
}

// ---- Uneven key times, the antipode ----------------------------------------------------------

// The angular velocity at time t, in rad per unit time and in the world frame, from one side of
// t only (side -1: before, +1: after): the second-order one-sided difference of the rotation
// logarithms relative to q(t), (4 L(h) - L(2h)) / 2h, so the curvature does not bias it.
template <typename T>
Vec3<T> angularVelocity(const QuaternionSpline<T>& spline, T t, T h, int side) {
    const Quaternion<T> at = conjugate(spline.evaluate(t));
    const Vec3<T> l1 = log(spline.evaluate(t + side * h) * at).vector();
    const Vec3<T> l2 = log(spline.evaluate(t + side * 2 * h) * at).vector();
    // Rotation angle is twice the logarithm's length.
    return (l1 * T(4) - l2) * (T(2) / (T(2) * h) * T(side));
}

TYPED_TEST(InterpolationTest, SplineAngularVelocityIsContinuousForUnevenKeyTimes) {
    using T = TypeParam;
    // Four keys about z at 0, 0.3, 0.6 and 0.9 rad, at times 0, 10, 40, 45: the rates of the
    // three segments are 0.03, 0.01 and 0.06 rad per unit time, and the spline must not jump
    // between them at the keys.
    const std::vector<T> times{0, 10, 40, 45};
    std::vector<Quaternion<T>> keys;
    for (T angle : {T(0), T(0.3), T(0.6), T(0.9)})
        keys.push_back(fromAxisAngle(Vec3<T>{0, 0, 1}, angle));
    const QuaternionSpline<T> spline(times, keys);
    const T h = sizeof(T) == 4 ? T(0.05) : T(1e-2);
    for (T key : {T(10), T(40)}) {
        const Vec3<T> before = angularVelocity(spline, key, h, -1);
        const Vec3<T> after = angularVelocity(spline, key, h, +1);
        EXPECT_NEAR(before.z, after.z, T(0.01) * length(after))
            << "at t = " << key << ": " << before.z << " before, " << after.z << " after";
        EXPECT_NEAR(before.x, T(0), T(1e-4));
        EXPECT_NEAR(before.y, T(0), T(1e-4));
    }

    // Random keys at random, uneven times: the speed and axis just before and just after each
    // interior key agree to the finite differences' own error, and every key is passed through.
    Random<T> rng(709);
    for (int trial = 0; trial < kPropertyCases / 10; ++trial) {
        std::vector<T> t{0};
        std::vector<Quaternion<T>> q{rng.unitQuaternion()};
        for (int k = 1; k < 5; ++k) {
            t.push_back(t.back() + rng.uniform(0.5, 20));
            q.push_back(q.back() * fromAxisAngle(rng.unitVec3(), rng.uniform(0.05, 0.8)));
        }
        const QuaternionSpline<T> random(t, q);
        for (int k = 1; k + 1 < 5; ++k) {
            ASSERT_TRUE(sameRotation(random.evaluate(t[k]), q[k], Tolerance<T>::kLoose * 10));
            const T step =
                (sizeof(T) == 4 ? T(5e-3) : T(1e-4)) * std::min(t[k] - t[k - 1], t[k + 1] - t[k]);
            const Vec3<T> before = angularVelocity(random, t[k], step, -1);
            const Vec3<T> after = angularVelocity(random, t[k], step, +1);
            // What the differences themselves err by: a per cent of the speed in float, where
            // the step is large for its rounding, far less in double.
            const T tol = (sizeof(T) == 4 ? T(0.01) : T(1e-4)) * (length(before) + length(after)) +
                          (sizeof(T) == 4 ? T(1e-4) : T(1e-7));
            ASSERT_LE(length(before - after), tol)
                << "seed " << rng.seed() << " trial " << trial << " key " << k << " speeds "
                << length(before) << " and " << length(after);
        }
    }
}

TYPED_TEST(InterpolationTest, SlerpNoFlipNearTheAntipodeEndsAtItsTarget) {
    using T = TypeParam;
    Random<T> rng(710);
    for (int n = 0; n < kPropertyCases / 10; ++n) {
        const Quaternion<T> a = rng.unitQuaternion();
        // -a, moved off the antipode by less than the threshold below which slerpNoFlip cannot
        // divide by sin θ.
        const T offset = rng.uniform(T(1e-7), sizeof(T) == 4 ? T(5e-4) : T(5e-7));
        const Quaternion<T> b = normalize(-a + rng.unitQuaternion() * offset);
        ASSERT_LE(maxAbsDifference(slerpNoFlip(a, b, T(1)), b), Tolerance<T>::kTight * 4)
            << "seed " << rng.seed() << " case " << n;
        ASSERT_LE(maxAbsDifference(slerpNoFlip(a, b, T(0)), a), Tolerance<T>::kTight * 4);
        // Unit and continuous along the way.
        Quaternion<T> previous = a;
        for (int i = 1; i <= 64; ++i) {
            const Quaternion<T> s = slerpNoFlip(a, b, T(i) / 64);
            ASSERT_NEAR(norm(s), T(1), Tolerance<T>::kTight * 4);
            ASSERT_LT(angleBetween(previous, s), T(0.2)) << "case " << n << " step " << i;
            previous = s;
        }
    }
}

}  // namespace
}  // namespace qjulia
