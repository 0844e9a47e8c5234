// Failure (core/rdef.cpp, core/fracture.cpp; MODEL.md §7, §8, §9): the RDEF selection and bond
// breaking, and whole runs to failure of a small single-fibre specimen — energy balance, event
// order, determinism, and the competition between debonding and matrix failure as the interface
// strength changes; the tool cases: 3-point bending against beam theory and indentation.
#include "config/load.hpp"
#include "core/bonding.hpp"
#include "core/fracture.hpp"
#include "core/rdef.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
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

// A small version of configs/cases/three_point_bending.toml: 400 disks, a beam about 9 disks
// deep, loaded 4 times faster than the shipped case (40 transit times in one smooth velocity
// bump). The first failure load is then within 0.3 % of the shipped rate's (seed 1: 17428 against
// 17385 N); the peak after it is not (26.3 against 17.9 kN): crack growth lags the loading.
cdem::RunSettings bending() {
    auto s = cdem::config::load_file(std::string(CDEM_SOURCE_DIR) +
                                     "/configs/cases/three_point_bending.toml");
    s.packing.disks = 400;
    s.loading.duration = 40.0;
    s.loading.ramp_fraction = 0.5;
    s.test_case.displacement = 0.02;
    return s;
}

// A small version of configs/cases/indentation.toml.
cdem::RunSettings indentation() {
    auto s =
        cdem::config::load_file(std::string(CDEM_SOURCE_DIR) + "/configs/cases/indentation.toml");
    s.packing.disks = 400;
    return s;
}

// The bounding box of the disks' rims.
struct Box {
    double xmin, xmax, ymin, ymax;
};
Box bounds(const cdem::Particles& p) {
    const auto b = cdem::specimen_bounds(p);
    return {b.xmin, b.xmax, b.ymin, b.ymax};
}

// No disk overlaps a tool in its reference position, and each tool touches one within 1e-8 R.
void expect_tools_just_touch(const cdem::Model& m) {
    const auto& p = m.particles;
    for (const auto& t : m.contact.tools) {
        double closest = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k < p.size(); ++k)
            closest = std::min(closest,
                               std::hypot(p.x[k] - t.x0, p.y[k] - t.y0) - t.radius - p.radius[k]);
        EXPECT_GT(closest, 0.0) << t.name;
        EXPECT_LT(closest, 1e-8 * cdem::mean_radius(p)) << t.name;
    }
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

// The tool cases' setup (core/fracture.hpp): rollers at mid-length and ± S/2, just touching,
// the x of the disk under the loading roller held; a cylinder over the top centre and the base
// held; and the errors.
TEST(ToolCases, PlaceTheToolsJustTouchingAndHoldOnlyWhatContactCannot) {
    const auto s = bending();
    const cdem::Model m = cdem::build_tool_model(s, cdem::build_specimen(s));
    const Box b = bounds(m.particles);
    const double height = b.ymax - b.ymin, xc = 0.5 * (b.xmin + b.xmax);
    ASSERT_EQ(m.contact.tools.size(), 3u);
    const auto &load = m.contact.tools[0], &left = m.contact.tools[1], &right = m.contact.tools[2];
    EXPECT_EQ(load.name, "loading_roller");
    EXPECT_EQ(load.x0, xc);
    EXPECT_GT(load.y0, b.ymax);
    EXPECT_DOUBLE_EQ(left.x0, xc - 2.0 * height);
    EXPECT_DOUBLE_EQ(right.x0, xc + 2.0 * height);
    EXPECT_LT(left.y0, b.ymin);
    EXPECT_LT(right.y0, b.ymin);
    EXPECT_DOUBLE_EQ(load.radius, 0.25 * height);
    EXPECT_DOUBLE_EQ(cdem::tool_displacement(load.motion, 1e9).y, -0.02 * height);
    EXPECT_EQ(cdem::tool_displacement(left.motion, 1e9).y, 0.0);
    expect_tools_just_touch(m);
    ASSERT_EQ(m.boundaries.size(), 1u);
    ASSERT_EQ(m.boundaries[0].members.size(), 1u);
    const auto anchor = static_cast<std::size_t>(m.boundaries[0].members[0]);
    EXPECT_EQ(m.particles.held[anchor], cdem::dof::x);
    EXPECT_EQ(std::count(m.particles.held.begin(), m.particles.held.end(), std::uint8_t{0}),
              static_cast<std::ptrdiff_t>(m.particles.size()) - 1);
    EXPECT_LT(std::abs(m.particles.x[anchor] - xc), 0.1 * height); // under the loading roller

    const auto t = indentation();
    const cdem::Model block = cdem::build_tool_model(t, cdem::build_specimen(t));
    ASSERT_EQ(block.contact.tools.size(), 1u);
    EXPECT_EQ(block.contact.tools[0].name, "indenter");
    expect_tools_just_touch(block);
    ASSERT_EQ(block.boundaries.size(), 1u);
    for (auto k : block.boundaries[0].members)
        EXPECT_EQ(block.particles.held[static_cast<std::size_t>(k)], cdem::dof::x | cdem::dof::y);

    auto wide = s;
    wide.test_case.span = 5.0; // longer than the beam
    EXPECT_THROW(cdem::build_tool_model(wide, cdem::build_specimen(wide)), std::invalid_argument);
    auto unknown = s;
    unknown.test_case.kind = "torsion";
    EXPECT_THROW(cdem::run_to_failure(unknown, cdem::build_specimen(unknown)),
                 std::invalid_argument);
}

// MODEL.md §8's beam theory for the elastic response: deflection F S³/(48 E I), I = e H³/12, so
// F/u = 4 E e (H/S)³ with E the material's macro modulus and H the beam's bounding box. The
// discrete beam is softer: shear (Timoshenko: × 1/(1 + 2.9 (H/S)²) = 0.85 at S = 4H, ν = 0.22),
// the rollers' indentation into the rough faces (the travel is the roller's, not the beam's),
// and a loose surface layer. Measured slope/beam theory at 400 disks (seeds 1, 2, 3): 0.60, 0.61,
// 0.68; 0.60–0.76 at 600 disks, 0.67 at 800, 0.68–0.70 at 2000. Hence [0.5, 0.9]. Also: the
// supports carry the roller's load once the roller has stopped (quasi-static), and the balance
// W = Σ tool work closes.
TEST(ToolCases, BendingIsElasticAsBeamTheoryWithinShearAndIndentation) {
    auto s = bending();
    s.matrix.strength = 0.0; // never fails
    s.test_case.displacement = 0.005;
    const auto specimen = cdem::build_specimen(s);
    const Box b = bounds(specimen.particles);
    const double height = b.ymax - b.ymin, span = s.test_case.span * height;
    const auto r = cdem::run_to_failure(s, specimen);
    const double beam =
        4.0 * s.matrix.youngs_modulus * s.specimen.thickness * std::pow(height / span, 3);
    const auto& c = r.curve.back();
    EXPECT_EQ(r.report.status, "max_strain");
    EXPECT_DOUBLE_EQ(c.displacement, 0.005 * height);
    // slope of the second half of the loading (least squares), where the response is quasi-static
    double su = 0, sf = 0, suu = 0, suf = 0, n = 0;
    for (const auto& q : r.curve)
        if (q.displacement > 0.5 * c.displacement) {
            su += q.displacement, sf += q.load, suu += q.displacement * q.displacement;
            suf += q.displacement * q.load, n += 1;
        }
    const double slope = (n * suf - su * sf) / (n * suu - su * su);
    const auto& tools = r.final_state.contact.tools;
    const double supports = -(tools[1].reaction_y + tools[2].reaction_y);
    std::cout << "bending: slope " << slope << " N/m, beam theory " << beam << " (ratio "
              << slope / beam << "); supports " << supports << " N for " << c.load
              << " N; energy balance error " << r.report.energy_balance_error << "\n";
    EXPECT_GT(slope / beam, 0.5);
    EXPECT_LT(slope / beam, 0.9);
    EXPECT_NEAR(supports / c.load, 1.0, 0.02); // MODEL.md §4's 2 %
    EXPECT_GT(tools[1].touching, 0u);
    EXPECT_GT(tools[2].touching, 0u);
    EXPECT_LT(r.report.energy_balance_error, 1e-3);
    EXPECT_DOUBLE_EQ(c.external_work, tools[0].work + tools[1].work + tools[2].work);
    EXPECT_EQ(tools[1].work, 0.0); // fixed supports do no work
}

// The crack starts where beam theory puts the largest tension: the bottom face at mid-span.
TEST(ToolCases, BendingFailsFromTheBottomNearMidSpan) {
    const auto s = bending();
    const auto specimen = cdem::build_specimen(s);
    const Box b = bounds(specimen.particles);
    const double height = b.ymax - b.ymin, xc = 0.5 * (b.xmin + b.xmax);
    const auto r = cdem::run_to_failure(s, specimen);
    const auto& q = r.report;
    ASSERT_FALSE(r.events.empty());
    const auto& first = r.events.front();
    // beam theory's load at sigma_xx,max = sigma_t: F = 2 sigma_t e H^2 / (3 S)
    const double beam = 2.0 * 300e6 * s.specimen.thickness * height / (3.0 * s.test_case.span);
    std::cout << "bending: " << q.status << ", first matrix failure at "
              << q.first_matrix_failure_load << " N (beam theory at sigma_t = 300 MPa: " << beam
              << " N), at x - x_c = " << (first.x - xc) / height
              << " H, y - y_min = " << (first.y - b.ymin) / height << " H; peak " << q.peak_load
              << " N; energy balance error " << q.energy_balance_error << ", " << q.steps
              << " steps\n";
    EXPECT_EQ(q.status, "failed");
    EXPECT_EQ(first.kind, cdem::FailureEvent::Kind::matrix_failure);
    EXPECT_LT(std::abs(first.x - xc), height);
    EXPECT_LT(first.y - b.ymin, 0.25 * height);
    EXPECT_LT(q.energy_balance_error, 0.05);
    // RDEF's strength was calibrated on the most stressed disk of 10^4 under uniform tension; in
    // bending few disks see the largest stress, so the first one fails at a higher beam stress
    // (3.7 times beam theory's load here, 1.7 at 2000 disks, 1.5 at 10^4)
    EXPECT_GT(q.first_matrix_failure_load, beam);
    EXPECT_EQ(first.load, q.first_matrix_failure_load);
    EXPECT_GT(first.displacement, 0.0);
    // the crack grows upwards: some disk failed above mid-height
    EXPECT_TRUE(std::any_of(r.events.begin(), r.events.end(),
                            [&](const auto& e) { return e.y - b.ymin > 0.5 * height; }));
}

TEST(ToolCases, IndentationReportsAPositiveReactionAndClosesItsBalance) {
    const auto s = indentation();
    const auto r = cdem::run_to_failure(s, cdem::build_specimen(s));
    const auto& q = r.report;
    const auto& c = r.curve.back();
    const auto& base = r.final_state.boundaries[0];
    std::cout << "indentation: " << q.status << ", peak " << q.peak_load << " N, final " << c.load
              << " N (base " << base.reaction_y << " N), failed disks " << q.failed_disks
              << ", energy balance error " << q.energy_balance_error << "\n";
    EXPECT_GT(q.peak_load, 0.0);
    EXPECT_GT(c.load, 0.0);
    EXPECT_GT(c.external_work, 0.0);
    EXPECT_NEAR(base.reaction_y / c.load, 1.0, 0.02); // the base carries it, quasi-statically
    EXPECT_LT(q.energy_balance_error, 0.05);
    for (std::size_t k = 1; k < r.curve.size(); ++k)
        EXPECT_GE(r.curve[k].displacement, r.curve[k - 1].displacement);
}

// failure.stop_crack_length, 0.5 in configs/cases/indentation.toml: the indenter's load does not
// fall as cracks form (failed disks carry it by contact), so the run ends once the main crack is
// half the block's height. A block of 600 disks pushed 0.08 H (at the case's 0.04 H a block this
// small cracks less than half its height) ends failed by it, saying so, with a final main crack
// at least that long, before the end of its loading; up to there it is the same bits as the run
// without the criterion, which goes on to the end.
TEST(ToolCases, IndentationEndsFailedOnceItsMainCrackIsHalfTheHeight) {
    auto s = indentation();
    s.packing.disks = 600;
    s.test_case.displacement = 0.08;
    ASSERT_EQ(s.failure.stop_crack_length, 0.5);
    const auto specimen = cdem::build_specimen(s);
    const auto r = cdem::run_to_failure(s, specimen);
    auto off = s;
    off.failure.stop_crack_length = 0.0;
    const auto o = cdem::run_to_failure(off, specimen);
    const auto& q = r.report;
    std::cout << "indentation: " << q.status << " (" << q.message << ") after " << q.steps
              << " steps, main crack " << q.main_crack_length / r.height << " H; without it "
              << o.report.status << " after " << o.report.steps << " steps, main crack "
              << o.report.main_crack_length / o.height << " H\n";
    EXPECT_EQ(q.status, "failed");
    EXPECT_NE(q.message.find("failure.stop_crack_length"), std::string::npos) << q.message;
    EXPECT_GE(q.main_crack_length, 0.5 * r.height);
    EXPECT_EQ(o.report.status, "max_strain");
    ASSERT_LT(q.steps, o.report.steps);
    ASSERT_LE(r.curve.size(), o.curve.size());
    for (std::size_t k = 0; k < r.curve.size(); ++k) {
        EXPECT_EQ(r.curve[k].load, o.curve[k].load) << k;
        EXPECT_EQ(r.curve[k].displacement, o.curve[k].displacement) << k;
        EXPECT_EQ(r.curve[k].kinetic, o.curve[k].kinetic) << k;
    }
    ASSERT_LE(r.events.size(), o.events.size());
    for (std::size_t k = 0; k < r.events.size(); ++k)
        EXPECT_EQ(r.events[k].id, o.events[k].id) << k;
}

// Nothing fails in an elastic run (matrix strength 0: RDEF off; no interface in the block), so
// there is no crack: with a stop at a crack of 1e-9 heights it runs to the end of its loading.
TEST(ToolCases, CrackLengthStopDoesNotFireOnAnIntactElasticRun) {
    auto s = indentation();
    s.matrix.strength = 0.0;
    s.failure.stop_crack_length = 1e-9;
    const auto r = cdem::run_to_failure(s, cdem::build_specimen(s));
    std::cout << "elastic indentation: " << r.report.status << " after " << r.report.steps
              << " steps\n";
    EXPECT_EQ(r.report.status, "max_strain");
    EXPECT_EQ(r.report.message, "");
    EXPECT_TRUE(r.events.empty());
    EXPECT_DOUBLE_EQ(r.curve.back().displacement, s.test_case.displacement * r.height);
}

} // namespace
