// Failure (core/rdef.cpp, core/fracture.cpp; MODEL.md §7, §9): the RDEF selection and bond
// breaking, and whole runs to failure of a small single-fibre specimen — energy balance, event
// order, determinism, and the competition between debonding and matrix failure as the interface
// strength changes.
#include "config/load.hpp"
#include "core/bonding.hpp"
#include "core/fracture.hpp"
#include "core/rdef.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace {

// A small version of configs/cases/single_fibre.toml.
cdem::RunSettings single_fibre(double interface_strength) {
    auto s =
        cdem::config::load_file(std::string(CDEM_SOURCE_DIR) + "/configs/cases/single_fibre.toml");
    s.packing.disks = 600;
    s.fibres.radius = 11.0;
    s.interface.strength = interface_strength;
    return s;
}

TEST(Rdef, FailsOnlyEligibleMatrixDisksAboveTheStrengthInIndexOrder) {
    cdem::Particles p;
    for (int k = 0; k < 5; ++k)
        p.add(k * 2e-3, 0.0, 1e-3, 1.0, 1.0, k == 3 ? cdem::Phase::fibre : cdem::Phase::matrix);
    cdem::ParticleStresses s;
    s.xx = {5.0, 1.0, 9.0, 9.0, 7.0};
    s.yy = {5.0, 1.0, 9.0, 9.0, 7.0};
    s.xy.assign(5, 0.0);
    s.volume.assign(5, 1.0);
    const std::vector<std::uint8_t> eligible{1, 1, 1, 1, 0};
    const auto f = cdem::rdef_failures(p, s, 4.0, eligible);
    ASSERT_EQ(f.size(), 2u); // 1 is below, 3 is a fibre, 4 is not eligible
    EXPECT_EQ(f[0].disk, 0);
    EXPECT_EQ(f[1].disk, 2);
    EXPECT_EQ(f[1].sigma_h, 9.0);
    EXPECT_TRUE(cdem::rdef_failures(p, s, 0.0, eligible).empty()); // 0: never fails
}

TEST(Rdef, BreaksEveryBondOfAFailedDiskAndBooksItsEnergy) {
    cdem::Particles p;
    for (int k = 0; k < 3; ++k)
        p.add(k * 2e-3, 0.0, 1e-3, 1.0, 1.0);
    cdem::Bonds b;
    cdem::add_beams(p, {{0, 1}, {1, 2}}, {1e9, 0.5}, b);
    p.x[2] += 1e-6; // load bond 1 only
    const auto broken = cdem::break_bonds_of(b, p, {0, 0, 1});
    ASSERT_EQ(broken.size(), 1u);
    EXPECT_EQ(broken[0].bond, 1);
    EXPECT_GT(broken[0].energy, 0.0);
    EXPECT_EQ(b.state[0], cdem::BondState::intact);
    EXPECT_EQ(b.state[1], cdem::BondState::broken);
}

TEST(Fracture, SingleFibreRunClosesItsEnergyBalanceAndLogsInOrder) {
    const auto r =
        cdem::run_to_failure(single_fibre(450e6), cdem::build_specimen(single_fibre(450e6)));
    const auto& q = r.report;
    std::cout << "status " << q.status << ", peak " << q.peak_load << " N, first "
              << q.first_mechanism << ", energy balance error " << q.energy_balance_error << ", "
              << q.steps << " steps, " << r.events.size() << " events\n";
    EXPECT_EQ(q.status, "failed");
    EXPECT_LT(q.energy_balance_error, 0.05); // the 5 %
    ASSERT_FALSE(r.events.empty());
    for (std::size_t k = 1; k < r.events.size(); ++k)
        EXPECT_LE(r.events[k - 1].step, r.events[k].step);
    EXPECT_GT(q.failed_disks, 0);
    EXPECT_GT(q.fracture_energy, 0.0);
    EXPECT_LE(q.first_matrix_failure_load, q.peak_load);
    // the curve's last energies are the report's
    EXPECT_EQ(r.curve.back().fracture_energy, q.fracture_energy);
}

TEST(Fracture, SameInputsGiveTheSameRun) {
    const auto s = single_fibre(450e6);
    const auto a = cdem::run_to_failure(s, cdem::build_specimen(s));
    const auto b = cdem::run_to_failure(s, cdem::build_specimen(s));
    ASSERT_EQ(a.events.size(), b.events.size());
    for (std::size_t k = 0; k < a.events.size(); ++k) {
        EXPECT_EQ(a.events[k].id, b.events[k].id);
        EXPECT_EQ(a.events[k].step, b.events[k].step);
        EXPECT_EQ(a.events[k].load, b.events[k].load);
    }
    EXPECT_EQ(a.report.peak_load, b.report.peak_load);
    EXPECT_EQ(a.final_state.particles.x, b.final_state.particles.x);
}

// MODEL.md §7, the competition: a strong interface (1.5 sigma_t) lets the matrix fail
// first, a weak one (0.5 sigma_t) starts debonding first.
TEST(Fracture, InterfaceStrengthSwitchesTheFirstMechanism) {
    const auto strong =
        cdem::run_to_failure(single_fibre(450e6), cdem::build_specimen(single_fibre(450e6)));
    const auto weak =
        cdem::run_to_failure(single_fibre(150e6), cdem::build_specimen(single_fibre(150e6)));
    std::cout << "strong: " << strong.report.first_mechanism << " (matrix at "
              << strong.report.first_matrix_failure_load << " N, interface at "
              << strong.report.first_interface_onset_load
              << " N); weak: " << weak.report.first_mechanism << " (matrix at "
              << weak.report.first_matrix_failure_load << " N, interface at "
              << weak.report.first_interface_onset_load << " N)\n";
    EXPECT_EQ(strong.report.first_mechanism, "matrix_failure");
    EXPECT_EQ(weak.report.first_mechanism, "interface_onset");
    EXPECT_LT(weak.report.first_interface_onset_load, strong.report.first_interface_onset_load);
}

} // namespace
