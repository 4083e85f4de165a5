// tests/kernels_de_test.cpp: the distance estimate's meaning: a safe lower bound on the distance
// to the set, an exact analytic gradient, and invariance under rotations of the slice and set.
#include <qjulia/interpolation.h>
#include <qjulia/kernels.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>

#include "kernel_support.h"
#include "test_support.h"

namespace qjulia {
namespace {

using testing::evaluateAll;
using testing::gridInBounds;
using testing::PointSet;
using testing::Results;

// The formulas the geometric properties are checked on (double precision: these are properties
// of the maths, not of rounding).
std::vector<testing::FormulaCase<double>> geometricCases() {
    std::vector<testing::FormulaCase<double>> out;
    for (const auto& c : testing::formulaCases<double>())
        if (c.name == "julia2-scalar" || c.name == "julia3-scalar" || c.name == "julia2.5-scalar" ||
            c.name == "mandelbrot2-quaternion" || c.name == "mandelbrot4.5-scalar")
            out.push_back(c);
    return out;
}

bool insideSet(const PreparedFractal<double>& deep, const Vec3<double>& p) {
    double distance;
    DistanceOutputs<double> out;
    out.distance = &distance;
    evaluateDistance(deep, &p.x, &p.y, &p.z, 1, out, Kernel::scalar());
    return distance == 0;
}

// For random exterior points, sample the ball of radius 0.9 DE densely and test every sample with
// the escape-time test at twice the iteration count: none may be inside. Also estimate the true
// distance (the nearest inside point found marching out along random directions) and report the
// typical ratio of true distance to DE.
TEST(DistanceEstimate, IsASafeLowerBound) {
    for (const auto& formula : geometricCases()) {
        SCOPED_TRACE(formula.name);
        const PreparedFractal<double> f = prepareFractal(formula.params);
        FractalParams<double> deeper = formula.params;
        deeper.maxIterations *= 2;
        const PreparedFractal<double> deep = prepareFractal(deeper);
        std::mt19937_64 rng(801);
        std::uniform_real_distribution<double> uniform(-1, 1);
        auto randomDirection = [&] {
            Vec3<double> v;
            do v = {uniform(rng), uniform(rng), uniform(rng)};
            while (lengthSquared(v) > 1 || lengthSquared(v) < 1e-6);
            return normalize(v);
        };
        std::vector<double> ratios;
        int tested = 0, violations = 0;
        // z^p for non-integer p is discontinuous across the negative real axis (the polar form's
        // axis is undefined there), so the estimate, which assumes an analytic map, can only be a
        // heuristic near that cut. Integer powers must hold everywhere.
        const bool integerPower = formula.params.power == std::round(formula.params.power);
        while (tested < 1000) {
            const Vec3<double> p =
                f.bounds.center +
                randomDirection() * (f.bounds.radius * std::cbrt(0.5 * (uniform(rng) + 1)));
            double de;
            DistanceOutputs<double> out;
            out.distance = &de;
            evaluateDistance(f, &p.x, &p.y, &p.z, 1, out, Kernel::scalar());
            if (!(de > 1e-4)) continue;  // inside or on the surface
            ++tested;
            const double safe = 0.9 * de;
            for (int s = 0; s < 150; ++s) {
                // Half the samples on the ball's surface, half inside it.
                const double radius = s % 2 ? safe : safe * std::cbrt(0.5 * (uniform(rng) + 1));
                const Vec3<double> q = p + randomDirection() * radius;
                if (!insideSet(deep, q)) continue;
                ++violations;
                ASSERT_FALSE(integerPower) << "point " << p << " DE " << de << ": " << q
                                           << " is inside, at distance " << length(q - p);
                break;
            }
            if (tested % 10 == 0) {
                double nearest = std::numeric_limits<double>::infinity();
                for (int dir = 0; dir < 48; ++dir) {
                    const Vec3<double> v = randomDirection();
                    for (double t = safe; t < std::min(nearest, 12 * de); t += de / 8)
                        if (insideSet(f, p + v * t)) {
                            nearest = std::min(nearest, t);
                            break;
                        }
                }
                if (std::isfinite(nearest)) ratios.push_back(nearest / de);
            }
        }
        ASSERT_FALSE(ratios.empty());
        std::sort(ratios.begin(), ratios.end());
        const double median = ratios[ratios.size() / 2];
        RecordProperty(formula.name + "_median_true_over_de", std::to_string(median));
        std::printf(
            "[ DE bound ] %-24s true distance / DE: median %.2f (%zu probes); "
            "balls violated: %d of %d\n",
            formula.name.c_str(), median, ratios.size(), violations, tested);
        EXPECT_GE(median, 0.9);
        EXPECT_LE(violations, tested / 100) << "non-integer power: at most 1% of balls";
    }
}

// The gradient from forward-mode differentiation equals central differences of the DE, away from
// the surface and away from the level sets where the iteration count changes.
TEST(DistanceEstimate, GradientMatchesCentralDifferences) {
    for (const auto& formula : geometricCases()) {
        SCOPED_TRACE(formula.name);
        const PreparedFractal<double> f = prepareFractal(formula.params);
        const PointSet<double> grid = gridInBounds(f, 14);
        std::vector<double> gx(grid.size()), gy(grid.size()), gz(grid.size());
        Results<double> base(grid.size());
        DistanceOutputs<double> out = base.outputs();
        out.gradient[0] = gx.data();
        out.gradient[1] = gy.data();
        out.gradient[2] = gz.data();
        evaluateDistance(f, grid.x.data(), grid.y.data(), grid.z.data(), grid.size(), out,
                         Kernel::automatic());
        const double h = 1e-6;
        int compared = 0;
        for (std::size_t i = 0; i < grid.size(); ++i) {
            if (!(base.distance[i] > 1e-3)) continue;
            PointSet<double> probes;
            for (int axis = 0; axis < 3; ++axis)
                for (double sign : {1.0, -1.0}) {
                    double p[3] = {grid.x[i], grid.y[i], grid.z[i]};
                    p[axis] += sign * h;
                    probes.add(p[0], p[1], p[2]);
                }
            const Results<double> r = evaluateAll(f, probes, Kernel::scalar());
            if (std::any_of(r.iterations.begin(), r.iterations.end(),
                            [&](int32_t n) { return n != base.iterations[i]; }))
                continue;
            const double numeric[3] = {(r.distance[0] - r.distance[1]) / (2 * h),
                                       (r.distance[2] - r.distance[3]) / (2 * h),
                                       (r.distance[4] - r.distance[5]) / (2 * h)};
            const double analytic[3] = {gx[i], gy[i], gz[i]};
            const double scale =
                std::max(1.0, std::sqrt(numeric[0] * numeric[0] + numeric[1] * numeric[1] +
                                        numeric[2] * numeric[2]));
            for (int axis = 0; axis < 3; ++axis)
                ASSERT_NEAR(analytic[axis], numeric[axis], 1e-5 * scale)
                    << "point " << i << " axis " << axis << " DE " << base.distance[i];
            ++compared;
        }
        EXPECT_GT(compared, 200);
    }
    // Float gradients come from the same code, in float.
    FractalParams<float> params;
    const PreparedFractal<float> f = prepareFractal(params);
    const float x = 1.2f, y = 0.3f, z = -0.2f;
    float distance, grad[3];
    DistanceOutputs<float> out;
    out.distance = &distance;
    for (int i = 0; i < 3; ++i) out.gradient[i] = &grad[i];
    evaluateDistance(f, &x, &y, &z, 1, out);
    EXPECT_GT(distance, 0);
    EXPECT_GT(grad[0], 0) << "outward: the DE grows away from the set";
}

// The common cases (Julia and Mandelbrot, powers 2 and 3, scalar derivative, float) take their
// gradient from the SIMD dual-number orbit: it must give the reference's bits, for points at every
// distance from the set (inside, on the surface, far out), several constants and Mandelbrot
// starts, a tilted 4D slice, and batch sizes that end in partial vectors.
TEST(DistanceEstimate, SimdGradientIsTheReferenceGradient) {
    std::mt19937 random(1212);
    std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
    int escapedPoints = 0, insidePoints = 0;
    const Quaternion<float> constants[] = {
        {-0.2f, 0.8f, 0, 0}, {-0.291f, -0.399f, 0.339f, 0.437f}, {-1.0f, 0.2f, 0, 0}};
    const Quaternion<float> starts[] = {{0, 0, 0, 0}, {0.1f, -0.2f, 0.05f, 0}, {0, 0, 0, 0.3f}};
    for (int variant = 0; variant < 24; ++variant) {
        FractalParams<float> params;
        params.power = variant < 12 ? 2.0f : 3.0f;
        if (variant % 12 < 6) {
            params.c = constants[variant % 3];
        } else {
            params.formula = FractalFormula::Mandelbrot;
            params.z0 = starts[variant % 3];
            params.bailout = 4.0f;
        }
        params.maxIterations = variant % 6 < 3 ? 12 : 40;
        if (variant % 2 == 1) {  // a tilted slice through w
            params.slice.origin = {0.1f, 0, 0, 0};
            params.slice.basis[0] = Quaternion<float>{0.6f, 0.8f, 0, 0};
            params.slice.basis[1] = Quaternion<float>::j();
            params.slice.basis[2] = Quaternion<float>::k();
        }
        const PreparedFractal<float> f = prepareFractal(params);
        for (std::size_t n : {std::size_t(1), std::size_t(15), std::size_t(16), std::size_t(333)}) {
            std::vector<float> x(n), y(n), z(n);
            for (std::size_t i = 0; i < n; ++i) {
                const float scale = i % 3 == 0 ? 0.4f : (i % 3 == 1 ? 1.0f : 1.6f);
                x[i] = scale * unit(random);
                y[i] = scale * unit(random);
                z[i] = scale * unit(random);
            }
            // The reference first, then Highway's choice and every pinned target (the
            // equivalent of HWY_EXPORT_AND_TEST_P).
            std::vector<Kernel> kernels{Kernel::scalar(), Kernel::automatic()};
            for (Kernel k : availableSimdKernels()) kernels.push_back(k);
            const std::size_t runs = kernels.size();
            std::vector<std::vector<float>> g[3], distance(runs);
            for (auto& axis : g) axis.resize(runs);
            std::vector<std::vector<int32_t>> iterations(runs);
            for (std::size_t k = 0; k < runs; ++k) {
                DistanceOutputs<float> out;
                distance[k].resize(n);
                iterations[k].resize(n);
                out.distance = distance[k].data();
                out.iterations = iterations[k].data();
                for (int a = 0; a < 3; ++a) {
                    g[a][k].assign(n, -7.0f);
                    out.gradient[a] = g[a][k].data();
                }
                evaluateDistance(f, x.data(), y.data(), z.data(), n, out, kernels[k]);
            }
            for (std::size_t i = 0; i < n; ++i) {
                for (std::size_t k = 1; k < runs; ++k)
                    for (int a = 0; a < 3; ++a)
                        ASSERT_EQ(std::bit_cast<uint32_t>(g[a][0][i]),
                                  std::bit_cast<uint32_t>(g[a][k][i]))
                            << kernelName(kernels[k]) << ", variant " << variant << " n " << n
                            << " point " << i << " axis " << a;
                (iterations[0][i] > params.maxIterations ? insidePoints : escapedPoints)++;
            }
        }
    }
    EXPECT_GT(escapedPoints, 500);
    EXPECT_GT(insidePoints, 100);
}

// ---- Slices and 4D rotations -----------------------------------------------------------------

// The classic slice is the complex plane times j, and z^2 + c with a complex c never leaves it:
// the k part of z^2 is 2 w k + (x y - y x), exactly 0 when k is (the two products round alike).
TEST(Slice, ClassicSliceOrbitsOfComplexConstantsHaveNoK) {
    testing::Random<double> rng(804);
    const Slice<double> classic = Slice<double>::classic();
    for (int trial = 0; trial < 200; ++trial) {
        const Vec3<double> p{rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5),
                             rng.uniform(-1.5, 1.5)};
        Quaternion<double> z = classic.map(p);
        ASSERT_EQ(z, (Quaternion<double>{p.x, p.y, p.z, 0}));
        const Quaternion<double> c{rng.uniform(-1, 1), rng.uniform(-1, 1), 0, 0};
        for (int n = 0; n < 12 && normSquared(z) <= 4; ++n) {
            z = z * z + c;
            ASSERT_EQ(z[3], 0.0) << trial << " " << n;
        }
    }
}

// Conjugation q -> u q u* is an automorphism of the quaternions: (u z u*)^p = u z^p u*. So the
// Julia set of u c u*, seen through the slice rotated by (u, u*), is the unrotated one.
TEST(SliceRotation, RotatedSliceOfRotatedSetEqualsUnrotated) {
    testing::Random<double> rng(802);
    for (const auto& formula : geometricCases()) {
        SCOPED_TRACE(formula.name);
        for (int trial = 0; trial < 5; ++trial) {
            const Quaternion<double> u = rng.unitQuaternion();
            FractalParams<double> rotated = formula.params;
            rotated.c = u * formula.params.c * conjugate(u);
            rotated.z0 = u * formula.params.z0 * conjugate(u);
            rotated.rotation = {u, conjugate(u)};
            const PreparedFractal<double> a = prepareFractal(formula.params);
            const PreparedFractal<double> b = prepareFractal(rotated);
            EXPECT_NEAR(a.bounds.radius, b.bounds.radius, 1e-12);
            const PointSet<double> grid = gridInBounds(a, 16);
            const Results<double> ra = evaluateAll(a, grid, Kernel::automatic());
            const Results<double> rb = evaluateAll(b, grid, Kernel::automatic());
            std::size_t mismatches = 0;
            for (std::size_t i = 0; i < grid.size(); ++i) {
                if (ra.iterations[i] != rb.iterations[i]) {
                    ++mismatches;
                    continue;
                }
                ASSERT_NEAR(ra.distance[i], rb.distance[i], 1e-9 * (1 + ra.distance[i])) << i;
            }
            EXPECT_LE(mismatches, grid.size() / 1000);
        }
    }
}

// (l, r) is an isometry of R^4: the folded slice stays orthonormal, the slice keeps its distance
// from the origin (so its bounding sphere), and evaluating through the rotation equals
// evaluating on the slice rotated by hand.
TEST(SliceRotation, FourDRotationIsAnIsometry) {
    testing::Random<double> rng(803);
    for (int trial = 0; trial < 50; ++trial) {
        FractalParams<double> params;
        params.slice.origin = {rng.uniform(-0.3, 0.3), 0, 0, 0};
        params.rotation = {rng.unitQuaternion(), rng.unitQuaternion()};
        const PreparedFractal<double> f = prepareFractal(params);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                ASSERT_NEAR(dot(f.slice.basis[i], f.slice.basis[j]), i == j ? 1.0 : 0.0, 1e-12);
        FractalParams<double> plain = params;
        plain.rotation = {};
        EXPECT_NEAR(prepareFractal(plain).bounds.radius, f.bounds.radius, 1e-12);
        FractalParams<double> byHand = plain;
        byHand.slice.origin = params.rotation.apply(params.slice.origin);
        for (int i = 0; i < 3; ++i)
            byHand.slice.basis[i] = params.rotation.apply(params.slice.basis[i]);
        const PreparedFractal<double> g = prepareFractal(byHand);
        const PointSet<double> grid = gridInBounds(f, 10);
        const Results<double> rf = evaluateAll(f, grid, Kernel::automatic());
        const Results<double> rg = evaluateAll(g, grid, Kernel::automatic());
        for (std::size_t i = 0; i < grid.size(); ++i) {
            ASSERT_EQ(rf.iterations[i], rg.iterations[i]) << i;
            ASSERT_NEAR(rf.distance[i], rg.distance[i], 1e-12 * (1 + rf.distance[i])) << i;
        }
    }
}

}  // namespace
}  // namespace qjulia
