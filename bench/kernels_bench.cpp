// bench/kernels_bench.cpp: distance-estimate kernels, one case per formula, precision, kernel
// and thread count, named julia/<formula>/<f32|f64>/<kernel>. The rate counter iters/s counts
// useful lane-iterations (f applications some point needed), not issued lane slots. The
// calls/<formula>/f32/auto/<points> cases time one call on a small batch, as the renderer makes.
//
// Points fill the bounding sphere on a regular grid, ordered in 4x2x2 bricks of neighbours as a
// renderer's packets of rays would be. The quadratic-inside case's grid is a small ball that
// never escapes: every lane slot is useful and refills are rare, so it times the stepping alone.
// The quadratic-sorted and quadratic-pairs cases reorder the standard points
// (reorderStandardPoints).
#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <oneapi/tbb/info.h>
#include <qjulia/kernels.h>

#include <algorithm>
#include <map>
#include <mutex>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_support.h"

namespace qjulia::bench {
namespace {

int gridSize = 64;

template <typename T>
struct Points {
    std::vector<T> x, y, z;
};

template <typename T>
Points<T> brickOrderedPoints(const PreparedFractal<T>& f, int n) {
    Points<T> p;
    const BoundingSphere<T>& b = f.bounds;
    auto coordinate = [&](int i, T center) {
        return center + b.radius * (T(2) * (T(i) + T(0.5)) / T(n) - T(1));
    };
    for (int bk = 0; bk < n; bk += 2)
        for (int bj = 0; bj < n; bj += 2)
            for (int bi = 0; bi < n; bi += 4)
                for (int k = bk; k < bk + 2 && k < n; ++k)
                    for (int j = bj; j < bj + 2 && j < n; ++j)
                        for (int i = bi; i < bi + 4 && i < n; ++i) {
                            const Vec3<T> q{coordinate(i, b.center.x), coordinate(j, b.center.y),
                                            coordinate(k, b.center.z)};
                            if (lengthSquared(q - b.center) > b.radius * b.radius) continue;
                            p.x.push_back(q.x);
                            p.y.push_back(q.y);
                            p.z.push_back(q.z);
                        }
    return p;
}

// ---- The formulas ----------------------------------------------------------------------------

template <typename T>
FractalParams<T> formulaParams(const std::string& formula) {
    FractalParams<T> p;  // c = (-0.2, 0.8, 0, 0), bailout 2: the standard case
    p.maxIterations = 32;
    if (formula == "quadratic-quaternion") p.derivative = DerivativeMode::Quaternion;
    // Deep orbits, as near the surface of a close-up: where lane compaction pays.
    if (formula == "quadratic-deep") p.maxIterations = 256;
    // Around the attracting fixed point (1 - sqrt 3) / 2 of z^2 - 1/2, which the ball of
    // kInsideRadius around the origin (in the pure slice, w = 0) never leaves.
    if (formula == "quadratic-inside") p.c = {-0.5, 0, 0, 0};
    // The classic slice w + x i + y j, as scenes/default.toml: no orbit has a k component.
    if (formula == "quadratic-classic") p.slice = Slice<T>::classic();
    if (formula == "cubic") {
        p.power = 3;
        p.c = {-0.1, 0.6, 0.2, 0};
    }
    if (formula == "power2.5") {
        p.power = T(2.5);
        p.c = {-0.3, 0.5, 0.1, 0.05};
    }
    if (formula == "mandelbrot") {
        p.formula = FractalFormula::Mandelbrot;
        p.slice = Slice<T>::classic();
    }
    return p;
}

const char* kFormulas[] = {"quadratic",      "quadratic-classic", "quadratic-quaternion",
                           "quadratic-deep", "quadratic-inside",  "cubic",
                           "power2.5",       "mandelbrot"};
constexpr double kInsideRadius = 0.1;
const char* const kOrders[] = {"quadratic-sorted", "quadratic-sorted-pairs-shuffled",
                               "quadratic-pairs-sorted", "quadratic-pairs-shuffled"};

// ---- Results shared with the summary ---------------------------------------------------------

struct Measured {
    double rate = 0;  // useful lane-iterations per second, all threads together
    double usefulFraction = 0;
};
std::map<std::string, Measured> results;  // "julia/<formula>/<precision>/<kernel>[ (N threads)]"

// A distance and an iteration count per point, and the kernel's view of them.
template <typename T>
struct OutputArrays {
    std::vector<T> distance;
    std::vector<int32_t> iterations;
    DistanceOutputs<T> out;
    explicit OutputArrays(std::size_t n) : distance(n), iterations(n) {
        out.distance = distance.data();
        out.iterations = iterations.data();
    }
    OutputArrays(const OutputArrays&) = delete;  // `out` points into this object's arrays
    OutputArrays& operator=(const OutputArrays&) = delete;
};

// The standard points in other orders, which split the standard case's time between its idle
// lanes and its mispredicted refills (docs/performance.md, Kernels). Counts are the scalar
// reference's; a pair is the 32 points two lane groups are refilled with together.
//   quadratic-sorted                 points by iteration count: every block's counts equal, so
//                                    every lane slot is useful, and a refill follows a run of
//                                    alike blocks, which the branch predictor foresees
//   quadratic-sorted-pairs-shuffled  the pairs of that order shuffled (seeded): lanes as
//                                    useful, no refill foreseeable
//   quadratic-pairs-sorted           the standard order's pairs by their longest count: the
//                                    standard case's blocks and idle lanes, refills foreseeable
//   quadratic-pairs-shuffled         the standard order's pairs shuffled: no refill foreseeable
template <typename T>
void reorderStandardPoints(const PreparedFractal<T>& f, Points<T>& p, const std::string& order) {
    const std::size_t n = p.x.size();
    OutputArrays<T> reference(n);
    evaluateDistance(f, p.x.data(), p.y.data(), p.z.data(), n, reference.out, Kernel::scalar());
    const std::vector<int32_t>& iterations = reference.iterations;
    std::vector<std::size_t> byPoint(n);
    std::iota(byPoint.begin(), byPoint.end(), std::size_t(0));
    if (order.rfind("quadratic-sorted", 0) == 0)
        std::stable_sort(byPoint.begin(), byPoint.end(), [&](std::size_t a, std::size_t b) {
            return iterations[a] < iterations[b];
        });
    constexpr std::size_t kPair = 32;
    std::vector<std::size_t> pairs(n / kPair);
    std::iota(pairs.begin(), pairs.end(), std::size_t(0));
    if (order == "quadratic-sorted-pairs-shuffled" || order == "quadratic-pairs-shuffled") {
        std::shuffle(pairs.begin(), pairs.end(), std::mt19937(1));
    } else if (order == "quadratic-pairs-sorted") {
        std::vector<int32_t> longest(pairs.size());
        for (std::size_t pair = 0; pair < pairs.size(); ++pair)
            for (std::size_t i = 0; i < kPair; ++i)
                longest[pair] = std::max(longest[pair], iterations[byPoint[pair * kPair + i]]);
        std::stable_sort(pairs.begin(), pairs.end(),
                         [&](std::size_t a, std::size_t b) { return longest[a] < longest[b]; });
    }
    Points<T> reordered;
    auto take = [&](std::size_t i) {
        reordered.x.push_back(p.x[i]);
        reordered.y.push_back(p.y[i]);
        reordered.z.push_back(p.z[i]);
    };
    for (std::size_t pair : pairs)
        for (std::size_t i = 0; i < kPair; ++i) take(byPoint[pair * kPair + i]);
    for (std::size_t i = pairs.size() * kPair; i < n; ++i) take(byPoint[i]);
    p = std::move(reordered);
}

// ---- The benchmark ---------------------------------------------------------------------------

template <typename T>
void kernelCase(benchmark::State& state, std::string formula, Kernel kernel) {
    static std::mutex setupMutex;
    const PreparedFractal<T> f = prepareFractal(formulaParams<T>(formula));
    Points<T> points;
    {
        std::lock_guard<std::mutex> lock(setupMutex);
        points = brickOrderedPoints(f, gridSize);
    }
    if (formula == "quadratic-inside") {
        // The grid over the bounding sphere, shrunk onto the ball around the origin.
        const T scale = T(kInsideRadius) / f.bounds.radius;
        const T center[3] = {f.bounds.center.x, f.bounds.center.y, f.bounds.center.z};
        std::vector<T>* axes[3] = {&points.x, &points.y, &points.z};
        for (int a = 0; a < 3; ++a)
            for (T& v : *axes[a]) v = (v - center[a]) * scale;
    }
    if (std::find(std::begin(kOrders), std::end(kOrders), formula) != std::end(kOrders))
        reorderStandardPoints(f, points, formula);
    const std::size_t n = points.x.size();
    OutputArrays<T> outputs(n);

    KernelStats stats;
    for (auto _ : state) {
        evaluateDistance(f, points.x.data(), points.y.data(), points.z.data(), n, outputs.out,
                         kernel, &stats);
        benchmark::DoNotOptimize(outputs.distance.data());
    }
    // A rate over real time, summed over threads: each thread runs the whole point set.
    state.counters["iters/s"] =
        benchmark::Counter(double(stats.usefulLaneIterations), benchmark::Counter::kIsRate);
    state.counters["useful_lanes"] =
        benchmark::Counter(stats.usefulLaneFraction(), benchmark::Counter::kAvgThreads);
    state.SetItemsProcessed(int64_t(stats.points));
}

// The renderer's calls: a march round is one call, and a wavefront's last rounds carry only its
// slowest rays, so most calls are small and each pays the kernel's fixed set-up. The standard
// point set, evaluated `batch` points per call; the time is per call.
void smallCallsCase(benchmark::State& state, Kernel kernel) {
    const std::size_t batch = std::size_t(state.range(0));
    const PreparedFractal<float> f = prepareFractal(formulaParams<float>("quadratic"));
    const Points<float> points = brickOrderedPoints(f, 32);
    const std::size_t n = points.x.size() / batch * batch;
    OutputArrays<float> outputs(batch);
    std::size_t start = 0;
    for (auto _ : state) {
        evaluateDistance(f, points.x.data() + start, points.y.data() + start,
                         points.z.data() + start, batch, outputs.out, kernel);
        benchmark::DoNotOptimize(outputs.distance.data());
        start = start + 2 * batch > n ? 0 : start + batch;
    }
    state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(batch));
}

template <typename T>
void registerPrecision(const char* precision) {
    const int allThreads = tbb::info::default_concurrency();
    std::vector<Kernel> kernels{Kernel::scalar()};
    for (Kernel k : availableSimdKernels()) kernels.push_back(k);
    for (const char* formula : kFormulas) {
        for (Kernel kernel : kernels) {
            const std::string name =
                fmt::format("julia/{}/{}/{}", formula, precision, kernelName(kernel));
            auto* b = benchmark::RegisterBenchmark(name.c_str(), kernelCase<T>,
                                                   std::string(formula), kernel);
            b->UseRealTime()->Unit(benchmark::kMillisecond)->Threads(1);
            if (allThreads > 1) b->Threads(allThreads);
        }
    }
}

}  // namespace

void standardPoints(const PreparedFractal<float>& f, std::vector<float>& x, std::vector<float>& y,
                    std::vector<float>& z) {
    Points<float> p = brickOrderedPoints(f, gridSize);
    x = std::move(p.x), y = std::move(p.y), z = std::move(p.z);
}

void setGridSize(int n) {
    if (n >= 4) gridSize = n;
}

void registerKernelBenchmarks() {
    registerPrecision<float>("f32");
    registerPrecision<double>("f64");
    for (const char* order : kOrders) {
        const std::string name = fmt::format("julia/{}/f32/auto", order);
        benchmark::RegisterBenchmark(name.c_str(), kernelCase<float>, std::string(order),
                                     Kernel::automatic())
            ->UseRealTime()
            ->Unit(benchmark::kMillisecond)
            ->Threads(1);
    }
    benchmark::RegisterBenchmark("calls/quadratic/f32/auto", smallCallsCase, Kernel::automatic())
        ->Arg(1)
        ->Arg(13)
        ->Arg(64)
        ->Arg(250)
        ->Arg(1024)
        ->Unit(benchmark::kNanosecond);
}

SummaryReporter::SummaryReporter() : display_(benchmark::CreateDefaultDisplayReporter()) {}

void SummaryReporter::ReportRuns(const std::vector<Run>& runs) {
    for (const Run& run : runs) {
        const std::string name = run.run_name.function_name;
        // With --benchmark_repetitions the median, reported after the repetitions, wins.
        const bool median = run.run_type == Run::RT_Aggregate && run.aggregate_name == "median";
        const bool kernelCase = name.rfind("julia/", 0) == 0 || name.rfind("baseline/", 0) == 0;
        if (!kernelCase || (run.run_type != Run::RT_Iteration && !median)) continue;
        const auto rate = run.counters.find("iters/s");
        const auto fraction = run.counters.find("useful_lanes");
        if (rate == run.counters.end()) continue;
        const std::string key =
            name + (run.threads == 1 ? "" : fmt::format(" ({} threads)", run.threads));
        results[key] = {rate->second.value,
                        fraction == run.counters.end() ? 0.0 : fraction->second.value};
    }
    display_->ReportRuns(runs);
}

void printKernelSummary() {
    if (results.empty()) return;
    // The standard case's plain scalar loop (baseline_bench.cpp): the speed-ups an optimised
    // scalar program would see, beside those over the reference.
    const auto plain = results.find("baseline/quadratic/f32/plain-scalar");
    fmt::print(stderr, "\nqjulia-bench kernel summary (grid {}^3, useful lane-iterations):\n",
               gridSize);
    // "issued": lane slots per second, idle lanes included (Giter/s over the useful fraction),
    // the rate a loop that counts every lane of every vector step would report.
    fmt::print(stderr, "{:<46} {:>10} {:>8} {:>8} {:>10} {:>10}\n", "case", "Giter/s", "useful",
               "issued", "vs scalar", "vs plain");
    for (const auto& [key, m] : results) {
        // The scalar reference of the same formula, precision and thread count; the baselines
        // are the standard case's.
        std::string scalarKey = key;
        if (key.rfind("baseline/", 0) == 0) {
            scalarKey = "julia/quadratic/f32/scalar";
        } else {
            const std::size_t kernelStart = key.rfind('/') + 1;
            const std::size_t kernelEnd = key.find(' ', kernelStart);
            scalarKey.replace(
                kernelStart,
                (kernelEnd == std::string::npos ? key.size() : kernelEnd) - kernelStart, "scalar");
        }
        auto ratio = [&, rate = m.rate](const auto& base) {
            return base != results.end() && base->second.rate > 0
                       ? fmt::format("{:.1f}x", rate / base->second.rate)
                       : std::string("-");
        };
        const bool standard = key.rfind("julia/quadratic/f32/", 0) == 0 ||
                              key.rfind("baseline/quadratic/f32/", 0) == 0;
        const std::string issued =
            m.usefulFraction > 0 ? fmt::format("{:.3f}", m.rate * 1e-9 / m.usefulFraction) : "-";
        fmt::print(stderr, "{:<46} {:>10.3f} {:>8.3f} {:>8} {:>10} {:>10}\n", key, m.rate * 1e-9,
                   m.usefulFraction, issued, ratio(results.find(scalarKey)),
                   standard ? ratio(plain) : std::string("-"));
    }
}

}  // namespace qjulia::bench
