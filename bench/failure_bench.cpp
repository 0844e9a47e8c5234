// Google Benchmark of a failure run's time step (loading.protocol = "failure", core/fracture.cpp)
// on the specimen of configs/cases/single_fibre.toml: 10⁴ disks of 5 µm, one central aluminium
// fibre, contact and the DDZM interface on. Its own executable (cdem_failure_bench): its counters
// differ from cdem_bench's (bench/README.md), and building the packing takes seconds.
//
// BM_FailureStep times the whole step; the other benchmarks time one stage each on the same state,
// so that the shares of a step are measured here rather than guessed from a profile:
//   BM_FailureBeams          clear_forces + accumulate_beam_forces (interface bonds skipped)
//   BM_FailureInterface      accumulate_interface_forces (the DDZM law)
//   BM_FailureContactCheck   update_contacts when nothing needs a rebuild
//   BM_FailureContactRebuild build_contacts
//   BM_FailureContactForces  accumulate_contact_forces
//   BM_FailureIntegration    boundary velocities, kick and drift, reactions, damping, second kick
//   BM_RdefCheck             the RDEF snapshot as run_to_failure takes it every
//                            failure.check_every steps: particle_areas, particle_stresses,
//                            rdef_failures (failure.check_every = 10: a tenth of it per step;
//                            run_to_failure also adds the contacts' stresses, a loop over the
//                            contact list costing at most BM_FailureContactForces)
//   BM_RdefCheckFixedAreas   the same with the areas computed once (compacity convention)
//   BM_EnergySample          the energies run_to_failure books every loading.record_every = 50
//                            steps: beam_strain_energy, interface_dissipated_energy, K
// Each benchmark takes a copy of the cached fixture, so they all start from the same state.
// Arguments: `lanes`, the width of the vectorised loops (2, or 4 with AVX2: core/lanes.hpp), and
// `cracked`: 0 is the specimen loaded to 1/50 of the run's final displacement, intact;
// 1 is the same with a crack across it: every matrix disk within 1 R̄ of the vertical line through
// the fibre's centre failed (bonds broken as RDEF breaks them), then 500 more steps, so that the
// contact list holds crack faces.
#include "config/load.hpp"
#include "core/contact.hpp"
#include "core/fracture.hpp"
#include "core/interface.hpp"
#include "core/lanes.hpp"
#include "core/rdef.hpp"
#include "core/specimen.hpp"
#include "core/step.hpp"
#include "core/stress.hpp"
#include "core/uniaxial_tension.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using cdem::Model;

const std::string config_file = std::string(CDEM_SOURCE_DIR) + "/configs/cases/single_fibre.toml";

struct Fixture {
    cdem::RunSettings settings;
    Model model;
    cdem::Box region;
    double hole_area = 0.0;
    cdem::ParticleVolume convention = cdem::ParticleVolume::compacity;
    std::vector<std::uint8_t> eligible; // free matrix disks, as run_to_failure sets them
};

// The model as run_to_failure builds it for a tension case, loaded and (optionally) cracked.
std::unique_ptr<Fixture> build_fixture(bool cracked) {
    auto f = std::make_unique<Fixture>();
    f->settings = cdem::config::load_file(config_file);
    const cdem::RunSettings& s = f->settings;
    cdem::Specimen specimen = cdem::build_specimen(s);
    const cdem::Circle fibre = specimen.fibres.fibres.at(0);
    for (const cdem::Circle& h : specimen.holes)
        f->hole_area += 3.141592653589793 * h.radius * h.radius;
    Model& m = f->model;
    m = cdem::build_tension_model(s, std::move(specimen));
    cdem::Particles& p = m.particles;
    const cdem::Bounds box = cdem::specimen_bounds(p);
    f->region = {box.xmin, box.ymin, box.xmax, box.ymax};
    f->convention = cdem::particle_volume(s.stress.particle_volume);
    m.contact.enabled = true;
    m.contact.law = {s.contact.stiffness_ratio * cdem::mean_axial_stiffness(m.bonds),
                     s.contact.friction, s.contact.tangential_ratio, s.contact.damping};
    m.contact.list = cdem::make_contacts(p, s.contact.skin);
    m.dt =
        std::min(m.dt, cdem::stable_contact_time_step(p, m.contact.law, s.solver.time_step_safety));
    m.interface.enabled = true;
    m.interface.law = cdem::interface_law_in_beam_units(s);
    cdem::validate_interface_law(m.interface.law, m.bonds);
    f->eligible.resize(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        f->eligible[k] = p.phase[k] == cdem::Phase::matrix && p.held[k] == 0;

    cdem::compute_initial_forces(m);
    // The run's loading lasts ceil(duration / Δt) steps: go 1/50 of the way.
    const auto total = static_cast<std::int64_t>(std::ceil(m.boundaries[1].motion.duration / m.dt));
    const std::int64_t warm_up = total / 50;
    for (std::int64_t k = 0; k < warm_up; ++k)
        cdem::step(m);
    if (cracked) {
        std::vector<std::uint8_t> failed(p.size(), 0);
        const double width = cdem::mean_radius(p);
        for (std::size_t k = 0; k < p.size(); ++k)
            if (f->eligible[k] && std::abs(p.x[k] - fibre.x) < width) {
                failed[k] = 1;
                f->eligible[k] = 0;
            }
        cdem::break_bonds_of(m.bonds, p, failed);
        m.contact.list.invalidate();
        for (int k = 0; k < 500; ++k)
            cdem::step(m);
    }
    m.interface.events.clear();
    return f;
}

const Fixture& fixture(bool cracked) {
    static std::map<bool, std::unique_ptr<Fixture>> cache;
    auto& slot = cache[cracked];
    if (!slot)
        slot = build_fixture(cracked);
    return *slot;
}

// The lane width of the vectorised loops (core/lanes.hpp), argument `lanes`: 2, or 4 where the CPU
// has AVX2. The results are the same bits either way; only the time differs.
bool use_lane_width(benchmark::State& state) {
    const auto width = static_cast<int>(state.range(1));
    if (width == 4 && !cdem::lanes::avx2_available()) {
        state.SkipWithError("four lanes need AVX2");
        return false;
    }
    cdem::lanes::set_width(width);
    return true;
}

// ns per bond-step as the app reports it (all bonds, broken ones included) and per disk-step;
// inverted iteration-invariant rates of items · 1e-9 (bench/README.md).
void report(benchmark::State& state, const Model& m) {
    using benchmark::Counter;
    const auto per_item = Counter::kIsIterationInvariantRate | Counter::kInvert;
    std::size_t intact = 0;
    for (const auto s : m.bonds.state)
        intact += s == cdem::BondState::intact;
    state.counters["disks"] = Counter(static_cast<double>(m.particles.size()));
    state.counters["bonds"] = Counter(static_cast<double>(m.bonds.size()));
    state.counters["intact"] = Counter(static_cast<double>(intact));
    state.counters["candidates"] = Counter(static_cast<double>(m.contact.list.size()));
    state.counters["contacts"] = Counter(static_cast<double>(m.contact.list.touching));
    state.counters["ns_per_bond_step"] =
        Counter(1e-9 * static_cast<double>(m.bonds.size()), per_item);
    state.counters["ns_per_disk_step"] =
        Counter(1e-9 * static_cast<double>(m.particles.size()), per_item);
}

void BM_FailureStep(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    Model m = fixture(state.range(0) != 0).model;
    for (auto _ : state) {
        cdem::step(m);
        m.interface.events.clear();
        benchmark::DoNotOptimize(m.particles.x.data());
        benchmark::ClobberMemory();
    }
    report(state, m);
}

void BM_FailureBeams(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    Model m = fixture(state.range(0) != 0).model;
    for (auto _ : state) {
        cdem::clear_forces(m.particles);
        cdem::accumulate_beam_forces(m.bonds, m.particles, true);
        benchmark::DoNotOptimize(m.particles.fx.data());
        benchmark::ClobberMemory();
    }
    report(state, m);
}

void BM_FailureInterface(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    Model m = fixture(state.range(0) != 0).model;
    for (auto _ : state) {
        cdem::accumulate_interface_forces(m.bonds, m.particles, m.interface.law,
                                          cdem::interface_members(m), m.step, m.interface.events);
        m.interface.events.clear();
        benchmark::DoNotOptimize(m.particles.fx.data());
        benchmark::ClobberMemory();
    }
    report(state, m);
}

void BM_FailureContactCheck(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    Model m = fixture(state.range(0) != 0).model;
    cdem::update_contacts(m.contact.list, m.particles, m.bonds);
    for (auto _ : state) {
        const bool rebuilt = cdem::update_contacts(m.contact.list, m.particles, m.bonds);
        benchmark::DoNotOptimize(rebuilt);
    }
    report(state, m);
}

void BM_FailureContactRebuild(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    Model m = fixture(state.range(0) != 0).model;
    for (auto _ : state) {
        cdem::build_contacts(m.contact.list, m.particles, m.bonds);
        benchmark::DoNotOptimize(m.contact.list.i.data());
        benchmark::ClobberMemory();
    }
    report(state, m);
}

void BM_FailureContactForces(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    Model m = fixture(state.range(0) != 0).model;
    for (auto _ : state) {
        cdem::accumulate_contact_forces(m.contact.list, m.particles, m.contact.law, m.dt);
        benchmark::DoNotOptimize(m.particles.fx.data());
        benchmark::ClobberMemory();
    }
    report(state, m);
}

// The per-disk stages of step(): they move the disks by v Δt per iteration, far below anything
// that changes the work done.
void BM_FailureIntegration(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    Model m = fixture(state.range(0) != 0).model;
    for (auto _ : state) {
        cdem::prescribe_boundary_velocities(m.boundaries, m.particles, m.time, m.dt);
        cdem::kick_and_drift(m.particles, m.dt);
        cdem::measure_reactions(m.boundaries, m.particles);
        m.damping_work += m.dt * cdem::apply_damping(m.particles, m.damping);
        cdem::kick(m.particles, m.dt);
        benchmark::DoNotOptimize(m.particles.x.data());
        benchmark::ClobberMemory();
    }
    report(state, m);
}

void BM_RdefCheck(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    const Fixture& f = fixture(state.range(0) != 0);
    const Model& m = f.model;
    const double thickness = f.settings.specimen.thickness;
    for (auto _ : state) {
        const cdem::ParticleStresses stresses = cdem::particle_stresses(
            m.particles, m.bonds, thickness,
            cdem::particle_areas(m.particles, f.convention, f.region, f.hole_area));
        const auto failures =
            cdem::rdef_failures(m.particles, stresses, f.settings.matrix.strength, f.eligible);
        benchmark::DoNotOptimize(failures.data());
        benchmark::ClobberMemory();
    }
    report(state, m);
}

// The check with the areas computed once outside the loop, as a run can for the compacity
// convention (radii and region only; the Voronoi cells move and are redone at every check).
void BM_RdefCheckFixedAreas(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    const Fixture& f = fixture(state.range(0) != 0);
    const Model& m = f.model;
    const double thickness = f.settings.specimen.thickness;
    const std::vector<double> areas =
        cdem::particle_areas(m.particles, f.convention, f.region, f.hole_area);
    for (auto _ : state) {
        const cdem::ParticleStresses stresses =
            cdem::particle_stresses(m.particles, m.bonds, thickness, areas);
        const auto failures =
            cdem::rdef_failures(m.particles, stresses, f.settings.matrix.strength, f.eligible);
        benchmark::DoNotOptimize(failures.data());
        benchmark::ClobberMemory();
    }
    report(state, m);
}

void BM_EnergySample(benchmark::State& state) {
    if (!use_lane_width(state))
        return;
    const Model& m = fixture(state.range(0) != 0).model;
    for (auto _ : state) {
        double e = cdem::beam_strain_energy(m.bonds, m.particles);
        e += cdem::interface_dissipated_energy(m.bonds);
        e += cdem::kinetic_energy(m.particles);
        benchmark::DoNotOptimize(e);
    }
    report(state, m);
}

void states(benchmark::internal::Benchmark* b) {
    b->ArgNames({"cracked", "lanes"});
    for (const std::int64_t lanes : {2, 4})
        for (const std::int64_t cracked : {0, 1})
            b->Args({cracked, lanes});
    b->UseRealTime()->Unit(benchmark::kMicrosecond);
}

BENCHMARK(BM_FailureStep)->Apply(states);
BENCHMARK(BM_FailureBeams)->Apply(states);
BENCHMARK(BM_FailureInterface)->Apply(states);
BENCHMARK(BM_FailureContactCheck)->Apply(states);
BENCHMARK(BM_FailureContactRebuild)->Apply(states);
BENCHMARK(BM_FailureContactForces)->Apply(states);
BENCHMARK(BM_FailureIntegration)->Apply(states);
BENCHMARK(BM_RdefCheck)->Apply(states);
BENCHMARK(BM_RdefCheckFixedAreas)->Apply(states);
BENCHMARK(BM_EnergySample)->Apply(states);

} // namespace

BENCHMARK_MAIN();
