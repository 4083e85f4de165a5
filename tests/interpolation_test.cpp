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

}  // namespace
}  // namespace qjulia
