// qjulia/kernels.h: distance estimates for 3D slices of quaternion fractals, over arrays of
// points.
//
// The interface is structure-of-arrays (x[], y[], z[] and a count) and exposes no SIMD types.
// One scalar reference kernel (the ground truth) and one Highway kernel per SIMD target compute
// the same quantities; `Kernel` picks which runs. See src/kernels/ for the maths.
#pragma once

#include <qjulia/fractal.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace qjulia {

// ---- Outputs ---------------------------------------------------------------------------------

// One entry per input point; every pointer except `distance` may be null, and the kernels skip
// the work of outputs nobody asked for.
template <typename T>
struct DistanceOutputs {
    // Hart-Sandin-Kauffman distance estimate 0.5 |z| ln|z| / |z'| at escape; 0 inside the set.
    T* distance = nullptr;
    // n such that z_n is the first iterate outside the bailout, in [0, maxIterations];
    // maxIterations + 1 for points inside (no iterate up to z_maxIterations escaped).
    int32_t* iterations = nullptr;
    // n + 1 - log_p(ln|z_n| / ln bailout), continuous in (n, n + 1]; maxIterations + 1 inside.
    T* smoothIterations = nullptr;
    // Orbit traps over z_0 .. z_n: min |z| and the min distance to each coordinate hyperplane,
    // in the order w, x, y, z (min |z.w|, ...).
    T* trapMinNorm = nullptr;
    T* trapMinPlane[4] = {nullptr, nullptr, nullptr, nullptr};
    // The gradient of the distance estimate with respect to the point (the outward surface
    // normal, unnormalised). Computed exactly by forward-mode differentiation of the reference
    // iteration; meant for hit points, not for whole grids.
    T* gradient[3] = {nullptr, nullptr, nullptr};
};

// Lane accounting of one or more kernel calls.
struct KernelStats {
    uint64_t points = 0;
    // f applications that some point needed: n for escaping points, maxIterations inside.
    uint64_t usefulLaneIterations = 0;
    // Lane slots the SIMD loop issued, useful or idle. Equal to the useful count for the scalar
    // kernel.
    uint64_t issuedLaneIterations = 0;

    double usefulLaneFraction() const {
        return issuedLaneIterations ? double(usefulLaneIterations) / double(issuedLaneIterations)
                                    : 1.0;
    }
    KernelStats& operator+=(const KernelStats& s) {
        points += s.points;
        usefulLaneIterations += s.usefulLaneIterations;
        issuedLaneIterations += s.issuedLaneIterations;
        return *this;
    }
};

// ---- Kernel selection ------------------------------------------------------------------------

// Which implementation runs: the scalar reference, Highway's best target for this CPU, or one
// pinned Highway target (a bit of HWY_TARGETS, e.g. HWY_AVX2).
struct Kernel {
    static constexpr int64_t kScalar = 0;
    static constexpr int64_t kAuto = -1;
    int64_t target = kAuto;

    static Kernel scalar() { return {kScalar}; }
    static Kernel automatic() { return {kAuto}; }
    bool operator==(const Kernel&) const = default;
};

// "scalar", "auto", or the Highway name of a target compiled in and supported by this CPU
// (e.g. "AVX3", "AVX2", "SSE4"; case-insensitive). Returns false for anything else.
bool parseKernel(std::string_view name, Kernel& kernel);
std::string kernelName(Kernel kernel);
// The Highway targets this build compiled that this CPU runs, best first.
std::vector<Kernel> availableSimdKernels();
// The target `Kernel::automatic()` resolves to on this CPU.
Kernel bestSimdKernel();
// "scalar", "auto", then every available SIMD kernel's name.
std::vector<std::string> availableKernelNames();

// ---- Evaluation ------------------------------------------------------------------------------

// Constants derived once from FractalParams: the folded slice map and the formula's invariants.
// Building one validates the parameters (throws MathError on a power < 2, a bailout <= 1, a
// maximum iteration count outside [0, 10^7], or a degenerate slice).
template <typename T>
struct PreparedFractal {
    FractalParams<T> params;
    Slice<T> slice;  // slice with the 4D rotation folded in
    BoundingSphere<T> bounds;
    T bailoutSquared = 4;
    T logBailout = 0;
    T inverseLog2Power = 1;
};

template <typename T>
PreparedFractal<T> prepareFractal(const FractalParams<T>& params);

// Evaluates `count` points (x[i], y[i], z[i]). Deterministic: a point's results depend only on
// the point and the parameters, never on its neighbours or on the kernel's lane placement.
// `stats`, when given, is added to.
template <typename T>
void evaluateDistance(const PreparedFractal<T>& fractal, const T* x, const T* y, const T* z,
                      std::size_t count, const DistanceOutputs<T>& out,
                      Kernel kernel = Kernel::automatic(), KernelStats* stats = nullptr);

extern template PreparedFractal<float> prepareFractal(const FractalParams<float>&);
extern template PreparedFractal<double> prepareFractal(const FractalParams<double>&);
extern template void evaluateDistance(const PreparedFractal<float>&, const float*, const float*,
                                      const float*, std::size_t, const DistanceOutputs<float>&,
                                      Kernel, KernelStats*);
extern template void evaluateDistance(const PreparedFractal<double>&, const double*, const double*,
                                      const double*, std::size_t, const DistanceOutputs<double>&,
                                      Kernel, KernelStats*);

}  // namespace qjulia
