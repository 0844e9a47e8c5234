// The static solver (core/static_solve.cpp): its frame-element stiffness is the derivative of the
// co-rotational beam force (−∂F/∂q by finite differences), its answer is the cantilever's closed
// form, and it is the state the explicit relaxation converges to.
#include "config/keys.hpp"
#include "core/bond_force.hpp"
#include "core/bonding.hpp"
#include "core/static_solve.hpp"
#include "core/step.hpp"
#include "core/uniaxial_tension.hpp"
#include "test_seed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

namespace {

using cdem::Model;

Model two_disks(double dx, double dy, double r_i, double r_j, double radius_ratio) {
    Model m;
    m.particles.add(0.0, 0.0, r_i, 3950.0, 1.0);
    m.particles.add(dx, dy, r_j, 3950.0, 1.0);
    cdem::add_beams(m.particles, {{0, 1}}, {370e9, radius_ratio}, m.bonds);
    return m;
}

// Generalised forces (F_x, F_y, M) on disks i then j of bond 0.
std::array<double, 6> bond_forces(const Model& m) {
    const auto r = cdem::bond_response(m.bonds, m.particles, 0);
    return {r.fx, r.fy, r.torque_i, -r.fx, -r.fy, r.torque_j};
}

TEST(StaticSolve, FrameStiffnessIsMinusTheDerivativeOfTheBeamForce) {
    cdem::test::Random random(cdem::test::test_seed(20261212));
    for (int trial = 0; trial < 20; ++trial) {
        const double angle = random.uniform(-3.1, 3.1), L = random.uniform(1.5e-3, 2.5e-3);
        Model m =
            two_disks(L * std::cos(angle), L * std::sin(angle), random.uniform(0.5e-3, 1.5e-3),
                      random.uniform(0.5e-3, 1.5e-3), random.uniform(0.2, 1.5));
        const auto K = cdem::beam_tangent_stiffness(m.bonds, 0);
        const std::array<double, 2> scale{L, 1.0}; // translations and rotations
        for (int c = 0; c < 6; ++c) {
            const double h = 1e-7 * scale[c % 3 == 2 ? 1 : 0];
            auto displaced = [&](double sign) {
                Model d = m;
                auto& p = d.particles;
                double* q[6] = {&p.x[0], &p.y[0], &p.phi[0], &p.x[1], &p.y[1], &p.phi[1]};
                *q[c] += sign * h;
                return bond_forces(d);
            };
            const auto plus = displaced(1.0), minus = displaced(-1.0);
            double column_norm = 0.0;
            for (int r = 0; r < 6; ++r)
                column_norm = std::max(column_norm, std::abs(K(r, c)));
            for (int r = 0; r < 6; ++r) {
                const double derivative = -(plus[r] - minus[r]) / (2.0 * h);
                EXPECT_NEAR(K(r, c), derivative, 1e-6 * column_norm)
                    << "trial " << trial << ", row " << r << ", column " << c;
            }
        }
        EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm()); // conservative: symmetric
    }
}

TEST(StaticSolve, CantileverTipDeflectionIsTheClosedForm) {
    constexpr int disks = 11;
    constexpr double R = 1e-3, E = 370e9;
    Model m;
    for (int k = 0; k < disks; ++k)
        m.particles.add(2.0 * R * k, 0.0, R, 3950.0, 1.0);
    std::vector<cdem::Pair> pairs;
    for (int k = 0; k + 1 < disks; ++k)
        pairs.emplace_back(k, k + 1);
    cdem::add_beams(m.particles, pairs, {E, 0.5}, m.bonds);
    m.boundaries.push_back({"clamp", {0}, cdem::dof::all, {}});
    cdem::hold(m.boundaries[0], m.particles);
    const double length = 2.0 * R * (disks - 1), I = m.bonds.beam.second_moment[0];
    const double deflection = 1e-4 * length;
    const double force = deflection * 3.0 * E * I / (length * length * length);
    m.loads.push_back({disks - 1, 0.0, force, 0.0});
    // The beams' axial stiffness is 10⁴ times their bending stiffness here, so the second-order
    // shortening of the bent chords leaves axial residuals that round-off bounds near 1e-8 of the
    // tip load: the converged test is at 1e-6.
    const auto report = cdem::solve_static(m, m.boundaries[0], 1e-6, 20);
    ASSERT_TRUE(report.failure.empty()) << report.failure;
    EXPECT_TRUE(report.converged) << report.unbalanced_force_ratio;
    EXPECT_EQ(report.dofs, 3 * (disks - 1));
    // Geometric non-linearity enters at the square of the 1e-4 rotation.
    EXPECT_NEAR(m.particles.y[disks - 1], deflection, 1e-6 * deflection);
}

TEST(StaticSolve, AgreesWithTheExplicitRelaxationOfALatticeInTension) {
    auto s = cdem::config::defaults();
    s.specimen.columns = 20;
    s.specimen.rows = 12;
    s.loading.relax_tolerance = 1e-10;
    const auto dynamic = cdem::run_uniaxial_tension(s);
    ASSERT_TRUE(dynamic.relaxed);
    Model m = cdem::build_tension_model(s);
    const auto report = cdem::solve_static(m, m.boundaries[1], 1e-10, 20);
    ASSERT_TRUE(report.failure.empty()) << report.failure;
    EXPECT_TRUE(report.converged) << report.unbalanced_force_ratio;
    std::cout << "modified-Newton iterations: " << report.iterations << ", unbalanced force ratio "
              << report.unbalanced_force_ratio << "\n";
    const auto& a = m.particles;
    const auto& b = dynamic.final_state.particles;
    const double scale = s.loading.strain * dynamic.width;
    double largest = 0.0;
    for (std::size_t k = 0; k < a.size(); ++k)
        largest = std::max({largest, std::abs(a.x[k] - b.x[k]), std::abs(a.y[k] - b.y[k])});
    EXPECT_LT(largest / scale, 1e-6);
}

// The same on a random packing, whose non-affine relaxation is what makes explicit relaxation
// slow: E_M and ν_M from both solvers.
TEST(StaticSolve, AgreesWithTheExplicitRelaxationOfAPackingInTension) {
    auto s = cdem::config::defaults();
    s.specimen.kind = "packing";
    s.packing.disks = 300;
    s.loading.relax_tolerance = 1e-8;
    const cdem::Specimen specimen = cdem::build_specimen(s);
    const auto dynamic = cdem::run_uniaxial_tension(s, specimen);
    ASSERT_TRUE(dynamic.relaxed);
    s.loading.solver = "static";
    const auto direct = cdem::run_uniaxial_tension(s, specimen);
    ASSERT_TRUE(direct.relaxed);
    std::cout << "E_M dynamic " << dynamic.youngs_modulus << ", static " << direct.youngs_modulus
              << "; nu_M " << dynamic.poisson_ratio << ", " << direct.poisson_ratio << " ("
              << dynamic.final_state.step << " explicit steps, " << direct.static_iterations
              << " Newton corrections)\n";
    EXPECT_NEAR(direct.youngs_modulus / dynamic.youngs_modulus, 1.0, 1e-5);
    EXPECT_NEAR(direct.poisson_ratio, dynamic.poisson_ratio, 1e-5);
    EXPECT_LT(direct.reaction_mismatch, 1e-6);
    EXPECT_EQ(direct.final_state.step, 0);
}

TEST(StaticSolve, ReportsAMechanismInsteadOfAnAnswer) {
    Model m = two_disks(2e-3, 0.0, 1e-3, 1e-3, 1.0);
    m.particles.add(10e-3, 0.0, 1e-3, 3950.0, 1.0); // free and unbonded: a mechanism
    m.boundaries.push_back({"clamp", {0}, cdem::dof::all, {}});
    cdem::hold(m.boundaries[0], m.particles);
    m.loads.push_back({1, 0.0, 1.0, 0.0});
    const auto report = cdem::solve_static(m, m.boundaries[0], 1e-12, 20);
    EXPECT_FALSE(report.converged);
    EXPECT_FALSE(report.failure.empty());
}

} // namespace
