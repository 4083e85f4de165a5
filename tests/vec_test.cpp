// tests/vec_test.cpp: the small vector and matrix types, and matrix re-orthonormalisation (§5).
#include <qjulia/rotation.h>
#include <qjulia/vec.h>

#include "test_support.h"

namespace qjulia {
namespace {

using testing::Random;

TEST(Vec, CrossDotAndMatrixProducts) {
    const Vec3<double> x{1, 0, 0}, y{0, 1, 0};
    EXPECT_EQ(cross(x, y), (Vec3<double>{0, 0, 1}));
    EXPECT_EQ(dot(x, y), 0.0);
    const Mat3<double> m = Mat3<double>::fromRows({1, 2, 3}, {4, 5, 6}, {7, 8, 10});
    EXPECT_EQ(m * Vec3<double>(1, 1, 1), (Vec3<double>{6, 15, 25}));
    EXPECT_EQ(m.transposed().row(0), (Vec3<double>{1, 4, 7}));
    EXPECT_EQ(Mat3<double>::fromColumns({1, 4, 7}, {2, 5, 8}, {3, 6, 10}).row(2), m.row(2));
    EXPECT_DOUBLE_EQ(m.determinant(), -3.0);
    EXPECT_EQ((m * Mat3<double>::identity()).row(1), m.row(1));
}

// M (M^T M)^(-1/2) of a drifted rotation matrix is orthonormal, and close to where it started.
TEST(Vec, PolarOrthonormalizationRepairsDrift) {
    Random<double> rng(601);
    for (int n = 0; n < 10000; ++n) {
        const Mat3<double> rotation = toMatrix(rng.unitQuaternion());
        Mat3<double> drifted = rotation;
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) drifted.m[r][c] += rng.uniform(-1e-3, 1e-3);
        const Mat3<double> fixed = orthonormalizePolar(drifted);
        ASSERT_LE(maxAbsDifference(fixed.transposed() * fixed, Mat3<double>::identity()), 1e-13)
            << "case " << n;
        ASSERT_NEAR(fixed.determinant(), 1.0, 1e-13);
        ASSERT_LE(maxAbsDifference(fixed, rotation), 3e-3) << "case " << n;
    }
}

}  // namespace
}  // namespace qjulia
