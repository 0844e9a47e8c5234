// The stages of the explicit step (core/step.hpp, MODEL.md §4), one by one: the velocity Verlet
// kicks and drift respect held DOFs, damping is Cundall's local law plus global viscous damping,
// reactions are minus the summed force of a set, held sets follow their prescribed motion
// exactly, the time step is the documented bound, and the undamped scheme conserves energy.
#include "core/beam_lanes.hpp"
#include "core/bond_force.hpp"
#include "core/bonding.hpp"
#include "core/boundary.hpp"
#include "core/lanes.hpp"
#include "core/lattice.hpp"
#include "core/model.hpp"
#include "core/parallel.hpp"
#include "core/state_hash.hpp"
#include "core/step.hpp"
#include "tests/test_seed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

namespace {

using cdem::Particles;
using cdem::test::Random;
namespace dof = cdem::dof;
constexpr double pi = std::numbers::pi;

// Disks with random properties, state, forces and held bits (all eight combinations occur).
Particles random_particles(Random& rng, std::size_t n) {
    Particles p;
    for (std::size_t k = 0; k < n; ++k) {
        p.add(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(0.1, 1.0),
              rng.uniform(1.0, 10.0), 1.0);
        p.phi[k] = rng.uniform(-pi, pi);
        p.vx[k] = rng.uniform(-1.0, 1.0);
        p.vy[k] = rng.uniform(-1.0, 1.0);
        p.omega[k] = rng.uniform(-1.0, 1.0);
        p.fx[k] = rng.uniform(-1.0, 1.0);
        p.fy[k] = rng.uniform(-1.0, 1.0);
        p.torque[k] = rng.uniform(-1.0, 1.0);
        p.held[k] = static_cast<std::uint8_t>(k % 8);
    }
    return p;
}

// ---------------------------------------------------------------------------------------------
// Stages 2 and 8: half kicks of the free DOFs, drift of all DOFs (MODEL.md §4, velocity Verlet)

TEST(StepKick, KickAndDriftKicksOnlyFreeDofsAndDriftsAll) {
    Random rng(cdem::test::test_seed(20240631));
    const Particles before = random_particles(rng, 64);
    Particles p = before;
    const double dt = 0.01;
    cdem::kick_and_drift(p, dt);
    for (std::size_t k = 0; k < p.size(); ++k) {
        const std::uint8_t h = before.held[k];
        const double vx =
            (h & dof::x) ? before.vx[k] : before.vx[k] + 0.5 * dt * before.fx[k] / before.mass[k];
        const double vy =
            (h & dof::y) ? before.vy[k] : before.vy[k] + 0.5 * dt * before.fy[k] / before.mass[k];
        const double w = (h & dof::rotation)
                             ? before.omega[k]
                             : before.omega[k] + 0.5 * dt * before.torque[k] / before.inertia[k];
        EXPECT_DOUBLE_EQ(p.vx[k], vx) << k;
        EXPECT_DOUBLE_EQ(p.vy[k], vy) << k;
        EXPECT_DOUBLE_EQ(p.omega[k], w) << k;
        // Held DOFs drift with their prescribed velocity too.
        EXPECT_DOUBLE_EQ(p.x[k], before.x[k] + dt * vx) << k;
        EXPECT_DOUBLE_EQ(p.y[k], before.y[k] + dt * vy) << k;
        EXPECT_DOUBLE_EQ(p.phi[k], before.phi[k] + dt * w) << k;
        // Forces and the reference configuration are untouched.
        EXPECT_EQ(p.fx[k], before.fx[k]);
        EXPECT_EQ(p.fy[k], before.fy[k]);
        EXPECT_EQ(p.torque[k], before.torque[k]);
        EXPECT_EQ(p.x0[k], before.x0[k]);
        EXPECT_EQ(p.held[k], before.held[k]);
    }
}

TEST(StepKick, KickKicksOnlyFreeDofsAndMovesNothing) {
    Random rng(cdem::test::test_seed(20240632));
    const Particles before = random_particles(rng, 64);
    Particles p = before;
    const double dt = 0.02;
    cdem::kick(p, dt);
    for (std::size_t k = 0; k < p.size(); ++k) {
        const std::uint8_t h = before.held[k];
        EXPECT_DOUBLE_EQ(p.vx[k], (h & dof::x)
                                      ? before.vx[k]
                                      : before.vx[k] + 0.5 * dt * before.fx[k] / before.mass[k]);
        EXPECT_DOUBLE_EQ(p.vy[k], (h & dof::y)
                                      ? before.vy[k]
                                      : before.vy[k] + 0.5 * dt * before.fy[k] / before.mass[k]);
        EXPECT_DOUBLE_EQ(p.omega[k],
                         (h & dof::rotation)
                             ? before.omega[k]
                             : before.omega[k] + 0.5 * dt * before.torque[k] / before.inertia[k]);
        EXPECT_EQ(p.x[k], before.x[k]);
        EXPECT_EQ(p.y[k], before.y[k]);
        EXPECT_EQ(p.phi[k], before.phi[k]);
    }
}

// The stages assembled by cdem::step form velocity Verlet, which is exact for a constant force:
// x(t) = x0 + v0 t + ½ (F/m) t², and likewise for a constant torque.
TEST(StepKick, StepIsExactForAConstantPointLoad) {
    cdem::Model m;
    m.particles.add(0.0, 0.0, 0.5, 2.0, 1.0);
    m.particles.vx[0] = 0.25;
    m.loads.push_back({0, 3.0, -1.0, 0.5});
    m.dt = 0.125; // exact in binary, so that the clock is exact too
    cdem::compute_initial_forces(m);
    const double mass = m.particles.mass[0], inertia = m.particles.inertia[0];
    for (int n = 1; n <= 200; ++n) {
        cdem::step(m);
        const double t = n * m.dt;
        ASSERT_EQ(m.step, n);
        ASSERT_EQ(m.time, t);
        ASSERT_NEAR(m.particles.x[0], 0.25 * t + 0.5 * 3.0 / mass * t * t, 1e-12 * t * t);
        ASSERT_NEAR(m.particles.y[0], 0.5 * -1.0 / mass * t * t, 1e-12 * t * t);
        ASSERT_NEAR(m.particles.phi[0], 0.5 * 0.5 / inertia * t * t, 1e-12 * t * t);
        ASSERT_NEAR(m.particles.vx[0], 0.25 + 3.0 / mass * t, 1e-12 * t);
        ASSERT_NEAR(m.particles.omega[0], 0.5 / inertia * t, 1e-12 * t);
    }
}

// ---------------------------------------------------------------------------------------------
// Stages 3–5: forces

TEST(StepForces, ClearAndPointLoads) {
    Random rng(cdem::test::test_seed(20240633));
    Particles p = random_particles(rng, 8);
    cdem::clear_forces(p);
    for (std::size_t k = 0; k < p.size(); ++k) {
        EXPECT_EQ(p.fx[k], 0.0);
        EXPECT_EQ(p.fy[k], 0.0);
        EXPECT_EQ(p.torque[k], 0.0);
    }
    // Two loads on one disk add up.
    cdem::apply_point_loads({{3, 1.0, 2.0, 3.0}, {3, 0.5, 0.0, -1.0}, {5, -4.0, 0.0, 0.0}}, p);
    EXPECT_EQ(p.fx[3], 1.5);
    EXPECT_EQ(p.fy[3], 2.0);
    EXPECT_EQ(p.torque[3], 2.0);
    EXPECT_EQ(p.fx[5], -4.0);
    EXPECT_EQ(p.fx[4], 0.0);
}

// A two-disk bond, stretched: the intact beam pulls the disks together; flagged broken it carries
// nothing (MODEL.md §7: bonds are flagged, never erased).
TEST(StepForces, BrokenBondsCarryNoForceOrEnergy) {
    Particles p;
    p.add(0.0, 0.0, 1.0, 1.0, 1.0);
    p.add(2.0, 0.0, 1.0, 1.0, 1.0);
    cdem::Bonds b;
    cdem::add_beams(p, {{0, 1}}, {1.0, 0.5}, b);
    p.x[1] = 2.1;
    cdem::clear_forces(p);
    cdem::accumulate_beam_forces(b, p);
    EXPECT_GT(p.fx[0], 0.0);
    EXPECT_LT(p.fx[1], 0.0);
    const double strain = cdem::beam_strain_energy(b, p);
    EXPECT_NEAR(strain, 0.5 * (1.0 * 0.25 * pi / 2.0) * 0.01, 1e-15); // ½ (E S/L0) ΔL²
    b.state[0] = cdem::BondState::broken;
    cdem::clear_forces(p);
    cdem::accumulate_beam_forces(b, p);
    EXPECT_EQ(p.fx[0], 0.0);
    EXPECT_EQ(p.fx[1], 0.0);
    EXPECT_EQ(cdem::beam_strain_energy(b, p), 0.0);
}

TEST(StepForces, KineticEnergyCountsTranslationAndRotation) {
    Particles p;
    p.add(0.0, 0.0, 1.0, 1.0 / pi, 1.0); // m = 1, J = ½
    p.vx[0] = 3.0;
    p.vy[0] = 4.0;
    p.omega[0] = 2.0;
    EXPECT_DOUBLE_EQ(cdem::kinetic_energy(p), 0.5 * 25.0 + 0.5 * 0.5 * 4.0);
}

// ---------------------------------------------------------------------------------------------
// The stages run two bonds or two disks per register (core/lanes.hpp, core/beam_lanes.hpp): they
// must give the bits of the scalar loops they replaced, which are written out here.

// The lane widths this machine runs: 2, and 4 where the CPU has AVX2 (core/lanes.hpp).
std::vector<int> lane_widths() {
    std::vector<int> out{2};
    if (cdem::lanes::avx2_available())
        out.push_back(4);
    return out;
}
// Forces a lane width for one scope.
struct LaneWidth {
    explicit LaneWidth(int w) { cdem::lanes::set_width(w); }
    ~LaneWidth() { cdem::lanes::set_width(0); }
    LaneWidth(const LaneWidth&) = delete;
    LaneWidth& operator=(const LaneWidth&) = delete;
};

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size())
        return false;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k]))
            return false;
    return true;
}

// A perturbed bonded lattice with every kind of bond the loops meet: small strains, chords turned
// past the series, disks turned by several turns, interface and broken bonds; a bond count that
// is not a multiple of the block, so that the loops' scalar tails run too.
struct Store {
    Particles p;
    cdem::Bonds b;
};
Store loaded_lattice(Random& rng) {
    Store s;
    s.p = cdem::triangular_lattice({11, 9, 1e-3, 2500.0, 1e-3});
    cdem::add_beams(s.p, cdem::close_pairs(s.p, 1e-9), {370e9, 0.8}, s.b);
    for (std::size_t k = 0; k < s.p.size(); ++k) {
        const double r = s.p.radius[k];
        const double shift = k % 7 == 3 ? 0.3 : 1e-4, turn = k % 11 == 5 ? 10.0 : 1e-4;
        s.p.x[k] += rng.uniform(-shift, shift) * r;
        s.p.y[k] += rng.uniform(-shift, shift) * r;
        s.p.phi[k] += rng.uniform(-turn, turn);
    }
    for (std::size_t k = 0; k < s.b.size(); ++k) {
        if (k % 13 == 0)
            s.b.state[k] = cdem::BondState::broken;
        if (k % 5 == 1) {
            s.b.family[k] = cdem::BondFamily::interface;
            s.b.damage[k] = rng.uniform(0.0, 0.5);
        }
    }
    return s;
}

TEST(StepLanes, BeamForcesAndStrainEnergyAreTheScalarLoopsBitForBit) {
    Random rng(cdem::test::test_seed(20250602));
    const Store s = loaded_lattice(rng);
    ASSERT_NE(s.b.size() % cdem::BeamBlock::size, 0u);
    for (const int width : lane_widths())
        for (const bool skip_interface : {false, true}) {
            const LaneWidth use(width);
            ASSERT_EQ(cdem::lanes::width_in_use(), width);
            Particles lanes = s.p, scalar = s.p;
            cdem::clear_forces(lanes);
            cdem::clear_forces(scalar);
            cdem::accumulate_beam_forces(s.b, lanes, skip_interface);
            for (std::size_t k = 0; k < s.b.size(); ++k) {
                if (s.b.state[k] != cdem::BondState::intact ||
                    (skip_interface && s.b.family[k] == cdem::BondFamily::interface))
                    continue;
                const std::int32_t i = s.b.i[k], j = s.b.j[k];
                const cdem::BeamResponse r = cdem::bond_response(s.b, scalar, k);
                scalar.fx[i] += r.fx;
                scalar.fy[i] += r.fy;
                scalar.fx[j] -= r.fx;
                scalar.fy[j] -= r.fy;
                scalar.torque[i] += r.torque_i;
                scalar.torque[j] += r.torque_j;
            }
            EXPECT_TRUE(same_bits(lanes.fx, scalar.fx)) << width << " lanes, " << skip_interface;
            EXPECT_TRUE(same_bits(lanes.fy, scalar.fy)) << width << " lanes, " << skip_interface;
            EXPECT_TRUE(same_bits(lanes.torque, scalar.torque))
                << width << " lanes, " << skip_interface;
        }
    double energy = 0.0;
    for (std::size_t k = 0; k < s.b.size(); ++k)
        if (s.b.state[k] == cdem::BondState::intact)
            energy += (1.0 - s.b.damage[k]) * cdem::bond_response(s.b, s.p, k).energy;
    for (const int width : lane_widths()) {
        const LaneWidth use(width);
        EXPECT_EQ(std::bit_cast<std::uint64_t>(cdem::beam_strain_energy(s.b, s.p)),
                  std::bit_cast<std::uint64_t>(energy))
            << width << " lanes";
    }
}

// The per-disk stages on an odd number of disks, with values over many orders of magnitude (so
// that any change in the order of the power's sum shows) and velocities of +0, −0 and NaN.
TEST(StepLanes, KicksDriftAndDampingAreTheScalarLoopsBitForBit) {
    Random rng(cdem::test::test_seed(20250603));
    Particles before = random_particles(rng, 1001);
    for (std::size_t k = 0; k < before.size(); ++k) {
        before.vx[k] *= std::exp(rng.uniform(-10.0, 10.0));
        before.fy[k] *= std::exp(rng.uniform(-10.0, 10.0));
        before.torque[k] *= std::exp(rng.uniform(-10.0, 10.0));
    }
    before.vx[3] = 0.0;
    before.vy[4] = -0.0;
    before.omega[5] = -0.0;
    before.fx[6] = -0.0;
    before.vx[9] = std::numeric_limits<double>::quiet_NaN();
    const double dt = 0.01, h = 0.5 * dt;
    auto kicked = [&](double v, double f, double m, std::uint8_t held, std::uint8_t bit) {
        return (held & bit) ? v : v + h * f / m;
    };
    for (const int width : lane_widths()) {
        const LaneWidth use(width);
        Particles p = before, q = before;
        cdem::kick_and_drift(p, dt);
        for (std::size_t k = 0; k < q.size(); ++k) {
            q.vx[k] = kicked(q.vx[k], q.fx[k], q.mass[k], q.held[k], dof::x);
            q.vy[k] = kicked(q.vy[k], q.fy[k], q.mass[k], q.held[k], dof::y);
            q.omega[k] = kicked(q.omega[k], q.torque[k], q.inertia[k], q.held[k], dof::rotation);
            q.x[k] += dt * q.vx[k];
            q.y[k] += dt * q.vy[k];
            q.phi[k] += dt * q.omega[k];
        }
        for (auto field : {&Particles::x, &Particles::y, &Particles::phi, &Particles::vx,
                           &Particles::vy, &Particles::omega})
            EXPECT_TRUE(same_bits(p.*field, q.*field)) << width << " lanes";
        cdem::kick(p, dt);
        for (std::size_t k = 0; k < q.size(); ++k) {
            q.vx[k] = kicked(q.vx[k], q.fx[k], q.mass[k], q.held[k], dof::x);
            q.vy[k] = kicked(q.vy[k], q.fy[k], q.mass[k], q.held[k], dof::y);
            q.omega[k] = kicked(q.omega[k], q.torque[k], q.inertia[k], q.held[k], dof::rotation);
        }
        for (auto field : {&Particles::vx, &Particles::vy, &Particles::omega})
            EXPECT_TRUE(same_bits(p.*field, q.*field)) << width << " lanes";
    }
    before.vx[9] = 1.0; // a NaN would make the power NaN, whatever the order of its sum
    for (const int width : lane_widths())
        for (const cdem::Damping d : {cdem::Damping{0.7, 0.0}, cdem::Damping{0.3, 2.5}}) {
            const LaneWidth use(width);
            Particles p = before, q = before;
            const double power = cdem::apply_damping(p, d);
            double reference = 0.0;
            auto damping = [&](double f, double v, double m, std::uint8_t held, std::uint8_t bit) {
                const double sign = static_cast<double>((v > 0.0) - (v < 0.0));
                return ((held & bit) ? 0.0 : 1.0) *
                       (-d.local * std::abs(f) * sign - d.viscous * m * v);
            };
            for (std::size_t k = 0; k < q.size(); ++k) {
                const double fx = damping(q.fx[k], q.vx[k], q.mass[k], q.held[k], dof::x);
                const double fy = damping(q.fy[k], q.vy[k], q.mass[k], q.held[k], dof::y);
                const double mz =
                    damping(q.torque[k], q.omega[k], q.inertia[k], q.held[k], dof::rotation);
                q.fx[k] += fx;
                q.fy[k] += fy;
                q.torque[k] += mz;
                reference -= fx * q.vx[k] + fy * q.vy[k] + mz * q.omega[k];
            }
            for (auto field : {&Particles::fx, &Particles::fy, &Particles::torque})
                EXPECT_TRUE(same_bits(p.*field, q.*field)) << width << " lanes, " << d.local;
            EXPECT_TRUE(same_bits({power}, {reference}))
                << width << " lanes: " << power << " vs " << reference;
        }
}

// ---------------------------------------------------------------------------------------------
// Threads inside the step (core/parallel.hpp, core/force_gather.hpp): the same bits at any count

// Asks for a thread count for one scope.
struct Threads {
    explicit Threads(int n) { cdem::parallel::set_threads(n); }
    ~Threads() { cdem::parallel::set_threads(1); }
    Threads(const Threads&) = delete;
    Threads& operator=(const Threads&) = delete;
};

// A perturbed lattice large enough for the stages to use threads (thousands of bonds per thread),
// its bonds in random order so that a disk's bonds lie anywhere in the store, as in a packing
// (whose disks are in no spatial order), with broken and interface bonds and a bond count that is
// not a multiple of the block.
cdem::Model shuffled_lattice(Random& rng, std::int64_t columns, std::int64_t rows) {
    cdem::Model m;
    m.particles = cdem::triangular_lattice({columns, rows, 1e-3, 2500.0, 1e-3});
    std::vector<cdem::Pair> pairs = cdem::close_pairs(m.particles, 1e-9);
    for (std::size_t k = pairs.size() - 1; k > 0; --k) {
        const auto pick = std::min(
            k, static_cast<std::size_t>(rng.uniform(0.0, 1.0) * static_cast<double>(k + 1)));
        std::swap(pairs[k], pairs[pick]);
    }
    pairs.pop_back(); // an odd count
    cdem::add_beams(m.particles, pairs, {370e9, 0.8}, m.bonds);
    Particles& p = m.particles;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double r = p.radius[k];
        p.x[k] += rng.uniform(-1e-3, 1e-3) * r;
        p.y[k] += rng.uniform(-1e-3, 1e-3) * r;
        p.phi[k] += rng.uniform(-1e-3, 1e-3);
        p.vx[k] = rng.uniform(-1.0, 1.0);
        p.vy[k] = rng.uniform(-1.0, 1.0);
        p.omega[k] = rng.uniform(-1e3, 1e3);
        p.held[k] = k % 17 == 0 ? dof::x | dof::y : 0;
    }
    for (std::size_t k = 0; k < m.bonds.size(); ++k) {
        if (k % 13 == 0)
            m.bonds.state[k] = cdem::BondState::broken;
        if (k % 5 == 1) {
            m.bonds.family[k] = cdem::BondFamily::interface;
            m.bonds.damage[k] = rng.uniform(0.0, 0.5);
        }
    }
    m.dt = cdem::stable_time_step(p, m.bonds, 0.1);
    m.damping = {0.7, 3.0};
    return m;
}

// Both passes of the threaded beam loop give the one-thread scatter's forces bit for bit, added to
// forces the disks already hold (−0 among them), at several thread counts, both lane widths, with
// and without the interface family.
TEST(StepThreads, BeamForcesAreTheOneThreadLoopsBitForBit) {
    Random rng(cdem::test::test_seed(20261221));
    cdem::Model m = shuffled_lattice(rng, 60, 50);
    ASSERT_GT(m.bonds.size(), 8000u);
    Particles& start = m.particles;
    for (std::size_t k = 0; k < start.size(); ++k) {
        start.fx[k] = k % 3 == 0 ? -0.0 : rng.uniform(-1.0, 1.0);
        start.fy[k] = rng.uniform(-1.0, 1.0);
        start.torque[k] = k % 4 == 0 ? -0.0 : rng.uniform(-1e-3, 1e-3);
    }
    for (const int width : lane_widths())
        for (const bool skip_interface : {false, true}) {
            const LaneWidth use(width);
            Particles one = start;
            cdem::accumulate_beam_forces(m.bonds, one, skip_interface);
            for (const int count : {2, 3, 4, 7}) {
                const Threads threads(count);
                Particles many = start;
                cdem::accumulate_beam_forces(m.bonds, many, skip_interface, m.beam_gather);
                ASSERT_EQ(m.beam_gather.built_for_bonds, m.bonds.size());
                EXPECT_TRUE(same_bits(one.fx, many.fx)) << count << " threads, " << width;
                EXPECT_TRUE(same_bits(one.fy, many.fy)) << count << " threads, " << width;
                EXPECT_TRUE(same_bits(one.torque, many.torque)) << count << " threads, " << width;
            }
        }
}

// Whole damped steps: the state and the damping work are the same bytes at 1, 2 and 3 threads
// (the per-disk stages take ranges of disks, the beam loop gathers, the damping power is summed
// over fixed chunks). The run really moves and damps, so a stage that raced would show.
TEST(StepThreads, StepsAreTheSameBytesAtAnyThreadCount) {
    const std::uint64_t seed = cdem::test::test_seed(20261222);
    std::vector<std::uint64_t> hashes, work;
    for (const int count : {1, 2, 3}) {
        Random rng(seed);
        cdem::Model m = shuffled_lattice(rng, 110, 90); // 9 855 disks: ranges of 4096 and more
        const Threads threads(count);
        cdem::compute_initial_forces(m);
        for (int n = 0; n < 40; ++n)
            cdem::step(m);
        EXPECT_GT(m.damping_work, 0.0);
        hashes.push_back(cdem::state_hash(m));
        work.push_back(std::bit_cast<std::uint64_t>(m.damping_work));
    }
    EXPECT_EQ(hashes[0], hashes[1]);
    EXPECT_EQ(hashes[0], hashes[2]);
    EXPECT_EQ(work[0], work[1]);
    EXPECT_EQ(work[0], work[2]);
}

// The damping power's order: chunks of 4096 disks, each summed in disk order, then the chunks in
// order (core/step.hpp) — the one order used at every thread count.
TEST(StepThreads, DampingPowerIsSummedOverFixedChunks) {
    Random rng(cdem::test::test_seed(20261223));
    Particles before = random_particles(rng, 10001);
    for (std::size_t k = 0; k < before.size(); ++k)
        before.vx[k] *= std::exp(rng.uniform(-10.0, 10.0));
    const cdem::Damping d{0.7, 2.5};
    const std::size_t chunk = 4096;
    Particles q = before;
    double reference = 0.0;
    for (std::size_t first = 0; first < q.size(); first += chunk) {
        double sum = 0.0;
        for (std::size_t k = first; k < std::min(q.size(), first + chunk); ++k) {
            const double sign_x = static_cast<double>((q.vx[k] > 0.0) - (q.vx[k] < 0.0));
            const double sign_y = static_cast<double>((q.vy[k] > 0.0) - (q.vy[k] < 0.0));
            const double sign_z = static_cast<double>((q.omega[k] > 0.0) - (q.omega[k] < 0.0));
            auto free = [&](std::uint8_t bit) { return (q.held[k] & bit) ? 0.0 : 1.0; };
            const double fx = free(dof::x) * (-d.local * std::abs(q.fx[k]) * sign_x -
                                              d.viscous * q.mass[k] * q.vx[k]);
            const double fy = free(dof::y) * (-d.local * std::abs(q.fy[k]) * sign_y -
                                              d.viscous * q.mass[k] * q.vy[k]);
            const double mz = free(dof::rotation) * (-d.local * std::abs(q.torque[k]) * sign_z -
                                                     d.viscous * q.inertia[k] * q.omega[k]);
            sum -= fx * q.vx[k] + fy * q.vy[k] + mz * q.omega[k];
        }
        reference += sum;
    }
    for (const int count : {1, 2, 3}) {
        const Threads threads(count);
        Particles p = before;
        const double power = cdem::apply_damping(p, d);
        EXPECT_TRUE(same_bits({power}, {reference})) << count << " threads";
    }
}

// ---------------------------------------------------------------------------------------------
// Stage 6: reactions

TEST(StepReactions, AreMinusTheSummedForceOfTheMembers) {
    Random rng(cdem::test::test_seed(20240634));
    const Particles p = random_particles(rng, 40);
    std::vector<cdem::BoundarySet> sets = {
        {"held", {0, 3, 5, 17}, dof::x, {}},
        {"observed", {2, 4, 6, 8, 39}, 0, {}},
        {"empty", {}, dof::all, {}},
    };
    sets[2].reaction_x = 7.0; // stale values must be overwritten
    cdem::measure_reactions(sets, p);
    for (const auto& set : sets) {
        double fx = 0.0, fy = 0.0, t = 0.0;
        for (auto k : set.members) {
            fx += p.fx[k];
            fy += p.fy[k];
            t += p.torque[k];
        }
        EXPECT_DOUBLE_EQ(set.reaction_x, -fx) << set.name;
        EXPECT_DOUBLE_EQ(set.reaction_y, -fy) << set.name;
        EXPECT_DOUBLE_EQ(set.reaction_torque, -t) << set.name;
    }
    EXPECT_EQ(sets[2].reaction_x, 0.0);
}

// In cdem::step the reactions are read before damping (step.hpp, stage 6): an observation-only
// set around a damped, moving disk reports the undamped force.
TEST(StepReactions, AreReadBeforeDampingInAStep) {
    cdem::Model m;
    m.particles.add(0.0, 0.0, 0.5, 1.0, 1.0);
    m.particles.vx[0] = 1.0;
    m.particles.omega[0] = -1.0;
    m.loads.push_back({0, 2.0, 0.0, 0.5});
    m.boundaries.push_back({"observed", {0}, 0, {}});
    m.damping = {0.5, 0.1};
    m.dt = 0.01;
    cdem::compute_initial_forces(m);
    cdem::step(m);
    EXPECT_EQ(m.boundaries[0].reaction_x, -2.0);
    EXPECT_EQ(m.boundaries[0].reaction_torque, -0.5);
    EXPECT_NE(m.particles.fx[0], 2.0); // the force the disk was integrated with was damped
}

// ---------------------------------------------------------------------------------------------
// Stage 7: damping (MODEL.md §4)

double sign(double v) {
    return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

TEST(StepDamping, CundallLocalDampingOpposesTheVelocityPerFreeDof) {
    Random rng(cdem::test::test_seed(20240635));
    const Particles before = random_particles(rng, 64);
    for (double alpha : {0.0, 0.3, 0.7, 0.99}) {
        Particles p = before;
        cdem::apply_damping(p, {alpha, 0.0});
        for (std::size_t k = 0; k < p.size(); ++k) {
            const std::uint8_t h = before.held[k];
            auto damped = [&](double f, double v) { return f - alpha * std::abs(f) * sign(v); };
            EXPECT_DOUBLE_EQ(p.fx[k],
                             (h & dof::x) ? before.fx[k] : damped(before.fx[k], before.vx[k]));
            EXPECT_DOUBLE_EQ(p.fy[k],
                             (h & dof::y) ? before.fy[k] : damped(before.fy[k], before.vy[k]));
            EXPECT_DOUBLE_EQ(p.torque[k], (h & dof::rotation)
                                              ? before.torque[k]
                                              : damped(before.torque[k], before.omega[k]));
        }
    }
}

// Cundall's damping never adds power: (F_damped − F)·v = −α |F| |v| ≤ 0, and a DOF at rest or a
// zero coefficient leaves the force alone.
TEST(StepDamping, LocalDampingRemovesPowerAndVanishesAtRestOrZeroCoefficient) {
    Random rng(cdem::test::test_seed(20240636));
    Particles p = random_particles(rng, 64);
    std::fill(p.held.begin(), p.held.end(), 0);
    for (std::size_t k = 0; k < p.size(); k += 3) {
        p.vx[k] = 0.0;
        p.vy[k] = 0.0;
        p.omega[k] = 0.0;
    }
    const Particles before = p;
    cdem::apply_damping(p, {0.7, 0.0});
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (k % 3 == 0) {
            EXPECT_EQ(p.fx[k], before.fx[k]);
            EXPECT_EQ(p.fy[k], before.fy[k]);
            EXPECT_EQ(p.torque[k], before.torque[k]);
            continue;
        }
        EXPECT_LT((p.fx[k] - before.fx[k]) * before.vx[k], 0.0);
        EXPECT_LT((p.fy[k] - before.fy[k]) * before.vy[k], 0.0);
        EXPECT_LT((p.torque[k] - before.torque[k]) * before.omega[k], 0.0);
        EXPECT_NEAR(std::abs(p.fx[k] - before.fx[k]), 0.7 * std::abs(before.fx[k]), 1e-15);
    }
    Particles q = before;
    cdem::apply_damping(q, {0.0, 0.0});
    EXPECT_EQ(q.fx, before.fx);
    EXPECT_EQ(q.fy, before.fy);
    EXPECT_EQ(q.torque, before.torque);
}

TEST(StepDamping, ViscousDampingIsMinusCMassVelocity) {
    Random rng(cdem::test::test_seed(20240637));
    const Particles before = random_particles(rng, 64);
    for (double alpha : {0.0, 0.5}) {
        Particles p = before;
        const double c = 3.5;
        cdem::apply_damping(p, {alpha, c});
        for (std::size_t k = 0; k < p.size(); ++k) {
            const std::uint8_t h = before.held[k];
            auto local = [&](double f, double v) { return -alpha * std::abs(f) * sign(v); };
            const double fx = before.fx[k] + local(before.fx[k], before.vx[k]) -
                              c * before.mass[k] * before.vx[k];
            const double fy = before.fy[k] + local(before.fy[k], before.vy[k]) -
                              c * before.mass[k] * before.vy[k];
            const double t = before.torque[k] + local(before.torque[k], before.omega[k]) -
                             c * before.inertia[k] * before.omega[k];
            EXPECT_NEAR(p.fx[k], (h & dof::x) ? before.fx[k] : fx, 1e-13 * (1.0 + std::abs(fx)))
                << k;
            EXPECT_NEAR(p.fy[k], (h & dof::y) ? before.fy[k] : fy, 1e-13 * (1.0 + std::abs(fy)))
                << k;
            EXPECT_NEAR(p.torque[k], (h & dof::rotation) ? before.torque[k] : t,
                        1e-13 * (1.0 + std::abs(t)))
                << k;
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Stage 1: prescribed boundary motion (MODEL.md §4: boundary speed ramped from 0)

TEST(MotionFraction, IsZeroBeforeOneAfterAndLinearWithoutRamp) {
    const cdem::BoundaryMotion m{1.0, 0.0, 2.0, 0.0};
    EXPECT_EQ(cdem::motion_fraction(m, -1.0), 0.0);
    EXPECT_EQ(cdem::motion_fraction(m, 0.0), 0.0);
    EXPECT_EQ(cdem::motion_fraction(m, 2.0), 1.0);
    EXPECT_EQ(cdem::motion_fraction(m, 5.0), 1.0);
    for (double t : {0.1, 0.5, 1.0, 1.7})
        EXPECT_DOUBLE_EQ(cdem::motion_fraction(m, t), t / 2.0);
}

// Continuity, monotonicity and the velocity profile: f is C¹ (the trapezoid's velocity is
// continuous), its slope is zero at both ends when ramped, and it cruises at 1/(T − t_r).
TEST(MotionFraction, IsContinuousMonotoneAndStartsAndStopsAtRest) {
    for (double ramp : {0.0, 0.05, 0.2, 0.5, 0.8 /* clamped to 0.5 */}) {
        SCOPED_TRACE(testing::Message() << "ramp fraction " << ramp);
        const double T = 3.0;
        const cdem::BoundaryMotion m{0.0, -2.0, T, ramp};
        auto f = [&](double t) { return cdem::motion_fraction(m, t); };
        EXPECT_EQ(f(0.0), 0.0);
        EXPECT_EQ(f(-1e-3), 0.0);
        EXPECT_EQ(f(T), 1.0);
        EXPECT_EQ(f(T + 1e-3), 1.0);
        // Monotone and continuous: on a fine grid the increments are non-negative and of the size
        // of the step times the peak velocity.
        const int n = 30000;
        const double h = T / n, peak = 1.0 / (T - std::min(ramp, 0.5) * T);
        double previous = f(-h);
        for (int k = 0; k <= n + 1; ++k) {
            const double value = f(k * h);
            ASSERT_GE(value, previous) << "t " << k * h;
            ASSERT_LE(value - previous, peak * h * (1.0 + 1e-9)) << "t " << k * h;
            ASSERT_GE(value, 0.0);
            ASSERT_LE(value, 1.0);
            previous = value;
        }
        // Slopes at the junctions of the trapezoid agree from both sides (velocity continuous).
        const double tr = std::min(ramp, 0.5) * T, d = 1e-7;
        for (double t : {tr, T - tr, 0.5 * T}) {
            if (t <= d || t >= T - d)
                continue;
            const double left = (f(t) - f(t - d)) / d, right = (f(t + d) - f(t)) / d;
            EXPECT_NEAR(left, right, 1e-5 * peak) << "t " << t;
            EXPECT_NEAR(f(t + d) - f(t - d), 2.0 * d * peak, 1e-6 * d * peak) << "t " << t;
        }
        if (ramp > 0.0) {
            // Zero slope at both ends: f(δ) = ½ (v/t_r) δ², so f(δ)/δ → 0.
            const double delta = 1e-8 * T;
            EXPECT_LT(f(delta) / delta, 1e-5 * peak);
            EXPECT_LT((1.0 - f(T - delta)) / delta, 1e-5 * peak);
            EXPECT_NEAR(f(delta), 0.5 * peak / tr * delta * delta,
                        1e-9 * delta * delta * peak / tr);
        } else {
            EXPECT_NEAR(f(1e-6 * T) / (1e-6 * T), peak, 1e-9 * peak);
        }
        // Symmetry of the trapezoid: f(t) + f(T − t) = 1.
        for (double t : {0.1, 0.4, 0.9, 1.3})
            EXPECT_NEAR(f(t) + f(T - t), 1.0, 1e-14) << "t " << t;
    }
}

// A held set follows u(t) = (ux, uy)·motion_fraction(t) exactly, step after step, while beams pull
// on it: its held DOFs take no force. Its rotation is held at zero spin. A set holding x only
// follows the motion in x while its y and rotation are integrated.
TEST(PrescribedMotion, HeldSetFollowsTheMotionExactly) {
    for (double ramp : {0.0, 0.2, 0.5}) {
        SCOPED_TRACE(testing::Message() << "ramp fraction " << ramp);
        cdem::Model m;
        m.particles = cdem::triangular_lattice({8, 5, 1e-3, 3950.0, 1.0});
        cdem::add_beams(m.particles, cdem::close_pairs(m.particles, 1e-9), {370e9, 0.8}, m.bonds);
        m.dt = cdem::stable_time_step(m.particles, m.bonds, 0.1);
        const int loading = 400, hold = 100;
        const cdem::BoundaryMotion pull{2e-6, -0.5e-6, loading * m.dt, ramp};
        const cdem::BoundaryMotion shear{1e-6, 0.0, loading * m.dt, ramp};
        const auto left = cdem::select_near_edge(m.particles, cdem::Edge::left, 1e-4);
        const auto right = cdem::select_near_edge(m.particles, cdem::Edge::right, 1e-4);
        // The top row without its corners, which belong to the left and right sets.
        std::vector<std::int32_t> top;
        for (auto k : cdem::select_near_edge(m.particles, cdem::Edge::top, 1e-4))
            if (std::find(left.begin(), left.end(), k) == left.end() &&
                std::find(right.begin(), right.end(), k) == right.end())
                top.push_back(k);
        ASSERT_FALSE(left.empty());
        ASSERT_FALSE(right.empty());
        ASSERT_FALSE(top.empty());
        m.boundaries = {
            {"left", left, dof::all, {}},
            {"right", right, dof::all, pull},
            {"top", top, dof::x, shear},
        };
        for (const auto& set : m.boundaries)
            cdem::hold(set, m.particles);
        m.damping = {0.7, 0.0};
        cdem::compute_initial_forces(m);

        // Round-off: each drift rounds a coordinate of the size of the specimen.
        const double size = cdem::specimen_bounds(m.particles).xmax;
        auto tol = [&](int steps) {
            return 4.0 * steps * std::numeric_limits<double>::epsilon() * size;
        };
        for (int n = 1; n <= loading + hold; ++n) {
            cdem::step(m);
            const double fraction = cdem::motion_fraction(pull, n * m.dt);
            for (auto k : right) {
                ASSERT_NEAR(m.particles.x[k] - m.particles.x0[k], pull.ux * fraction, tol(n))
                    << "step " << n << " disk " << k;
                ASSERT_NEAR(m.particles.y[k] - m.particles.y0[k], pull.uy * fraction, tol(n))
                    << "step " << n << " disk " << k;
                ASSERT_EQ(m.particles.phi[k], 0.0);
            }
            for (auto k : top)
                ASSERT_NEAR(m.particles.x[k] - m.particles.x0[k], shear.ux * fraction, tol(n))
                    << "step " << n << " disk " << k;
            for (auto k : left) {
                ASSERT_EQ(m.particles.x[k], m.particles.x0[k]);
                ASSERT_EQ(m.particles.y[k], m.particles.y0[k]);
                ASSERT_EQ(m.particles.phi[k], 0.0);
            }
        }
        // After the loading the right set holds exactly at (ux, uy), to round-off.
        for (auto k : right) {
            EXPECT_NEAR(m.particles.x[k] - m.particles.x0[k], pull.ux, tol(loading + hold));
            EXPECT_NEAR(m.particles.y[k] - m.particles.y0[k], pull.uy, tol(loading + hold));
        }
        // The DOFs the top set does not hold are integrated: they move under the beam forces.
        bool y_moved = false, turned = false;
        for (auto k : top) {
            y_moved = y_moved || m.particles.y[k] != m.particles.y0[k];
            turned = turned || m.particles.phi[k] != 0.0;
        }
        EXPECT_TRUE(y_moved);
        EXPECT_TRUE(turned);
        // The stretched beams pull the right set back towards −x, so the support holding it
        // pushes along +x: reaction_x = −Σ f_x > 0.
        EXPECT_GT(m.boundaries[1].reaction_x, 0.0);
    }
}

// Stage 1 alone: the velocity it sets is the mean over the step, (u(t+Δt) − u(t))/Δt, on the held
// DOFs only; an observation-only set is ignored.
TEST(PrescribedMotion, VelocityIsTheMeanOverTheStep) {
    Particles p;
    for (int k = 0; k < 4; ++k)
        p.add(k, 0.0, 0.5, 1.0, 1.0);
    for (std::size_t k = 0; k < 4; ++k) {
        p.vx[k] = 9.0;
        p.vy[k] = 9.0;
        p.omega[k] = 9.0;
    }
    const cdem::BoundaryMotion motion{3.0, 1.0, 1.0, 0.25};
    std::vector<cdem::BoundarySet> sets = {
        {"xy", {0}, dof::x | dof::y, motion},
        {"rotation", {1}, dof::rotation, motion},
        {"observed", {2}, 0, motion},
    };
    const double t = 0.1, dt = 0.05;
    cdem::prescribe_boundary_velocities(sets, p, t, dt);
    const double du = cdem::motion_fraction(motion, t + dt) - cdem::motion_fraction(motion, t);
    EXPECT_DOUBLE_EQ(p.vx[0], 3.0 * du / dt);
    EXPECT_DOUBLE_EQ(p.vy[0], 1.0 * du / dt);
    EXPECT_EQ(p.omega[0], 9.0);
    EXPECT_EQ(p.vx[1], 9.0);
    EXPECT_EQ(p.vy[1], 9.0);
    EXPECT_EQ(p.omega[1], 0.0);
    for (std::size_t k : {2u, 3u}) {
        EXPECT_EQ(p.vx[k], 9.0);
        EXPECT_EQ(p.vy[k], 9.0);
        EXPECT_EQ(p.omega[k], 9.0);
    }
}

// ---------------------------------------------------------------------------------------------
// Time step (MODEL.md §4)

// Two bonds of different disks: Δt = c·min over bonds of √(m_min/k_ax) and √(J_min/k_rot),
// k_ax = E S/L0, k_rot = 4EI/L0. For L0 = 2R and r_μ = r̃R the rotational bound is the tighter one
// exactly when r̃ > 1/√2.
TEST(StableTimeStep, IsSafetyTimesTheTightestBondBound) {
    for (double ratio : {0.3, 0.6, 0.8, 1.0}) {
        SCOPED_TRACE(testing::Message() << "r̃ " << ratio);
        Particles p;
        p.add(0.0, 0.0, 1e-3, 3950.0, 1.0);
        p.add(2.2e-3, 0.0, 1.2e-3, 3950.0, 1.0);
        p.add(2.2e-3, 2.0e-3, 0.8e-3, 2000.0, 1.0);
        cdem::Bonds b;
        cdem::add_beams(p, {{0, 1}, {1, 2}}, {370e9, ratio}, b);
        double expected = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < b.size(); ++k) {
            const auto i = b.i[k], j = b.j[k];
            const double r = ratio * 0.5 * (p.radius[i] + p.radius[j]);
            const double area = pi * r * r, second = 0.25 * pi * r * r * r * r;
            const double l0 = std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]);
            const double m = std::min(p.mass[i], p.mass[j]),
                         J = std::min(p.inertia[i], p.inertia[j]);
            expected = std::min({expected, std::sqrt(m / (370e9 * area / l0)),
                                 std::sqrt(J / (4.0 * 370e9 * second / l0))});
        }
        EXPECT_NEAR(cdem::stable_time_step(p, b, 0.1), 0.1 * expected, 1e-12 * expected);
        EXPECT_NEAR(cdem::stable_time_step(p, b, 0.37), 0.37 * expected, 1e-12 * expected);
        // Broken bonds do not limit the step.
        b.state[1] = cdem::BondState::broken;
        const double r = ratio * 0.5 * (p.radius[0] + p.radius[1]);
        const double m = std::min(p.mass[0], p.mass[1]), J = std::min(p.inertia[0], p.inertia[1]);
        const double only = std::min(std::sqrt(m / (370e9 * pi * r * r / b.length0[0])),
                                     std::sqrt(J / (370e9 * pi * r * r * r * r / b.length0[0])));
        EXPECT_NEAR(cdem::stable_time_step(p, b, 0.1), 0.1 * only, 1e-12 * only);
    }
}

// Which bound is active: for equal disks at contact (L0 = 2R, r_μ = r̃R), m/k_ax = 2ρeR/(E r̃²)
// and J/k_rot = ρeR/(E r̃⁴).
TEST(StableTimeStep, RotationalBoundTakesOverAboveInverseSqrtTwo) {
    for (double ratio : {0.3, 0.5, 0.7, 0.72, 0.9, 1.2}) {
        Particles p;
        p.add(0.0, 0.0, 1e-3, 3950.0, 2.0);
        p.add(2e-3, 0.0, 1e-3, 3950.0, 2.0);
        cdem::Bonds b;
        cdem::add_beams(p, {{0, 1}}, {370e9, ratio}, b);
        const double base = 3950.0 * 2.0 * 1e-3 / 370e9;
        const double expected =
            std::min(std::sqrt(2.0 * base / (ratio * ratio)), std::sqrt(base / std::pow(ratio, 4)));
        EXPECT_NEAR(cdem::stable_time_step(p, b, 1.0), expected, 1e-12 * expected) << ratio;
    }
}

// ---------------------------------------------------------------------------------------------
// Stability of the undamped scheme (MODEL.md §4: "measure what is stable and document it")

cdem::Model perturbed_lattice(std::uint64_t seed, double safety) {
    cdem::Model m;
    m.particles = cdem::triangular_lattice({12, 10, 1e-3, 3950.0, 1.0});
    cdem::add_beams(m.particles, cdem::close_pairs(m.particles, 1e-9), {370e9, 1.0}, m.bonds);
    m.dt = cdem::stable_time_step(m.particles, m.bonds, safety);
    // Random displacements of 1e-3 R and rotations of 1e-3 rad: every mode is excited, the highest
    // (which limit stability) included, while the beams stay in their linear range.
    Random rng(seed);
    for (std::size_t k = 0; k < m.particles.size(); ++k) {
        m.particles.x[k] += rng.uniform(-1e-6, 1e-6);
        m.particles.y[k] += rng.uniform(-1e-6, 1e-6);
        m.particles.phi[k] += rng.uniform(-1e-3, 1e-3);
    }
    cdem::compute_initial_forces(m);
    return m;
}

double total_energy(const cdem::Model& m) {
    return cdem::kinetic_energy(m.particles) + cdem::beam_strain_energy(m.bonds, m.particles);
}

// The energy velocity Verlet conserves exactly on a linear system (modal analysis: each mode keeps
// ½ v² + ½ ω² x² (1 − (ωΔt)²/4)): H̃ = K + U − (Δt²/8) Σ (f²/m + M²/J). The plain K + U
// fluctuates by O((ω_max Δt)²) around it, ≈ 1 % at c_Δt = 0.1 when the highest modes are excited.
double verlet_energy(const cdem::Model& m) {
    const Particles& p = m.particles;
    double forces = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k)
        forces += (p.fx[k] * p.fx[k] + p.fy[k] * p.fy[k]) / p.mass[k] +
                  p.torque[k] * p.torque[k] / p.inertia[k];
    return total_energy(m) - m.dt * m.dt / 8.0 * forces;
}

// At the default c_Δt = 0.1 the free, undamped lattice stays bounded and conserves energy over
// 2000 steps. Measured on this lattice with this perturbation (worst over 2000 steps):
//   c_Δt     |K + U − E0|/E0   Verlet energy H̃   drift of the mean of K + U (last − first 500)
//   0.025    6.3e-4            3.1e-8            1e-6
//   0.05     2.5e-3            1.3e-7            3e-7
//   0.1      1.0e-2            5.7e-7            4e-6
//   0.2      4.0e-2            3.8e-6            1e-5
// so K + U itself cannot stay within 1e-3 at c_Δt = 0.1 (the fluctuation is the (ωΔt)² of the
// scheme, not an instability); H̃ stays within 1e-5, the mean of K + U does not drift.
// Stability limit, measured with a scratch program (bisection on c_Δt, blow-up = energy × 10 within
// 2·10⁴–5·10⁴ steps): c_Δt ≈ 0.67 for r̃_μ = 1 and 0.7 (12×10 and 24×20 lattices alike), ≈ 0.80
// for r̃_μ = 0.5, ≈ 0.82 for r̃_μ = 0.3. The default 0.1 keeps a factor ≈ 6.7 of margin.
TEST(Stability, UndampedLatticeConservesEnergyAtDefaultSafety) {
    cdem::Model m = perturbed_lattice(cdem::test::test_seed(20240638), 0.1);
    const double e0 = total_energy(m), h0 = verlet_energy(m);
    ASSERT_GT(e0, 0.0);
    double worst_plain = 0.0, worst_verlet = 0.0, first = 0.0, last = 0.0;
    const int steps = 2000, window = 500;
    for (int n = 0; n < steps; ++n) {
        cdem::step(m);
        const double e = total_energy(m);
        worst_plain = std::max(worst_plain, std::abs(e - e0) / e0);
        worst_verlet = std::max(worst_verlet, std::abs(verlet_energy(m) - h0) / h0);
        ASSERT_LE(worst_verlet, 1e-5) << "step " << n;
        ASSERT_LE(worst_plain, 2e-2) << "step " << n;
        if (n < window)
            first += e / window;
        if (n >= steps - window)
            last += e / window;
    }
    EXPECT_LE(std::abs(last - first) / e0, 1e-4);
    std::cout << "[          ] worst relative energy error: K + U " << worst_plain << ", Verlet "
              << worst_verlet << ", drift " << (last - first) / e0 << "\n";
    // The lattice really moves: the energy is exchanged between strain and motion.
    EXPECT_GT(cdem::kinetic_energy(m.particles), 0.1 * e0);
}

// The check above can fail: beyond the measured limit (c_Δt = 1) the same lattice blows up.
TEST(Stability, UndampedLatticeBlowsUpBeyondTheStabilityLimit) {
    cdem::Model m = perturbed_lattice(cdem::test::test_seed(20240639), 1.0);
    const double e0 = total_energy(m);
    bool blew_up = false;
    for (int n = 0; n < 2000 && !blew_up; ++n) {
        cdem::step(m);
        blew_up = !(total_energy(m) < 10.0 * e0);
    }
    EXPECT_TRUE(blew_up);
}

} // namespace
