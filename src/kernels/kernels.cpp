// src/kernels/kernels.cpp: the public kernel API: validation, kernel selection, and the scalar
// reference loop. The SIMD kernels themselves are in distance-inl.h.
#include <qjulia/kernels.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "hwy/highway.h"
#include "src/kernels/dual.h"
#include "src/kernels/gradient_orbit.h"
#include "src/kernels/reference.h"
#include "src/kernels/simd.h"

namespace qjulia {

// ---- Kernel selection ------------------------------------------------------------------------

namespace kernels {

const std::vector<int64_t>& simdTargets() {
    // SupportedAndGeneratedTargets uses this translation unit's HWY_TARGETS, which the build
    // defines identically for every kernel file. The CPU does not change: ask once.
    static const std::vector<int64_t> targets = [] {
        std::vector<int64_t> t = hwy::SupportedAndGeneratedTargets();
        std::sort(t.begin(), t.end());  // a lower bit is a better target
        return t;
    }();
    return targets;
}

}  // namespace kernels

std::vector<Kernel> availableSimdKernels() {
    std::vector<Kernel> out;
    for (int64_t target : kernels::simdTargets()) out.push_back(Kernel{target});
    return out;
}

Kernel bestSimdKernel() {
    const std::vector<Kernel> all = availableSimdKernels();
    return all.empty() ? Kernel::scalar() : all.front();
}

std::string kernelName(Kernel kernel) {
    if (kernel.target == Kernel::kScalar) return "scalar";
    if (kernel.target == Kernel::kAuto) return "auto";
    return hwy::TargetName(kernel.target);
}

std::vector<std::string> availableKernelNames() {
    std::vector<std::string> names{"scalar", "auto"};
    for (Kernel k : availableSimdKernels()) names.push_back(kernelName(k));
    return names;
}

bool parseKernel(std::string_view name, Kernel& kernel) {
    // Exact names first: "scalar" is the reference, "SCALAR" Highway's own fallback target.
    for (Kernel k : availableSimdKernels()) {
        if (kernelName(k) == name) {
            kernel = k;
            return true;
        }
    }
    std::string lower(name);
    std::transform(lower.begin(), lower.end(), lower.begin(),
                   [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    if (lower == "scalar" || lower == "reference") {
        kernel = Kernel::scalar();
        return true;
    }
    if (lower == "auto") {
        kernel = Kernel::automatic();
        return true;
    }
    for (Kernel k : availableSimdKernels()) {
        std::string candidate = kernelName(k);
        std::transform(candidate.begin(), candidate.end(), candidate.begin(),
                       [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
        if (candidate == lower) {
            kernel = k;
            return true;
        }
    }
    return false;
}

// ---- Preparation -----------------------------------------------------------------------------

namespace {

template <typename T>
bool finite(const Quaternion<T>& q) {
    return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

}  // namespace

template <typename T>
PreparedFractal<T> prepareFractal(const FractalParams<T>& params) {
    if (!(std::isfinite(params.power) && params.power >= T(2)))
        throw MathError("fractal power must be a finite real >= 2");
    if (!(std::isfinite(params.bailout) && params.bailout > T(1)))
        throw MathError("bailout (escape radius) must be finite and > 1");
    if (params.maxIterations < 0 || params.maxIterations > 10'000'000)
        throw MathError("max_iterations must be in [0, 10000000]");
    if (!finite(params.c) || !finite(params.z0)) throw MathError("c and z0 must be finite");
    if (params.formula == FractalFormula::Mandelbrot && !(norm(params.z0) <= params.bailout))
        throw MathError("the Mandelbrot start z0 lies outside the bailout: every point escapes");
    for (int i = 0; i < 3; ++i)
        if (!finite(params.slice.basis[i])) throw MathError("slice basis must be finite");
    if (!finite(params.slice.origin)) throw MathError("slice origin must be finite");

    PreparedFractal<T> f;
    f.params = params;
    f.params.slice = orthonormalized(params.slice);
    f.params.rotation.left = normalize(params.rotation.left);
    f.params.rotation.right = normalize(params.rotation.right);
    f.slice = worldSlice(f.params);
    f.bounds = boundingSphere(f.params);
    f.bailoutSquared = f.params.bailout * f.params.bailout;
    f.logBailout = std::log(f.params.bailout);
    f.inverseLog2Power = T(1) / std::log2(f.params.power);
    return f;
}

// ---- Evaluation ------------------------------------------------------------------------------

namespace {

template <typename T>
void evaluateReference(const PreparedFractal<T>& f, const T* x, const T* y, const T* z,
                       std::size_t count, const DistanceOutputs<T>& out, KernelStats* stats) {
    uint64_t useful = 0;
    for (std::size_t i = 0; i < count; ++i) {
        const kernels::PointResult<T> r = kernels::iteratePoint<T, T>(f, x[i], y[i], z[i]);
        useful += static_cast<uint64_t>(r.usefulIterations);
        out.distance[i] = r.distance;
        if (out.iterations) out.iterations[i] = r.iterations;
        if (out.smoothIterations) out.smoothIterations[i] = r.smoothIterations;
        if (out.trapMinNorm) out.trapMinNorm[i] = r.trapMinNorm;
        for (int t = 0; t < 4; ++t)
            if (out.trapMinPlane[t]) out.trapMinPlane[t][i] = r.trapMinPlane[t];
    }
    if (stats) {
        stats->points += count;
        stats->usefulLaneIterations += useful;
        stats->issuedLaneIterations += useful;
    }
}

// Forward-mode differentiation of the reference iteration: exact, and the same for every kernel.
template <typename T>
void evaluateGradient(const PreparedFractal<T>& f, const T* x, const T* y, const T* z,
                      std::size_t count, const DistanceOutputs<T>& out, Kernel kernel) {
    if constexpr (std::is_same_v<T, float>) {
        const FractalParams<float>& p = f.params;
        if (kernel.target != Kernel::kScalar && (p.power == 2 || p.power == 3) &&
            p.derivative == DerivativeMode::Scalar) {
            // The same bits as the loop below, at a fraction of the cost.
            kernels::dualOrbitGradient(kernel.target, f, x, y, z, count, out.gradient);
            return;
        }
    }
    using Dual = kernels::Dual3<T>;
    for (std::size_t i = 0; i < count; ++i) {
        const kernels::PointResult<Dual> r = kernels::iteratePoint<T, Dual>(
            f, Dual(x[i], 1, 0, 0), Dual(y[i], 0, 1, 0), Dual(z[i], 0, 0, 1));
        for (int axis = 0; axis < 3; ++axis)
            if (out.gradient[axis]) out.gradient[axis][i] = r.distance.d[axis];
    }
}

void evaluateSimd(Kernel kernel, const PreparedFractal<float>& f, const float* x, const float* y,
                  const float* z, std::size_t count, const DistanceOutputs<float>& out,
                  KernelStats* stats) {
    if (f.params.formula == FractalFormula::Mandelbrot)
        kernels::evaluateMandelbrotF32(kernel.target, f, x, y, z, count, out, stats);
    else
        kernels::evaluateJuliaF32(kernel.target, f, x, y, z, count, out, stats);
}

void evaluateSimd(Kernel kernel, const PreparedFractal<double>& f, const double* x, const double* y,
                  const double* z, std::size_t count, const DistanceOutputs<double>& out,
                  KernelStats* stats) {
    if (f.params.formula == FractalFormula::Mandelbrot)
        kernels::evaluateMandelbrotF64(kernel.target, f, x, y, z, count, out, stats);
    else
        kernels::evaluateJuliaF64(kernel.target, f, x, y, z, count, out, stats);
}

}  // namespace

template <typename T>
void evaluateDistance(const PreparedFractal<T>& fractal, const T* x, const T* y, const T* z,
                      std::size_t count, const DistanceOutputs<T>& out, Kernel kernel,
                      KernelStats* stats) {
    if (count == 0) return;
    if (kernel.target == Kernel::kScalar) {
        evaluateReference(fractal, x, y, z, count, out, stats);
    } else {
        if (kernel.target != Kernel::kAuto) {
            const std::vector<int64_t>& targets = kernels::simdTargets();
            if (std::find(targets.begin(), targets.end(), kernel.target) == targets.end())
                throw MathError("kernel " + kernelName(kernel) +
                                " is not compiled in or not supported by this CPU");
        }
        evaluateSimd(kernel, fractal, x, y, z, count, out, stats);
    }
    if (out.gradient[0] || out.gradient[1] || out.gradient[2])
        evaluateGradient(fractal, x, y, z, count, out, kernel);
}

template PreparedFractal<float> prepareFractal(const FractalParams<float>&);
template PreparedFractal<double> prepareFractal(const FractalParams<double>&);
template void evaluateDistance(const PreparedFractal<float>&, const float*, const float*,
                               const float*, std::size_t, const DistanceOutputs<float>&, Kernel,
                               KernelStats*);
template void evaluateDistance(const PreparedFractal<double>&, const double*, const double*,
                               const double*, std::size_t, const DistanceOutputs<double>&, Kernel,
                               KernelStats*);

}  // namespace qjulia
