// tests/kernel_support.h: point sets and formula cases shared by the kernel tests.
#pragma once

#include <qjulia/kernels.h>

#include <string>
#include <type_traits>
#include <vector>

namespace qjulia::testing {

template <typename T>
struct PointSet {
    std::vector<T> x, y, z;
    std::size_t size() const { return x.size(); }
    void add(T px, T py, T pz) {
        x.push_back(px);
        y.push_back(py);
        z.push_back(pz);
    }
};

// A regular grid of n^3 points over the cube around the bounding sphere, keeping those inside
// the sphere.
template <typename T>
PointSet<T> gridInBounds(const PreparedFractal<T>& f, int n) {
    PointSet<T> points;
    const BoundingSphere<T>& b = f.bounds;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            for (int k = 0; k < n; ++k) {
                const Vec3<T> p{b.center.x + b.radius * (T(2) * (T(i) + T(0.5)) / T(n) - T(1)),
                                b.center.y + b.radius * (T(2) * (T(j) + T(0.5)) / T(n) - T(1)),
                                b.center.z + b.radius * (T(2) * (T(k) + T(0.5)) / T(n) - T(1))};
                if (lengthSquared(p - b.center) <= b.radius * b.radius) points.add(p.x, p.y, p.z);
            }
    return points;
}

// The formulas every kernel must agree on.
template <typename T>
struct FormulaCase {
    std::string name;
    FractalParams<T> params;
    // The least useful-lane fraction the SIMD kernels may reach: long orbits leave more lanes
    // waiting for the slowest of their block.
    double minUsefulLaneFraction = 0.3;
    // The most points (float only) set aside as within rounding of the surface.
    double maxIllConditionedFraction = 0.01;
};

template <typename T>
std::vector<FormulaCase<T>> formulaCases() {
    std::vector<FormulaCase<T>> cases;
    auto julia = [](T power, DerivativeMode mode, int iterations) {
        FractalParams<T> p;
        p.power = power;
        p.derivative = mode;
        p.maxIterations = iterations;
        return p;
    };
    cases.push_back({"julia2-scalar", julia(2, DerivativeMode::Scalar, 12)});
    // Orbits past 16 steps (and 32 and 48 in double), where the SIMD kernels take 4^16 back out
    // of their scaled |z'|^2 (distance-inl.h, kDeferredFour). Float stops at 24, and 2% of its
    // points lie within float rounding of the surface there (deeper, more: 3.5% at 64).
    cases.push_back({"julia2-scalar-deep",
                     julia(2, DerivativeMode::Scalar, std::is_same_v<T, float> ? 24 : 64), 0.15,
                     0.025});
    // The classic slice w + x i + y j with c = a + b i: no orbit has a k component, and the SIMD
    // kernels step three components (Config::kNoK).
    FractalParams<T> classic = julia(2, DerivativeMode::Scalar, 12);
    classic.slice = Slice<T>::classic();
    cases.push_back({"julia2-scalar-classic-slice", classic});
    cases.push_back({"julia2-quaternion", julia(2, DerivativeMode::Quaternion, 12)});
    FractalParams<T> cubic = julia(3, DerivativeMode::Scalar, 10);
    cubic.c = {-0.1, 0.6, 0.2, 0};
    cases.push_back({"julia3-scalar", cubic});
    cubic.derivative = DerivativeMode::Quaternion;
    cases.push_back({"julia3-quaternion", cubic});
    FractalParams<T> general = julia(T(2.5), DerivativeMode::Scalar, 8);
    general.c = {-0.3, 0.5, 0.1, 0.05};
    cases.push_back({"julia2.5-scalar", general});
    general.derivative = DerivativeMode::Quaternion;
    cases.push_back({"julia2.5-quaternion", general});
    FractalParams<T> mandel = julia(2, DerivativeMode::Scalar, 12);
    mandel.formula = FractalFormula::Mandelbrot;
    // The (w, x, y) slice: the complex Mandelbrot set times a third axis.
    mandel.slice = Slice<T>::classic();
    cases.push_back({"mandelbrot2-scalar", mandel});
    mandel.derivative = DerivativeMode::Quaternion;
    cases.push_back({"mandelbrot2-quaternion", mandel});
    FractalParams<T> mandel3 = mandel;
    mandel3.power = 3;
    mandel3.maxIterations = 10;
    cases.push_back({"mandelbrot3-quaternion", mandel3});
    mandel3.power = T(4.5);
    mandel3.derivative = DerivativeMode::Scalar;
    mandel3.z0 = {0.05, 0.0, 0.02, 0};
    cases.push_back({"mandelbrot4.5-scalar", mandel3});
    return cases;
}

// All of one evaluation's outputs, owned.
template <typename T>
struct Results {
    std::vector<T> distance, smooth, trapNorm, trapPlane[4];
    std::vector<int32_t> iterations;
    KernelStats stats;

    explicit Results(std::size_t n)
        : distance(n),
          smooth(n),
          trapNorm(n),
          trapPlane{std::vector<T>(n), std::vector<T>(n), std::vector<T>(n), std::vector<T>(n)},
          iterations(n) {}

    DistanceOutputs<T> outputs() {
        DistanceOutputs<T> out;
        out.distance = distance.data();
        out.iterations = iterations.data();
        out.smoothIterations = smooth.data();
        out.trapMinNorm = trapNorm.data();
        for (int i = 0; i < 4; ++i) out.trapMinPlane[i] = trapPlane[i].data();
        return out;
    }
};

template <typename T>
Results<T> evaluateAll(const PreparedFractal<T>& f, const PointSet<T>& points, Kernel kernel) {
    Results<T> r(points.size());
    evaluateDistance(f, points.x.data(), points.y.data(), points.z.data(), points.size(),
                     r.outputs(), kernel, &r.stats);
    return r;
}

}  // namespace qjulia::testing
