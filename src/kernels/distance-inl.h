// src/kernels/distance-inl.h: the Highway distance-estimate kernel, compiled once per target.
//
// Computes exactly what reference.h computes (see there for the maths: seed eqs. 4 and 10-12 for
// the powers, Hart, Sandin & Kauffman 1989 for DE = 0.5 |z| ln|z| / |z'|), for a stream of
// points. What keeps the lanes busy (all measured; docs/performance.md):
//
// - Blocks of neighbours. Points escape after very different iteration counts, and a lane whose
//   point has escaped idles until the slowest lane of its vector is done. Neighbouring points
//   have similar orbits, so a vector takes a block of consecutive points (callers order them as
//   4x2x2 bricks or packets of neighbouring rays) and is refilled from the stream when its last
//   lane finishes.
// - Update, then test. A step applies f and then tests the new z, so a group stops on the step
//   that finds its last escape; z_0 is tested when the lanes are filled.
// - Branchless records. A lane that finishes keeps |z|^2, |z'| and its count n frozen in place
//   (its z iterates on harmlessly), so they are its record; a quaternion z' and the traps leave
//   records by masked moves. AVX-512 merges each live-lane result in the operation itself
//   (masked-inl.h). Finish turns the records into outputs in one throughput-bound pass per chunk.
// - Four vectors in flight, refilled in pairs. A step is a dependent chain of about 25 cycles;
//   four independent lane groups cover it. Whether a group is done is data, so each refill
//   branch mispredicts, at the cost of several steps; refilling two neighbouring groups at once
//   halves the mispredicts for a few more idle lanes.
// - Cheap refills. The pure slice's points are read where they lie, other slices are mapped into
//   4D a chunk at a time, and a refill builds nothing lane by lane (Highway's Iota stores its
//   lanes one at a time, and the vector load after it stalled on store forwarding).
//
// Included by the per-precision translation units through foreach_target.h, so it has the
// per-target include guard of Highway's skeleton-inl.h.
#if defined(QJULIA_KERNELS_DISTANCE_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef QJULIA_KERNELS_DISTANCE_INL_H_
#undef QJULIA_KERNELS_DISTANCE_INL_H_
#else
#define QJULIA_KERNELS_DISTANCE_INL_H_
#endif

#include <qjulia/kernels.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

#include "hwy/contrib/math/math-inl.h"
#include "hwy/highway.h"
#include "src/kernels/lane_group-inl.h"
#include "src/kernels/masked-inl.h"

HWY_BEFORE_NAMESPACE();
namespace qjulia::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// ---- Stream bookkeeping ----------------------------------------------------------------------

// The stream of one chunk of points. Finished lanes leave raw records (|z|^2, |z'|^2, n, the
// traps) in the chunk's scratch arrays; Finish turns them into outputs afterwards, in one pass
// whose logarithms and divisions overlap instead of forming one long dependent chain per group.
template <class D>
struct Stream {
    using T = hn::TFromD<D>;
    // The points in 4D, padded by a vector; null where a component is 0 for every point. An
    // axis-aligned slice's components are read straight from the caller's arrays, and then the
    // last, partial block reads `tail`, a padded copy, instead (the caller's arrays end there).
    const T* q[4];
    size_t count;
    size_t wholeEnd;   // where the partial block starts
    const T* tail[4];  // its points, a vector of each, when q reads the caller's arrays
    size_t next = 0;   // first point not yet handed to a lane
    // One per point and a vector of padding, which takes the records of a last, partial block's
    // empty lanes (and an idle group's) so that every flush is whole vectors.
    T* recordR2;
    T* recordDerivative2;
    T* recordIterations;
    T* recordTrap[5];  // null when traps are off
};

// Stores the records of g's lanes at its block's place in the record arrays. The lanes past the
// end of a partial block (and an idle group) write into the padding.
template <class C, class D>
HWY_INLINE void Flush(D d, const LaneGroup<D>& g, Stream<D>& stream) {
    const size_t base = g.first;
    hn::StoreU(g.r2, d, stream.recordR2 + base);
    hn::StoreU(C::kFrozenDerivative ? DerivativeSquared<C>(g) : g.recordDerivative2, d,
               stream.recordDerivative2 + base);
    hn::StoreU(g.iterations, d, stream.recordIterations + base);
    if constexpr (C::kTraps)
        for (int t = 0; t < 5; ++t) hn::StoreU(g.recordTrap[t], d, stream.recordTrap[t] + base);
}

// A whole count 0 <= n < 2^m (m the mantissa's bits; counts are at most the scene's 100,000
// iterations + 1), plus 2^m: exact, and its bit pattern is 2^m's with n in the mantissa's low bits.
// Finish takes its integers from it: Highway's ConvertTo also saturates out-of-range inputs, which
// counts cannot be, at four more instructions a vector on AVX-512, three times a vector there.
template <class T>
constexpr T kTwoToTheMantissa = T(uint64_t(1) << (std::numeric_limits<T>::digits - 1));

template <class D>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> CountBitsBiased(D d, hn::Vec<D> n) {
    const auto biased = hn::Add(n, hn::Set(d, kTwoToTheMantissa<hn::TFromD<D>>));
    return hn::BitCast(hn::RebindToSigned<D>(), biased);
}

// The count n (as CountBitsBiased) as an integer.
template <class D>
HWY_INLINE hn::Vec<hn::RebindToSigned<D>> CountToInt(D d, hn::Vec<D> n) {
    const hn::RebindToSigned<D> di;
    const auto bias = hn::BitCast(di, hn::Set(d, kTwoToTheMantissa<hn::TFromD<D>>));
    return hn::Sub(CountBitsBiased(d, n), bias);
}

// 4^(n mod 16) for whole counts n, built in the exponent field: what kDeferredFour's scaled
// |z'|^2 still lacks after n updates.
template <class D>
HWY_INLINE hn::Vec<D> FourToTheResidue(D d, hn::Vec<D> n) {
    using T = hn::TFromD<D>;
    using TI = hwy::MakeSigned<T>;
    const hn::RebindToSigned<D> di;
    constexpr int kMantissaBits = std::numeric_limits<T>::digits - 1;
    constexpr TI kExponentBias = TI(std::numeric_limits<T>::max_exponent - 1);
    // n's low four bits are the biased pattern's (2^m has none set there).
    const auto residue = hn::And(CountBitsBiased(d, n), hn::Set(di, TI(15)));
    // 2^(2 r): the exponent field holds bias + 2 r.
    return hn::BitCast(d, hn::Add(hn::ShiftLeft<kMantissaBits + 1>(residue),
                                  hn::Set(di, TI(kExponentBias << kMantissaBits))));
}

// Records -> outputs for points [0, count) of a chunk whose outputs start at `out`. Returns the
// useful work: n applications of f for an escape at n, maxIterations inside.
template <class C, class D>
HWY_NOINLINE uint64_t Finish(D d, const PreparedFractal<hn::TFromD<D>>& f, const Stream<D>& stream,
                             const DistanceOutputs<hn::TFromD<D>>& out, size_t count) {
    using T = hn::TFromD<D>;
    using V = hn::Vec<D>;
    const hn::RebindToSigned<D> di;
    // Its constants as locals, built here rather than read from the stepping's `Constants`: a
    // store through Highway's (may_alias) vector types could change any memory, and GCC reloaded
    // whatever it read through a reference after every store.
    const V bailoutSquared = hn::Set(d, f.bailoutSquared);
    const V insideIterations = hn::Set(d, T(f.params.maxIterations + 1));
    const V one = hn::Set(d, T(1)), quarter = hn::Set(d, T(0.25)), zero = hn::Zero(d);
    const V infinity = hn::Set(d, std::numeric_limits<T>::infinity());
    // The smooth count's constants, only for callers that ask for it (the division would be on
    // every call's path otherwise).
    V logBailoutHalfInverse = zero, inverseLog2Power = zero;
    if (out.smoothIterations) {
        logBailoutHalfInverse = hn::Set(d, T(0.5) / f.logBailout);
        inverseLog2Power = hn::Set(d, f.inverseLog2Power);
    }
    constexpr size_t kMax = HWY_MAX_BYTES / sizeof(T);
    const size_t lanes = hn::Lanes(d);
    uint64_t useful = 0;
    // The work of whole vectors adds up lane-wise in integers and is reduced every
    // kVectorsPerSum vectors: a reduction per vector was a chain of shuffles as long as the rest
    // of the loop. Eight vectors of at most 10^7 iterations per lane cannot overflow an int32 sum.
    constexpr size_t kVectorsPerSum = 8;
    hn::Vec<decltype(di)> usefulLanes = hn::Zero(di);
    size_t summedVectors = 0;
    auto reduceUseful = [&] {
        useful += static_cast<uint64_t>(hn::GetLane(hn::SumOfLanes(di, usefulLanes)));
        usefulLanes = hn::Zero(di);
        summedVectors = 0;
    };
    // The arrays in locals too, for the same reason.
    const T* const recordR2 = stream.recordR2;
    const T* const recordIterations = stream.recordIterations;
    const T* const recordDerivative2 = stream.recordDerivative2;
    T* const distanceOut = out.distance;
    T* const smoothOut = out.smoothIterations;
    int32_t* const iterationsOut = out.iterations;
    for (size_t i = 0; i < count; i += lanes) {
        const size_t valid = HWY_MIN(lanes, count - i);
        // The scratch arrays are padded to whole vectors; the padding holds harmless values.
        const V r2 = hn::LoadU(d, recordR2 + i);
        const V n = hn::LoadU(d, recordIterations + i);
        V d2 = hn::LoadU(d, recordDerivative2 + i);
        if constexpr (C::kDeferredFour) d2 = hn::Mul(d2, FourToTheResidue(d, n));
        const auto escaped = hn::Gt(r2, bailoutSquared);
        const V iterations = hn::IfThenElse(escaped, n, insideIterations);
        // Highway's Log without its rescaling of subnormal inputs, which it skips bit for bit
        // for normal ones: the input is an escaped |z|^2, above the bailout's square > 1, or 1.
        const V logR2 =
            hn::impl::Log<D, V, /*kAllowSubnormals=*/false>(d, hn::IfThenElse(escaped, r2, one));
        const auto finite = hn::Lt(d2, infinity);
        const V estimate = hn::Mul(hn::Mul(quarter, hn::Sqrt(hn::Div(r2, d2))), logR2);
        const V distance = hn::IfThenElseZero(hn::And(escaped, finite), estimate);
        V smooth = zero;
        if (smoothOut) {
            const V smoothEscaped =
                hn::NegMulAdd(inverseLog2Power, hn::Log2(d, hn::Mul(logR2, logBailoutHalfInverse)),
                              hn::Add(iterations, one));
            smooth = hn::IfThenElse(escaped, smoothEscaped, insideIterations);
        }
        V trap[5];
        if constexpr (C::kTraps) {
            trap[0] = hn::Sqrt(hn::LoadU(d, stream.recordTrap[0] + i));
            for (int t = 1; t < 5; ++t) trap[t] = hn::LoadU(d, stream.recordTrap[t] + i);
        }
        const V work = n;
        if (valid == lanes) {
            usefulLanes = hn::Add(usefulLanes, CountToInt(d, work));
            if (++summedVectors == kVectorsPerSum) reduceUseful();
            hn::StoreU(distance, d, distanceOut + i);
            if (smoothOut) hn::StoreU(smooth, d, smoothOut + i);
            if (iterationsOut) {
                if constexpr (sizeof(T) == 4) {
                    hn::StoreU(CountToInt(d, iterations), di, iterationsOut + i);
                } else {
                    HWY_ALIGN T lanesN[kMax];
                    hn::Store(iterations, d, lanesN);
                    for (size_t j = 0; j < lanes; ++j)
                        out.iterations[i + j] = static_cast<int32_t>(lanesN[j]);
                }
            }
            if constexpr (C::kTraps) {
                if (out.trapMinNorm) hn::StoreU(trap[0], d, out.trapMinNorm + i);
                for (int t = 0; t < 4; ++t)
                    if (out.trapMinPlane[t]) hn::StoreU(trap[t + 1], d, out.trapMinPlane[t] + i);
            }
            continue;
        }
        // The last, partial vector: lane by lane.
        HWY_ALIGN T values[8][kMax];
        hn::Store(distance, d, values[0]);
        hn::Store(smooth, d, values[1]);
        hn::Store(iterations, d, values[2]);
        hn::Store(work, d, values[3]);
        if constexpr (C::kTraps)
            for (int t = 0; t < 4; ++t) hn::Store(trap[t], d, values[4 + t]);
        HWY_ALIGN T lastTrap[kMax];
        if constexpr (C::kTraps) hn::Store(trap[4], d, lastTrap);
        for (size_t j = 0; j < valid; ++j) {
            useful += static_cast<uint64_t>(values[3][j]);
            out.distance[i + j] = values[0][j];
            if (out.smoothIterations) out.smoothIterations[i + j] = values[1][j];
            if (out.iterations) out.iterations[i + j] = static_cast<int32_t>(values[2][j]);
            if constexpr (C::kTraps) {
                if (out.trapMinNorm) out.trapMinNorm[i + j] = values[4][j];
                for (int t = 0; t < 3; ++t)
                    if (out.trapMinPlane[t]) out.trapMinPlane[t][i + j] = values[5 + t][j];
                if (out.trapMinPlane[3]) out.trapMinPlane[3][i + j] = lastTrap[j];
            }
        }
    }
    reduceUseful();
    return useful;
}

// Replaces g's points, once every lane has finished, with the next block of the stream. The
// block's points are neighbours (the caller orders them so), which keeps their orbit lengths
// alike and the lanes busy.
//
// Measured alternative, not kept: refilling as soon as half the lanes are free, by compacting
// the live lanes (Compress) and permuting fresh points in behind them. It raised the useful-lane
// fraction but lost throughput on every target: the per-lane bookkeeping costs more than the
// idle lanes it saves (docs/performance.md has the figures).
template <class C, class D>
HWY_INLINE void Refill(D d, const Constants<D>& k, LaneGroup<D>& g, Stream<D>& stream) {
    const size_t lanes = hn::Lanes(d);

    Flush<C>(d, g, stream);
    const size_t count = HWY_MIN(lanes, stream.count - stream.next);
    for (int i = 0; i < 4; ++i) {
        const hn::Vec<D> q =
            !stream.q[i] ? k.zero
                         : hn::LoadU(d, stream.next < stream.wholeEnd ? stream.q[i] + stream.next
                                                                      : stream.tail[i]);
        g.z[i] = C::kMandelbrot ? k.z0[i] : q;
        if constexpr (C::kMandelbrot) g.c[i] = q;
    }
    g.dz[0] = C::kMandelbrot ? k.zero : k.one;
    if constexpr (C::kQuaternionDerivative)
        for (int i = 1; i < 4; ++i) g.dz[i] = k.zero;
    if constexpr (C::kTraps)
        for (int i = 0; i < 5; ++i) g.trap[i] = k.infinity;
    g.iterations = k.zero;
    g.steps = 0;
    g.nextEvent = NextEvent<C>(k, 0);
    g.first = stream.next;
    stream.next += count;
    g.live = hn::FirstN(d, count);        // lanes past the stream's end are empty
    g.r2 = k.infinity;                    // and stay so (Test)
    Test<C>(g, ThresholdAfter(d, k, 0));  // z_0, which may already lie outside the bailout
}

// ---- The loop --------------------------------------------------------------------------------

// q = o + x e1 + y e2 + z e3 for a chunk's points, in one pass before the lanes start: as part of
// each refill, these loads and multiplies sat on the path between one block and the next. Lanes
// past the end map (0, 0, 0): a last, partial block reads whole vectors.
template <class D, size_t kStride>
HWY_INLINE void MapToSlice(D d, const Slice<hn::TFromD<D>>& slice,
                           const hn::TFromD<D>* HWY_RESTRICT x, const hn::TFromD<D>* HWY_RESTRICT y,
                           const hn::TFromD<D>* HWY_RESTRICT z, size_t n,
                           hn::TFromD<D> (*mapped)[kStride]) {
    using T = hn::TFromD<D>;
    using V = hn::Vec<D>;
    constexpr size_t kMax = HWY_MAX_BYTES / sizeof(T);
    const size_t lanes = hn::Lanes(d);
    V origin[4], basis[3][4];
    for (int c = 0; c < 4; ++c) {
        origin[c] = hn::Set(d, slice.origin[c]);
        for (int b = 0; b < 3; ++b) basis[b][c] = hn::Set(d, slice.basis[b][c]);
    }
    auto map = [&](size_t i, V px, V py, V pz) {
        for (int c = 0; c < 4; ++c)
            hn::StoreU(
                hn::MulAdd(pz, basis[2][c],
                           hn::MulAdd(py, basis[1][c], hn::MulAdd(px, basis[0][c], origin[c]))),
                d, mapped[c] + i);
    };
    size_t i = 0;
    for (; i + lanes <= n; i += lanes)
        map(i, hn::LoadU(d, x + i), hn::LoadU(d, y + i), hn::LoadU(d, z + i));
    // The rest, and the padding vector after it.
    HWY_ALIGN T padded[3][kMax] = {};
    for (size_t j = 0; i + j < n; ++j) {
        padded[0][j] = x[i + j];
        padded[1][j] = y[i + j];
        padded[2][j] = z[i + j];
    }
    map(i, hn::Load(d, padded[0]), hn::Load(d, padded[1]), hn::Load(d, padded[2]));
}

// One chunk of the stream through the lane groups.
template <class C, class D>
HWY_NOINLINE void RunChunk(D d, const PreparedFractal<hn::TFromD<D>>& fractal, Stream<D>& chunk,
                           uint64_t& loops) {
    // A local copy of the stream and local constants, whose addresses are never taken: the
    // records' vector stores may alias anything (Highway's vector types are may_alias), so
    // through references every store reloaded the stream's pointers and the constants.
    Stream<D> stream = chunk;
    const Constants<D> k(d, fractal);
    // Four groups in flight, as named locals: with Refill and Flush inlined, nothing takes their
    // address and the compiler keeps the hot state in registers. (An array of groups, or state in
    // memory, puts a store-to-load round trip on every step's dependency chain.) One step is a
    // long dependency chain; four independent chains cover its latency, and fewer or more
    // measured slower.
    //
    // The groups are refilled in pairs, when both of a pair's lanes are all done. Whether a
    // group is done is data, so the refill branch mispredicts about once per refill, and a
    // mispredict costs several steps' worth of work here. A pair's two blocks are neighbours
    // with alike orbits, so it waits little for its slower half: fewer useful lanes, a higher
    // rate. All four groups at once idles too many lanes and was slower again.
    auto init = [&](LaneGroup<D>& g) {
        for (int i = 0; i < 4; ++i) g.z[i] = g.c[i] = g.dz[i] = k.zero;
        g.r2 = k.zero;
        for (int i = 0; i < 5; ++i) g.trap[i] = g.recordTrap[i] = k.infinity;
        g.recordDerivative2 = g.iterations = k.zero;
        g.steps = 0;
        g.nextEvent = NextEvent<C>(k, 0);
        g.live = hn::FirstN(d, 0);
        g.first = stream.count;  // the padding
    };
    LaneGroup<D> g0, g1, g2, g3;
    init(g0);
    init(g1);
    init(g2);
    init(g3);
    // Long orbits spread a pair's two lengths further apart and make the mispredicts rarer per
    // step, so past 48 iterations single refills are faster. The standard 32 gains from pairs.
    const bool paired = C::kPairedRefills && k.maxIterations <= 48;
    uint64_t groupSteps = 0;  // a local: an add through `loops` went to memory every round
    auto refillIfDue = [&](LaneGroup<D>& g) {
        if (hn::AllFalse(d, g.live) && stream.next < stream.count) Refill<C>(d, k, g, stream);
    };
    auto refillPairIfDue = [&](LaneGroup<D>& a, LaneGroup<D>& b) {
        if (hn::AllFalse(d, hn::Or(a.live, b.live)) && stream.next < stream.count) {
            Refill<C>(d, k, a, stream);
            // The first may have taken the stream's last points; a refill past its end would
            // read past the caller's arrays (the pure slice is read in place, unpadded).
            if (stream.next < stream.count) Refill<C>(d, k, b, stream);
        }
    };
    // Each pair's refill test comes just before its own steps, half a round after the other
    // pair's: when a test mispredicts (once per refill), the other pair's steps, older in program
    // order and still in flight, keep the pipes busy while the refill is fetched. With both tests
    // at the top of the round the flush found nothing left to do. Two loops, the choice between
    // paired and single refills made once: one loop choosing at each half round lost the gain,
    // and one loop body shared as a generic lambda took the groups' state out of registers (twice
    // as slow), so the two are written out.
    if (paired) {
        for (;;) {
            refillPairIfDue(g0, g1);
            if (stream.next >= stream.count) break;
            StepGroup<C>(d, k, g0);
            StepGroup<C>(d, k, g1);
            groupSteps += 2;
            refillPairIfDue(g2, g3);
            if (stream.next >= stream.count) break;
            StepGroup<C>(d, k, g2);
            StepGroup<C>(d, k, g3);
            groupSteps += 2;
        }
    } else {
        for (;;) {
            refillIfDue(g0);
            refillIfDue(g1);
            if (stream.next >= stream.count) break;
            StepGroup<C>(d, k, g0);
            StepGroup<C>(d, k, g1);
            groupSteps += 2;
            refillIfDue(g2);
            refillIfDue(g3);
            if (stream.next >= stream.count) break;
            StepGroup<C>(d, k, g2);
            StepGroup<C>(d, k, g3);
            groupSteps += 2;
        }
    }
    // The drain: with no points left to hand out, only the groups with live lanes step. Stepping
    // all four had idle groups cost as much as busy ones, which on the renderer's small batches
    // (a third of its kernel calls have under 64 points) was most of a call.
    auto stepIfLive = [&](LaneGroup<D>& g) {
        if (hn::AllFalse(d, g.live)) return false;
        StepGroup<C>(d, k, g);
        ++groupSteps;
        return true;
    };
    for (;;) {
        const bool any0 = stepIfLive(g0), any1 = stepIfLive(g1);
        const bool any2 = stepIfLive(g2), any3 = stepIfLive(g3);
        if (!(any0 || any1 || any2 || any3)) break;
    }
    loops += groupSteps;
    // One call per group, not a loop over their addresses, which would give the groups a home in
    // memory.
    Flush<C>(d, g0, stream);
    Flush<C>(d, g1, stream);
    Flush<C>(d, g2, stream);
    Flush<C>(d, g3, stream);
    chunk.next = stream.next;
}

// Points per chunk: 32 KiB per array, so that a chunk's records stay in L2 (12 arrays, 384 KiB
// of stack), while the four groups' drain at each chunk's end (some groups idle while the last
// blocks finish) stays rare: larger chunks than the first 2048 points measured faster.
template <class T>
constexpr size_t ChunkPoints() {
    return 32768 / sizeof(T);
}

// Which input array feeds each 4D component, when the slice is axis-aligned (origin 0, each
// basis vector a distinct unit axis, as the pure slice and the classic x + y i + z j are):
// axisOf[c] is 0, 1 or 2 for x, y or z, or -1 where the component is 0. False for other slices,
// which MapToSlice maps.
template <class T>
bool AxisAlignedSlice(const Slice<T>& slice, int axisOf[4]) {
    if (!(slice.origin == Quaternion<T>{0, 0, 0, 0})) return false;
    for (int c = 0; c < 4; ++c) axisOf[c] = -1;
    for (int b = 0; b < 3; ++b) {
        int one = -1;
        for (int c = 0; c < 4; ++c) {
            const T v = slice.basis[b][c];
            if (v == T(1) && one < 0 && axisOf[c] < 0) {
                one = c;
            } else if (v != T(0)) {
                return false;
            }
        }
        if (one < 0) return false;
        axisOf[one] = b;
    }
    return true;
}

template <class C, class D>
HWY_NOINLINE void Run(D d, const PreparedFractal<hn::TFromD<D>>& fractal, const hn::TFromD<D>* x,
                      const hn::TFromD<D>* y, const hn::TFromD<D>* z, size_t count,
                      const DistanceOutputs<hn::TFromD<D>>& out, KernelStats* stats) {
    using T = hn::TFromD<D>;
    constexpr size_t kMax = HWY_MAX_BYTES / sizeof(T);
    constexpr size_t kChunkPoints = ChunkPoints<T>();
    HWY_ALIGN T records[3 + 5][kChunkPoints + kMax];
    HWY_ALIGN T mapped[4][kChunkPoints + kMax];
    int axisOf[4];
    const bool inPlace = AxisAlignedSlice(fractal.slice, axisOf);
    const size_t lanes = hn::Lanes(d);
    HWY_ALIGN T tail[3][kMax];       // an in-place chunk's last, partial block, padded
    uint64_t loops = 0, useful = 0;  // loops: group steps issued
    for (size_t start = 0; start < count; start += kChunkPoints) {
        const size_t n = HWY_MIN(kChunkPoints, count - start);
        Stream<D> stream{{mapped[0], mapped[1], mapped[2], mapped[3]},
                         n,
                         n,  // every block reads q
                         {},
                         0,
                         records[0],
                         records[1],
                         records[2],
                         {records[3], records[4], records[5], records[6], records[7]}};
        // An axis-aligned slice (the pure slice (x, y, z) -> (0, x, y, z) is the default) reads
        // a chunk where it lies: copying it was a visible part of the kernel's time on streams
        // larger than L2, whose loads the refills otherwise overlap with the steps, and so was
        // mapping every small batch of the renderer's marcher.
        if (inPlace) {
            const T* input[3] = {x + start, y + start, z + start};
            stream.wholeEnd = n / lanes * lanes;
            // A vector store and a short copy: a lane-by-lane loop with a test per lane was a
            // visible part of the renderer's many small calls.
            if (const size_t rest = n - stream.wholeEnd; rest > 0) {
                for (int b = 0; b < 3; ++b) {
                    hn::Store(hn::Zero(d), d, tail[b]);
                    std::memcpy(tail[b], input[b] + stream.wholeEnd, rest * sizeof(T));
                }
            }
            for (int c = 0; c < 4; ++c) {
                stream.q[c] = axisOf[c] < 0 ? nullptr : input[axisOf[c]];
                stream.tail[c] = axisOf[c] < 0 ? nullptr : tail[axisOf[c]];
            }
        } else {
            MapToSlice(d, fractal.slice, x + start, y + start, z + start, n, mapped);
        }
        RunChunk<C>(d, fractal, stream, loops);
        // Finish reads whole vectors: give the lanes past the chunk's end defined values (the
        // traps' records only where Finish reads them).
        const size_t recordArrays = C::kTraps ? 8 : 3;
        for (size_t r = 0; r < recordArrays; ++r) hn::StoreU(hn::Set(d, T(1)), d, records[r] + n);
        DistanceOutputs<T> chunkOut = out;
        auto advance = [start](auto*& p) {
            if (p) p += start;
        };
        advance(chunkOut.distance);
        advance(chunkOut.iterations);
        advance(chunkOut.smoothIterations);
        advance(chunkOut.trapMinNorm);
        for (auto*& p : chunkOut.trapMinPlane) advance(p);
        useful += Finish<C>(d, fractal, stream, chunkOut, n);
    }
    if (stats) {
        stats->points += count;
        stats->usefulLaneIterations += useful;
        stats->issuedLaneIterations += loops * hn::Lanes(d);
    }
}

// Whether every orbit of z^2 + c keeps a k component of 0 (Config::kNoK): the slice maps no point
// off the w, i, j subspace, and the formula's fixed quaternion (Julia's c, Mandelbrot's z_0) has
// no k either. For finite points: the mapped k of a point is then +-0 (an infinite coordinate
// times a zero basis entry would be NaN).
template <bool kMandelbrot, class T>
bool OrbitsAvoidK(const PreparedFractal<T>& f) {
    const Slice<T>& s = f.slice;
    const T fixedK = kMandelbrot ? f.params.z0[3] : f.params.c[3];
    return fixedK == T(0) && s.origin[3] == T(0) && s.basis[0][3] == T(0) &&
           s.basis[1][3] == T(0) && s.basis[2][3] == T(0);
}

// Whether Julia's c lies in the w, i plane (Config::kPlanarC): its j and k parts are +0. A -0
// takes the general step, which gives the same results (the tests compare the two so).
template <class T>
bool PlanarJuliaConstant(const PreparedFractal<T>& f) {
    const T cj = f.params.c[2], ck = f.params.c[3];
    return cj == T(0) && ck == T(0) && !std::signbit(cj) && !std::signbit(ck);
}

// Picks the compile-time configuration that matches the parameters.
template <class D, bool kMandelbrot>
HWY_INLINE void RunFormula(D d, const PreparedFractal<hn::TFromD<D>>& fractal,
                           const hn::TFromD<D>* x, const hn::TFromD<D>* y, const hn::TFromD<D>* z,
                           size_t count, const DistanceOutputs<hn::TFromD<D>>& out,
                           KernelStats* stats) {
    const FractalParams<hn::TFromD<D>>& p = fractal.params;
    const bool quaternion = p.derivative == DerivativeMode::Quaternion;
    const bool traps = out.trapMinNorm || out.trapMinPlane[0] || out.trapMinPlane[1] ||
                       out.trapMinPlane[2] || out.trapMinPlane[3];
    const int power = p.power == 2 ? 2 : (p.power == 3 ? 3 : 0);
    auto go = [&](auto config) { Run<decltype(config)>(d, fractal, x, y, z, count, out, stats); };
    if (power == 2 && !quaternion) {
        auto pick = [&](auto noK, auto planarC) {
            constexpr bool kNoK = decltype(noK)::value, kPlanarC = decltype(planarC)::value;
            if (traps) return go(Config<kMandelbrot, 2, false, true, kNoK, kPlanarC>{});
            return go(Config<kMandelbrot, 2, false, false, kNoK, kPlanarC>{});
        };
        using Yes = std::true_type;
        using No = std::false_type;
        const bool noK = OrbitsAvoidK<kMandelbrot>(fractal);
        if constexpr (!kMandelbrot) {
            if (PlanarJuliaConstant(fractal)) return noK ? pick(Yes{}, Yes{}) : pick(No{}, Yes{});
        }
        return noK ? pick(Yes{}, No{}) : pick(No{}, No{});
    }
#define QJULIA_POWER_CASE(P)                                            \
    if (power == P) {                                                   \
        if (quaternion) {                                               \
            if (traps) return go(Config<kMandelbrot, P, true, true>{}); \
            return go(Config<kMandelbrot, P, true, false>{});           \
        }                                                               \
        if (traps) return go(Config<kMandelbrot, P, false, true>{});    \
        return go(Config<kMandelbrot, P, false, false>{});              \
    }
    QJULIA_POWER_CASE(2)
    QJULIA_POWER_CASE(3)
    QJULIA_POWER_CASE(0)
#undef QJULIA_POWER_CASE
}

}  // namespace qjulia::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // include guard
