// bench/table1_bench.cpp: the seed's Table 1 on this CPU: rotations as quaternions versus 3x3
// matrices, for composing, rotating a vector, and repairing drift (§5: divide by ||q|| versus
// M (M^T M)^(-1/2)).
#include <benchmark/benchmark.h>
#include <qjulia/rotation.h>

#include <random>
#include <vector>

#include "bench/bench_support.h"

namespace qjulia::bench {
namespace {

// Enough independent operands that the loop is throughput-bound and stays in L1.
constexpr int kOperands = 1024;

template <typename T>
struct Operands {
    std::vector<Quaternion<T>> quaternions;
    std::vector<Mat3<T>> matrices;
    std::vector<Vec3<T>> vectors;

    // Rotations with a little drift, as after many incremental small-angle updates.
    explicit Operands(T drift = 0) {
        std::mt19937_64 rng(2024);
        std::normal_distribution<T> normal;
        std::uniform_real_distribution<T> noise(-drift, drift);
        for (int i = 0; i < kOperands; ++i) {
            Quaternion<T> q =
                normalize(Quaternion<T>{normal(rng), normal(rng), normal(rng), normal(rng)});
            Mat3<T> m = toMatrix(q);
            if (drift > 0) {
                q = q * (T(1) + noise(rng));
                for (int r = 0; r < 3; ++r)
                    for (int c = 0; c < 3; ++c) m.m[r][c] += noise(rng);
            }
            quaternions.push_back(q);
            matrices.push_back(m);
            vectors.push_back({normal(rng), normal(rng), normal(rng)});
        }
    }
};

template <typename T>
void composeQuaternions(benchmark::State& state) {
    const Operands<T> ops;
    std::vector<Quaternion<T>> out(kOperands);
    for (auto _ : state) {
        for (int i = 0; i < kOperands; ++i)
            out[i] = compose(ops.quaternions[i], ops.quaternions[(i + 1) % kOperands]);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kOperands);
}

template <typename T>
void composeMatrices(benchmark::State& state) {
    const Operands<T> ops;
    std::vector<Mat3<T>> out(kOperands);
    for (auto _ : state) {
        for (int i = 0; i < kOperands; ++i)
            out[i] = ops.matrices[i] * ops.matrices[(i + 1) % kOperands];
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kOperands);
}

template <typename T, Vec3<T> (*Rotate)(const Quaternion<T>&, const Vec3<T>&)>
void rotateByQuaternion(benchmark::State& state) {
    const Operands<T> ops;
    std::vector<Vec3<T>> out(kOperands);
    for (auto _ : state) {
        for (int i = 0; i < kOperands; ++i) out[i] = Rotate(ops.quaternions[i], ops.vectors[i]);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kOperands);
}

template <typename T>
Vec3<T> rotateFastPath(const Quaternion<T>& q, const Vec3<T>& v) {
    return rotate(q, v);
}
template <typename T>
Vec3<T> rotateTwoProducts(const Quaternion<T>& q, const Vec3<T>& v) {
    return rotateByProducts(q, v);
}

template <typename T>
void rotateByMatrix(benchmark::State& state) {
    const Operands<T> ops;
    std::vector<Vec3<T>> out(kOperands);
    for (auto _ : state) {
        for (int i = 0; i < kOperands; ++i) out[i] = ops.matrices[i] * ops.vectors[i];
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kOperands);
}

template <typename T>
void renormalizeQuaternion(benchmark::State& state) {
    const Operands<T> ops(T(1e-3));
    std::vector<Quaternion<T>> out(kOperands);
    for (auto _ : state) {
        for (int i = 0; i < kOperands; ++i) out[i] = ops.quaternions[i] / norm(ops.quaternions[i]);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kOperands);
}

template <typename T>
void orthonormalizeMatrix(benchmark::State& state) {
    const Operands<T> ops(T(1e-3));
    std::vector<Mat3<T>> out(kOperands);
    for (auto _ : state) {
        for (int i = 0; i < kOperands; ++i) out[i] = orthonormalizePolar(ops.matrices[i]);
        benchmark::DoNotOptimize(out.data());
        benchmark::ClobberMemory();
    }
    state.SetItemsProcessed(state.iterations() * kOperands);
}

template <typename T>
void registerPrecision(const char* suffix) {
    auto name = [&](const char* base) { return std::string("table1/") + base + "/" + suffix; };
    benchmark::RegisterBenchmark(name("compose/quaternion").c_str(), composeQuaternions<T>);
    benchmark::RegisterBenchmark(name("compose/matrix").c_str(), composeMatrices<T>);
    benchmark::RegisterBenchmark(name("rotate/quaternion").c_str(),
                                 rotateByQuaternion<T, rotateFastPath<T>>);
    benchmark::RegisterBenchmark(name("rotate/quaternion-two-products").c_str(),
                                 rotateByQuaternion<T, rotateTwoProducts<T>>);
    benchmark::RegisterBenchmark(name("rotate/matrix").c_str(), rotateByMatrix<T>);
    benchmark::RegisterBenchmark(name("renormalize/quaternion").c_str(), renormalizeQuaternion<T>);
    benchmark::RegisterBenchmark(name("renormalize/matrix-polar").c_str(), orthonormalizeMatrix<T>);
}

}  // namespace

void registerTable1Benchmarks() {
    registerPrecision<float>("f32");
    registerPrecision<double>("f64");
}

}  // namespace qjulia::bench
