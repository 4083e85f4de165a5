// tests/quaternion_test.cpp: the algebra of the seed's §2 (eqs. 1-12), as seeded property tests.
#include <qjulia/quaternion.h>

#include <limits>

#include "test_support.h"

namespace qjulia {
namespace {

using testing::kPropertyCases;
using testing::Random;
using testing::Tolerance;

template <typename T>
class QuaternionTest : public ::testing::Test {};
using Precisions = ::testing::Types<float, double>;
TYPED_TEST_SUITE(QuaternionTest, Precisions);

// ---- Construction and basis ------------------------------------------------------------------

TYPED_TEST(QuaternionTest, ConstructionAndPredicates) {
    using T = TypeParam;
    const Quaternion<T> q(T(1), Vec3<T>{2, 3, 4});
    EXPECT_EQ(q, (Quaternion<T>{1, 2, 3, 4}));
    EXPECT_EQ(q.scalar(), T(1));
    EXPECT_EQ(q.vector(), (Vec3<T>{2, 3, 4}));
    EXPECT_TRUE(Quaternion<T>(5, 0, 0, 0).isReal());
    EXPECT_FALSE(q.isReal());
    EXPECT_TRUE(Quaternion<T>::pure({1, 2, 3}).isPure());
    EXPECT_FALSE(q.isPure());
    EXPECT_TRUE(Quaternion<T>(1e-9, 1, 0, 0).isPure(T(1e-6)));
    EXPECT_EQ(Quaternion<T>::one(), (Quaternion<T>{1, 0, 0, 0}));
    EXPECT_EQ(Quaternion<T>::i(), (Quaternion<T>{0, 1, 0, 0}));
    EXPECT_EQ(Quaternion<T>::j(), (Quaternion<T>{0, 0, 1, 0}));
    EXPECT_EQ(Quaternion<T>::k(), (Quaternion<T>{0, 0, 0, 1}));
}

// Eq. 3: i^2 = j^2 = k^2 = ijk = -1, ij = -ji = k, jk = -kj = i, ki = -ik = j.
TYPED_TEST(QuaternionTest, HamiltonProductTable) {
    using Q = Quaternion<TypeParam>;
    const Q one = Q::one(), i = Q::i(), j = Q::j(), k = Q::k();
    EXPECT_EQ(i * i, -one);
    EXPECT_EQ(j * j, -one);
    EXPECT_EQ(k * k, -one);
    EXPECT_EQ(i * j * k, -one);
    EXPECT_EQ(i * j, k);
    EXPECT_EQ(j * i, -k);
    EXPECT_EQ(j * k, i);
    EXPECT_EQ(k * j, -i);
    EXPECT_EQ(k * i, j);
    EXPECT_EQ(i * k, -j);
    for (const Q& q : {one, i, j, k}) {
        EXPECT_EQ(one * q, q);
        EXPECT_EQ(q * one, q);
    }
}

// Eq. 4 in its scalar/vector form equals the component expansion.
TYPED_TEST(QuaternionTest, ProductMatchesScalarVectorForm) {
    using T = TypeParam;
    Random<T> rng(401);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> p = rng.quaternion(), q = rng.quaternion();
        const Vec3<T> v = p.vector(), w = q.vector();
        const Quaternion<T> expected(p.w * q.w - dot(v, w), w * p.w + v * q.w + cross(v, w));
        ASSERT_LE(maxAbsDifference(p * q, expected), Tolerance<T>::kTight * 16)
            << "seed " << rng.seed() << " case " << n << " p=" << p << " q=" << q;
    }
}

// Eq. 6, and the failure of commutativity.
TYPED_TEST(QuaternionTest, AssociativeDistributiveNotCommutative) {
    using T = TypeParam;
    Random<T> rng(402);
    int nonCommuting = 0;
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> p = rng.quaternion(), q = rng.quaternion(), r = rng.quaternion();
        const T tol = Tolerance<T>::kTight * 64;
        ASSERT_LE(maxAbsDifference((p * q) * r, p * (q * r)), tol)
            << "seed " << rng.seed() << " case " << n << " p=" << p << " q=" << q << " r=" << r;
        ASSERT_LE(maxAbsDifference((p + q) * r, p * r + q * r), tol) << "case " << n;
        ASSERT_LE(maxAbsDifference(p * (q + r), p * q + p * r), tol) << "case " << n;
        if (maxAbsDifference(p * q, q * p) > T(1e-3)) ++nonCommuting;
    }
    // pq = qp only when the vector parts are parallel, which random draws almost never are.
    EXPECT_GT(nonCommuting, kPropertyCases * 99 / 100);
}

// ---- Conjugate, norm, inverse (eqs. 7-9) -----------------------------------------------------

TYPED_TEST(QuaternionTest, ConjugateAndNorm) {
    using T = TypeParam;
    Random<T> rng(403);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> p = rng.quaternion(), q = rng.quaternion();
        const T tol = Tolerance<T>::kTight * 16;
        // Eq. 8: q q* is real and equals ||q||^2.
        const Quaternion<T> qqStar = q * conjugate(q);
        ASSERT_NEAR(qqStar.w, normSquared(q), tol * normSquared(q)) << "case " << n;
        ASSERT_TRUE(qqStar.isReal(tol * normSquared(q))) << "case " << n << " q=" << q;
        // (pq)* = q* p*.
        ASSERT_LE(maxAbsDifference(conjugate(p * q), conjugate(q) * conjugate(p)), tol * 4);
        // |pq| = |p||q|.
        ASSERT_NEAR(norm(p * q), norm(p) * norm(q), tol * norm(p) * norm(q))
            << "seed " << rng.seed() << " case " << n << " p=" << p << " q=" << q;
        ASSERT_NEAR(dot(p, q), (p * conjugate(q)).w, tol * 8);
        ASSERT_NEAR(norm(normalize(q)), T(1), tol);
    }
}

TYPED_TEST(QuaternionTest, InverseBothSides) {
    using T = TypeParam;
    Random<T> rng(404);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> q = rng.quaternion();
        if (norm(q) < T(1e-2)) continue;
        const Quaternion<T> inv = inverse(q);
        const T tol = Tolerance<T>::kTight * 8;
        ASSERT_LE(maxAbsDifference(q * inv, Quaternion<T>::one()), tol)
            << "seed " << rng.seed() << " case " << n << " q=" << q;
        ASSERT_LE(maxAbsDifference(inv * q, Quaternion<T>::one()), tol) << "case " << n;
    }
}

TYPED_TEST(QuaternionTest, InverseOfZeroIsAnError) {
    using T = TypeParam;
    EXPECT_FALSE(tryInverse(Quaternion<T>{}).has_value());
    EXPECT_THROW(inverse(Quaternion<T>{}), MathError);
    EXPECT_THROW(normalize(Quaternion<T>{}), MathError);
    // Tiny but non-zero quaternions invert without overflowing ||q||^2.
    const T tiny = std::numeric_limits<T>::min() * T(4);
    const Quaternion<T> q{tiny, tiny, 0, 0};
    const Quaternion<T> product = q * inverse(q);
    EXPECT_LE(maxAbsDifference(product, Quaternion<T>::one()), Tolerance<T>::kTight);
}

// ---- exp, log, powers (eqs. 10-12) -----------------------------------------------------------

TYPED_TEST(QuaternionTest, ExpOfLogIsIdentity) {
    using T = TypeParam;
    Random<T> rng(405);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> q = rng.quaternion(3);
        if (norm(q) < T(1e-3)) continue;
        const Quaternion<T> back = exp(log(q));
        ASSERT_LE(maxAbsDifference(back, q), Tolerance<T>::kLoose * norm(q))
            << "seed " << rng.seed() << " case " << n << " q=" << q;
    }
}

// Eqs. 10-11: for unit q = (cos θ, sin θ v), log q = (0, θ v) and exp inverts it.
TYPED_TEST(QuaternionTest, UnitLogIsPureAngleAxis) {
    using T = TypeParam;
    Random<T> rng(406);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Vec3<T> axis = rng.unitVec3();
        const T theta = rng.uniform(T(0), T(3.1));
        const Quaternion<T> q(std::cos(theta), axis * std::sin(theta));
        const Quaternion<T> l = log(q);
        const T tol = Tolerance<T>::kLoose;
        ASSERT_NEAR(l.w, T(0), tol) << "case " << n;
        ASSERT_LE(testing::maxAbsDifference3(l.vector(), axis * theta), tol * 4) << "case " << n;
    }
}

TYPED_TEST(QuaternionTest, PowersAddForUnitQuaternions) {
    using T = TypeParam;
    Random<T> rng(407);
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> q = rng.unitQuaternion();
        const T a = rng.uniform(-2, 2), b = rng.uniform(-2, 2);
        const Quaternion<T> lhs = pow(q, a) * pow(q, b);
        ASSERT_LE(maxAbsDifference(lhs, pow(q, a + b)), Tolerance<T>::kLoose * 4)
            << "seed " << rng.seed() << " case " << n << " q=" << q << " a=" << a << " b=" << b;
    }
    // Integer powers agree with repeated products, for any q.
    for (int n = 0; n < kPropertyCases; ++n) {
        const Quaternion<T> q = rng.quaternion(1.5);
        if (norm(q) < T(0.1)) continue;
        const Quaternion<T> cube = q * q * q;
        ASSERT_LE(maxAbsDifference(pow(q, T(3)), cube),
                  Tolerance<T>::kLoose * 16 * normSquared(q) * norm(q))
            << "case " << n << " q=" << q;
    }
}

TYPED_TEST(QuaternionTest, LimitsNearTheRealAxis) {
    using T = TypeParam;
    using Q = Quaternion<T>;
    // v -> 0: exp(a + v) -> e^a (1, v).
    const T small = T(1e-6);
    const Q e = exp(Q{1, small, 0, 0});
    EXPECT_NEAR(e.w, std::exp(T(1)), Tolerance<T>::kTight * 8);
    EXPECT_NEAR(e.x, std::exp(T(1)) * small, small * Tolerance<T>::kLoose);
    EXPECT_EQ(exp(Q{2, 0, 0, 0}), (Q{std::exp(T(2)), 0, 0, 0}));
    // log of a positive real is real; of a negative real, the principal value (ln|w|, pi i).
    EXPECT_EQ(log(Q{std::exp(T(1)), 0, 0, 0}).vector(), (Vec3<T>{0, 0, 0}));
    const Q logMinusOne = log(Q{-1, 0, 0, 0});
    EXPECT_NEAR(logMinusOne.w, T(0), Tolerance<T>::kTight);
    EXPECT_NEAR(logMinusOne.x, std::numbers::pi_v<T>, Tolerance<T>::kTight);
    EXPECT_LE(maxAbsDifference(exp(logMinusOne), Q{-1, 0, 0, 0}), Tolerance<T>::kTight * 4);
    // Tiny vector parts on the negative axis do not blow up.
    const Q nearMinusOne{-1, std::numeric_limits<T>::denorm_min(), 0, 0};
    const Q l = log(nearMinusOne);
    EXPECT_TRUE(std::isfinite(l.x));
    EXPECT_NEAR(l.x, std::numbers::pi_v<T>, Tolerance<T>::kTight);
    EXPECT_EQ(pow(Q{}, T(0)), Q::one());
    EXPECT_EQ(pow(Q{}, T(2)), Q{});
}

// No finite input makes exp, log or pow produce a NaN, even where they overflow.
TYPED_TEST(QuaternionTest, NoNanForFiniteInputs) {
    using T = TypeParam;
    using Q = Quaternion<T>;
    const T big = std::numeric_limits<T>::max();
    const T tiny = std::numeric_limits<T>::denorm_min();
    const T values[] = {0, tiny, -tiny, T(1e-30), T(-1), T(1), T(700), T(-700), big / 2, -big, big};
    auto noNan = [](const Q& q) {
        return !std::isnan(q.w) && !std::isnan(q.x) && !std::isnan(q.y) && !std::isnan(q.z);
    };
    for (T w : values)
        for (T x : values)
            for (T y : {T(0), T(1), big}) {
                const Q q{w, x, y, 0};
                EXPECT_TRUE(noNan(exp(q))) << "exp " << q << " = " << exp(q);
                EXPECT_TRUE(noNan(log(q))) << "log " << q << " = " << log(q);
                for (T t : {T(0), T(0.5), T(-1), T(3)})
                    EXPECT_TRUE(noNan(pow(q, t))) << "pow " << q << " ^ " << t;
            }
}

TYPED_TEST(QuaternionTest, NormalizeIsUnitFromSubnormalToHuge) {
    using T = TypeParam;
    const T tiny = std::numeric_limits<T>::denorm_min(), huge = std::numeric_limits<T>::max();
    const T eps = std::numeric_limits<T>::epsilon();
    for (const Quaternion<T>& q :
         {Quaternion<T>{tiny, tiny, 0, 0}, Quaternion<T>{0, 0, 0, tiny},
          Quaternion<T>{tiny * 3, -tiny, tiny * 2, tiny}, Quaternion<T>{huge, huge, huge, -huge},
          Quaternion<T>{std::numeric_limits<T>::min(), 0, 0, std::numeric_limits<T>::min()}}) {
        const Quaternion<T> u = normalize(q);
        EXPECT_NEAR(norm(u), T(1), 4 * eps) << q.w << " " << q.x << " " << q.y << " " << q.z;
    }
    const Quaternion<T> u = normalize(Quaternion<T>{tiny, tiny, 0, 0});
    EXPECT_NEAR(u.w, std::sqrt(T(0.5)), 2 * eps);
    EXPECT_NEAR(u.x, std::sqrt(T(0.5)), 2 * eps);
    EXPECT_THROW(normalize(Quaternion<T>{0, 0, 0, 0}), MathError);
}

}  // namespace
}  // namespace qjulia
