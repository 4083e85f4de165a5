// tests/rotation_test.cpp: rotations of the seed's §3 and §5 (eqs. 13-19), and 4D rotations.
#include <qjulia/rotation.h>

#include <limits>
#include <numbers>

#include "test_support.h"

namespace qjulia {
namespace {

using testing::kPropertyCases;
using testing::maxAbsDifference3;
using testing::Random;
using testing::Tolerance;

template <typename T>
class RotationTest : public ::testing::Test {};
using Precisions = ::testing::Types<float, double>;
TYPED_TEST_SUITE(RotationTest, Precisions);

// Eq. 14 written with the axis (l, m, n) and angle θ, as the seed prints it.
template <typename T>
Mat3<T> seedEq14(const Vec3<T>& axis, T theta) {
    const T l = axis.x, m = axis.y, n = axis.z, c = std::cos(theta), s = std::sin(theta);
    return Mat3<T>::fromRows(
        {l * l * (1 - c) + c, l * m * (1 - c) - n * s, n * l * (1 - c) + m * s},
        {l * m * (1 - c) + n * s, m * m * (1 - c) + c, m * n * (1 - c) - l * s},
        {n * l * (1 - c) - m * s, m * n * (1 - c) + l * s, n * n * (1 - c) + c});
}

// ---- The operator L_q (eqs. 14-19) -----------------------------------------------------------

TYPED_TEST(RotationTest, OperatorEqualsEq14Matrix) {
    using T = TypeParam;
    Random<T> rng(501);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Vec3<T> axis = rng.unitVec3();
        const T theta = rng.uniform(-T(3.14), T(3.14));
        const Quaternion<T> q = fromAxisAngle(axis, theta);  // eq. 15
        const Vec3<T> v = rng.vec3();
        const Mat3<T> m = seedEq14(axis, theta);
        const T tol = Tolerance<T>::kTight * 16;
        ASSERT_LE(maxAbsDifference(toMatrix(q), m), tol)
            << "seed " << rng.seed() << " case " << n << " axis " << axis << " theta " << theta;
        ASSERT_LE(maxAbsDifference3(rotate(q, v), m * v), tol * 2) << "case " << n;
        ASSERT_LE(maxAbsDifference3(rotateByProducts(q, v), rotate(q, v)), tol) << "case " << n;
    }
}

TYPED_TEST(RotationTest, OperatorIsLinearAndPreservesLength) {
    using T = TypeParam;
    Random<T> rng(502);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> q = rng.unitQuaternion();
        const Vec3<T> a = rng.vec3(), b = rng.vec3();
        const T k = rng.uniform(-3, 3);
        const T tol = Tolerance<T>::kTight * 32;
        // Eq. 17.
        ASSERT_LE(maxAbsDifference3(rotate(q, a * k + b), rotate(q, a) * k + rotate(q, b)), tol)
            << "seed " << rng.seed() << " case " << n << " q=" << q;
        ASSERT_NEAR(length(rotate(q, a)), length(a), tol) << "case " << n;
        // q and -q are one rotation.
        ASSERT_LE(maxAbsDifference3(rotate(-q, a), rotate(q, a)), tol) << "case " << n;
    }
}

TYPED_TEST(RotationTest, CompositionIsTheProduct) {
    using T = TypeParam;
    Random<T> rng(503);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> q1 = rng.unitQuaternion(), q2 = rng.unitQuaternion();
        const Vec3<T> v = rng.vec3();
        const T tol = Tolerance<T>::kTight * 32;
        // Eq. 18: L_{q2}(L_{q1}(v)) = L_{q2 q1}(v), and matrices compose the same way.
        ASSERT_LE(maxAbsDifference3(rotate(q2, rotate(q1, v)), rotate(compose(q2, q1), v)), tol)
            << "seed " << rng.seed() << " case " << n;
        ASSERT_LE(maxAbsDifference(toMatrix(q2 * q1), toMatrix(q2) * toMatrix(q1)), tol);
        // Eq. 19: the frame rotation undoes the point rotation.
        ASSERT_LE(maxAbsDifference3(rotateFrame(q1, rotate(q1, v)), v), tol) << "case " << n;
    }
}

TYPED_TEST(RotationTest, AxisAngleRoundTrip) {
    using T = TypeParam;
    Random<T> rng(504);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Vec3<T> axis = rng.unitVec3();
        const T theta = rng.uniform(T(0.01), T(3.13));
        const AxisAngle<T> back = toAxisAngle(fromAxisAngle(axis, theta));
        ASSERT_NEAR(back.angle, theta, Tolerance<T>::kLoose * 4) << "case " << n;
        ASSERT_LE(maxAbsDifference3(back.axis, axis), Tolerance<T>::kLoose * 4) << "case " << n;
    }
    EXPECT_THROW(fromAxisAngle(Vec3<T>{0, 0, 0}, T(1)), MathError);
    EXPECT_EQ(toAxisAngle(Quaternion<T>::one()).angle, T(0));
}

// ---- Matrices --------------------------------------------------------------------------------

TYPED_TEST(RotationTest, MatrixRoundTripIncludingHalfTurns) {
    using T = TypeParam;
    Random<T> rng(505);
    const T pi = std::numbers::pi_v<T>;
    for (int n = 0; n < kPropertyCases; ++n) {
        // A third of the cases within 1e-4 of 180°, where the trace formula breaks down.
        const Vec3<T> axis = rng.unitVec3();
        const T theta = n % 3 == 0 ? pi - rng.uniform(0, T(1e-4)) : rng.uniform(-pi, pi);
        const Quaternion<T> q = fromAxisAngle(axis, theta);
        const Mat3<T> m = toMatrix(q);
        const Quaternion<T> back = fromMatrix(m);
        const T tol = Tolerance<T>::kTight * 16;
        ASSERT_LE(maxAbsDifference(toMatrix(back), m), tol)
            << "seed " << rng.seed() << " case " << n << " axis " << axis << " theta " << theta;
        ASSERT_TRUE(sameRotation(back, q, tol)) << "case " << n << " " << back << " vs " << q;
        ASSERT_NEAR(norm(back), T(1), tol);
    }
    // Exactly 180° about each axis: the trace is -1.
    for (const Vec3<T>& axis : {Vec3<T>{1, 0, 0}, Vec3<T>{0, 1, 0}, Vec3<T>{0, 0, 1}}) {
        const Quaternion<T> q = fromAxisAngle(axis, pi);
        EXPECT_TRUE(sameRotation(fromMatrix(toMatrix(q)), q, Tolerance<T>::kTight * 4));
    }
}

// ---- Euler angles (eq. 13) -------------------------------------------------------------------

template <typename T>
Mat3<T> seedEq13(T psi, T phi, T theta) {
    const Mat3<T> rz = Mat3<T>::fromRows({std::cos(theta), -std::sin(theta), 0},
                                         {std::sin(theta), std::cos(theta), 0}, {0, 0, 1});
    const Mat3<T> ry = Mat3<T>::fromRows({std::cos(phi), 0, std::sin(phi)}, {0, 1, 0},
                                         {-std::sin(phi), 0, std::cos(phi)});
    const Mat3<T> rx = Mat3<T>::fromRows({1, 0, 0}, {0, std::cos(psi), -std::sin(psi)},
                                         {0, std::sin(psi), std::cos(psi)});
    return rz * ry * rx;
}

TYPED_TEST(RotationTest, EulerMatchesEq13AndRoundTrips) {
    using T = TypeParam;
    Random<T> rng(506);
    for (int n = 0; n < kPropertyCases; ++n) {
        const T psi = rng.uniform(-3.1, 3.1), phi = rng.uniform(-1.5, 1.5),
                theta = rng.uniform(-3.1, 3.1);
        const Quaternion<T> q = fromEuler(psi, phi, theta);
        const T tol = Tolerance<T>::kTight * 16;
        ASSERT_LE(maxAbsDifference(toMatrix(q), seedEq13(psi, phi, theta)), tol)
            << "seed " << rng.seed() << " case " << n;
        const EulerAngles<T> e = toEuler(q);
        ASSERT_FALSE(e.gimbalLock) << "case " << n << " phi " << phi;
        const T angleTol = Tolerance<T>::kLoose * 16;
        ASSERT_NEAR(e.psi, psi, angleTol) << "case " << n;
        ASSERT_NEAR(e.phi, phi, angleTol) << "case " << n;
        ASSERT_NEAR(e.theta, theta, angleTol) << "case " << n;
    }
}

TYPED_TEST(RotationTest, EulerAtGimbalLockIsCanonicalAndConsistent) {
    using T = TypeParam;
    Random<T> rng(507);
    const T halfPi = std::numbers::pi_v<T> / 2;
    for (int n = 0; n < kPropertyCases; ++n) {
        const T phi = n % 2 ? halfPi : -halfPi;
        const T psi = rng.uniform(-3, 3), theta = rng.uniform(-3, 3);
        const Quaternion<T> q = fromEuler(psi, phi, theta);
        const EulerAngles<T> e = toEuler(q);
        ASSERT_TRUE(e.gimbalLock) << "case " << n;
        ASSERT_EQ(e.psi, T(0)) << "canonical answer puts all freedom in theta";
        // The reported angles rebuild the same rotation.
        ASSERT_LE(maxAbsDifference(toMatrix(fromEuler(e)), toMatrix(q)), Tolerance<T>::kLoose * 16)
            << "seed " << rng.seed() << " case " << n << " psi " << psi << " theta " << theta;
    }
}

// ---- Look-at ---------------------------------------------------------------------------------

TYPED_TEST(RotationTest, LookRotationFramesForwardAndUp) {
    using T = TypeParam;
    Random<T> rng(508);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Vec3<T> forward = rng.vec3(), up = rng.vec3();
        if (length(cross(normalize(forward), normalize(up))) < T(0.05)) continue;
        const Quaternion<T> q = lookRotation(forward, up);
        const T tol = Tolerance<T>::kTight * 64;
        ASSERT_LE(maxAbsDifference3(rotate(q, Vec3<T>{0, 0, -1}), normalize(forward)), tol)
            << "seed " << rng.seed() << " case " << n;
        const Vec3<T> cameraUp = rotate(q, Vec3<T>{0, 1, 0});
        ASSERT_NEAR(dot(cameraUp, normalize(forward)), T(0), tol);
        ASSERT_GT(dot(cameraUp, up), T(0)) << "up stays on the same side";
    }
    EXPECT_THROW(lookRotation(Vec3<T>{0, 1, 0}, Vec3<T>{0, 2, 0}), MathError);
    EXPECT_THROW(lookRotation(Vec3<T>{0, 0, 0}, Vec3<T>{0, 1, 0}), MathError);
    EXPECT_THROW(lookRotation(Vec3<T>{1, 0, 0}, Vec3<T>{0, 0, 0}), MathError);
}

// ---- 4D rotations ----------------------------------------------------------------------------

// The coordinate of quaternion q along R^4 axis a, with axes named x, y, z, w.
template <typename T>
T axisValue(const Quaternion<T>& q, char a) {
    return a == 'x' ? q.x : (a == 'y' ? q.y : (a == 'z' ? q.z : q.w));
}

TYPED_TEST(RotationTest, PlaneRotationsOfR4) {
    using T = TypeParam;
    Random<T> rng(509);
    const char* names[] = {"xy", "xz", "xw", "yz", "yw", "zw"};
    for (int n = 0; n < kPropertyCases; ++n) {
        Plane4 plane;
        const char* name = names[n % 6];
        ASSERT_TRUE(parsePlane4(name, plane));
        const T angle = rng.uniform(-3, 3);
        const Rotation4<T> r = Rotation4<T>::inPlane(plane, angle);
        const Quaternion<T> q = rng.quaternion();
        const Quaternion<T> out = r.apply(q);
        const T tol = Tolerance<T>::kTight * 32;
        // The plane turns by `angle`, first axis toward the second; the other two stay.
        const T a = axisValue(q, name[0]), b = axisValue(q, name[1]);
        ASSERT_NEAR(axisValue(out, name[0]), a * std::cos(angle) - b * std::sin(angle), tol)
            << "seed " << rng.seed() << " case " << n << " plane " << name;
        ASSERT_NEAR(axisValue(out, name[1]), a * std::sin(angle) + b * std::cos(angle), tol);
        for (char other : {'x', 'y', 'z', 'w'}) {
            if (other == name[0] || other == name[1]) continue;
            ASSERT_NEAR(axisValue(out, other), axisValue(q, other), tol) << "plane " << name;
        }
        // An isometry, undone by its inverse.
        ASSERT_NEAR(norm(out), norm(q), tol);
        ASSERT_LE(maxAbsDifference(r.applyInverse(out), q), tol);
        const Rotation4<T> s = Rotation4<T>::inPlane(Plane4::XW, T(0.7));
        ASSERT_LE(maxAbsDifference(s.after(r).apply(q), s.apply(r.apply(q))), tol);
    }
    Plane4 plane;
    EXPECT_FALSE(parsePlane4("xx", plane));
}

// ---- Euler angles near the lock ----------------------------------------------------------------

TYPED_TEST(RotationTest, EulerRebuildsTheRotationAsWellJustInsideTheLockBandAsOutside) {
    using T = TypeParam;
    const T eps = std::numeric_limits<T>::epsilon();
    const T halfPi = std::numbers::pi_v<T> / 2;
    Random<T> rng(509);
    T worstInside = 0, worstOutside = 0;
    for (int n = 0; n < kPropertyCases / 10; ++n) {
        const T psi = rng.uniform(-3, 3), theta = rng.uniform(-3, 3);
        // cos φ from well outside the band, across its edge (16 eps), down to the lock itself.
        for (T cosPhi : {T(1e-2), T(1e-3), T(4) * std::sqrt(eps), T(64) * eps, T(20) * eps,
                         T(12) * eps, T(4) * eps, eps, T(0)}) {
            const T phi = (n % 2 ? 1 : -1) * (halfPi - std::asin(cosPhi));
            const Quaternion<T> q = fromEuler(psi, phi, theta);
            const EulerAngles<T> e = toEuler(q);
            const T error = maxAbsDifference(toMatrix(fromEuler(e)), toMatrix(q));
            (e.gimbalLock ? worstInside : worstOutside) =
                std::max(e.gimbalLock ? worstInside : worstOutside, error);
        }
    }
    // The rebuilt rotation errs at rounding level on both sides of the band's edge.
    EXPECT_LE(worstOutside, T(64) * eps);
    EXPECT_LE(worstInside, T(64) * eps);
    EXPECT_GT(worstInside, T(0)) << "some cases fall inside the band";
}

// ---- Small-angle increments (seed eq. 20) -------------------------------------------------------

TYPED_TEST(RotationTest, SmallAngleIncrementsDriftAndTheirRepairsRestoreARotation) {
    using T = TypeParam;
    Random<T> rng(510);
    const T eps = std::numeric_limits<T>::epsilon();
    Mat3<T> m = Mat3<T>::identity();
    Quaternion<T> q{1, 0, 0, 0};
    Quaternion<T> exact{1, 0, 0, 0};  // the same increments with their true sines and cosines
    const int steps = 2000;
    const T angle = T(2e-3);
    for (int i = 0; i < steps; ++i) {
        const T psi = rng.uniform(-angle, angle), phi = rng.uniform(-angle, angle),
                theta = rng.uniform(-angle, angle);
        // Eq. 20 is eq. 13 with cos = 1 and sin = the angle: to second order, the true matrix.
        ASSERT_LE(maxAbsDifference(smallAngleMatrix(psi, phi, theta),
                                   toMatrix(fromEuler(psi, phi, theta))),
                  T(2) * angle * angle);
        m = smallAngleMatrix(psi, phi, theta) * m;
        q = smallAngleQuaternion(psi, phi, theta) * q;
        exact = normalize(fromEuler(psi, phi, theta) * exact);
    }
    // The drift: the matrix is no longer orthogonal, the quaternion no longer unit.
    const T orthogonalityError = maxAbsDifference(m.transposed() * m, Mat3<T>::identity());
    const T normError = std::abs(norm(q) - T(1));
    EXPECT_GT(orthogonalityError, T(steps) * angle * angle / 100);
    EXPECT_GT(normError, T(steps) * angle * angle / 100);
    // The repairs: M (M^T M)^(-1/2) is orthogonal again, q / ||q|| unit again, to rounding.
    const Mat3<T> repaired = orthonormalizePolar(m);
    EXPECT_LE(maxAbsDifference(repaired.transposed() * repaired, Mat3<T>::identity()), 64 * eps);
    const Quaternion<T> unit = normalize(q);
    EXPECT_NEAR(norm(unit), T(1), 4 * eps);
    // Both repaired increments describe the same rotation, near the exact one: the approximation
    // errs by the angles' squares each step, with no systematic drift left.
    EXPECT_LE(maxAbsDifference(repaired, toMatrix(unit)), T(steps) * angle * angle);
    EXPECT_LE(maxAbsDifference(toMatrix(unit), toMatrix(exact)), T(steps) * angle * angle);
}

}  // namespace
}  // namespace qjulia
