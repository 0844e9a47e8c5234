// The machine's streaming bound, for the roofline of the time step (bench/README.md, "Roofline"):
// a triad a = b + s·c over three arrays of doubles, at working sets that stay in the last-level
// cache and at one far beyond it. The step's beam loop streams its bond store (74 B per bond)
// the way the triad streams its arrays; the triad's rate is the most that stream can reach.
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace {

void BM_StreamTriad(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0)) / (3 * sizeof(double));
    std::vector<double> a(n, 0.0), b(n, 1.0), c(n, 2.0);
    const double s = 3.0;
    for (auto _ : state) {
        const double* pb = b.data();
        const double* pc = c.data();
        double* pa = a.data();
        for (std::size_t k = 0; k < n; ++k)
            pa[k] = pb[k] + s * pc[k];
        benchmark::DoNotOptimize(pa);
        benchmark::ClobberMemory();
    }
    // Two streams read and one written: 24 B per element (the write-allocate read of a's lines,
    // which the hardware adds, is not counted, as STREAM does not count it).
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) *
                            static_cast<std::int64_t>(24 * n));
    state.counters["working_set_MB"] = static_cast<double>(24 * n) / 1e6;
}

// Working sets [bytes]: 1 MB (L2), 12 MB (the step's at 39 900 disks), 50 MB (at 159 800), 384 MB
// (memory).
BENCHMARK(BM_StreamTriad)
    ->Arg(1 << 20)
    ->Arg(12'000'000)
    ->Arg(50'000'000)
    ->Arg(384'000'000)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

} // namespace

BENCHMARK_MAIN();
