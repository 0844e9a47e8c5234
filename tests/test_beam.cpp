// The cohesive beam law cdem::beam_response (MODEL.md §3) tested as a pure function: its forces
// are the exact gradient of its energy, it is objective (rigid motions carry no strain, up to ±π),
// it balances linear and angular momentum, it does not depend on which end is called i, and it
// reproduces the closed forms of MODEL.md §3 on hand-made geometries. beam_block, the same law for
// blocks of bonds in SIMD lanes (core/beam_lanes.hpp), gives its bits.
#include "core/beam.hpp"
#include "core/beam_lanes.hpp"
#include "core/bond_force.hpp"
#include "core/bonding.hpp"
#include "core/bonds.hpp"
#include "core/lanes.hpp"
#include "core/lattice.hpp"
#include "core/particles.hpp"
#include "core/step.hpp"
#include "tests/test_seed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

// -Wpsabi: see core/lanes.hpp (four-lane blocks are only evaluated in target("avx2") code here).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace {

using cdem::BeamResponse;
using cdem::BeamRest;
using cdem::BeamSection;
using cdem::test::Random;
constexpr double pi = std::numbers::pi;

// Generalised coordinates of a bonded pair, in the order (x_i, y_i, φ_i, x_j, y_j, φ_j).
using Coords = std::array<double, 6>;

BeamResponse respond(const Coords& q, const BeamRest& rest, const BeamSection& s) {
    return cdem::beam_response(q[3] - q[0], q[4] - q[1], q[2], q[5], rest,
                               cdem::beam_stiffness(s, rest.length));
}

// The generalised forces the law claims, −∂U/∂q in the order of Coords: F_j = −F_i.
Coords generalised_forces(const BeamResponse& r) {
    return {r.fx, r.fy, r.torque_i, -r.fx, -r.fy, r.torque_j};
}

// Rest state of a pair exactly as add_beams builds it (MODEL.md §3: L0 the centre distance at
// creation, α0 the chord direction, φ0 the rotations).
BeamRest rest_of(const Coords& q0) {
    const double dx = q0[3] - q0[0], dy = q0[4] - q0[1];
    const double l0 = std::hypot(dx, dy);
    return {l0, dx / l0, dy / l0, q0[2], q0[5]};
}

BeamSection section_of(double modulus, double radius_ratio, double disk_radius) {
    const auto g = cdem::circular_section(radius_ratio, disk_radius, disk_radius);
    return {modulus, g.area, g.second_moment};
}

// A random bonded pair: rest state (chord direction, L0, rest rotations, section) and a current
// state reached by a stretch, a chord rotation Δα and end rotations θ relative to the chord.
struct Case {
    BeamRest rest;
    BeamSection section;
    Coords q;
    double chord_rotation, theta_i, theta_j, stretch;
};

Case make_case(const BeamRest& rest, const BeamSection& section, double xi, double yi,
               double stretch, double chord_rotation, double theta_i, double theta_j) {
    const double alpha = std::atan2(rest.dir_y, rest.dir_x) + chord_rotation;
    const double length = rest.length * (1.0 + stretch);
    Case c{rest, section, {}, chord_rotation, theta_i, theta_j, stretch};
    c.q = {xi,
           yi,
           rest.phi_i + chord_rotation + theta_i,
           xi + length * std::cos(alpha),
           yi + length * std::sin(alpha),
           rest.phi_j + chord_rotation + theta_j};
    return c;
}

// L0 over four decades, any rest chord direction, unwrapped rest rotations of up to a turn,
// stretches of ±5 %, end rotations up to ±0.5 rad and the chord rotation drawn by the caller.
Case random_case(Random& rng, double chord_rotation) {
    const double l0 = std::pow(10.0, rng.uniform(-4.0, 0.0));
    const double alpha0 = rng.uniform(-pi, pi);
    const BeamRest rest{l0, std::cos(alpha0), std::sin(alpha0), rng.uniform(-2.0 * pi, 2.0 * pi),
                        rng.uniform(-2.0 * pi, 2.0 * pi)};
    const BeamSection section =
        section_of(std::pow(10.0, rng.uniform(8.0, 12.0)), rng.uniform(0.2, 1.2), 0.5 * l0);
    return make_case(rest, section, rng.uniform(-5.0, 5.0) * l0, rng.uniform(-5.0, 5.0) * l0,
                     rng.uniform(-0.05, 0.05), chord_rotation, rng.uniform(-0.5, 0.5),
                     rng.uniform(-0.5, 0.5));
}

// Central finite differences of U: −∂U/∂q_k. Steps: 1e-6 L0 for positions, 1e-6 rad for
// rotations; the truncation error (∝ h²) and the round-off (∝ ε U/h) are then both far below the
// 1e-6 tolerance (MODEL.md §3 reports 6–7 digits; the worst case here is ≈ 2e-10, because the
// law is the exact gradient).
Coords finite_difference_forces(const Case& c) {
    Coords g{};
    for (std::size_t k = 0; k < 6; ++k) {
        const double h = (k == 2 || k == 5) ? 1e-6 : 1e-6 * c.rest.length;
        Coords plus = c.q, minus = c.q;
        plus[k] += h;
        minus[k] -= h;
        const double up = respond(plus, c.rest, c.section).energy;
        const double down = respond(minus, c.rest, c.section).energy;
        g[k] = -(up - down) / (plus[k] - minus[k]);
    }
    return g;
}

// Largest discrepancy between the law's generalised forces and the finite differences, relative
// to the force scale max(|F|, |M|/L0) of the finite differences themselves (so that a law that
// returns zero cannot pass).
double gradient_error(const Case& c) {
    const Coords fd = finite_difference_forces(c);
    const Coords law = generalised_forces(respond(c.q, c.rest, c.section));
    double scale = 0.0, error = 0.0;
    for (std::size_t k = 0; k < 6; ++k) {
        const double unit = (k == 2 || k == 5) ? c.rest.length : 1.0; // torques → forces
        scale = std::max(scale, std::abs(fd[k]) / unit);
        error = std::max(error, std::abs(fd[k] - law[k]) / unit);
    }
    return error / scale;
}

// Force of a unit stretch (ΔL = L0), E S, and the matching energy and torque scales: the yardstick
// of "zero to round-off".
double unit_force(const BeamSection& s) {
    return s.modulus * s.area;
}

// ---------------------------------------------------------------------------------------------
// Exact gradient: F = −∂U/∂q (MODEL.md §3, with the shear taken as V L0/L, the comment in beam.hpp)

TEST(BeamGradient, ForcesAndTorquesAreMinusEnergyGradientOnRandomGeometries) {
    Random rng(cdem::test::test_seed(20240611));
    double worst = 0.0;
    for (int n = 0; n < 2000; ++n) {
        const Case c = random_case(rng, rng.uniform(-0.3, 0.3));
        const double e = gradient_error(c);
        worst = std::max(worst, e);
        ASSERT_LE(e, 1e-6) << "case " << n << ": L0 " << c.rest.length << " stretch " << c.stretch
                           << " chord rotation " << c.chord_rotation << " θi " << c.theta_i
                           << " θj " << c.theta_j;
    }
    std::cout << "[          ] worst relative gradient error " << worst << "\n";
}

TEST(BeamGradient, HoldsForLargeChordRotations) {
    Random rng(cdem::test::test_seed(20240612));
    for (int n = 0; n < 2000; ++n) {
        const Case c = random_case(rng, rng.uniform(-pi, pi));
        ASSERT_LE(gradient_error(c), 1e-6)
            << "case " << n << ": chord rotation " << c.chord_rotation;
    }
}

// Δα = ±π is the branch cut of atan2: the finite-difference stencil straddles it, so the energy
// must be smooth across it (θ = wrap(φ − φ0 − Δα) absorbs the jump of Δα).
TEST(BeamGradient, IsSmoothAcrossTheChordRotationBranchCut) {
    Random rng(cdem::test::test_seed(20240613));
    const std::vector<double> offsets = {0.0, 1e-12, 1e-9, 1e-7, 1e-5, 1e-3};
    for (double offset : offsets)
        for (double side : {1.0, -1.0})
            for (int n = 0; n < 50; ++n) {
                const Case c = random_case(rng, side * (pi - offset));
                ASSERT_LE(gradient_error(c), 1e-6)
                    << "chord rotation " << side << "·(π − " << offset << ")";
            }
}

// ---------------------------------------------------------------------------------------------
// Objectivity: rigid motions of the pair strain nothing (MODEL.md §3 invariants)

struct RigidCheck {
    double force, torque, energy; // magnitudes relative to E S, E S L0, E S L0
};

RigidCheck rigid_residual(const BeamRest& rest, const BeamSection& s, const Coords& q) {
    const BeamResponse r = respond(q, rest, s);
    const double f = unit_force(s);
    return {std::hypot(r.fx, r.fy) / f,
            std::max(std::abs(r.torque_i), std::abs(r.torque_j)) / (f * rest.length),
            std::abs(r.energy) / (f * rest.length)};
}

Coords random_rest_coords(Random& rng, double l0) {
    const double alpha0 = rng.uniform(-pi, pi);
    const double xi = rng.uniform(-3.0, 3.0) * l0, yi = rng.uniform(-3.0, 3.0) * l0;
    return {xi,
            yi,
            rng.uniform(-2.0 * pi, 2.0 * pi),
            xi + l0 * std::cos(alpha0),
            yi + l0 * std::sin(alpha0),
            rng.uniform(-2.0 * pi, 2.0 * pi)};
}

// Rotation of the pair by `angle` about (px, py): centres rotate, disks turn by the same angle.
Coords rotate_pair(const Coords& q, double angle, double px, double py) {
    const double c = std::cos(angle), s = std::sin(angle);
    auto turn = [&](double x, double y) {
        return std::array<double, 2>{px + c * (x - px) - s * (y - py),
                                     py + s * (x - px) + c * (y - py)};
    };
    const auto a = turn(q[0], q[1]), b = turn(q[3], q[4]);
    return {a[0], a[1], q[2] + angle, b[0], b[1], q[5] + angle};
}

TEST(BeamObjectivity, RigidTranslationGivesNoForceTorqueOrEnergy) {
    Random rng(cdem::test::test_seed(20240614));
    for (int n = 0; n < 500; ++n) {
        const double l0 = std::pow(10.0, rng.uniform(-4.0, 0.0));
        const Coords q0 = random_rest_coords(rng, l0);
        const BeamRest rest = rest_of(q0);
        const BeamSection s = section_of(370e9, rng.uniform(0.2, 1.2), 0.5 * l0);
        const double tx = rng.uniform(-10.0, 10.0) * l0, ty = rng.uniform(-10.0, 10.0) * l0;
        const Coords q = {q0[0] + tx, q0[1] + ty, q0[2], q0[3] + tx, q0[4] + ty, q0[5]};
        const RigidCheck r = rigid_residual(rest, s, q);
        ASSERT_LE(r.force, 1e-12) << "translation " << tx << ", " << ty;
        ASSERT_LE(r.torque, 1e-12);
        ASSERT_LE(r.energy, 1e-24);
    }
}

// Angles over (−π, π], both ends of the interval (−π itself is the same rotation as π), values
// within a few ulps of ±π, and about arbitrary pivots: the chord rotation then sits on the
// branch cut of atan2 and only the wrap of θ keeps the strain at zero.
TEST(BeamObjectivity, RigidRotationUpToPlusMinusPiGivesNoForceTorqueOrEnergy) {
    Random rng(cdem::test::test_seed(20240615));
    std::vector<double> angles;
    for (int k = -36; k <= 36; ++k)
        angles.push_back(pi * k / 36.0); // includes −π, 0, π
    for (double d : {1e-15, 1e-12, 1e-9, 1e-6, 1e-3}) {
        angles.push_back(pi - d);
        angles.push_back(-pi + d);
    }
    angles.push_back(std::nextafter(pi, 0.0));
    angles.push_back(std::nextafter(-pi, 0.0));
    angles.push_back(std::nextafter(pi, 4.0)); // just above π: the same as just above −π
    for (int k = 0; k < 50; ++k)
        angles.push_back(rng.uniform(-pi, pi));

    for (double angle : angles)
        for (int n = 0; n < 20; ++n) {
            const double l0 = std::pow(10.0, rng.uniform(-4.0, 0.0));
            const Coords q0 = random_rest_coords(rng, l0);
            const BeamRest rest = rest_of(q0);
            const BeamSection s = section_of(370e9, rng.uniform(0.2, 1.2), 0.5 * l0);
            const Coords q =
                rotate_pair(q0, angle, rng.uniform(-3.0, 3.0) * l0, rng.uniform(-3.0, 3.0) * l0);
            const RigidCheck r = rigid_residual(rest, s, q);
            ASSERT_LE(r.force, 1e-12) << "angle " << angle;
            ASSERT_LE(r.torque, 1e-12) << "angle " << angle;
            ASSERT_LE(r.energy, 1e-24) << "angle " << angle;
        }
}

// Frame indifference of a strained pair: rotating it rigidly rotates the forces and leaves torques,
// energy and the section forces unchanged (the law is co-rotational, MODEL.md §3).
TEST(BeamObjectivity, RigidRotationOfAStrainedPairRotatesItsForces) {
    Random rng(cdem::test::test_seed(20240616));
    for (int n = 0; n < 1000; ++n) {
        const Case c = random_case(rng, rng.uniform(-pi, pi));
        const double angle = rng.uniform(-pi, pi);
        const Coords q = rotate_pair(c.q, angle, rng.uniform(-3.0, 3.0) * c.rest.length,
                                     rng.uniform(-3.0, 3.0) * c.rest.length);
        const BeamResponse a = respond(c.q, c.rest, c.section);
        const BeamResponse b = respond(q, c.rest, c.section);
        const double f = std::hypot(a.fx, a.fy) + std::abs(a.torque_i) / c.rest.length +
                         std::abs(a.torque_j) / c.rest.length;
        const double co = std::cos(angle), si = std::sin(angle);
        ASSERT_NEAR(b.fx, co * a.fx - si * a.fy, 1e-9 * f) << "angle " << angle;
        ASSERT_NEAR(b.fy, si * a.fx + co * a.fy, 1e-9 * f) << "angle " << angle;
        ASSERT_NEAR(b.torque_i, a.torque_i, 1e-9 * f * c.rest.length);
        ASSERT_NEAR(b.torque_j, a.torque_j, 1e-9 * f * c.rest.length);
        ASSERT_NEAR(b.energy, a.energy, 1e-9 * a.energy);
    }
}

// ---------------------------------------------------------------------------------------------
// Balance laws

// Angular momentum about x_i: M_i + M_j + (x_j − x_i) × F_j, relative to the sizes of its terms.
double angular_momentum_residual(double dx, double dy, double fjx, double fjy, double mi,
                                 double mj) {
    const double moment = dx * fjy - dy * fjx;
    return std::abs(mi + mj + moment) / (std::abs(mi) + std::abs(mj) + std::abs(moment));
}

TEST(BeamBalance, AngularMomentumIsBalancedToRoundOff) {
    Random rng(cdem::test::test_seed(20240617));
    for (int n = 0; n < 2000; ++n) {
        const Case c = random_case(rng, rng.uniform(-pi, pi));
        const BeamResponse r = respond(c.q, c.rest, c.section);
        ASSERT_LE(angular_momentum_residual(c.q[3] - c.q[0], c.q[4] - c.q[1], -r.fx, -r.fy,
                                            r.torque_i, r.torque_j),
                  1e-12)
            << "case " << n << ": stretch " << c.stretch;
    }
}

// Stage 4 of the step on a two-disk store: the accumulated forces are the beam law's, they sum to
// zero exactly, and the torques balance the moment of the pair force.
TEST(BeamBalance, AccumulatedForcesOfATwoDiskBondSumToZero) {
    Random rng(cdem::test::test_seed(20240618));
    for (int n = 0; n < 500; ++n) {
        const double radius = std::pow(10.0, rng.uniform(-4.0, -1.0));
        cdem::Particles p;
        const double alpha0 = rng.uniform(-pi, pi);
        const double ri = radius * rng.uniform(0.5, 1.5), rj = radius * rng.uniform(0.5, 1.5);
        p.add(0.0, 0.0, ri, 3950.0, 1.0);
        p.add((ri + rj) * std::cos(alpha0), (ri + rj) * std::sin(alpha0), rj, 3950.0, 1.0);
        p.phi[0] = rng.uniform(-pi, pi);
        p.phi[1] = rng.uniform(-pi, pi);
        cdem::Bonds b;
        cdem::add_beams(p, {{0, 1}}, {370e9, rng.uniform(0.2, 1.2)}, b);
        // Move both disks away from the rest state.
        for (std::size_t k = 0; k < 2; ++k) {
            p.x[k] += rng.uniform(-0.05, 0.05) * radius;
            p.y[k] += rng.uniform(-0.05, 0.05) * radius;
            p.phi[k] += rng.uniform(-0.5, 0.5);
        }
        cdem::clear_forces(p);
        cdem::accumulate_beam_forces(b, p);

        EXPECT_EQ(p.fx[0] + p.fx[1], 0.0);
        EXPECT_EQ(p.fy[0] + p.fy[1], 0.0);
        const BeamRest rest{b.length0[0], b.dir0_x[0], b.dir0_y[0], b.phi_i0[0], b.phi_j0[0]};
        const cdem::BeamStiffness s{b.axial_stiffness[0], b.bending_stiffness[0]};
        const BeamResponse r =
            cdem::beam_response(p.x[1] - p.x[0], p.y[1] - p.y[0], p.phi[0], p.phi[1], rest, s);
        EXPECT_EQ(p.fx[0], r.fx);
        EXPECT_EQ(p.fy[0], r.fy);
        EXPECT_EQ(p.torque[0], r.torque_i);
        EXPECT_EQ(p.torque[1], r.torque_j);
        ASSERT_GT(std::hypot(p.fx[0], p.fy[0]), 0.0);
        ASSERT_LE(angular_momentum_residual(p.x[1] - p.x[0], p.y[1] - p.y[0], p.fx[1], p.fy[1],
                                            p.torque[0], p.torque[1]),
                  1e-12);
    }
}

// ---------------------------------------------------------------------------------------------
// Symmetry: which end is called i is a convention (MODEL.md §3)

TEST(BeamSymmetry, SwappingEndsGivesTheSamePhysics) {
    Random rng(cdem::test::test_seed(20240619));
    for (int n = 0; n < 1000; ++n) {
        const double radius = std::pow(10.0, rng.uniform(-4.0, -1.0));
        cdem::Particles p;
        const double alpha0 = rng.uniform(-pi, pi);
        const double ri = radius * rng.uniform(0.5, 1.5), rj = radius * rng.uniform(0.5, 1.5);
        p.add(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), ri, 3950.0, 1.0);
        p.add(p.x[0] + (ri + rj) * std::cos(alpha0), p.y[0] + (ri + rj) * std::sin(alpha0), rj,
              3950.0, 1.0);
        p.phi[0] = rng.uniform(-pi, pi);
        p.phi[1] = rng.uniform(-pi, pi);
        // Rest state built once from (0, 1) and once from the swapped pair (1, 0).
        cdem::Bonds b;
        cdem::add_beams(p, {{0, 1}, {1, 0}}, {370e9, rng.uniform(0.2, 1.2)}, b);
        const double turn = rng.uniform(-pi, pi);
        const double c = std::cos(turn), s = std::sin(turn),
                     stretch = 1.0 + rng.uniform(-0.05, 0.05);
        const double dx = p.x[1] - p.x[0], dy = p.y[1] - p.y[0];
        p.x[1] = p.x[0] + stretch * (c * dx - s * dy);
        p.y[1] = p.y[0] + stretch * (s * dx + c * dy);
        p.phi[0] += turn + rng.uniform(-0.5, 0.5);
        p.phi[1] += turn + rng.uniform(-0.5, 0.5);

        auto response_of = [&](std::size_t k) {
            const std::int32_t i = b.i[k], j = b.j[k];
            const BeamRest rest{b.length0[k], b.dir0_x[k], b.dir0_y[k], b.phi_i0[k], b.phi_j0[k]};
            const cdem::BeamStiffness sec{b.axial_stiffness[k], b.bending_stiffness[k]};
            return cdem::beam_response(p.x[j] - p.x[i], p.y[j] - p.y[i], p.phi[i], p.phi[j], rest,
                                       sec);
        };
        const BeamResponse a = response_of(0), w = response_of(1);
        const double f = std::hypot(a.fx, a.fy);
        const double m = std::max(std::abs(a.torque_i), std::abs(a.torque_j));
        ASSERT_NEAR(w.energy, a.energy, 1e-12 * a.energy);
        ASSERT_NEAR(w.fx, -a.fx, 1e-12 * f); // force on the new i (disk 1) is F_j = −F_i
        ASSERT_NEAR(w.fy, -a.fy, 1e-12 * f);
        ASSERT_NEAR(w.torque_i, a.torque_j, 1e-12 * m);
        ASSERT_NEAR(w.torque_j, a.torque_i, 1e-12 * m);
        ASSERT_NEAR(w.theta_i, a.theta_j, 1e-12);
        ASSERT_NEAR(w.theta_j, a.theta_i, 1e-12);
        ASSERT_NEAR(w.axial, a.axial, 1e-12 * std::abs(a.axial));
        ASSERT_NEAR(w.shear, a.shear, 1e-12 * std::abs(a.shear));
    }
}

// ---------------------------------------------------------------------------------------------
// Closed forms of MODEL.md §3 on hand-made geometries. Parameters are chosen as small integers so
// that every expected value can be checked on paper: E = 2, S = 3, I = 0.5, L0 = 1.5, hence
// E S/L0 = 4, 2EI/L0 = 4/3, 6EI/L0² = 8/3.

struct ClosedForm {
    const char* name;
    double alpha0;                                   // rest chord angle
    double stretch;                                  // ΔL
    double chord_rotation;                           // Δα
    double theta_i, theta_j;                         // end rotations relative to the chord
    double axial, shear, torque_i, torque_j, energy; // expected N, V, M_i, M_j, U
};

TEST(BeamClosedForm, MatchesModelSection3) {
    const double E = 2.0, S = 3.0, I = 0.5, L0 = 1.5;
    const double ka = E * S / L0, kb = 2.0 * E * I / L0; // 4, 4/3
    const double th = 0.01, dl = 0.003;
    const std::vector<ClosedForm> table = {
        // pure stretch: N = E S ΔL/L0, U = ½ (E S/L0) ΔL²
        {"stretch", 0.0, dl, 0.0, 0.0, 0.0, ka * dl, 0.0, 0.0, 0.0, 0.5 * ka * dl * dl},
        {"compression", 0.7, -dl, 0.0, 0.0, 0.0, -ka * dl, 0.0, 0.0, 0.0, 0.5 * ka * dl * dl},
        // pure end rotation θ_i: M_i = −(2EI/L0)(2θ_i), M_j = −(2EI/L0)θ_i, V = 6EIθ_i/L0²
        {"end rotation i", 0.0, 0.0, 0.0, th, 0.0, 0.0, 6.0 * E * I * th / (L0 * L0),
         -kb * 2.0 * th, -kb * th, kb * th * th},
        {"end rotation j", -2.0, 0.0, 0.0, 0.0, th, 0.0, 6.0 * E * I * th / (L0 * L0), -kb * th,
         -kb * 2.0 * th, kb * th * th},
        // antisymmetric bending θ_j = −θ_i: no shear, equal and opposite torques
        {"antisymmetric", 1.0, 0.0, 0.0, th, -th, 0.0, 0.0, -kb * th, kb * th, kb * th * th},
        // chord rotation β with disks held: θ_i = θ_j = −β, U = (2EI/L0)·3β²
        {"chord rotation", 2.5, 0.0, th, -th, -th, 0.0, -12.0 * E * I * th / (L0 * L0),
         3.0 * kb * th, 3.0 * kb * th, 3.0 * kb * th * th},
        // everything at once: U = ½ ka ΔL² + kb (θi² + θiθj + θj²)
        {"combined", -0.4, dl, 0.2, 2.0 * th, -0.5 * th, ka * dl,
         6.0 * E * I * 1.5 * th / (L0 * L0), -kb * 3.5 * th, -kb * th,
         0.5 * ka * dl * dl + kb * (4.0 - 1.0 + 0.25) * th * th},
    };
    const BeamSection section{E, S, I};
    const cdem::BeamStiffness made = cdem::beam_stiffness(section, L0);
    EXPECT_EQ(made.axial, ka);
    EXPECT_EQ(made.bending, kb);
    for (const auto& t : table) {
        SCOPED_TRACE(t.name);
        const BeamRest rest{L0, std::cos(t.alpha0), std::sin(t.alpha0), 0.3, -0.2};
        const Case c = make_case(rest, section, 1.0, 2.0, t.stretch / L0, t.chord_rotation,
                                 t.theta_i, t.theta_j);
        const BeamResponse r = respond(c.q, rest, section);
        const double tol = 1e-12;
        EXPECT_NEAR(r.theta_i, t.theta_i, tol);
        EXPECT_NEAR(r.theta_j, t.theta_j, tol);
        EXPECT_NEAR(r.axial, t.axial, tol);
        EXPECT_NEAR(r.shear, t.shear, tol);
        EXPECT_NEAR(r.torque_i, t.torque_i, tol);
        EXPECT_NEAR(r.torque_j, t.torque_j, tol);
        EXPECT_NEAR(r.energy, t.energy, 1e-12 * t.energy);
        // F_i = N t̂ − V (L0/L) n̂ with t̂ the current chord (MODEL.md §3 and beam.hpp).
        const double alpha = t.alpha0 + t.chord_rotation, length = L0 + t.stretch;
        const double tx = std::cos(alpha), ty = std::sin(alpha), nx = -ty, ny = tx;
        const double transverse = t.shear * L0 / length;
        EXPECT_NEAR(r.fx, t.axial * tx - transverse * nx, tol);
        EXPECT_NEAR(r.fy, t.axial * ty - transverse * ny, tol);
    }
}

// A unit stretch of a real section: N = E S ΔL/L0 in SI units, force along the chord, pulling i
// towards j when in tension.
TEST(BeamClosedForm, TensionPullsTheDisksTogether) {
    const BeamSection s = section_of(370e9, 0.8, 1e-3);
    const BeamRest rest{2e-3, 0.6, 0.8, 0.0, 0.0};
    const double dl = 1e-6;
    const BeamResponse r = cdem::beam_response(0.6 * (2e-3 + dl), 0.8 * (2e-3 + dl), 0.0, 0.0, rest,
                                               cdem::beam_stiffness(s, rest.length));
    const double n = 370e9 * s.area * dl / 2e-3;
    EXPECT_NEAR(r.axial, n, 1e-9 * n);
    EXPECT_NEAR(r.fx, 0.6 * n, 1e-9 * n); // on i, towards j
    EXPECT_NEAR(r.fy, 0.8 * n, 1e-9 * n);
    EXPECT_NEAR(r.torque_i, 0.0, 1e-12 * n * 2e-3);
    EXPECT_NEAR(r.torque_j, 0.0, 1e-12 * n * 2e-3);
}

// wrap_angle maps into (−π, π]: π stays, −π goes to π, and the range needed by the beam is exact.
TEST(BeamWrap, MapsIntoHalfOpenInterval) {
    EXPECT_EQ(cdem::wrap_angle(pi), pi);
    EXPECT_EQ(cdem::wrap_angle(-pi), pi);
    EXPECT_EQ(cdem::wrap_angle(0.0), 0.0);
    EXPECT_NEAR(cdem::wrap_angle(1.5 * pi), -0.5 * pi, 1e-15);
    EXPECT_NEAR(cdem::wrap_angle(-1.5 * pi), 0.5 * pi, 1e-15);
    EXPECT_NEAR(cdem::wrap_angle(2.5 * pi), 0.5 * pi, 1e-15);
    EXPECT_NEAR(cdem::wrap_angle(-2.5 * pi), -0.5 * pi, 1e-15);
    Random rng(cdem::test::test_seed(20240620));
    for (int n = 0; n < 10000; ++n) {
        const double a = rng.uniform(-3.0 * pi, 3.0 * pi);
        const double w = cdem::wrap_angle(a);
        ASSERT_GT(w, -pi);
        ASSERT_LE(w, pi);
        ASSERT_NEAR(std::remainder(w - a, 2.0 * pi), 0.0, 1e-14) << a;
    }
}

// Disk rotations are stored unwrapped: a fragment spinning for many turns must still see a rigid
// rotation as no strain (this failed for |φ − φ0| > 5π before wrap_angle handled any magnitude).
TEST(BeamWrap, RigidRotationByManyTurnsGivesNoStrain) {
    for (const double turns : {2.6, 3.0, 7.25, -4.4, 100.1, -1000.3}) {
        const double a = turns * 2.0 * pi + 0.3;
        const BeamResponse r =
            cdem::beam_response(std::cos(a), std::sin(a), a, a, {1, 1, 0, 0, 0}, {1, 0.2});
        EXPECT_NEAR(r.theta_i, 0.0, 1e-9) << turns;
        EXPECT_NEAR(r.theta_j, 0.0, 1e-9) << turns;
        EXPECT_NEAR(r.energy, 0.0, 1e-15) << turns;
        EXPECT_NEAR(r.torque_i, 0.0, 1e-9) << turns;
    }
    Random rng(cdem::test::test_seed(20261212));
    for (int n = 0; n < 10000; ++n) {
        const double a = rng.uniform(-1e4, 1e4);
        const double w = cdem::wrap_angle(a);
        ASSERT_GT(w, -pi) << a;
        ASSERT_LE(w, pi) << a;
        ASSERT_NEAR(std::remainder(w - a, 2.0 * pi), 0.0, 1e-11) << a;
    }
}

// The chord rotation's fast path (a series of asin for small rotations) agrees with std::atan2 to
// a few ulp on both sides of its threshold, and the fallback covers every other direction.
TEST(BeamChordAngle, AgreesWithAtan2EverywhereAndAcrossTheFastPathThreshold) {
    Random rng(cdem::test::test_seed(64));
    double worst = 0.0;
    auto check = [&](double angle) {
        const double c = std::sin(angle), d = std::cos(angle);
        const double fast = cdem::chord_angle(c, d), reference = std::atan2(c, d);
        const double error = std::abs(fast - reference) / std::max(std::abs(reference), 1e-300);
        worst = std::max(worst, error);
        ASSERT_LE(error, 4e-16) << "angle " << angle;
    };
    const double threshold = std::asin(1.0 / 64.0);
    for (int n = 0; n < 20000; ++n) {
        check(rng.uniform(-2.0 * threshold, 2.0 * threshold));
        check(rng.uniform(-pi, pi));
        check(rng.uniform(-1e-6, 1e-6));
    }
    for (const double a : {0.0, 1e-300, -1e-300, threshold, -threshold,
                           std::nextafter(threshold, 1.0), 0.5 * pi, pi, -0.5 * pi})
        check(a);
    std::cout << "largest relative difference from atan2: " << worst << "\n";
}

// ---------------------------------------------------------------------------------------------
// beam_block (core/beam_lanes.hpp): bond_response two bonds per register, bit for bit

// A bonded lattice moved away from its rest state in every way the lanes must hand back to
// bond_response, beside the small strains they take themselves: disks turned by several turns
// (wrap_angle moves φ − φ0), pairs whose chord turned beyond the series' 1/64 (atan2), end
// rotations near ±π, a disk at NaN, broken bonds.
struct Store {
    cdem::Particles p;
    cdem::Bonds b;
};
Store perturbed_lattice(Random& rng) {
    Store s;
    s.p = cdem::triangular_lattice({12, 9, 1e-3, 2500.0, 1e-3});
    cdem::add_beams(s.p, cdem::close_pairs(s.p, 1e-9), {370e9, 0.8}, s.b);
    for (std::size_t k = 0; k < s.p.size(); ++k) {
        const double r = s.p.radius[k];
        double shift = 1e-4, turn = 1e-4; // most disks: small strains, the lanes' own case
        if (k % 7 == 3)
            shift = 0.3; // chords turn by up to ~0.3 rad: chord_angle's atan2 branch
        if (k % 11 == 5)
            turn = 10.0; // several turns: wrap_angle moves its argument
        s.p.x[k] += rng.uniform(-shift, shift) * r;
        s.p.y[k] += rng.uniform(-shift, shift) * r;
        s.p.phi[k] += rng.uniform(-turn, turn);
    }
    s.p.phi[17] = s.p.phi[17] + pi - 1e-9; // end rotations next to the cut at ±π
    s.p.phi[40] = s.p.phi[40] - pi + 1e-9;
    s.p.x[60] = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t k = 0; k < s.b.size(); k += 13)
        s.b.state[k] = cdem::BondState::broken;
    return s;
}

bool same_bits(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

#if defined(CDEM_LANES_AVX2)
// beam_block with four lanes belongs in AVX2 code, as in core/step.cpp.
[[gnu::target("avx2"), gnu::flatten]] void
four_lane_block(const cdem::Bonds& b, const cdem::Particles& p, std::size_t first, bool energy,
                cdem::BeamBlockOf<cdem::lanes::f64x4>& out) {
    if (energy)
        cdem::beam_block<true>(b, p, first, out);
    else
        cdem::beam_block<false>(b, p, first, out);
}
#endif

// Every start, aligned or not, so that each bond sits in every lane; with and without the energy.
template <class Block, class Evaluate>
void expect_bond_response(const Store& s, Evaluate evaluate, const char* what) {
    const std::size_t n = s.b.size(), w = Block::size;
    ASSERT_GT(n, 4 * w);
    std::size_t compared = 0, atan2_path = 0, wrapped = 0;
    for (std::size_t first = 0; first + w <= n; ++first) {
        Block with_energy, without;
        evaluate(first, true, with_energy);
        evaluate(first, false, without);
        for (std::size_t q = 0; q < w; ++q) {
            const std::size_t k = first + q;
            if (s.b.state[k] != cdem::BondState::intact)
                continue;
            const cdem::BeamResponse r = cdem::bond_response(s.b, s.p, k);
            for (const Block* out : {&with_energy, &without}) {
                ASSERT_TRUE(same_bits(out->fx[q], r.fx))
                    << what << ", bond " << k << ": " << out->fx[q] << " vs " << r.fx;
                ASSERT_TRUE(same_bits(out->fy[q], r.fy)) << what << ", bond " << k;
                ASSERT_TRUE(same_bits(out->torque_i[q], r.torque_i)) << what << ", bond " << k;
                ASSERT_TRUE(same_bits(out->torque_j[q], r.torque_j)) << what << ", bond " << k;
            }
            ASSERT_TRUE(same_bits(with_energy.energy[q], r.energy)) << what << ", bond " << k;
            ++compared;
            if (q == 0) { // classify each bond once
                const std::int32_t i = s.b.i[k], j = s.b.j[k];
                const double dx = s.p.x[j] - s.p.x[i], dy = s.p.y[j] - s.p.y[i];
                const double l = std::hypot(dx, dy);
                const double cross = (s.b.dir0_x[k] * dy - s.b.dir0_y[k] * dx) / l;
                atan2_path += std::abs(cross) > 1.0 / 64.0;
                wrapped += std::abs(s.p.phi[i] - s.b.phi_i0[k]) > pi ||
                           std::abs(s.p.phi[j] - s.b.phi_j0[k]) > pi;
            }
        }
    }
    std::cout << what << ": " << compared << " lanes compared; bonds on the atan2 path "
              << atan2_path << ", with a wrapped rotation " << wrapped << "\n";
    EXPECT_GT(atan2_path, 10u);
    EXPECT_GT(wrapped, 10u);
}

TEST(BeamBlock, TwoLanesAreBondResponseBitForBitOnEveryIntactBond) {
    Random rng(cdem::test::test_seed(20250601));
    const Store s = perturbed_lattice(rng);
    expect_bond_response<cdem::BeamBlock>(
        s,
        [&](std::size_t first, bool energy, cdem::BeamBlock& out) {
            if (energy)
                cdem::beam_block<true>(s.b, s.p, first, out);
            else
                cdem::beam_block<false>(s.b, s.p, first, out);
        },
        "two lanes");
}

TEST(BeamBlock, FourLanesAreBondResponseBitForBitOnEveryIntactBond) {
#if defined(CDEM_LANES_AVX2)
    if (!cdem::lanes::avx2_available())
        GTEST_SKIP() << "this CPU has no AVX2";
    Random rng(cdem::test::test_seed(20250601));
    const Store s = perturbed_lattice(rng);
    using Block = cdem::BeamBlockOf<cdem::lanes::f64x4>;
    expect_bond_response<Block>(
        s,
        [&](std::size_t first, bool energy, Block& out) {
            four_lane_block(s.b, s.p, first, energy, out);
        },
        "four lanes");
#else
    GTEST_SKIP() << "no four-lane path in this build";
#endif
}

} // namespace
