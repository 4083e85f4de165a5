// bench/baseline_bench.cpp: plain loops over the kernels' standard case, as yardsticks for them:
// quadratic Julia, c = (-0.2, 0.8, 0, 0), bailout 2, 32 iterations, the scalar |z'| recurrence,
// on the same brick-ordered points as julia/quadratic/f32 (kernels_bench.cpp).
//
//   baseline/quadratic/f32/plain-scalar       one point at a time, the loop a C++ programmer
//                                             would write, compiled as the project compiles
//   baseline/quadratic/f32/avx512-intrinsics  AVX-512 by hand: each vector a 4x2x2 brick, two
//                                             vectors interleaved, the escape test merged into
//                                             the step, Cephes' polynomial logarithm at the
//                                             end, and no refills (a pair of vectors runs until
//                                             all its lanes are done)
//
// They serve no other point stream than this one, and neither is used by the renderer: they
// measure what the kernels' generality (refills, any slice and formula, the outputs the renderer
// needs) costs, re-measured on every machine. Each checks its distances against the scalar
// reference before it is timed. The AVX-512 case is registered where the CPU has AVX-512.
#include <benchmark/benchmark.h>
#include <immintrin.h>
#include <qjulia/kernels.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "bench/bench_support.h"

namespace qjulia::bench {
namespace {

constexpr int kIterations = 32;

struct StandardCase {
    PreparedFractal<float> fractal;
    std::vector<float> x, y, z;
};

const StandardCase& standardCase() {
    static const StandardCase c = [] {
        StandardCase s;
        FractalParams<float> params;  // the defaults are the standard case's set and slice
        params.maxIterations = kIterations;
        s.fractal = prepareFractal(params);
        standardPoints(s.fractal, s.x, s.y, s.z);
        return s;
    }();
    return c;
}

// The scene point's quaternion on the slice, as the kernels map it.
struct Quat4 {
    float w, x, y, z;
};

Quat4 onSlice(const Slice<float>& s, float px, float py, float pz) {
    auto axis = [&](float Quaternion<float>::*part) {
        return s.origin.*part + px * s.basis[0].*part + py * s.basis[1].*part +
               pz * s.basis[2].*part;
    };
    return {axis(&Quaternion<float>::w), axis(&Quaternion<float>::x), axis(&Quaternion<float>::y),
            axis(&Quaternion<float>::z)};
}

// ---- Plain scalar ------------------------------------------------------------------------------

uint64_t plainScalar(const StandardCase& s, float* distance, uint64_t* slots) {
    const Quaternion<float> c = s.fractal.params.c;
    const float bailout2 = s.fractal.bailoutSquared;
    uint64_t useful = 0;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
        Quat4 z = onSlice(s.fractal.slice, s.x[i], s.y[i], s.z[i]);
        float r2 = z.w * z.w + z.x * z.x + z.y * z.y + z.z * z.z, dr2 = 1;
        int n = 0;
        for (; n < kIterations && r2 <= bailout2; ++n) {
            dr2 *= 4 * r2;
            z = {z.w * z.w - z.x * z.x - z.y * z.y - z.z * z.z + c.w, 2 * z.w * z.x + c.x,
                 2 * z.w * z.y + c.y, 2 * z.w * z.z + c.z};
            r2 = z.w * z.w + z.x * z.x + z.y * z.y + z.z * z.z;
        }
        useful += uint64_t(n);
        *slots += uint64_t(n);
        distance[i] = r2 > bailout2 ? 0.25f * std::log(r2) * std::sqrt(r2 / dr2) : 0.0f;
    }
    return useful;
}

// ---- AVX-512 intrinsics
// --------------------------------------------------------------------------

// Compiled for AVX-512 whatever the build's flags, and called only where the CPU has it. The
// vectors never cross a function this file does not compile so: hence no ABI warning matters.
// (Clang has no `#pragma GCC target`: there each function says so.)
#if defined(__clang__)
#define QJULIA_AVX512 __attribute__((target("avx512f,avx512dq")))
#else
#pragma GCC push_options
#pragma GCC target("avx512f,avx512dq")
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"  // in GCC 12's own AVX-512 headers
#define QJULIA_AVX512
#endif

// Cephes' logf: the exponent and mantissa apart, the mantissa in [sqrt(1/2), sqrt(2)), a
// polynomial of degree 9.
QJULIA_AVX512 __m512 logPolynomial(__m512 x) {
    __m512 e = _mm512_getexp_ps(x);
    __m512 m = _mm512_getmant_ps(x, _MM_MANT_NORM_1_2, _MM_MANT_SIGN_src);
    const __mmask16 high = _mm512_cmp_ps_mask(m, _mm512_set1_ps(1.41421356f), _CMP_GT_OQ);
    m = _mm512_mask_mul_ps(m, high, m, _mm512_set1_ps(0.5f));
    e = _mm512_mask_add_ps(e, high, e, _mm512_set1_ps(1.0f));
    const __m512 u = _mm512_sub_ps(m, _mm512_set1_ps(1.0f)), u2 = _mm512_mul_ps(u, u);
    __m512 p = _mm512_set1_ps(7.0376836292e-2f);
    for (float k : {-1.1514610310e-1f, 1.1676998740e-1f, -1.2420140846e-1f, 1.4249322787e-1f,
                    -1.6668057665e-1f, 2.0000714765e-1f, -2.4999993993e-1f, 3.3333331174e-1f})
        p = _mm512_fmadd_ps(p, u, _mm512_set1_ps(k));
    __m512 y = _mm512_mul_ps(_mm512_mul_ps(p, u), u2);
    y = _mm512_fmadd_ps(e, _mm512_set1_ps(-2.12194440e-4f), y);
    y = _mm512_fmadd_ps(u2, _mm512_set1_ps(-0.5f), y);
    return _mm512_fmadd_ps(e, _mm512_set1_ps(0.693359375f), _mm512_add_ps(u, y));
}

// 16 lanes: z = (w, x, y, z), |v|^2 = x^2 + y^2 + z^2 and |z|^2 kept from the step that made
// them, |z'|^2, and the lanes still iterating.
struct Lanes {
    __m512 w, x, y, z, v2, r2, dr2;
    __mmask16 live;
};

QJULIA_AVX512 inline __m512 axis(__m512 px, __m512 py, __m512 pz, float o, float b0, float b1,
                                 float b2) {
    return _mm512_fmadd_ps(
        px, _mm512_set1_ps(b0),
        _mm512_fmadd_ps(py, _mm512_set1_ps(b1),
                        _mm512_fmadd_ps(pz, _mm512_set1_ps(b2), _mm512_set1_ps(o))));
}

QJULIA_AVX512 Lanes load(const StandardCase& s, std::size_t at, __mmask16 valid) {
    const Slice<float>& sl = s.fractal.slice;
    const __m512 px = _mm512_maskz_loadu_ps(valid, s.x.data() + at);
    const __m512 py = _mm512_maskz_loadu_ps(valid, s.y.data() + at);
    const __m512 pz = _mm512_maskz_loadu_ps(valid, s.z.data() + at);
    Lanes l;
    l.w = axis(px, py, pz, sl.origin.w, sl.basis[0].w, sl.basis[1].w, sl.basis[2].w);
    l.x = axis(px, py, pz, sl.origin.x, sl.basis[0].x, sl.basis[1].x, sl.basis[2].x);
    l.y = axis(px, py, pz, sl.origin.y, sl.basis[0].y, sl.basis[1].y, sl.basis[2].y);
    l.z = axis(px, py, pz, sl.origin.z, sl.basis[0].z, sl.basis[1].z, sl.basis[2].z);
    l.v2 = _mm512_fmadd_ps(l.x, l.x, _mm512_fmadd_ps(l.y, l.y, _mm512_mul_ps(l.z, l.z)));
    l.r2 = _mm512_fmadd_ps(l.w, l.w, l.v2);
    l.dr2 = _mm512_set1_ps(1.0f);
    l.live = valid & _mm512_cmp_ps_mask(l.r2, _mm512_set1_ps(s.fractal.bailoutSquared), _CMP_LE_OQ);
    return l;
}

// One step z <- z^2 + c of the live lanes, the escape test merged in. The sums are trees, and
// the next |v|^2 is this step's by-product, so the chain from one |z|^2 to the next is five
// operations deep.
QJULIA_AVX512 inline void step(Lanes& l, __m512 cw, __m512 cx, __m512 cy, __m512 cz,
                               __m512 bailout2) {
    const __mmask16 a = l.live;
    l.dr2 = _mm512_mask_mul_ps(l.dr2, a, l.dr2, _mm512_mul_ps(_mm512_set1_ps(4.0f), l.r2));
    const __m512 w2 = _mm512_add_ps(l.w, l.w);
    const __m512 w = _mm512_sub_ps(_mm512_fmadd_ps(l.w, l.w, cw), l.v2);
    const __m512 x = _mm512_fmadd_ps(w2, l.x, cx), y = _mm512_fmadd_ps(w2, l.y, cy),
                 z = _mm512_fmadd_ps(w2, l.z, cz);
    const __m512 zz = _mm512_mul_ps(z, z), xy = _mm512_fmadd_ps(y, y, _mm512_mul_ps(x, x));
    const __m512 v2 = _mm512_add_ps(xy, zz);
    const __m512 r2 = _mm512_add_ps(_mm512_fmadd_ps(w, w, zz), xy);
    l.w = _mm512_mask_mov_ps(l.w, a, w);
    l.x = _mm512_mask_mov_ps(l.x, a, x);
    l.y = _mm512_mask_mov_ps(l.y, a, y);
    l.z = _mm512_mask_mov_ps(l.z, a, z);
    l.v2 = _mm512_mask_mov_ps(l.v2, a, v2);
    l.r2 = _mm512_mask_mov_ps(l.r2, a, r2);
    l.live = _mm512_mask_cmp_ps_mask(a, r2, bailout2, _CMP_LE_OQ);
}

QJULIA_AVX512 void store(const Lanes& l, float bailout2, __mmask16 valid, float* out) {
    const __mmask16 escaped = _mm512_cmp_ps_mask(l.r2, _mm512_set1_ps(bailout2), _CMP_GT_OQ);
    const __m512 de = _mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(0.25f), logPolynomial(l.r2)),
                                    _mm512_sqrt_ps(_mm512_div_ps(l.r2, l.dr2)));
    _mm512_mask_storeu_ps(out, valid, _mm512_maskz_mov_ps(escaped, de));
}

QJULIA_AVX512 uint64_t avx512Intrinsics(const StandardCase& s, float* distance, uint64_t* slots) {
    const Quaternion<float> c = s.fractal.params.c;
    const __m512 cw = _mm512_set1_ps(c.w), cx = _mm512_set1_ps(c.x), cy = _mm512_set1_ps(c.y),
                 cz = _mm512_set1_ps(c.z), bailout2 = _mm512_set1_ps(s.fractal.bailoutSquared);
    const std::size_t n = s.x.size();
    uint64_t useful = 0;
    for (std::size_t at = 0; at < n; at += 32) {
        auto validAt = [&](std::size_t from) {
            return from >= n        ? __mmask16(0)
                   : n - from >= 16 ? __mmask16(0xffff)
                                    : __mmask16((1u << (n - from)) - 1);
        };
        const __mmask16 valid0 = validAt(at), valid1 = validAt(at + 16);
        Lanes a = load(s, at, valid0), b = load(s, at + 16, valid1);
        for (int i = 0; i < kIterations && (a.live | b.live); ++i) {
            useful += uint64_t(__builtin_popcount(a.live) + __builtin_popcount(b.live));
            *slots += 32;
            step(a, cw, cx, cy, cz, bailout2);
            step(b, cw, cx, cy, cz, bailout2);
        }
        store(a, s.fractal.bailoutSquared, valid0, distance + at);
        if (valid1) store(b, s.fractal.bailoutSquared, valid1, distance + at + 16);
    }
    return useful;
}

#if !defined(__clang__)
#pragma GCC diagnostic pop
#pragma GCC pop_options
#endif

// ---- The cases
// -------------------------------------------------------------------------------------

using Loop = uint64_t (*)(const StandardCase&, float*, uint64_t* slots);

void baselineCase(benchmark::State& state, Loop loop) {
    const StandardCase& s = standardCase();
    const std::size_t n = s.x.size();
    std::vector<float> distance(n), reference(n);
    std::vector<int32_t> iterations(n);
    DistanceOutputs<float> out;
    out.distance = reference.data();
    out.iterations = iterations.data();
    KernelStats referenceStats;
    evaluateDistance(s.fractal, s.x.data(), s.y.data(), s.z.data(), n, out, Kernel::scalar(),
                     &referenceStats);
    // The same distances and iterations as the reference, but for the few points where a
    // rounding (FMA here, none there) moves an escape by a step.
    uint64_t slots = 0;
    const uint64_t useful = loop(s, distance.data(), &slots);
    std::size_t differing = 0;
    for (std::size_t i = 0; i < n; ++i)
        differing +=
            !(std::abs(distance[i] - reference[i]) <= 1e-4f * std::abs(reference[i]) + 1e-7f);
    const double usefulRatio = double(useful) / double(referenceStats.usefulLaneIterations);
    if (differing > n / 1000 || std::abs(usefulRatio - 1) > 1e-3) {
        state.SkipWithError("distances or iterations differ from the scalar reference");
        return;
    }
    uint64_t total = 0;
    slots = 0;
    for (auto _ : state) {
        total += loop(s, distance.data(), &slots);
        benchmark::DoNotOptimize(distance.data());
    }
    state.counters["iters/s"] = benchmark::Counter(double(total), benchmark::Counter::kIsRate);
    state.counters["useful_lanes"] = double(total) / double(std::max<uint64_t>(slots, 1));
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(n));
}

}  // namespace

void registerBaselineBenchmarks() {
    benchmark::RegisterBenchmark("baseline/quadratic/f32/plain-scalar", baselineCase, &plainScalar)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Threads(1);
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq"))
        benchmark::RegisterBenchmark("baseline/quadratic/f32/avx512-intrinsics", baselineCase,
                                     &avx512Intrinsics)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->Threads(1);
}

}  // namespace qjulia::bench
