// The explicit step's stages one by one at one and at two threads inside the step
// (core/parallel.hpp): where the threads' speed-up is won and lost (bench/README.md, "Threads
// inside one realisation"). A plain driver, not a Google Benchmark: the point is the split of
// one step, each stage timed over the same 50 repetitions after one warm-up, on the square
// triangular lattice of BM_Step without boundary sets (local damping 0.7).
//
//   build/bench/bench/cdem_step_stages [columns = rows, default 400: 159 800 disks]
#include "core/bonding.hpp"
#include "core/lattice.hpp"
#include "core/model.hpp"
#include "core/parallel.hpp"
#include "core/step.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
    const std::int64_t side = argc > 1 ? std::atoll(argv[1]) : 400;
    if (side < 2) {
        std::fprintf(stderr, "usage: cdem_step_stages [columns = rows >= 2]\n");
        return 2;
    }
    cdem::Model m;
    m.particles = cdem::triangular_lattice({side, side, 1e-3, 2500.0, 1e-3});
    cdem::add_beams(m.particles, cdem::close_pairs(m.particles, 1e-9), {370e9, 0.8}, m.bonds);
    m.dt = cdem::stable_time_step(m.particles, m.bonds, 0.1);
    m.damping = {0.7, 0.0};
    std::printf("threads,stage,microseconds,disks,bonds\n");
    for (const int threads : {1, 2}) {
        cdem::parallel::set_threads(threads);
        auto time = [&](const char* stage, auto&& run) {
            constexpr int repetitions = 50;
            run();
            const auto start = std::chrono::steady_clock::now();
            for (int r = 0; r < repetitions; ++r)
                run();
            const std::chrono::duration<double, std::micro> spent =
                std::chrono::steady_clock::now() - start;
            std::printf("%d,%s,%.1f,%zu,%zu\n", threads, stage, spent.count() / repetitions,
                        m.particles.size(), m.bonds.size());
        };
        // dt = 0 in the per-disk stages: the same work, and the lattice stays where it is
        time("kick_and_drift", [&] { cdem::kick_and_drift(m.particles, 0.0); });
        time("clear_forces", [&] { cdem::clear_forces(m.particles); });
        time("beam_forces",
             [&] { cdem::accumulate_beam_forces(m.bonds, m.particles, false, m.beam_gather); });
        time("apply_damping", [&] { cdem::apply_damping(m.particles, m.damping); });
        time("kick", [&] { cdem::kick(m.particles, 0.0); });
        time("kick_drift_and_clear", [&] { cdem::kick_drift_and_clear(m.particles, 0.0); });
        time("damp_and_kick", [&] { cdem::damp_and_kick(m.particles, m.damping, 0.0); });
        time("step", [&] { cdem::step(m); });
    }
    return 0;
}
