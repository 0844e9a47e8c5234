// Google Benchmark suite of the core (bench/README.md): the bond-force kernel alone and the whole
// time step, single thread, on regular triangular lattices of about 1e4, 4e4 and 1.6e5 disks.
// Every benchmark reports wall-clock (real) time, and its per-item counters are derived from it.
#include "config/keys.hpp"
#include "core/bonding.hpp"
#include "core/lattice.hpp"
#include "core/model.hpp"
#include "core/parallel.hpp"
#include "core/settings.hpp"
#include "core/step.hpp"
#include "core/uniaxial_tension.hpp"

#include <benchmark/benchmark.h>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <utility>

namespace {

using cdem::Bonds;
using cdem::Model;
using cdem::Particles;

// The specimen and material of the tension protocol (configs' defaults), every field set because
// the settings structs carry no defaults.
// The documented defaults (config/keys.cpp) with the benchmark's lattice size: no field left
// unset when the settings grow.
cdem::RunSettings tension_settings(std::int64_t columns, std::int64_t rows) {
    cdem::RunSettings s = cdem::config::defaults();
    s.specimen.columns = columns;
    s.specimen.rows = rows;
    s.loading.relax_steps = 0;
    return s;
}

// A perfect lattice straight after bonding is at its rest state: every chord rotation is a
// rounding error and every force zero, a state no run spends its time in, and one where atan2
// and the branches could take paths a loaded specimen does not. Random displacements of 1e-4 R
// and rotations of 1e-4 rad (strains of the order of the tension protocol's) load every beam.
// Boost.Random, not std:: distributions, so that the state is the same with every standard library.
constexpr double shift_amplitude = 1e-4; // × disk radius
constexpr double turn_amplitude = 1e-4;  // rad
void perturb(Particles& p, std::uint64_t seed) {
    boost::random::mt19937_64 engine(seed);
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double a = shift_amplitude * p.radius[k];
        boost::random::uniform_real_distribution<double> shift(-a, a);
        boost::random::uniform_real_distribution<double> turn(-turn_amplitude, turn_amplitude);
        // One statement per draw: the order of the draws is then fixed by the language.
        p.x[k] += shift(engine);
        p.y[k] += shift(engine);
        p.phi[k] += turn(engine);
    }
}

// Enough steps for the boundary motion to start and the perturbation to turn into waves, few
// enough that building the largest fixture takes seconds.
constexpr int warm_up_steps = 200;
constexpr std::uint64_t lattice_seed = 20241;
constexpr std::uint64_t model_seed = 20242;

struct Lattice {
    Particles particles;
    Bonds bonds;
};

// Fixtures are built once per size and kept: Google Benchmark calls a benchmark function several
// times (to size the iteration count, then once per repetition), and building the 1.6e5-disk
// fixtures costs far more than measuring them.
const Lattice& loaded_lattice(std::int64_t columns, std::int64_t rows) {
    static std::map<std::pair<std::int64_t, std::int64_t>, std::unique_ptr<Lattice>> cache;
    auto& slot = cache[{columns, rows}];
    if (!slot) {
        const cdem::RunSettings s = tension_settings(columns, rows);
        slot = std::make_unique<Lattice>();
        slot->particles = cdem::triangular_lattice(
            {columns, rows, s.specimen.disk_radius, s.matrix.density, s.specimen.thickness});
        const double max_gap = s.bonding.gap_tolerance * cdem::mean_radius(slot->particles);
        cdem::add_beams(slot->particles, cdem::close_pairs(slot->particles, max_gap),
                        {s.matrix.beam_modulus, s.matrix.beam_radius_ratio}, slot->bonds);
        perturb(slot->particles, lattice_seed);
    }
    return *slot;
}

const Model& loaded_tension_model(std::int64_t columns, std::int64_t rows) {
    static std::map<std::pair<std::int64_t, std::int64_t>, std::unique_ptr<Model>> cache;
    auto& slot = cache[{columns, rows}];
    if (!slot) {
        slot = std::make_unique<Model>(cdem::build_tension_model(tension_settings(columns, rows)));
        perturb(slot->particles, model_seed);
        cdem::compute_initial_forces(*slot);
        for (int k = 0; k < warm_up_steps; ++k)
            cdem::step(*slot);
    }
    return *slot;
}

std::size_t intact_bonds(const Bonds& b) {
    std::size_t n = 0;
    for (const auto s : b.state)
        n += s == cdem::BondState::intact ? 1 : 0;
    return n;
}

// Per-item times from the benchmark's own clock. An iteration-invariant inverted rate is
// time / (iterations · value); a value of items · 1e-9 turns its seconds into nanoseconds, so the
// CSV holds ns per bond-step and per disk-step directly (the console prints them with an "s").
void report_counts(benchmark::State& state, std::size_t disks, std::size_t bonds) {
    using benchmark::Counter;
    const auto per_item = Counter::kIsIterationInvariantRate | Counter::kInvert;
    state.counters["disks"] = Counter(static_cast<double>(disks));
    state.counters["bonds"] = Counter(static_cast<double>(bonds));
    state.counters["ns_per_disk_step"] = Counter(1e-9 * static_cast<double>(disks), per_item);
    state.counters["ns_per_bond_step"] = Counter(1e-9 * static_cast<double>(bonds), per_item);
}

bool has_expected_size(benchmark::State& state, const Particles& p) {
    if (static_cast<std::int64_t>(p.size()) ==
        cdem::triangular_lattice_disks(state.range(0), state.range(1)))
        return true;
    state.SkipWithError("lattice has an unexpected number of disks");
    return false;
}

// Stages 3 and 4 of the step: clearing the force arrays and the one loop over beams.
void BM_BeamForces(benchmark::State& state) {
    const Lattice& lattice = loaded_lattice(state.range(0), state.range(1));
    // A private copy of the stores, so that the cached fixture stays untouched.
    Particles p = lattice.particles;
    const Bonds& b = lattice.bonds;
    if (!has_expected_size(state, p))
        return;
    for (auto _ : state) {
        cdem::clear_forces(p);
        cdem::accumulate_beam_forces(b, p);
        benchmark::DoNotOptimize(p.fx.data());
        benchmark::DoNotOptimize(p.fy.data());
        benchmark::DoNotOptimize(p.torque.data());
        benchmark::ClobberMemory();
    }
    report_counts(state, p.size(), intact_bonds(b));
}

// The whole explicit step on a tension specimen: boundary velocities, kick and drift, forces,
// reactions, damping and the second kick. Each call starts from the same warmed-up state.
// The timed loop of the full-step benchmarks, and their counters.
void time_steps(benchmark::State& state, Model& m) {
    for (auto _ : state) {
        cdem::step(m);
        benchmark::DoNotOptimize(m.particles.x.data());
        benchmark::DoNotOptimize(m.particles.vx.data());
        benchmark::DoNotOptimize(m.boundaries.data());
        benchmark::ClobberMemory();
    }
    report_counts(state, m.particles.size(), intact_bonds(m.bonds));
}

void BM_FullStep(benchmark::State& state) {
    Model m = loaded_tension_model(state.range(0), state.range(1));
    if (!has_expected_size(state, m.particles))
        return;
    time_steps(state, m);
}

// The side n of the square lattice (n columns, n rows) of exactly `disks` disks, or 0 when no
// square lattice has that many. disks(n, n) = n² - floor(n / 2) grows with n, so the search is
// short.
std::int64_t square_lattice_side(std::int64_t disks) {
    for (std::int64_t n = 2; cdem::triangular_lattice_disks(n, n) <= disks; ++n)
        if (cdem::triangular_lattice_disks(n, n) == disks)
            return n;
    return 0;
}

// BM_FullStep under the name scripts rely on: BM_Step/<disks>, the single argument being the
// disk count of the square lattice (the same cached fixture as BM_FullStep/columns:n/rows:n), and
// the same counters, ns_per_bond_step among them (bench/peers/lammps_ratio.sh reads it).
void BM_Step(benchmark::State& state) {
    const std::int64_t n = square_lattice_side(state.range(0));
    if (n == 0) {
        state.SkipWithError("no square triangular lattice has that many disks");
        return;
    }
    Model m = loaded_tension_model(n, n);
    if (static_cast<std::int64_t>(m.particles.size()) != state.range(0)) {
        state.SkipWithError("lattice has an unexpected number of disks");
        return;
    }
    time_steps(state, m);
}

// BM_Step on `threads` threads inside the step (core/parallel.hpp): BM_StepThreads/<disks>/
// threads:<t>, the same fixture and counters. Real time, since the threads' CPU time adds up.
void BM_StepThreads(benchmark::State& state) {
    cdem::parallel::set_threads(static_cast<int>(state.range(1)));
    BM_Step(state);
    cdem::parallel::set_threads(1);
}

// columns × rows = 100², 200², 400²: 9 950, 39 900 and 159 800 disks, about 3 bonds per disk.
void lattice_sizes(benchmark::internal::Benchmark* b) {
    b->ArgNames({"columns", "rows"});
    for (const std::int64_t n : {100, 200, 400})
        b->Args({n, n});
    b->UseRealTime()->Unit(benchmark::kMicrosecond);
}

constexpr std::int64_t step_sizes[] = {9950, 39900, 159800}; // the disks of lattice_sizes

BENCHMARK(BM_BeamForces)->Apply(lattice_sizes);
BENCHMARK(BM_FullStep)->Apply(lattice_sizes);
BENCHMARK(BM_Step)
    ->Arg(step_sizes[0])
    ->Arg(step_sizes[1])
    ->Arg(step_sizes[2])
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_StepThreads)
    ->ArgNames({"", "threads"})
    ->ArgsProduct({{step_sizes[1], step_sizes[2]}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

// CDEM_BENCH_STEP_DISKS=N[,N...] registers BM_Step/N for other square-lattice disk counts (the
// peer comparison, bench/peers/lammps_ratio.sh, asks for the size it was given). Returns false,
// with a message, on a count no square lattice has.
bool register_extra_step_sizes() {
    const char* env = std::getenv("CDEM_BENCH_STEP_DISKS");
    if (env == nullptr)
        return true;
    std::string list(env);
    std::size_t start = 0;
    while (start <= list.size()) {
        const std::size_t end = std::min(list.find(',', start), list.size());
        const std::string item = list.substr(start, end - start);
        start = end + 1;
        if (item.empty())
            continue;
        char* tail = nullptr;
        const long long disks = std::strtoll(item.c_str(), &tail, 10);
        if (*tail != '\0' || disks <= 0 || square_lattice_side(disks) == 0) {
            std::fprintf(stderr,
                         "CDEM_BENCH_STEP_DISKS: %s is not the disk count of a square lattice "
                         "(n columns, n rows: n² - floor(n/2) disks)\n",
                         item.c_str());
            return false;
        }
        if (std::find(std::begin(step_sizes), std::end(step_sizes), disks) != std::end(step_sizes))
            continue; // registered already
        benchmark::RegisterBenchmark("BM_Step", BM_Step)
            ->Arg(disks)
            ->UseRealTime()
            ->Unit(benchmark::kMicrosecond);
    }
    return true;
}

} // namespace

// BENCHMARK_MAIN() with the extra sizes registered after the flags are read.
int main(int argc, char** argv) {
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv))
        return 1;
    if (!register_extra_step_sizes())
        return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
