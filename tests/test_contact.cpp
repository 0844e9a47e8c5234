// Contact after failure and rigid tools (MODEL.md §4; core/contact.hpp, core/tools.hpp): the
// Verlet list against brute force, bonded pairs excluded until broken, the normal law
// (compression only, k_n δ), stick and slip at μ F_n, Newton III and angular momentum balance
// with friction, energy conservation of an elastic collision and the energy balance with friction
// and damping, and tools' reactions against the forces on the disks.
#include "core/bonding.hpp"
#include "core/contact.hpp"
#include "core/lattice.hpp"
#include "core/settings.hpp"
#include "core/step.hpp"
#include "core/tools.hpp"
#include "tests/test_seed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

namespace {

using cdem::Bonds;
using cdem::ContactLaw;
using cdem::Contacts;
using cdem::Particles;
using cdem::RigidTool;
using cdem::test::Random;
using PairList = std::vector<std::pair<std::int32_t, std::int32_t>>;
constexpr double pi = std::numbers::pi;

constexpr double radius = 1e-3;    // [m]
constexpr double density = 2500.0; // [kg/m³]

PairList listed(const Contacts& c) {
    PairList out;
    for (std::size_t k = 0; k < c.size(); ++k)
        out.emplace_back(c.i[k], c.j[k]);
    return out;
}

// Disks of radii in [0.5, 1.5] R, placed at random in a box at a 0.8 area fraction (they overlap),
// with random velocities and spins.
Particles random_disks(Random& rng, std::size_t n) {
    const double side = std::sqrt(static_cast<double>(n) * pi * radius * radius / 0.8);
    Particles p;
    for (std::size_t k = 0; k < n; ++k) {
        p.add(rng.uniform(0.0, side), rng.uniform(0.0, side), radius * rng.uniform(0.5, 1.5),
              density, 1.0);
        p.vx[k] = rng.uniform(-0.1, 0.1);
        p.vy[k] = rng.uniform(-0.1, 0.1);
        p.omega[k] = rng.uniform(-100.0, 100.0);
    }
    return p;
}

// Beams between the pairs of p closer than 0.1 R, one in three of them.
Bonds some_beams(const Particles& p) {
    const auto close = cdem::close_pairs(p, 0.1 * radius);
    std::vector<cdem::Pair> chosen;
    for (std::size_t k = 0; k < close.size(); k += 3)
        chosen.push_back(close[k]);
    Bonds b;
    cdem::add_beams(p, chosen, {1e9, 0.5}, b);
    return b;
}

void expect_sorted_unique_unbonded(const Contacts& c, const Bonds& b) {
    const PairList l = listed(c);
    EXPECT_TRUE(std::is_sorted(l.begin(), l.end()));
    EXPECT_EQ(std::adjacent_find(l.begin(), l.end()), l.end());
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] == cdem::BondState::intact) {
            EXPECT_FALSE(std::binary_search(l.begin(), l.end(), std::pair{b.i[k], b.j[k]}))
                << b.i[k] << " " << b.j[k];
        }
    }
}

// Two disks of radius R; the second at distance d along direction angle.
Particles pair_of_disks(double d, double angle, double r_i = radius, double r_j = radius) {
    Particles p;
    p.add(0.0, 0.0, r_i, density, 1.0);
    p.add(d * std::cos(angle), d * std::sin(angle), r_j, density, 1.0);
    return p;
}

ContactLaw law(double kn, double mu = 0.0, double ratio = 0.0, double zeta = 0.0) {
    return {kn, mu, ratio, zeta};
}

// Velocity Verlet with contacts and tools only (core/step.hpp's stages).
struct Simulation {
    Particles p;
    Bonds b;
    Contacts c;
    std::vector<RigidTool> tools;
    ContactLaw law;
    double dt;
    double time = 0.0;
    cdem::Damping damping{0.0, 0.0};

    void initial_forces() {
        cdem::update_contacts(c, p, b);
        cdem::move_tools(tools, time, 0.0);
        forces(0.0);
    }
    void forces(double h) {
        cdem::clear_forces(p);
        cdem::accumulate_beam_forces(b, p);
        cdem::accumulate_contact_forces(c, p, law, h);
        cdem::accumulate_tool_forces(tools, p, law, h);
    }
    void step() {
        cdem::kick_and_drift(p, dt);
        cdem::move_tools(tools, time, dt);
        cdem::update_contacts(c, p, b);
        forces(dt);
        cdem::apply_damping(p, damping);
        cdem::kick(p, dt);
        time += dt;
    }
    [[nodiscard]] double dissipated() const {
        double w = c.friction_work + c.damping_work;
        for (const auto& t : tools)
            w += t.friction_work + t.damping_work;
        return w;
    }
    [[nodiscard]] double energy() const { return cdem::kinetic_energy(p) + c.elastic_energy; }
};

double angular_momentum(const Particles& p) {
    double l = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k)
        l += p.mass[k] * (p.x[k] * p.vy[k] - p.y[k] * p.vx[k]) + p.inertia[k] * p.omega[k];
    return l;
}

// ---------------------------------------------------------------------------------------------
// Neighbour search

// After random moves, some beyond half the skin: the list is rebuilt exactly when some disk moved
// more than half the skin since the last build, a rebuilt list equals the brute-force candidates,
// and at all times every touching unbonded pair is listed.
TEST(ContactSearch, VerletListMatchesBruteForceAfterRandomMoves) {
    Random rng(cdem::test::test_seed(20250401));
    Particles p = random_disks(rng, 600);
    const Bonds b = some_beams(p);
    ASSERT_GT(b.size(), 50u);
    Contacts c = cdem::make_contacts(p, 0.4);
    EXPECT_DOUBLE_EQ(c.skin, 0.4 * cdem::mean_radius(p));
    ASSERT_TRUE(cdem::update_contacts(c, p, b));
    EXPECT_EQ(listed(c), cdem::contact_candidates_brute_force(p, b, c.skin));
    std::vector<double> ref_x = p.x, ref_y = p.y;
    int rebuilds = 0;
    for (int round = 0; round < 40; ++round) {
        // Mostly small moves; every fifth round one disk jumps by more than the skin.
        const double a = 0.03 * c.skin;
        for (std::size_t k = 0; k < p.size(); ++k) {
            p.x[k] += rng.uniform(-a, a);
            p.y[k] += rng.uniform(-a, a);
        }
        if (round % 5 == 4) {
            const auto k = static_cast<std::size_t>(rng.uniform(0.0, 599.99));
            p.x[k] += 1.2 * c.skin;
        }
        double worst = 0.0;
        for (std::size_t k = 0; k < p.size(); ++k)
            worst = std::max(worst, std::hypot(p.x[k] - ref_x[k], p.y[k] - ref_y[k]));
        const bool rebuilt = cdem::update_contacts(c, p, b);
        ASSERT_EQ(rebuilt, worst > 0.5 * c.skin) << "round " << round;
        if (rebuilt) {
            ++rebuilds;
            ref_x = p.x, ref_y = p.y;
            ASSERT_EQ(listed(c), cdem::contact_candidates_brute_force(p, b, c.skin));
        }
        const PairList l = listed(c);
        for (const auto& pair : cdem::contact_candidates_brute_force(p, b, 0.0))
            ASSERT_TRUE(std::binary_search(l.begin(), l.end(), pair))
                << "round " << round << ": touching pair " << pair.first << " " << pair.second
                << " missing";
        expect_sorted_unique_unbonded(c, b);
    }
    EXPECT_GE(rebuilds, 8);
    EXPECT_EQ(c.builds, rebuilds + 1);
}

// Disks flung far apart make the grid sparse: the cells are hashed, with the same pairs.
TEST(ContactSearch, SparseSpreadUsesHashedCellsWithTheSamePairs) {
    Random rng(cdem::test::test_seed(20250402));
    Particles p = random_disks(rng, 300);
    const Bonds b = some_beams(p); // before the spread: close_pairs' grid is dense
    for (std::size_t k = 0; k < p.size(); k += 7) {
        p.x[k] += 1e4 * radius * rng.uniform(-1.0, 1.0);
        p.y[k] -= 3e3 * radius;
    }
    // Pairs of debris on top of each other, far out.
    for (int k = 0; k < 20; ++k) {
        const double x = 1e5 * radius * rng.uniform(-1.0, 1.0), y = 1e5 * radius;
        p.add(x, y, radius, density, 1.0);
        p.add(x + 1.5 * radius, y, radius, density, 1.0);
    }
    Contacts c = cdem::make_contacts(p, 0.5);
    cdem::build_contacts(c, p, b);
    const PairList l = listed(c);
    EXPECT_EQ(l, cdem::contact_candidates_brute_force(p, b, c.skin));
    EXPECT_TRUE(std::binary_search(l.begin(), l.end(), std::pair{300, 301}));
}

// A bonded lattice has no candidate (every close pair is bonded); a broken bond's pair becomes a
// candidate at the next update, whether the caller invalidates the list or not.
TEST(ContactSearch, BondedPairsAreExcludedUntilTheBondBreaks) {
    Particles p = cdem::triangular_lattice({6, 5, radius, density, 1.0});
    Bonds b;
    cdem::add_beams(p, cdem::close_pairs(p, 0.01 * radius), {1e9, 0.5}, b);
    Contacts c = cdem::make_contacts(p, 0.5);
    cdem::update_contacts(c, p, b);
    EXPECT_EQ(c.size(), 0u);
    EXPECT_FALSE(cdem::update_contacts(c, p, b)); // nothing moved, nothing broke

    b.state[3] = cdem::BondState::broken;
    c.invalidate();
    EXPECT_TRUE(cdem::update_contacts(c, p, b));
    EXPECT_EQ(listed(c), (PairList{{b.i[3], b.j[3]}}));

    b.state[10] = cdem::BondState::broken; // no invalidate: the intact count changed
    EXPECT_TRUE(cdem::update_contacts(c, p, b));
    PairList expected{{b.i[3], b.j[3]}, {b.i[10], b.j[10]}};
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(listed(c), expected);
    EXPECT_EQ(listed(c), cdem::contact_candidates_brute_force(p, b, c.skin));
}

// The tangential spring of a pair present before and after a rebuild is kept; new pairs start
// unloaded.
TEST(ContactSearch, TangentialSpringsSurviveRebuilds) {
    Particles p;
    p.add(10 * radius, 0.0, radius, density, 1.0);
    p.add(11.9 * radius, 0.0, radius, density, 1.0);
    p.add(0.0, 0.0, radius, density, 1.0);
    p.add(30 * radius, 0.0, radius, density, 1.0);
    const Bonds b;
    Contacts c = cdem::make_contacts(p, 0.4);
    cdem::update_contacts(c, p, b);
    ASSERT_EQ(listed(c), (PairList{{0, 1}}));
    const ContactLaw l = law(1e6, 0.5, 1.0);
    p.vy[1] = 1e-3;
    cdem::accumulate_contact_forces(c, p, l, 1e-3); // s = 1e-6 m, under the cap μ k_n δ / k_t
    ASSERT_DOUBLE_EQ(c.tangential[0], 1e-6);
    // Disk 2 comes close to disk 0 (a new pair before (0, 1)), disk 3 too far to matter.
    p.x[2] = 8.05 * radius;
    EXPECT_TRUE(cdem::update_contacts(c, p, b));
    ASSERT_EQ(listed(c), (PairList{{0, 1}, {0, 2}}));
    EXPECT_DOUBLE_EQ(c.tangential[0], 1e-6);
    EXPECT_EQ(c.tangential[1], 0.0);
}

// ---------------------------------------------------------------------------------------------
// The contact law

TEST(ContactLaw, MeanAxialStiffnessOfTheIntactBonds) {
    Particles p = cdem::triangular_lattice({4, 3, radius, density, 1.0});
    Bonds b;
    cdem::add_beams(p, cdem::close_pairs(p, 0.01 * radius), {2e9, 0.5}, b);
    const double r = 0.5 * radius;
    EXPECT_NEAR(cdem::mean_axial_stiffness(b), 2e9 * pi * r * r / (2.0 * radius), 1e-6);
    cdem::set_beam(b, 0, {4e9, b.beam.area[0], b.beam.second_moment[0]});
    b.state[1] = cdem::BondState::broken;
    const double n = static_cast<double>(b.size() - 1);
    EXPECT_NEAR(cdem::mean_axial_stiffness(b), 2e9 * pi * r * r / (2.0 * radius) * (n + 1.0) / n,
                1e-6);
    EXPECT_EQ(cdem::mean_axial_stiffness(Bonds{}), 0.0);
}

TEST(ContactLaw, NormalForceIsStiffnessTimesOverlap) {
    Random rng(cdem::test::test_seed(20250403));
    for (int trial = 0; trial < 20; ++trial) {
        const double ri = radius * rng.uniform(0.5, 1.5), rj = radius * rng.uniform(0.5, 1.5);
        const double overlap = 1e-2 * radius * rng.uniform(0.0, 1.0);
        const double angle = rng.uniform(-pi, pi);
        Particles p = pair_of_disks(ri + rj - overlap, angle, ri, rj);
        p.vx[1] = rng.uniform(-1.0, 1.0); // no dashpot, no friction: velocities do not matter
        p.omega[0] = rng.uniform(-1e3, 1e3);
        Contacts c = cdem::make_contacts(p, 0.4);
        cdem::update_contacts(c, p, Bonds{});
        cdem::clear_forces(p);
        const double kn = 3e6;
        cdem::accumulate_contact_forces(c, p, law(kn), 1e-6);
        const double delta = ri + rj - std::hypot(p.x[1], p.y[1]);
        const double nx = p.x[1] / std::hypot(p.x[1], p.y[1]),
                     ny = p.y[1] / std::hypot(p.x[1], p.y[1]);
        EXPECT_NEAR(p.fx[1], kn * delta * nx, 1e-9 * kn * radius);
        EXPECT_NEAR(p.fy[1], kn * delta * ny, 1e-9 * kn * radius);
        EXPECT_EQ(p.fx[0], -p.fx[1]);
        EXPECT_EQ(p.fy[0], -p.fy[1]);
        EXPECT_EQ(p.torque[0], 0.0);
        EXPECT_EQ(p.torque[1], 0.0);
        EXPECT_EQ(c.fx[0], p.fx[0]);
        EXPECT_NEAR(c.elastic_energy, 0.5 * kn * delta * delta, 1e-12 * kn * radius * radius);
        EXPECT_EQ(c.touching, 1u);
    }
}

// Separated (or exactly touching) disks feel nothing, even approaching fast through a dashpot and
// with friction; a dashpot never pulls either.
TEST(ContactLaw, CompressionOnly) {
    for (const double gap : {1e-9 * radius, 0.0, 0.1 * radius}) {
        Particles p = pair_of_disks(2.0 * radius + gap, 0.3);
        p.vx[0] = 1.0;
        p.omega[1] = 1e3;
        Contacts c = cdem::make_contacts(p, 0.4);
        cdem::update_contacts(c, p, Bonds{});
        ASSERT_EQ(c.size(), 1u);
        cdem::clear_forces(p);
        cdem::accumulate_contact_forces(c, p, law(1e6, 0.5, 1.0, 0.5), 1e-6);
        for (std::size_t k = 0; k < 2; ++k) {
            EXPECT_EQ(p.fx[k], 0.0);
            EXPECT_EQ(p.fy[k], 0.0);
            EXPECT_EQ(p.torque[k], 0.0);
        }
        EXPECT_EQ(c.touching, 0u);
        EXPECT_EQ(c.elastic_energy, 0.0);
    }
    // Overlapping but separating faster than the spring: the dashpot would pull; F_n = 0.
    double s = 0.0, dashpot_force = 0.0;
    const auto r = cdem::contact_response(1e-6, 10.0, 0.0, {s, dashpot_force},
                                          cdem::contact_dashpot(law(1e6, 0, 0, 1.0), 1.0),
                                          law(1e6, 0.0, 0.0, 1.0), 1e-6);
    EXPECT_EQ(r.normal, 0.0);
    EXPECT_EQ(dashpot_force, -1e6 * 1e-6); // it cancelled the spring, no more
    EXPECT_GT(r.damping_work, 0.0);
}

// Disk 0 fixed, disk 1 overlapping by δ along x and sliding along +y: the tangential force grows
// as k_t s (stick) up to μ F_n, then stays there (slip) while the slip dissipates μ F_n per unit
// slip (the mean force of the step times its slip: core/contact.hpp); reversing, it unloads
// elastically, then slips the other way.
TEST(ContactLaw, StickThenSlipAtCoulombLimit) {
    const double delta = 1e-2 * radius, kn = 1e6, mu = 0.4, ratio = 0.5;
    Particles p = pair_of_disks(2.0 * radius - delta, 0.0);
    Contacts c = cdem::make_contacts(p, 0.4);
    cdem::update_contacts(c, p, Bonds{});
    const ContactLaw l = law(kn, mu, ratio);
    const double kt = ratio * kn, cap = mu * kn * delta, step = 0.01 * cap / kt, dt = 1e-6;
    const double arm = radius - 0.5 * delta;
    double u = 0.0, elastic = 0.0, work = 0.0;
    for (int n = 0; n < 400; ++n) {
        const double v = n < 200 ? step / dt : -step / dt;
        p.vy[1] = v;
        cdem::clear_forces(p);
        cdem::accumulate_contact_forces(c, p, l, dt);
        u += v * dt;
        // Reference: elastic-plastic spring.
        const double trial = elastic + v * dt;
        const double capped = std::clamp(trial, -cap / kt, cap / kt);
        work += 0.5 * kt * (elastic + capped) * (trial - capped);
        elastic = capped;
        const double ft = kt * elastic; // on disk 0 along t̂ = +y: dragged by disk 1
        ASSERT_NEAR(p.fy[0], ft, 1e-9 * cap) << n;
        ASSERT_NEAR(p.fy[1], -ft, 1e-9 * cap) << n;
        ASSERT_NEAR(p.fx[0], -kn * delta, 1e-9 * cap) << n;
        ASSERT_NEAR(p.torque[0], arm * ft, 1e-9 * cap * radius) << n;
        ASSERT_NEAR(p.torque[1], arm * ft, 1e-9 * cap * radius) << n;
        ASSERT_LE(std::abs(p.fy[0]), cap * (1.0 + 1e-12)) << n;
        ASSERT_NEAR(c.friction_work, work, 1e-9 * cap * step);
    }
    // Stuck for 100 increments, slipped for 100, stuck back for 200, slipped for the last 0.
    EXPECT_NEAR(c.friction_work, cap * 100 * step, 1e-6 * cap * step);
    EXPECT_NEAR(p.fy[0], -cap, 1e-9 * cap);
    // Apart, the spring is released and its energy counted as frictional work.
    p.x[1] = 3.0 * radius;
    cdem::accumulate_contact_forces(c, p, l, dt);
    EXPECT_EQ(c.tangential[0], 0.0);
    EXPECT_NEAR(c.friction_work, cap * 100 * step + 0.5 * cap * cap / kt, 1e-6 * cap * step);
}

// Random overlapping disks with random velocities, spins, friction (stick and slip both occur) and
// a dashpot: the contact forces sum to zero and their moments about the origin too, step after
// step.
TEST(ContactLaw, NewtonThirdLawAndAngularMomentumBalanceWithFriction) {
    Random rng(cdem::test::test_seed(20250404));
    Particles p = random_disks(rng, 300);
    Contacts c = cdem::make_contacts(p, 0.4);
    const ContactLaw l = law(1e6, 0.3, 0.8, 0.2);
    const double dt = 1e-4; // tangential increments of ~1e-2 R per step: slip at small overlaps
    for (int n = 0; n < 5; ++n) {
        cdem::update_contacts(c, p, Bonds{});
        cdem::clear_forces(p);
        cdem::accumulate_contact_forces(c, p, l, dt);
        ASSERT_GT(c.touching, 100u);
        double fx = 0.0, fy = 0.0, m = 0.0, scale = 0.0;
        for (std::size_t k = 0; k < p.size(); ++k) {
            fx += p.fx[k];
            fy += p.fy[k];
            m += p.x[k] * p.fy[k] - p.y[k] * p.fx[k] + p.torque[k];
            scale += std::hypot(p.fx[k], p.fy[k]);
        }
        const double size = std::sqrt(static_cast<double>(p.size())) * 2.0 * radius;
        EXPECT_LT(std::abs(fx), 1e-13 * scale);
        EXPECT_LT(std::abs(fy), 1e-13 * scale);
        EXPECT_LT(std::abs(m), 1e-13 * scale * size);
        for (std::size_t k = 0; k < p.size(); ++k) {
            p.x[k] += dt * p.vx[k];
            p.y[k] += dt * p.vy[k];
        }
    }
    // Friction was active: some slip dissipated.
    EXPECT_GT(c.friction_work, 0.0);
}

TEST(ContactLaw, TimeStepBound) {
    Particles p = pair_of_disks(3.0 * radius, 0.0, radius, 0.5 * radius);
    const double m = p.mass[1];
    EXPECT_DOUBLE_EQ(cdem::stable_contact_time_step(p, law(4e6), 0.1), 0.1 * std::sqrt(m / 4e6));
    EXPECT_DOUBLE_EQ(cdem::stable_contact_time_step(p, law(4e6, 0.5, 0.5), 0.1),
                     0.1 * std::sqrt(m / (3.0 * 2e6)));
}

// ---------------------------------------------------------------------------------------------
// Dynamics: energy

// Two equal disks meeting head on, no dashpot, no friction: velocity Verlet (Δt = T_c/500)
// conserves kinetic + contact energy throughout, and the disks swap velocities.
TEST(ContactDynamics, HeadOnElasticCollisionConservesEnergy) {
    Simulation r{pair_of_disks(2.02 * radius, 0.0), {}, {}, {}, law(1e6), 0.0};
    r.c = cdem::make_contacts(r.p, 0.4);
    const double v0 = 0.1;
    r.p.vx[0] = v0;
    r.p.vx[1] = -v0;
    const double contact_time = pi * std::sqrt(0.5 * r.p.mass[0] / r.law.normal_stiffness);
    r.dt = contact_time / 500.0;
    r.initial_forces();
    const double e0 = r.energy();
    double worst = 0.0;
    bool touched = false;
    for (int n = 0; n < 2000; ++n) {
        r.step();
        worst = std::max(worst, std::abs(r.energy() - e0));
        touched = touched || r.c.touching > 0;
    }
    ASSERT_TRUE(touched);
    EXPECT_EQ(r.c.touching, 0u);
    EXPECT_LT(worst, 1e-4 * e0);
    EXPECT_NEAR(r.energy(), e0, 1e-6 * e0);
    EXPECT_NEAR(r.p.vx[0], -v0, 1e-5 * v0);
    EXPECT_NEAR(r.p.vx[1], v0, 1e-5 * v0);
    EXPECT_EQ(r.c.friction_work, 0.0);
    EXPECT_EQ(r.c.damping_work, 0.0);
}

// A spinning disk hits another off-centre with friction (it slips, then sticks) and, when ζ > 0, a
// dashpot. Returns the largest |E_kin + E_elastic + W_friction + W_damping − E_0| / E_0 over the
// run, with Δt = T_c / steps_per_contact.
struct CollisionResult {
    double worst, friction, damping; // the last two / E_0
};
CollisionResult oblique_collision(double zeta, double steps_per_contact) {
    Simulation r{pair_of_disks(1.72 * radius, 0.4, radius, 0.7 * radius),
                 {},
                 {},
                 {},
                 law(1e6, 0.5, 0.7, zeta),
                 0.0};
    r.c = cdem::make_contacts(r.p, 0.4);
    r.p.vx[0] = 0.1;
    r.p.vy[1] = -0.03;
    r.p.omega[0] = 300.0;
    r.p.omega[1] = -100.0;
    const double contact_time = pi * std::sqrt(0.5 * r.p.mass[1] / r.law.normal_stiffness);
    r.dt = contact_time / steps_per_contact;
    r.initial_forces();
    const double e0 = r.energy(), l0 = angular_momentum(r.p);
    const double px0 = r.p.mass[0] * r.p.vx[0] + r.p.mass[1] * r.p.vx[1];
    double worst = 0.0;
    bool touched = false;
    for (int n = 0; n < static_cast<int>(4 * steps_per_contact); ++n) {
        r.step();
        worst = std::max(worst, std::abs(r.energy() + r.dissipated() - e0));
        touched = touched || r.c.touching > 0;
    }
    EXPECT_TRUE(touched);
    EXPECT_EQ(r.c.touching, 0u) << zeta;
    EXPECT_NEAR(angular_momentum(r.p), l0, 1e-9 * std::abs(l0)) << zeta;
    EXPECT_NEAR(r.p.mass[0] * r.p.vx[0] + r.p.mass[1] * r.p.vx[1], px0, 1e-12 * px0) << zeta;
    return {worst / e0, r.c.friction_work / e0, r.c.damping_work / e0};
}

// The recorded frictional and damping work is what the collision dissipated: the energy balance
// closes to 1e-6 with Δt = T_c/1000 (it is booked as velocity Verlet integrates, so the error is
// the scheme's O(Δt²): halving Δt divides it by about 4), while the dissipation is 8–14 % of the
// energy. Linear and angular momentum are conserved.
TEST(ContactDynamics, FrictionAndDampingDissipateTheRecordedWork) {
    for (const double zeta : {0.0, 0.3}) {
        const CollisionResult fine = oblique_collision(zeta, 1000.0);
        EXPECT_GT(fine.friction, 0.05) << zeta;
        if (zeta > 0.0) {
            EXPECT_GT(fine.damping, 0.03) << zeta;
        }
        EXPECT_LT(fine.worst, 1e-6) << zeta;
        const CollisionResult coarse = oblique_collision(zeta, 250.0);
        EXPECT_GT(coarse.worst / fine.worst, 8.0) << zeta; // O(Δt²): 16 for Δt × 4
    }
}

// ---------------------------------------------------------------------------------------------
// Rigid tools

TEST(RigidTools, MotionRampsToConstantVelocityPlusHistory) {
    cdem::ToolMotion m;
    m.vx = 2.0;
    m.vy = -1.0;
    m.ramp_time = 0.5;
    EXPECT_EQ(cdem::tool_displacement(m, -1.0).x, 0.0);
    EXPECT_DOUBLE_EQ(cdem::tool_displacement(m, 0.25).x, 0.5 * 2.0 * 0.0625 / 0.5);
    EXPECT_DOUBLE_EQ(cdem::tool_displacement(m, 2.0).x, 2.0 * (2.0 - 0.25));
    EXPECT_DOUBLE_EQ(cdem::tool_displacement(m, 2.0).y, -1.0 * (2.0 - 0.25));
    m.history = {0.0, 3.0, 1.0, 0.2};
    EXPECT_DOUBLE_EQ(cdem::tool_displacement(m, 0.6).y,
                     -1.0 * (0.6 - 0.25) + 3.0 * cdem::motion_fraction(m.history, 0.6));
    EXPECT_DOUBLE_EQ(cdem::tool_displacement(m, 5.0).y, -1.0 * (5.0 - 0.25) + 3.0);

    std::vector<RigidTool> tools{cdem::make_disk_tool("indenter", 1.0, 2.0, 0.5, m)};
    cdem::move_tools(tools, 1.0, 0.125);
    const auto a = cdem::tool_displacement(m, 1.0), b = cdem::tool_displacement(m, 1.125);
    EXPECT_DOUBLE_EQ(tools[0].x, 1.0 + b.x);
    EXPECT_DOUBLE_EQ(tools[0].y, 2.0 + b.y);
    EXPECT_DOUBLE_EQ(tools[0].vx, (b.x - a.x) / 0.125);
    EXPECT_DOUBLE_EQ(tools[0].vy, (b.y - a.y) / 0.125);
}

// A rigid disk pressed into the top of a bonded block, a half-plane under it and one inclined at
// its side, with friction: the tools' reactions are equal and opposite to the forces they put on
// the disks, and the moments balance too.
TEST(RigidTools, ReactionsAreMinusTheForcesOnTheDisks) {
    Random rng(cdem::test::test_seed(20250405));
    Particles p = cdem::triangular_lattice({8, 5, radius, density, 1.0});
    Bonds b;
    cdem::add_beams(p, cdem::close_pairs(p, 0.01 * radius), {1e10, 0.5}, b);
    for (std::size_t k = 0; k < p.size(); ++k) {
        p.vx[k] = rng.uniform(-0.01, 0.01);
        p.vy[k] = rng.uniform(-0.01, 0.01);
        p.omega[k] = rng.uniform(-10.0, 10.0);
    }
    const double top_row = radius * (1.0 + 4.0 * std::sqrt(3.0));
    std::vector<RigidTool> tools{
        cdem::make_disk_tool("indenter", 8.0 * radius, top_row + 4.88 * radius, 4.0 * radius),
        cdem::make_half_plane("base", 0.0, 0.02 * radius, 0.0, 1.0),
        cdem::make_half_plane("wall", 0.03 * radius, 0.0, 1.0, -0.05)};
    tools[0].motion.vy = -0.05;
    const ContactLaw l = law(cdem::mean_axial_stiffness(b), 0.4, 0.5, 0.1);
    double dt = 1e-7;
    for (int n = 0; n < 4; ++n) {
        cdem::move_tools(tools, n * dt, dt);
        cdem::clear_forces(p);
        cdem::accumulate_tool_forces(tools, p, l, dt);
        for (const auto& t : tools)
            ASSERT_GT(t.touching, 0u) << t.name;
        double fx = 0.0, fy = 0.0, m = 0.0, rx = 0.0, ry = 0.0, mt = 0.0, scale = 0.0;
        for (std::size_t k = 0; k < p.size(); ++k) {
            fx += p.fx[k];
            fy += p.fy[k];
            m += p.x[k] * p.fy[k] - p.y[k] * p.fx[k] + p.torque[k];
            scale += std::hypot(p.fx[k], p.fy[k]);
        }
        for (const auto& t : tools) {
            rx += t.reaction_x;
            ry += t.reaction_y;
            mt += t.x * t.reaction_y - t.y * t.reaction_x + t.reaction_torque;
        }
        EXPECT_NEAR(rx, -fx, 1e-13 * scale);
        EXPECT_NEAR(ry, -fy, 1e-13 * scale);
        EXPECT_NEAR(mt, -m, 1e-13 * scale * 16.0 * radius);
        // Each tool alone, too.
        for (std::size_t q = 0; q < tools.size(); ++q) {
            std::vector<RigidTool> one{tools[q]};
            one[0].contact_disk.clear(); // a fresh tool: no springs, so compare normal parts only
            one[0].contact_tangential.clear();
            one[0].contact_dashpot_force.clear();
            Particles alone = p;
            cdem::clear_forces(alone);
            cdem::accumulate_tool_forces(one, alone, law(l.normal_stiffness), dt);
            double sx = 0.0, sy = 0.0;
            for (std::size_t k = 0; k < p.size(); ++k)
                sx += alone.fx[k], sy += alone.fy[k];
            EXPECT_NEAR(one[0].reaction_x, -sx, 1e-13 * scale) << one[0].name;
            EXPECT_NEAR(one[0].reaction_y, -sy, 1e-13 * scale) << one[0].name;
        }
    }
    EXPECT_GT(tools[0].reaction_y, 0.0); // the block pushes the indenter up
    EXPECT_LT(tools[1].reaction_y, 0.0); // and the base down
}

// A bonded block on a frictional base, indented quasi-statically by a rigid disk and relaxed with
// Cundall damping: at rest the base carries the indenter's load (reactions equal and opposite).
TEST(RigidTools, IndentedBlockOnABaseIsInEquilibrium) {
    Simulation r;
    r.p = cdem::triangular_lattice({8, 5, radius, density, 1.0});
    cdem::add_beams(r.p, cdem::close_pairs(r.p, 0.01 * radius), {1e10, 0.5}, r.b);
    r.c = cdem::make_contacts(r.p, 0.4);
    r.law = law(cdem::mean_axial_stiffness(r.b), 0.3, 0.5);
    r.dt = std::min(cdem::stable_time_step(r.p, r.b, 0.1),
                    cdem::stable_contact_time_step(r.p, r.law, 0.1));
    r.damping = {0.7, 0.0};
    // The indenter touches the two middle disks of the top row (x = 7R, 9R, y = R + 4√3 R).
    const double top_row = radius * (1.0 + 4.0 * std::sqrt(3.0));
    const double tool_r = 4.0 * radius;
    const double tool_y = top_row + std::sqrt(25.0 - 1.0) * radius;
    cdem::ToolMotion press;
    press.history = {0.0, -0.01 * radius, 1500 * r.dt, 0.5};
    r.tools = {cdem::make_disk_tool("indenter", 8.0 * radius, tool_y, tool_r, press),
               cdem::make_half_plane("base", 0.0, 0.0, 0.0, 1.0)};
    r.initial_forces();
    for (int n = 0; n < 4000; ++n)
        r.step();
    const RigidTool& indenter = r.tools[0];
    const RigidTool& base = r.tools[1];
    EXPECT_EQ(indenter.touching, 2u);
    EXPECT_EQ(base.touching, 8u);
    ASSERT_GT(indenter.reaction_y, 0.0);
    EXPECT_NEAR(base.reaction_y, -indenter.reaction_y, 1e-3 * indenter.reaction_y);
    EXPECT_NEAR(base.reaction_x, -indenter.reaction_x, 1e-3 * indenter.reaction_y);
    EXPECT_NEAR(indenter.reaction_x, 0.0, 1e-6 * indenter.reaction_y); // symmetric
    EXPECT_EQ(r.c.size(), 0u);                                         // nothing broke
    EXPECT_GT(indenter.work, 0.0);
}

// Without damping, a rigid disk driven deep into a bonded block on a base (about a dozen disks
// touch each tool): the work the tools did equals the kinetic, beam and contact energy plus the
// frictional work recorded. Frictionless, to ~1e-8 (the normal spring's trapezoidal work is exact);
// with friction, to ~1e-6 at c_Δt = 0.1, converging as O(Δt): the slip is booked along the contact
// frame of the step's end, and the disks slide round the indenter, turning that frame.
double indentation_energy_error(double safety, double mu) {
    Simulation r;
    r.p = cdem::triangular_lattice({8, 5, radius, density, 1.0});
    cdem::add_beams(r.p, cdem::close_pairs(r.p, 0.01 * radius), {1e10, 0.5}, r.b);
    r.c = cdem::make_contacts(r.p, 0.4);
    r.law = law(cdem::mean_axial_stiffness(r.b), 0.3, 0.5);
    r.dt = std::min(cdem::stable_time_step(r.p, r.b, safety),
                    cdem::stable_contact_time_step(r.p, r.law, safety));
    r.law.friction = mu;
    const double top_row = radius * (1.0 + 4.0 * std::sqrt(3.0));
    cdem::ToolMotion press;
    press.vy = -0.5;
    press.ramp_time = 20.0 * r.dt / safety;
    r.tools = {cdem::make_disk_tool("indenter", 8.0 * radius, top_row + std::sqrt(24.0) * radius,
                                    4.0 * radius, press),
               cdem::make_half_plane("base", 0.0, 0.0, 0.0, 1.0)};
    r.initial_forces();
    double worst = 0.0, work = 0.0;
    for (int n = 0; n < static_cast<int>(400.0 / safety); ++n) {
        r.step();
        if (n % 10 != 9)
            continue;
        double e = r.energy() + cdem::beam_strain_energy(r.b, r.p) + r.dissipated();
        work = 0.0;
        for (const auto& t : r.tools) {
            e += t.elastic_energy;
            work += t.work;
        }
        worst = std::max(worst, std::abs(e - work));
    }
    EXPECT_GT(r.tools[0].touching, 8u);
    EXPECT_GT(r.tools[1].touching, 8u);
    if (mu > 0.0) {
        EXPECT_GT(r.tools[0].friction_work + r.tools[1].friction_work, 1e-2 * work);
    }
    return worst / work;
}

TEST(RigidTools, ToolWorkBalancesTheEnergyOfAnIndentation) {
    EXPECT_LT(indentation_energy_error(0.1, 0.0), 1e-7);
    const double coarse = indentation_energy_error(0.1, 0.3);
    const double fine = indentation_energy_error(0.05, 0.3);
    EXPECT_LT(coarse, 5e-6);
    EXPECT_GT(coarse / fine, 1.8);
}

// One disk on a half-plane base under a downward point load, damped to rest: the base's reaction
// is the load, the overlap is load / k_n.
TEST(RigidTools, HalfPlaneBaseSupportsAPointLoad) {
    Simulation r;
    r.p.add(0.0, radius, radius, density, 1.0);
    r.c = cdem::make_contacts(r.p, 0.4);
    r.law = law(1e6, 0.3, 0.5, 0.5);
    r.dt = cdem::stable_contact_time_step(r.p, r.law, 0.1);
    r.tools = {cdem::make_half_plane("base", 0.0, 0.0, 0.0, 1.0)};
    const double load = -0.5; // [N]
    r.initial_forces();
    for (int n = 0; n < 3000; ++n) {
        cdem::kick_and_drift(r.p, r.dt);
        cdem::move_tools(r.tools, r.time, r.dt);
        r.forces(r.dt);
        cdem::apply_point_loads({{0, 0.0, load, 0.0}}, r.p);
        cdem::kick(r.p, r.dt);
        r.time += r.dt;
    }
    const RigidTool& base = r.tools[0];
    EXPECT_NEAR(base.reaction_y, load, 1e-9 * std::abs(load));
    EXPECT_NEAR(base.reaction_x, 0.0, 1e-12);
    EXPECT_NEAR(radius - r.p.y[0], -load / r.law.normal_stiffness, 1e-9 * radius);
    EXPECT_GT(base.damping_work, 0.0);
}

// A held disk pressed on a base that slides along +x: the friction force drags the disk along +x
// and grows as k_t u (stick) until μ F_n (slip); the reaction on the base is its opposite.
TEST(RigidTools, SlidingBaseSticksThenSlips) {
    Particles p;
    p.add(0.0, 0.99 * radius, radius, density, 1.0);
    p.held[0] = cdem::dof::all;
    const double kn = 1e6, mu = 0.5, ratio = 0.5, v = 1.0, dt = 1e-6;
    cdem::ToolMotion slide;
    slide.vx = v;
    std::vector<RigidTool> tools{cdem::make_half_plane("base", 0.0, 0.0, 0.0, 1.0, slide)};
    const double fn = kn * 0.01 * radius, cap = mu * fn, kt = ratio * kn;
    double work = 0.0, tool_work = 0.0, previous = 0.0;
    for (int n = 0; n < 40; ++n) {
        cdem::move_tools(tools, n * dt, dt);
        cdem::clear_forces(p);
        cdem::accumulate_tool_forces(tools, p, law(kn, mu, ratio), dt);
        const double ft = std::min(kt * v * dt * (n + 1), cap);
        EXPECT_NEAR(p.fx[0], ft, 1e-9 * cap) << n;
        EXPECT_NEAR(p.fy[0], fn, 1e-9 * fn) << n;
        // At the bottom of the disk, along +x: counter-clockwise.
        EXPECT_NEAR(p.torque[0], (radius - 0.005 * radius) * ft, 1e-9 * cap * radius) << n;
        EXPECT_NEAR(tools[0].reaction_x, -ft, 1e-9 * cap) << n;
        const double trial = std::min(kt * v * dt * n, cap) / kt + v * dt;
        work += 0.5 * (std::min(kt * v * dt * n, cap) + ft) * (trial - ft / kt);
        tool_work += 0.5 * (previous + ft) * v * dt;
        previous = ft;
    }
    EXPECT_GT(work, 0.0);
    EXPECT_NEAR(tools[0].friction_work, work, 1e-9 * cap * v * dt);
    EXPECT_NEAR(tools[0].work, tool_work, 1e-9 * tool_work);
    // The tool's work went into the spring and the slip, booked alike (trapezoidal rule).
    EXPECT_NEAR(tools[0].work, work + 0.5 * cap * cap / kt, 1e-9 * tool_work);
}

} // namespace
