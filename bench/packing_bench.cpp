// Google Benchmark of the packing generator (bench/README.md, BM_Packing): one Lubachevsky–
// Stillinger packing (MODEL.md §2) per run at 2 500 to 40 000 disks, single thread, to check that
// the event-driven generator scales as N log N (cell lists make a prediction O(1); the event
// calendar is a binary heap, O(log N) per event; the number of collisions per disk to jamming
// does not grow with N).
#include "config/keys.hpp"
#include "core/packing.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>

namespace {

// The documented defaults (config/keys.cpp: growth rate 0.01, jamming tolerance 1e-4), with the
// benchmark's size. 0.85 is beyond jamming at this growth rate for these sizes, so every run ends
// by the jamming test of MODEL.md §2 step 7, the way real packings are made.
cdem::PackingSettings default_packing(std::int64_t disks) {
    cdem::PackingSettings s = cdem::config::defaults().packing;
    s.disks = disks;
    s.seed = 20245;
    return s;
}

// One packing per iteration, timed whole (radii, placement, event loop, output). A run takes
// seconds, so one iteration is enough for a stable time and more would only multiply it.
void BM_Packing(benchmark::State& state) {
    const cdem::PackingSettings s = default_packing(state.range(0));
    cdem::PackingStats stats{};
    for (auto _ : state) {
        cdem::Packing p = cdem::generate_packing(s, 3950.0, 1.0);
        benchmark::DoNotOptimize(p.particles.x.data());
        benchmark::ClobberMemory();
        stats = p.stats;
    }
    using benchmark::Counter;
    const double n = static_cast<double>(s.disks);
    state.counters["disks"] = Counter(n);
    state.counters["collisions_per_disk"] = Counter(static_cast<double>(stats.collisions) / n);
    state.counters["compacity"] = Counter(stats.compacity);
    // Times from the benchmark's own (real-time) clock, as in core_bench.cpp: an
    // iteration-invariant inverted rate is time / (iterations · value), so a value of N · 1e-6
    // gives µs per disk and one of N log2 N · 1e-9 gives ns per N log2 N, the number that stays
    // flat when the generator is N log N.
    const auto per_item = Counter::kIsIterationInvariantRate | Counter::kInvert;
    state.counters["us_per_disk"] = Counter(1e-6 * n, per_item);
    state.counters["ns_per_n_log2_n"] = Counter(1e-9 * n * std::log2(n), per_item);
}

BENCHMARK(BM_Packing)
    ->ArgName("disks")
    ->Arg(2500)
    ->Arg(5000)
    ->Arg(10000)
    ->Arg(20000)
    ->Arg(40000)
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

} // namespace
