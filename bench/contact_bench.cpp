// Google Benchmark of the contact family (core/contact.hpp, core/tools.hpp), single thread: the
// force loop per contact, the Verlet-list rebuild and its per-step check per disk, and a rigid
// tool's brute-force loop per disk. Its own executable (cdem_contact_bench): its counters differ
// from cdem_bench's, and Google Benchmark's CSV reporter aborts on counters it has not seen in the
// first benchmark of a run (bench/README.md).
//
// Fixture: a triangular lattice of 1 mm disks, shrunk by 0.2 % so that the six neighbours of every
// disk overlap it (~3 contacts per disk, a fully fragmented granular assembly: the worst case a
// failure run can reach), perturbed by up to 1e-2 R, with random velocities and spins. Bonded
// fixtures: the same lattice with beams on every contact and one bond in ten broken.
#include "core/bonding.hpp"
#include "core/contact.hpp"
#include "core/lattice.hpp"
#include "core/step.hpp"
#include "core/tools.hpp"

#include <benchmark/benchmark.h>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <vector>

namespace {

using cdem::Bonds;
using cdem::Contacts;
using cdem::Particles;

constexpr double radius = 1e-3;
constexpr double skin = 0.4; // mean radii
constexpr std::uint64_t seed = 20250410;

struct Fixture {
    Particles particles;
    Bonds bonds;
    Contacts contacts;
    cdem::ContactLaw law;
};

Particles granular_lattice(std::int64_t n) {
    Particles p = cdem::triangular_lattice({n, n, radius, 2500.0, 1.0});
    boost::random::mt19937_64 engine(seed);
    boost::random::uniform_real_distribution<double> shift(-1e-2 * radius, 1e-2 * radius);
    boost::random::uniform_real_distribution<double> speed(-0.1, 0.1);
    for (std::size_t k = 0; k < p.size(); ++k) {
        // One statement per draw: the order of the draws is then fixed by the language.
        p.x[k] *= 0.998;
        p.y[k] *= 0.998;
        p.x[k] += shift(engine);
        p.y[k] += shift(engine);
        p.vx[k] = speed(engine);
        p.vy[k] = speed(engine);
        p.omega[k] = 1e3 * speed(engine);
    }
    return p;
}

const Fixture& fixture(std::int64_t n, bool bonded) {
    static std::map<std::pair<std::int64_t, bool>, std::unique_ptr<Fixture>> cache;
    auto& slot = cache[{n, bonded}];
    if (!slot) {
        slot = std::make_unique<Fixture>();
        slot->particles = granular_lattice(n);
        if (bonded) {
            cdem::add_beams(slot->particles, cdem::close_pairs(slot->particles, 0.0), {370e9, 1.0},
                            slot->bonds);
            for (std::size_t k = 0; k < slot->bonds.size(); k += 10)
                slot->bonds.state[k] = cdem::BondState::broken;
        }
        slot->contacts = cdem::make_contacts(slot->particles, skin);
        cdem::build_contacts(slot->contacts, slot->particles, slot->bonds);
        const double kn = 370e9 * 3.14159 * radius * radius / (2.0 * radius);
        slot->law = {kn, 0.5, 0.5, 0.1};
    }
    return *slot;
}

void report(benchmark::State& state, std::size_t disks, std::size_t candidates,
            std::size_t touching) {
    using benchmark::Counter;
    const auto per_item = Counter::kIsIterationInvariantRate | Counter::kInvert;
    state.counters["disks"] = Counter(static_cast<double>(disks));
    state.counters["candidates"] = Counter(static_cast<double>(candidates));
    state.counters["contacts"] = Counter(static_cast<double>(touching));
    state.counters["ns_per_disk"] = Counter(1e-9 * static_cast<double>(disks), per_item);
    state.counters["ns_per_contact"] = Counter(1e-9 * static_cast<double>(touching), per_item);
}

// The force loop with the full law (friction, dashpot) or the normal spring alone.
void contact_forces(benchmark::State& state, bool full_law) {
    const Fixture& f = fixture(state.range(0), false);
    Particles p = f.particles;
    Contacts c = f.contacts;
    cdem::ContactLaw law = f.law;
    if (!full_law)
        law = {law.normal_stiffness, 0.0, 0.0, 0.0};
    for (auto _ : state) {
        cdem::accumulate_contact_forces(c, p, law, 1e-9);
        benchmark::DoNotOptimize(p.fx.data());
        benchmark::ClobberMemory();
    }
    report(state, p.size(), c.size(), c.touching);
}
void BM_ContactForcesFriction(benchmark::State& state) {
    contact_forces(state, true);
}
void BM_ContactForcesNormal(benchmark::State& state) {
    contact_forces(state, false);
}

// A full rebuild of the Verlet list (cell list, bond exclusion, history merge).
void rebuild(benchmark::State& state, bool bonded) {
    const Fixture& f = fixture(state.range(0), bonded);
    Contacts c = f.contacts;
    for (auto _ : state) {
        cdem::build_contacts(c, f.particles, f.bonds);
        benchmark::DoNotOptimize(c.i.data());
        benchmark::ClobberMemory();
    }
    Particles p = f.particles;
    cdem::accumulate_contact_forces(c, p, f.law, 0.0);
    report(state, p.size(), c.size(), c.touching);
}
void BM_ContactRebuild(benchmark::State& state) {
    rebuild(state, false);
}
void BM_ContactRebuildBonded(benchmark::State& state) {
    rebuild(state, true);
}

// The per-step check of update_contacts when nothing needs rebuilding (the displacement scan
// and the intact-bond count).
void BM_ContactUpdateCheck(benchmark::State& state) {
    const Fixture& f = fixture(state.range(0), true);
    Contacts c = f.contacts;
    for (auto _ : state) {
        const bool rebuilt = cdem::update_contacts(c, f.particles, f.bonds);
        benchmark::DoNotOptimize(rebuilt);
    }
    report(state, f.particles.size(), c.size(), 0);
}

// A rigid disk tool of 20 R pressed into the fixture's top edge: brute force over every disk.
void BM_ToolForces(benchmark::State& state) {
    const Fixture& f = fixture(state.range(0), false);
    Particles p = f.particles;
    double top = 0.0, mid = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        top = std::max(top, p.y[k] + p.radius[k]);
        mid = std::max(mid, p.x[k]);
    }
    std::vector<cdem::RigidTool> tools{
        cdem::make_disk_tool("indenter", 0.5 * mid, top + 19.9 * radius, 20.0 * radius)};
    for (auto _ : state) {
        cdem::accumulate_tool_forces(tools, p, f.law, 1e-9);
        benchmark::DoNotOptimize(p.fx.data());
        benchmark::ClobberMemory();
    }
    report(state, p.size(), 0, tools[0].touching);
}

// columns × rows = 100², 200², 400²: 9 950, 39 900 and 159 800 disks.
void sizes(benchmark::internal::Benchmark* b) {
    b->ArgNames({"columns"});
    for (const std::int64_t n : {100, 200, 400})
        b->Args({n});
    b->UseRealTime()->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_ContactForcesFriction)->Apply(sizes);
BENCHMARK(BM_ContactForcesNormal)->Apply(sizes);
BENCHMARK(BM_ContactRebuild)->Apply(sizes);
BENCHMARK(BM_ContactRebuildBonded)->Apply(sizes);
BENCHMARK(BM_ContactUpdateCheck)->Apply(sizes);
BENCHMARK(BM_ToolForces)->Apply(sizes);

} // namespace

BENCHMARK_MAIN();
