// tests/kernels_test.cpp: every compiled SIMD kernel agrees with the scalar reference, for every
// formula and both precisions; kernel selection and lane accounting.
#include <qjulia/kernels.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kernel_support.h"
#include "test_support.h"

namespace qjulia {
namespace {

using testing::evaluateAll;
using testing::formulaCases;
using testing::gridInBounds;
using testing::Results;

template <typename T>
class KernelAgreement : public ::testing::Test {};
using Precisions = ::testing::Types<float, double>;
TYPED_TEST_SUITE(KernelAgreement, Precisions);

template <typename T>
constexpr T kDistanceTolerance = std::is_same_v<T, float> ? T(1e-4) : T(1e-10);

// Near the surface an orbit amplifies every rounding by |z'|, and where the estimate moves by
// more than the tolerance when the point moves by a couple of float ulps, no two float kernels
// can be asked to agree to it: the point is within float rounding of the escape boundary. Those
// points are found with the double reference and set aside (and counted). For double, every
// point counts.
template <typename T>
std::vector<bool> wellConditioned(const FractalParams<T>& params,
                                  const testing::PointSet<T>& points) {
    std::vector<bool> keep(points.size(), true);
    if constexpr (std::is_same_v<T, float>) {
        FractalParams<double> wide;
        wide.formula = params.formula;
        wide.power = params.power;
        wide.derivative = params.derivative;
        wide.maxIterations = params.maxIterations;
        wide.bailout = params.bailout;
        auto widen = [](const Quaternion<float>& q) {
            return Quaternion<double>{q.w, q.x, q.y, q.z};
        };
        wide.c = widen(params.c);
        wide.z0 = widen(params.z0);
        wide.slice.origin = widen(params.slice.origin);
        for (int i = 0; i < 3; ++i) wide.slice.basis[i] = widen(params.slice.basis[i]);
        const PreparedFractal<double> exact = prepareFractal(wide);
        const double ulps = 2 * std::numeric_limits<float>::epsilon();
        testing::PointSet<double> probes;  // each point, then six neighbours 2 ulps away
        for (std::size_t i = 0; i < points.size(); ++i) {
            const double p[3] = {points.x[i], points.y[i], points.z[i]};
            probes.add(p[0], p[1], p[2]);
            for (int axis = 0; axis < 3; ++axis)
                for (double sign : {-1.0, 1.0}) {
                    double q[3] = {p[0], p[1], p[2]};
                    q[axis] += sign * ulps * std::max(std::abs(p[axis]), 1e-3);
                    probes.add(q[0], q[1], q[2]);
                }
        }
        const Results<double> r = evaluateAll(exact, probes, Kernel::scalar());
        for (std::size_t i = 0; i < points.size(); ++i) {
            const std::size_t base = i * 7;
            const double scale = std::max(std::abs(r.distance[base]), 1e-30);
            for (std::size_t j = 1; j < 7; ++j) {
                const bool sameIterations = r.iterations[base + j] == r.iterations[base];
                const double change = std::abs(r.distance[base + j] - r.distance[base]) / scale;
                if (!sameIterations || change > kDistanceTolerance<T> / 2) keep[i] = false;
            }
        }
    }
    return keep;
}

// The loop over targets is the equivalent of HWY_EXPORT_AND_TEST_P: each target this CPU runs.
TYPED_TEST(KernelAgreement, EveryTargetMatchesTheReference) {
    using T = TypeParam;
    const std::vector<Kernel> kernels = availableSimdKernels();
    ASSERT_FALSE(kernels.empty());
    for (const auto& formula : formulaCases<T>()) {
        const PreparedFractal<T> f = prepareFractal(formula.params);
        const auto points = gridInBounds(f, 36);
        const Results<T> reference = evaluateAll(f, points, Kernel::scalar());
        const std::vector<bool> conditioned = wellConditioned(formula.params, points);
        const auto illConditioned = std::count(conditioned.begin(), conditioned.end(), false);
        // Those points are few, and all within rounding of the surface.
        EXPECT_LE(double(illConditioned), formula.maxIllConditionedFraction * double(points.size()))
            << formula.name;
        this->RecordProperty(formula.name + "_ill_conditioned", std::to_string(illConditioned));
        for (Kernel kernel : kernels) {
            SCOPED_TRACE(formula.name + " on " + kernelName(kernel));
            const Results<T> simd = evaluateAll(f, points, kernel);
            std::size_t iterationMismatches = 0, distanceMismatches = 0, worstPoint = 0;
            T worstRelative = 0;
            for (std::size_t i = 0; i < points.size(); ++i) {
                if (simd.iterations[i] != reference.iterations[i]) {
                    ++iterationMismatches;
                    continue;
                }
                if (!conditioned[i]) continue;
                const T ref = reference.distance[i], got = simd.distance[i];
                const T relative = std::abs(got - ref) / std::max(std::abs(ref), T(1e-30));
                if (ref == 0 && got == 0) continue;
                if (relative > kDistanceTolerance<T>) ++distanceMismatches;
                if (relative > worstRelative) {
                    worstRelative = relative;
                    worstPoint = i;
                }
                ASSERT_NEAR(simd.smooth[i], reference.smooth[i],
                            T(1e-2) + kDistanceTolerance<T> * 1e3)
                    << "point " << i;
                ASSERT_NEAR(simd.trapNorm[i], reference.trapNorm[i],
                            kDistanceTolerance<T> * (1 + reference.trapNorm[i]) * 10);
                for (int t = 0; t < 4; ++t)
                    ASSERT_NEAR(simd.trapPlane[t][i], reference.trapPlane[t][i],
                                kDistanceTolerance<T> * 10 * (1 + reference.trapPlane[t][i]));
            }
            // At most 0.01% of points, those within rounding of the escape boundary.
            EXPECT_LE(iterationMismatches, points.size() / 10000)
                << iterationMismatches << " of " << points.size() << " points differ";
            EXPECT_EQ(distanceMismatches, 0u) << " of " << points.size();
            EXPECT_LE(worstRelative, kDistanceTolerance<T>)
                << "at (" << points.x[worstPoint] << ", " << points.y[worstPoint] << ", "
                << points.z[worstPoint] << "): reference " << reference.distance[worstPoint]
                << ", simd " << simd.distance[worstPoint];
            // Lane accounting: the useful work is the reference's, and idle lanes are counted.
            const double usefulDifference = std::abs(double(simd.stats.usefulLaneIterations) -
                                                     double(reference.stats.usefulLaneIterations));
            EXPECT_LE(usefulDifference, 0.001 * double(reference.stats.usefulLaneIterations));
            EXPECT_GE(simd.stats.issuedLaneIterations, simd.stats.usefulLaneIterations);
            EXPECT_GT(simd.stats.usefulLaneFraction(), formula.minUsefulLaneFraction);
            EXPECT_EQ(simd.stats.points, points.size());
        }
    }
}

// Lane refill and compaction must not depend on how many points a call gets or on the order:
// a point's result is the same alone, in any batch size, and shuffled.
TYPED_TEST(KernelAgreement, ResultsIndependentOfBatchingAndOrder) {
    using T = TypeParam;
    FractalParams<T> params;
    params.maxIterations = 16;
    const PreparedFractal<T> f = prepareFractal(params);
    const auto points = gridInBounds(f, 20);
    const Results<T> whole = evaluateAll(f, points, Kernel::automatic());
    for (std::size_t batch : {std::size_t(1), std::size_t(3), std::size_t(17), std::size_t(64)}) {
        std::vector<T> distance(points.size());
        std::vector<int32_t> iterations(points.size());
        for (std::size_t start = 0; start < points.size(); start += batch) {
            const std::size_t n = std::min(batch, points.size() - start);
            DistanceOutputs<T> out;
            out.distance = distance.data() + start;
            out.iterations = iterations.data() + start;
            evaluateDistance(f, points.x.data() + start, points.y.data() + start,
                             points.z.data() + start, n, out);
        }
        EXPECT_EQ(distance, whole.distance) << "batch " << batch;
        EXPECT_EQ(iterations, whole.iterations) << "batch " << batch;
    }
    testing::PointSet<T> reversed;
    for (std::size_t i = points.size(); i-- > 0;)
        reversed.add(points.x[i], points.y[i], points.z[i]);
    const Results<T> backwards = evaluateAll(f, reversed, Kernel::automatic());
    for (std::size_t i = 0; i < points.size(); ++i) {
        ASSERT_EQ(backwards.distance[points.size() - 1 - i], whole.distance[i]) << i;
        ASSERT_EQ(backwards.iterations[points.size() - 1 - i], whole.iterations[i]) << i;
    }
}

// For Julia sets |z'| <- p |z|^(p-1) |z'| is exactly the norm of the quaternion recurrence.
TYPED_TEST(KernelAgreement, ScalarDerivativeEqualsQuaternionDerivativeForJulia) {
    using T = TypeParam;
    for (T power : {T(2), T(3), T(2.5)}) {
        FractalParams<T> params;
        params.power = power;
        params.maxIterations = 10;
        params.derivative = DerivativeMode::Scalar;
        const PreparedFractal<T> scalarMode = prepareFractal(params);
        params.derivative = DerivativeMode::Quaternion;
        const PreparedFractal<T> quaternionMode = prepareFractal(params);
        const auto points = gridInBounds(scalarMode, 24);
        for (Kernel kernel : {Kernel::scalar(), Kernel::automatic()}) {
            const Results<T> a = evaluateAll(scalarMode, points, kernel);
            const Results<T> b = evaluateAll(quaternionMode, points, kernel);
            std::size_t compared = 0;
            for (std::size_t i = 0; i < points.size(); ++i) {
                if (a.iterations[i] != b.iterations[i])
                    continue;  // p != 2, 3: z^p differs in rounding
                ++compared;
                const T scale = std::max(std::abs(a.distance[i]), T(1e-30));
                ASSERT_LE(std::abs(a.distance[i] - b.distance[i]) / scale,
                          (std::is_same_v<T, float> ? T(2e-4) : T(1e-10)))
                    << "power " << power << " point " << i << " kernel " << kernelName(kernel);
            }
            EXPECT_GE(compared, points.size() * 999 / 1000);
        }
    }
}

// A point's results depend on the point alone: not on the batch it comes in, its place in a
// vector, or whether the slice's points are read in place (axis-aligned slices) or mapped first.
// Each batch is copied into arrays of exactly its length, so a read past the end shows under ASan.
TEST(KernelBatches, ResultsDoNotDependOnTheBatch) {
    using T = float;
    FractalParams<T> pure, axisPermuted, tilted;
    axisPermuted.slice = Slice<T>::classic();    // x + y i + z j, read in place
    tilted.slice.basis[0] = {0.6f, 0.8f, 0, 0};  // mapped
    tilted.slice.basis[1] = {0, 0, 1, 0};
    tilted.slice.basis[2] = {0, 0, 0, 1};
    std::vector<Kernel> kernels = availableSimdKernels();
    kernels.push_back(Kernel::scalar());
    for (const FractalParams<T>* params : {&pure, &axisPermuted, &tilted}) {
        const PreparedFractal<T> f = prepareFractal(*params);
        auto points = gridInBounds(f, 28);  // past one 8192-point chunk
        while (points.size() % 16 != 7) {   // and ending in a partial vector
            points.x.pop_back(), points.y.pop_back(), points.z.pop_back();
        }
        ASSERT_GT(points.size(), 8300u);
        for (Kernel kernel : kernels) {
            const Results<T> whole = evaluateAll(f, points, kernel);
            const std::size_t batches[][2] = {{0, 1}, {3, 15}, {5, 17}, {40, 33}, {100, 8197}};
            for (const auto& [start, length] : batches) {
                testing::PointSet<T> part;
                for (std::size_t j = start; j < start + length; ++j)
                    part.add(points.x[j], points.y[j], points.z[j]);
                const Results<T> r = evaluateAll(f, part, kernel);
                for (std::size_t j = 0; j < length; ++j) {
                    ASSERT_EQ(r.iterations[j], whole.iterations[start + j])
                        << kernelName(kernel) << " batch " << start << "+" << length;
                    ASSERT_EQ(r.distance[j], whole.distance[start + j])
                        << kernelName(kernel) << " batch " << start << "+" << length;
                    ASSERT_EQ(r.smooth[j], whole.smooth[start + j])
                        << kernelName(kernel) << " batch " << start << "+" << length;
                }
            }
        }
    }
}

// The other tests ask for every output, traps included, while the renderer's marcher and the
// bench ask for the distance alone or with counts, which the kernels run as a configuration of
// their own (no trap state in the lane groups, another stepping loop). Its results are bit for
// bit those of the configuration with traps, in one large call (past one chunk, as the bench's)
// and in small ones (as the marcher's), for iteration limits around the deferred factor four's
// rescales, three and four components, the exact and the polar powers, slices read in place
// and mapped, and the Mandelbrot set.
TYPED_TEST(KernelAgreement, OutputsWithoutTrapsAreTheSameBitForBit) {
    using T = TypeParam;
    struct Case {
        const char* name;
        FractalParams<T> params;
    };
    std::vector<Case> cases;
    for (int iterations : {9, 17, 32, 40}) {
        FractalParams<T> pure;
        pure.maxIterations = iterations;
        cases.push_back({"pure", pure});
        FractalParams<T> classic = pure;
        classic.slice = Slice<T>::classic();
        cases.push_back({"classic", classic});
    }
    FractalParams<T> tilted;
    tilted.maxIterations = 32;
    tilted.slice.basis[0] = {T(0.6), T(0.8), 0, 0};
    tilted.slice.basis[1] = {0, 0, 1, 0};
    tilted.slice.basis[2] = {0, 0, 0, 1};
    cases.push_back({"tilted", tilted});
    FractalParams<T> cubic;
    cubic.power = 3;
    cubic.c = {T(-0.1), T(0.6), T(0.2), 0};
    cubic.maxIterations = 20;
    cases.push_back({"cubic", cubic});
    FractalParams<T> polar;
    polar.power = T(2.5);
    polar.c = {T(-0.3), T(0.5), T(0.1), T(0.05)};
    polar.maxIterations = 12;
    cases.push_back({"power 2.5", polar});
    FractalParams<T> mandelbrot;
    mandelbrot.formula = FractalFormula::Mandelbrot;
    mandelbrot.slice = Slice<T>::classic();
    mandelbrot.maxIterations = 24;
    cases.push_back({"mandelbrot", mandelbrot});
    struct Outputs {
        std::vector<T> distance, smooth;
        std::vector<int32_t> iterations;
    };
    auto withoutTraps = [](const PreparedFractal<T>& f, const testing::PointSet<T>& points,
                           Kernel kernel, std::size_t batch) {
        Outputs r{std::vector<T>(points.size()), std::vector<T>(points.size()),
                  std::vector<int32_t>(points.size())};
        for (std::size_t start = 0; start < points.size(); start += batch) {
            const std::size_t n = std::min(batch, points.size() - start);
            DistanceOutputs<T> out;
            out.distance = r.distance.data() + start;
            out.smoothIterations = r.smooth.data() + start;
            out.iterations = r.iterations.data() + start;
            evaluateDistance(f, points.x.data() + start, points.y.data() + start,
                             points.z.data() + start, n, out, kernel);
        }
        return r;
    };
    for (const Case& c : cases) {
        const PreparedFractal<T> f = prepareFractal(c.params);
        const auto points = gridInBounds(f, 26);  // past one float chunk of 8192 points
        for (Kernel kernel : availableSimdKernels()) {
            SCOPED_TRACE(std::string(c.name) + ", " + std::to_string(c.params.maxIterations) +
                         " iterations, " + kernelName(kernel));
            const Results<T> traps = evaluateAll(f, points, kernel);
            for (std::size_t batch : {points.size(), std::size_t(37)}) {
                const Outputs plain = withoutTraps(f, points, kernel, batch);
                std::size_t escaped = 0;
                for (std::size_t i = 0; i < points.size(); ++i) {
                    ASSERT_EQ(plain.iterations[i], traps.iterations[i]) << "point " << i;
                    ASSERT_EQ(plain.distance[i], traps.distance[i]) << "point " << i;
                    ASSERT_EQ(plain.smooth[i], traps.smooth[i]) << "point " << i;
                    escaped += plain.iterations[i] <= c.params.maxIterations;
                }
                EXPECT_GT(escaped, 0u);  // escaping and inside orbits are both compared
                EXPECT_LT(escaped, points.size());
            }
        }
    }
}

// Every output of two evaluations of the same points is the same, bit for bit; counts the
// escaping and the inside orbits compared, which the callers require both of.
template <class T>
void expectSameBits(const Results<T>& a, const Results<T>& b, int maxIterations,
                    std::size_t& escaped, std::size_t& inside) {
    for (std::size_t i = 0; i < a.distance.size(); ++i) {
        ASSERT_EQ(a.iterations[i], b.iterations[i]) << "point " << i;
        ASSERT_EQ(a.distance[i], b.distance[i]) << "point " << i;
        ASSERT_EQ(a.smooth[i], b.smooth[i]) << "point " << i;
        ASSERT_EQ(a.trapNorm[i], b.trapNorm[i]) << "point " << i;
        for (int t = 0; t < 4; ++t)
            ASSERT_EQ(a.trapPlane[t][i], b.trapPlane[t][i]) << "point " << i;
        (a.iterations[i] > maxIterations ? inside : escaped) += 1;
    }
}

// Where no point of the slice and neither Julia's c nor Mandelbrot's z_0 has a k part, z's k
// stays 0 through z^2 + c and the kernels step three components instead of four
// (lane_group-inl.h, Config::kNoK; the Mandelbrot cases of formulaCases take that path too). The
// results are bit for bit the four-component step's: on the plane x = 0 the slice w + x i + y j
// (three components) and the same slice with a trace of k on its x axis (four, mapped) give
// every point the same 4D value.
TYPED_TEST(KernelAgreement, OrbitsWithoutKAreTheFourComponentStepBitForBit) {
    using T = TypeParam;
    // 40 iterations: past the deferred factor four's rescales (Julia sets).
    for (const auto& [formula, iterations] :
         {std::pair{FractalFormula::Julia, 12}, std::pair{FractalFormula::Julia, 40},
          std::pair{FractalFormula::Mandelbrot, 12}}) {
        FractalParams<T> threeComponents;
        threeComponents.formula = formula;
        threeComponents.maxIterations = iterations;
        threeComponents.slice = Slice<T>::classic();
        FractalParams<T> fourComponents = threeComponents;
        fourComponents.slice.basis[0] = {T(1), T(0), T(0), T(1e-30)};
        const PreparedFractal<T> a = prepareFractal(threeComponents);
        const PreparedFractal<T> b = prepareFractal(fourComponents);
        ASSERT_NE(b.slice.basis[0][3], T(0));
        testing::PointSet<T> plane;  // x = 0: past one chunk, ending in a partial vector
        for (int i = 0; i < 97; ++i)
            for (int j = 0; j < 89; ++j)
                plane.add(T(0), T(-1.4) + T(2.8) * T(i) / T(96), T(-1.4) + T(2.8) * T(j) / T(88));
        std::vector<Kernel> kernels = availableSimdKernels();
        std::size_t escaped = 0, inside = 0;
        for (Kernel kernel : kernels) {
            SCOPED_TRACE(kernelName(kernel) +
                         (formula == FractalFormula::Julia ? " Julia" : " Mandelbrot") + " at " +
                         std::to_string(iterations) + " iterations");
            const Results<T> three = evaluateAll(a, plane, kernel);
            const Results<T> four = evaluateAll(b, plane, kernel);
            ASSERT_NO_FATAL_FAILURE(expectSameBits(three, four, iterations, escaped, inside));
        }
        EXPECT_GT(escaped, 0u);  // both kinds of orbit are compared
        EXPECT_GT(inside, 0u);
    }
}

// Where Julia's c has no j and k parts the kernels update z's j and k as products, not as
// multiply-adds of 0 (lane_group-inl.h, Config::kPlanarC), on the pure slice (four components)
// and on the classic one (three). A c whose j and k are -0 takes the general step, and both
// give the same results bit for bit, traps included.
TYPED_TEST(KernelAgreement, PlanarJuliaConstantIsTheGeneralStepBitForBit) {
    using T = TypeParam;
    for (const bool classic : {false, true}) {
        for (const int iterations : {12, 40}) {  // 40: past the deferred factor four's rescales
            FractalParams<T> planar;
            planar.maxIterations = iterations;
            if (classic) planar.slice = Slice<T>::classic();
            ASSERT_EQ(planar.c[2], T(0));
            ASSERT_EQ(planar.c[3], T(0));
            FractalParams<T> general = planar;
            general.c.y = general.c.z = -T(0);
            const PreparedFractal<T> a = prepareFractal(planar);
            const PreparedFractal<T> b = prepareFractal(general);
            ASSERT_TRUE(std::signbit(b.params.c[2]) && std::signbit(b.params.c[3]));
            const auto points = gridInBounds(a, 26);  // past one chunk of floats
            std::size_t escaped = 0, inside = 0;
            for (Kernel kernel : availableSimdKernels()) {
                SCOPED_TRACE(kernelName(kernel) + (classic ? " classic" : " pure") + " slice at " +
                             std::to_string(iterations) + " iterations");
                const Results<T> planarStep = evaluateAll(a, points, kernel);
                const Results<T> generalStep = evaluateAll(b, points, kernel);
                ASSERT_NO_FATAL_FAILURE(
                    expectSameBits(planarStep, generalStep, iterations, escaped, inside));
            }
            EXPECT_GT(escaped, 0u);  // both kinds of orbit are compared
            EXPECT_GT(inside, 0u);
        }
    }
}

TEST(KernelSelection, NamesParseAndRoundTrip) {
    Kernel k;
    ASSERT_TRUE(parseKernel("scalar", k));
    EXPECT_EQ(k, Kernel::scalar());
    ASSERT_TRUE(parseKernel("auto", k));
    EXPECT_EQ(k, Kernel::automatic());
    for (Kernel simd : availableSimdKernels()) {
        ASSERT_TRUE(parseKernel(kernelName(simd), k)) << kernelName(simd);
        EXPECT_EQ(k, simd);
    }
    EXPECT_FALSE(parseKernel("AVX9000", k));
    const std::vector<std::string> names = availableKernelNames();
    EXPECT_EQ(names[0], "scalar");
    EXPECT_EQ(names[1], "auto");
    EXPECT_EQ(kernelName(bestSimdKernel()), names[2]);
}

TEST(KernelSelection, InvalidParametersAreRejected) {
    FractalParams<float> p;
    p.power = 1.5f;
    EXPECT_THROW(prepareFractal(p), MathError);
    p = {};
    p.bailout = 1.0f;
    EXPECT_THROW(prepareFractal(p), MathError);
    p = {};
    p.maxIterations = -1;
    EXPECT_THROW(prepareFractal(p), MathError);
    p = {};
    p.slice.basis[2] = p.slice.basis[0] * 2.0f;
    EXPECT_THROW(prepareFractal(p), MathError);
    p = {};
    p.c.w = std::numeric_limits<float>::quiet_NaN();
    EXPECT_THROW(prepareFractal(p), MathError);
    p = {};
    p.formula = FractalFormula::Mandelbrot;
    p.z0 = {3, 0, 0, 0};
    EXPECT_THROW(prepareFractal(p), MathError);
}

TEST(KernelOutputs, OnlyDistanceRequiredAndInsideIsReported) {
    FractalParams<double> params;
    params.maxIterations = 20;
    const PreparedFractal<double> f = prepareFractal(params);
    // The origin is inside for c = -0.2 + 0.8i (c is in the Mandelbrot set); (1.9, 0, 0) is not.
    const double x[] = {0.0, 1.9}, y[] = {0.0, 0.0}, z[] = {0.0, 0.0};
    double distance[2];
    int32_t iterations[2];
    DistanceOutputs<double> out;
    out.distance = distance;
    out.iterations = iterations;
    for (Kernel kernel : {Kernel::scalar(), Kernel::automatic()}) {
        evaluateDistance(f, x, y, z, 2, out, kernel);
        EXPECT_EQ(distance[0], 0.0);
        EXPECT_EQ(iterations[0], params.maxIterations + 1);
        EXPECT_GT(distance[1], 0.0);
        EXPECT_LE(iterations[1], 2);
    }
    // Bounding sphere of the default Julia set: the root of R^2 = R + |c|.
    const double cNorm = norm(params.c);
    EXPECT_NEAR(f.bounds.radius, 0.5 + std::sqrt(0.25 + cNorm), 1e-12);
    EXPECT_FALSE(f.bounds.empty);
}

}  // namespace
}  // namespace qjulia
