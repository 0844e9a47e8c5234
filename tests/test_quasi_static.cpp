// The quasi-static event-driven solver (core/quasi_static.cpp): its linear solve against the
// static solver, the linearity the load factors rely on, the first failure load against σ_f^μ
// over the unit stress, the saw-tooth's energy, determinism, the cases it refuses and the
// bending case, and its agreement with the explicit run on a small single fibre.
#include "config/load.hpp"
#include "core/bonding.hpp"
#include "core/quasi_static.hpp"
#include "core/static_solve.hpp"
#include "tests/test_seed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <string>

namespace {

std::string source(const std::string& file) {
    return std::string(CDEM_SOURCE_DIR) + "/" + file;
}

// A 20 × 12 lattice of the default material, failure protocol, tension, quasi-static.
cdem::RunSettings lattice(double strength) {
    auto s = cdem::config::load_file(source("configs/cases/single_fibre.toml"),
                                     {"loading.solver=quasi-static"});
    s.specimen.kind = "triangular_lattice";
    s.specimen.columns = 20;
    s.specimen.rows = 12;
    s.specimen.disk_radius = 5e-6;
    s.fibres.arrangement = "none";
    s.matrix.strength = strength;
    return s;
}

// A small version of configs/cases/single_fibre.toml (tests/test_fracture.cpp's).
cdem::RunSettings single_fibre(const std::string& solver) {
    auto s = cdem::config::load_file(source("configs/cases/single_fibre.toml"),
                                     {"loading.solver=" + solver});
    s.packing.disks = 600;
    s.fibres.radius = 11.0;
    return s;
}

// The eligible matrix disks' largest σ_h in a snapshot, and that disk.
std::pair<double, std::size_t> largest_sigma_h(const cdem::FractureSnapshot& snap) {
    const auto& p = snap.particles;
    double best = -std::numeric_limits<double>::infinity();
    std::size_t at = 0;
    for (std::size_t d = 0; d < p.size(); ++d) {
        if (p.phase[d] != cdem::Phase::matrix || p.held[d] != 0)
            continue;
        const double h = cdem::hydrostatic(snap.stresses.xx[d], snap.stresses.yy[d]);
        if (h > best)
            best = h, at = d;
    }
    return {best, at};
}

} // namespace

// The linear solve is the small-strain limit of solve_static's nonlinear equilibrium: at a
// strain of 1e-7 they differ by the geometric nonlinearity, of the order of the strain.
TEST(QuasiStatic, LinearSolveAgreesWithTheStaticSolver) {
    auto s = lattice(0.0);
    s.loading.strain = 1e-7;
    const auto linear = cdem::run_quasi_static(s, cdem::build_specimen(s));
    EXPECT_EQ(linear.report.status, "max_strain");
    cdem::Model m = cdem::build_tension_model(s);
    const auto report = cdem::solve_static(m, m.boundaries[1], 1e-12, 20);
    ASSERT_TRUE(report.failure.empty()) << report.failure;
    const auto& a = linear.final_state.particles;
    const auto& b = m.particles;
    double largest = 0.0, difference = 0.0;
    for (std::size_t d = 0; d < a.size(); ++d) {
        largest = std::max({largest, std::abs(b.x[d] - b.x0[d]), std::abs(b.y[d] - b.y0[d])});
        difference = std::max({difference, std::abs(a.x[d] - b.x[d]), std::abs(a.y[d] - b.y[d])});
    }
    std::cout << "largest displacement " << largest << " m, largest difference " << difference
              << " m\n";
    EXPECT_LT(difference, 1e-5 * largest);
    EXPECT_NEAR(linear.curve.back().load, m.boundaries[1].reaction_x,
                1e-5 * std::abs(m.boundaries[1].reaction_x));
}

// σ_h is linear in the displacement field, so σ_h(λ u) = λ σ_h(u): what makes the load factor of
// the next failure explicit.
TEST(QuasiStatic, StressesScaleWithTheLoadFactor) {
    const auto s = lattice(0.0);
    cdem::Model m = cdem::build_tension_model(s);
    const cdem::NetworkStiffness net(m);
    const std::vector<double> scale(m.bonds.size(), 1.0);
    const std::vector<double> areas(m.particles.size(), 1e-10);
    Eigen::VectorXd u(static_cast<Eigen::Index>(3 * m.particles.size()));
    for (Eigen::Index k = 0; k < u.size(); ++k)
        u[k] = 1e-9 * std::sin(0.37 * static_cast<double>(k)); // any field
    const double lambda = 0.375; // a power of two apart from 3: exact in binary
    const auto one = cdem::linear_response(net, m.bonds, scale, u, areas, 1.0);
    const Eigen::VectorXd scaled = lambda * u;
    const auto two = cdem::linear_response(net, m.bonds, scale, scaled, areas, 1.0);
    for (std::size_t d = 0; d < m.particles.size(); ++d) {
        const double h1 = cdem::hydrostatic(one.stresses.xx[d], one.stresses.yy[d]);
        const double h2 = cdem::hydrostatic(two.stresses.xx[d], two.stresses.yy[d]);
        EXPECT_NEAR(h2, lambda * h1, 1e-12 * std::abs(h1) + 1e-300);
    }
    for (std::size_t k = 0; k < m.bonds.size(); ++k) {
        const double opening = cdem::linear_opening(m.bonds, k, u, 1.0);
        EXPECT_NEAR(cdem::linear_opening(m.bonds, k, scaled, 1.0), lambda * opening,
                    1e-14 * opening);
    }
}

// The first failure comes at λ* = σ_f / max σ_h,unit over the eligible disks: the load there is
// λ* times the unit load, and the disk that fails is the one of the largest unit σ_h.
TEST(QuasiStatic, FirstFailureLoadIsTheStrengthOverTheUnitStress) {
    const auto unit = cdem::run_quasi_static(lattice(0.0), cdem::build_specimen(lattice(0.0)));
    const auto& final = unit.snapshots.back();
    ASSERT_EQ(final.name, "final");
    const auto [sigma, disk] = largest_sigma_h(final);
    ASSERT_GT(sigma, 0.0);
    const double strength = 0.5 * sigma; // fails half-way through the loading
    const auto s = lattice(strength);
    const auto r = cdem::run_quasi_static(s, cdem::build_specimen(s));
    ASSERT_FALSE(r.events.empty());
    const double expected = strength / sigma * unit.curve.back().load;
    std::cout << "first failure at " << r.report.first_matrix_failure_load << " N, expected "
              << expected << " N\n";
    EXPECT_NEAR(r.report.first_matrix_failure_load, expected, 1e-9 * expected);
    EXPECT_EQ(r.events.front().id, static_cast<std::int32_t>(disk));
    EXPECT_NEAR(r.events.front().value, strength, 1e-9 * strength);
    // before it, the curve is a straight line through the origin
    const auto& first = r.curve[1];
    EXPECT_NEAR(first.load / first.displacement,
                unit.curve.back().load / unit.curve.back().displacement,
                1e-12 * first.load / first.displacement);
}

// The saw-tooth releases the envelope's G_c at any tooth count (the stretch of the envelope is
// chosen for it), its first tooth peaks at σ_c, and its peaks approach the original envelope as
// the teeth multiply.
TEST(QuasiStaticSawTooth, DissipatesTheEnvelopesEnergyAtAnyToothCount) {
    for (const auto softening : {cdem::Softening::exponential, cdem::Softening::bilinear}) {
        const cdem::InterfaceLaw law{150e6, 30.0, 1.0, softening, 0.99};
        const double k0 = 300e9 / 1e-5;
        const auto c = cdem::interface_curve(law, k0);
        double previous_gap = std::numeric_limits<double>::infinity();
        for (const int n : {5, 20, 80, 320}) {
            const auto t = cdem::saw_tooth(law, k0, n);
            EXPECT_NEAR(cdem::saw_tooth_dissipation(t, k0), law.fracture_energy,
                        1e-12 * law.fracture_energy)
                << cdem::softening_name(softening) << ", " << n << " teeth";
            EXPECT_EQ(t.jump_opening[0], c.onset);
            // Each tooth's peak traction against the original envelope at the same opening.
            double gap = 0.0;
            for (std::size_t k = 0; k < t.damage.size(); ++k) {
                if (k > 0) {
                    EXPECT_GT(t.jump_opening[k], t.jump_opening[k - 1]);
                }
                const double peak = (1.0 - t.damage[k]) * k0 * t.jump_opening[k];
                gap =
                    std::max(gap, std::abs(peak - cdem::interface_traction(c, t.jump_opening[k])));
            }
            std::cout << cdem::softening_name(softening) << ", " << n
                      << " teeth: largest gap to the envelope " << gap / law.strength
                      << " sigma_c\n";
            EXPECT_LT(gap, previous_gap);
            previous_gap = gap;
        }
        EXPECT_LT(previous_gap, 0.02 * law.strength);
    }
    EXPECT_THROW(cdem::saw_tooth({150e6, 30.0, 1.0, cdem::Softening::exponential, 0.99}, 3e16, 1),
                 std::invalid_argument);
}

// Two disks, one interface bond, pulled apart in mode I: the run books G_c S (beam units) as
// debonding when the bond breaks, and the onset load is σ_c S.
TEST(QuasiStaticSawTooth, OneInterfaceBondDissipatesFractureEnergyTimesSection) {
    auto s = lattice(0.0);
    s.loading.strain = 0.05;
    s.loading.steps = 1000; // one bond has no plane modulus, hence no transit time
    s.loading.relax_steps = 1;
    s.failure.stop_load_drop = 0.0; // on to the break
    const double r = 5e-6;
    cdem::Particles p;
    p.add(0.0, 0.0, r, s.matrix.density, s.specimen.thickness, cdem::Phase::matrix);
    p.add(2.0 * r, 0.0, r, s.fibre.density, s.specimen.thickness, cdem::Phase::fibre);
    const cdem::Box box{-r, -r, 3.0 * r, r};
    const auto specimen = cdem::specimen_from_disks(p, box, {{0, 1}}, s);
    ASSERT_EQ(specimen.bonds.family[0], cdem::BondFamily::interface);
    const auto result = cdem::run_quasi_static(s, specimen);
    const auto law = cdem::interface_law_in_beam_units(s);
    const double section = specimen.bonds.beam.area[0];
    std::cout << "debonding " << result.report.interface_energy << " J, G_c S "
              << law.fracture_energy * section << " J, status " << result.report.status << "\n";
    EXPECT_EQ(result.report.broken_interface_bonds, 1);
    EXPECT_NEAR(result.report.interface_energy, law.fracture_energy * section,
                1e-6 * law.fracture_energy * section);
    EXPECT_NEAR(result.report.first_interface_onset_load, law.strength * section,
                1e-9 * law.strength * section);
    EXPECT_LT(result.report.energy_balance_error, 1e-6);
}

TEST(QuasiStatic, SameInputsGiveTheSameBits) {
    const auto s = single_fibre("quasi-static");
    const auto a = cdem::run_quasi_static(s, cdem::build_specimen(s));
    const auto b = cdem::run_quasi_static(s, cdem::build_specimen(s));
    ASSERT_EQ(a.events.size(), b.events.size());
    for (std::size_t k = 0; k < a.events.size(); ++k) {
        EXPECT_EQ(a.events[k].id, b.events[k].id);
        EXPECT_EQ(a.events[k].load, b.events[k].load);
    }
    ASSERT_EQ(a.curve.size(), b.curve.size());
    for (std::size_t k = 0; k < a.curve.size(); ++k)
        EXPECT_EQ(a.curve[k].load, b.curve[k].load);
    EXPECT_EQ(a.final_state.particles.x, b.final_state.particles.x);
    // and it is a complete failure run
    EXPECT_EQ(a.report.status, "failed");
    EXPECT_LT(a.report.energy_balance_error, 1e-6);
    EXPECT_GT(a.report.fracture_energy, 0.0);
    ASSERT_EQ(a.snapshots.size(), 3u);
    EXPECT_EQ(a.snapshots[0].name, "before_initiation");
    EXPECT_EQ(a.snapshots[1].name, "initiation");
    EXPECT_GT(a.report.main_crack_disks, 0);
}

// failure.stop_crack_length holds for this solver too: with a stop at a main crack of 0.2
// specimen heights, the small single fibre ends failed by it, saying so, in fewer rounds than
// its load takes to drop, and up to there it is the run without the stop.
TEST(QuasiStatic, StopsOnceTheMainCrackReachesItsLength) {
    auto s = single_fibre("quasi-static");
    s.failure.stop_crack_length = 0.2;
    const auto specimen = cdem::build_specimen(s);
    const auto r = cdem::run_quasi_static(s, specimen);
    auto off = s;
    off.failure.stop_crack_length = 0.0;
    const auto o = cdem::run_quasi_static(off, specimen);
    std::cout << r.report.status << " (" << r.report.message << ") after " << r.report.steps
              << " rounds, main crack " << r.report.main_crack_length / r.height
              << " H; without the stop " << o.report.status << " (" << o.report.message
              << ") after " << o.report.steps << " rounds, main crack "
              << o.report.main_crack_length / o.height << " H\n";
    EXPECT_EQ(r.report.status, "failed");
    EXPECT_NE(r.report.message.find("failure.stop_crack_length"), std::string::npos);
    EXPECT_GE(r.report.main_crack_length, 0.2 * r.height);
    EXPECT_NE(o.report.message.find("failure.stop_load_drop"), std::string::npos);
    ASSERT_LT(r.report.steps, o.report.steps);
    ASSERT_LT(r.events.size(), o.events.size());
    for (std::size_t k = 0; k < r.events.size(); ++k) {
        EXPECT_EQ(r.events[k].id, o.events[k].id) << k;
        EXPECT_EQ(r.events[k].load, o.events[k].load) << k;
    }
}

TEST(QuasiStatic, IndentationAndElasticRunsAreRefusedWithTheReason) {
    try {
        cdem::config::load_file(source("configs/cases/indentation.toml"),
                                {"loading.solver=quasi-static"});
        FAIL() << "indentation accepted";
    } catch (const cdem::config::ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("case.kind = \"indentation\""), std::string::npos) << what;
        EXPECT_NE(what.find("moving contact"), std::string::npos) << what;
        EXPECT_NE(what.find("accepted"), std::string::npos) << what;
    }
    EXPECT_THROW(cdem::config::load_file(source("configs/demo/lattice_tension.toml"),
                                         {"loading.solver=quasi-static"}),
                 cdem::config::ConfigError);
    auto s = cdem::config::load_file(source("configs/cases/indentation.toml"));
    s.loading.solver = "quasi-static";
    s.packing.disks = 200;
    EXPECT_THROW(cdem::run_quasi_static(s, cdem::build_specimen(s)), std::invalid_argument);
}

// 3-point bending with the rollers as imposed displacements: the crack starts at the bottom
// face near mid-span (MODEL.md §8), and the energy balance closes.
TEST(QuasiStatic, BendingFailsFromTheBottomFaceAtMidSpan) {
    auto s = cdem::config::load_file(source("configs/cases/three_point_bending.toml"),
                                     {"loading.solver=quasi-static"});
    s.packing.disks = 400;
    s.test_case.displacement = 0.02;
    const auto r = cdem::run_to_failure(s, cdem::build_specimen(s));
    const auto& q = r.report;
    std::cout << "bending: status " << q.status << ", first failure " << q.first_matrix_failure_load
              << " N, peak " << q.peak_load << " N, " << q.steps << " rounds, initiation at ("
              << q.initiation_x << ", " << q.initiation_y << ")\n";
    EXPECT_EQ(q.status, "failed");
    EXPECT_LT(q.energy_balance_error, 1e-6);
    const auto b = cdem::specimen_bounds(r.final_state.particles);
    const double height = r.height;
    ASSERT_TRUE(std::isfinite(q.initiation_x));
    EXPECT_LT(std::abs(q.initiation_x - 0.5 * (b.xmin + b.xmax)), height);
    EXPECT_LT(q.initiation_y - b.ymin, 0.25 * height);
    // the supports carry the load
    EXPECT_NEAR(r.curve[1].support_load, r.curve[1].load, 1e-6 * r.curve[1].load);
}

// The explicit run sees the same first failure as the quasi-static one, up to what the explicit
// run adds: the RDEF check every failure.check_every steps, the inertia of the loading (0.3 % of
// the load at the case's 40 transit times, ARCHITECTURE.md) and the nonlinear stresses (of the
// order of the strain, 1e-3). Measured on this specimen: the quasi-static load is 1.7 % lower.
// The offset is the explicit run's loading rate: at twice loading.duration the explicit first
// failure loads of 6 such specimens come within 0.44 % of the quasi-static ones on average
// (3.9 % at the case's rate), while failure.check_every = 1 moves them by at most 0.05 %
// (ARCHITECTURE.md); 3 % holds it with room while catching a wrong load factor.
TEST(QuasiStatic, InitiationLoadAgreesWithTheExplicitRun) {
    const auto qs = cdem::run_to_failure(single_fibre("quasi-static"),
                                         cdem::build_specimen(single_fibre("quasi-static")));
    const auto ex = cdem::run_to_failure(single_fibre("dynamic"),
                                         cdem::build_specimen(single_fibre("dynamic")));
    const double a = qs.report.first_matrix_failure_load, b = ex.report.first_matrix_failure_load;
    std::cout << "first matrix failure: quasi-static " << a << " N, explicit " << b << " N ("
              << 100.0 * (a / b - 1.0) << " %); peak " << qs.report.peak_load << " against "
              << ex.report.peak_load << " N\n";
    EXPECT_NEAR(a, b, 0.03 * b);
    EXPECT_EQ(qs.report.first_mechanism, ex.report.first_mechanism);
}

// Both fill-reducing orders are permutations of the disks.
TEST(QuasiStaticSolver, FillReducingOrdersArePermutations) {
    const auto s = single_fibre("quasi-static");
    const cdem::Model m = cdem::build_tension_model(s, cdem::build_specimen(s));
    for (const auto o : {cdem::FillOrdering::amd, cdem::FillOrdering::nested_dissection}) {
        std::vector<std::int32_t> order = cdem::fill_reducing_disk_order(m, o);
        ASSERT_EQ(order.size(), m.particles.size()) << cdem::fill_ordering_name(o);
        std::sort(order.begin(), order.end());
        for (std::size_t k = 0; k < order.size(); ++k)
            ASSERT_EQ(order[k], static_cast<std::int32_t>(k)) << cdem::fill_ordering_name(o);
    }
}

// ldlt_update's Woodbury correction solves the changed matrix as a fresh factorisation does:
// bonds removed and softened round after round (and a disk's spring, as for a floating
// cluster), the same solutions to round-off.
TEST(QuasiStaticSolver, CorrectedSolvesAgreeWithAFreshFactorisation) {
    const auto s = single_fibre("quasi-static");
    const cdem::Model m = cdem::build_tension_model(s, cdem::build_specimen(s));
    const cdem::NetworkStiffness net(m, cdem::fill_reducing_disk_order(m, cdem::FillOrdering::amd));
    std::vector<double> scale(m.bonds.size(), 1.0);
    std::vector<std::uint8_t> grounded(m.particles.size(), 1);
    cdem::QuasiStaticOptions options;
    cdem::NetworkSolver updated(cdem::LinearSolver::ldlt_update, options);
    // forces on the disks, no torques (as the loading's): the solves' residual check is on the
    // loads' norm
    Eigen::VectorXd b = Eigen::VectorXd::Zero(net.free_dofs());
    for (std::size_t d = 0; d < m.particles.size(); ++d)
        for (std::size_t c = 0; c < 2; ++c)
            if (const auto f = net.index()[3 * d + c]; f >= 0)
                b[f] = std::cos(0.61 * static_cast<double>(3 * d + c));
    std::size_t bond = 7;
    for (int round = 0; round < 12; ++round) {
        if (round > 0)
            for (int c = 0; c < 3; ++c) {
                scale[bond % scale.size()] = c == 0 ? 0.0 : 0.5 * scale[bond % scale.size()];
                bond += 131;
            }
        if (round == 6)
            grounded[5] = 0;
        cdem::NetworkStiffness fresh_net = net;
        fresh_net.assemble(scale, grounded);
        cdem::NetworkSolver fresh(cdem::LinearSolver::ldlt, options);
        fresh.update(fresh_net.matrix());
        const Eigen::VectorXd expected = fresh.solve(b, b);
        cdem::NetworkStiffness& k = fresh_net;
        updated.update(k.matrix());
        const Eigen::VectorXd got = updated.solve(b, b);
        EXPECT_LT((got - expected).norm(), 1e-9 * expected.norm()) << "round " << round;
    }
    // most rounds are corrections (the cost rule may renew the factor once it pays)
    EXPECT_LE(updated.stats().factorisations, 3);
    EXPECT_GT(updated.stats().largest_correction, 0);
}

// Assembling only what changed (bonds broken, softened, stiffened again; disks leaving and
// rejoining the grounded part) gives the bits of the whole assembly, round after round.
TEST(QuasiStaticSolver, AssemblingTheChangesIsTheWholeAssemblyBitForBit) {
    cdem::test::Random rng(cdem::test::test_seed(20261222));
    const auto s = single_fibre("quasi-static");
    const cdem::Model m = cdem::build_tension_model(s, cdem::build_specimen(s));
    const cdem::NetworkStiffness pristine(
        m, cdem::fill_reducing_disk_order(m, cdem::FillOrdering::amd));
    cdem::NetworkStiffness changing = pristine;
    std::vector<double> scale(m.bonds.size(), 1.0);
    std::vector<std::uint8_t> grounded(m.particles.size(), 1);
    const auto pick = [&](std::size_t n) {
        return std::min(n - 1, static_cast<std::size_t>(rng.uniform(0.0, static_cast<double>(n))));
    };
    for (int round = 0; round < 40; ++round) {
        for (int c = 0; c < 1 + round % 5; ++c) {
            const std::size_t k = pick(scale.size());
            const int what = c % 3;
            scale[k] = what == 0 ? 0.0 : what == 1 ? rng.uniform(0.01, 1.0) : 1.0;
        }
        if (round % 7 == 3)
            grounded[pick(grounded.size())] ^= 1;
        changing.assemble(scale, grounded);
        cdem::NetworkStiffness whole = pristine; // never assembled: assembles everything
        whole.assemble(scale, grounded);
        const auto& a = changing.matrix();
        const auto& b = whole.matrix();
        ASSERT_EQ(a.nonZeros(), b.nonZeros());
        ASSERT_EQ(std::memcmp(a.valuePtr(), b.valuePtr(),
                              static_cast<std::size_t>(a.nonZeros()) * sizeof(double)),
                  0)
            << "round " << round;
    }
}

// Every strategy and order runs the same failure: the same events, loads to round-off.
TEST(QuasiStaticSolver, StrategiesAndOrdersGiveTheSameRun) {
    const auto s = single_fibre("quasi-static");
    const cdem::Specimen specimen = cdem::build_specimen(s);
    const auto reference = cdem::run_quasi_static(s, specimen);
    for (const auto solver : {cdem::LinearSolver::ldlt, cdem::LinearSolver::llt,
                              cdem::LinearSolver::stale_ldlt, cdem::LinearSolver::ldlt_update})
        for (const auto o : {cdem::FillOrdering::amd, cdem::FillOrdering::nested_dissection}) {
            cdem::QuasiStaticOptions options;
            options.solver = solver;
            options.ordering = o;
            const auto r = cdem::run_quasi_static(s, specimen, {}, options);
            const std::string what =
                std::string(cdem::linear_solver_name(solver)) + " " + cdem::fill_ordering_name(o);
            ASSERT_EQ(r.events.size(), reference.events.size()) << what;
            for (std::size_t k = 0; k < r.events.size(); ++k) {
                EXPECT_EQ(r.events[k].id, reference.events[k].id) << what;
                EXPECT_NEAR(r.events[k].load, reference.events[k].load,
                            1e-8 * std::abs(reference.events[k].load))
                    << what;
            }
            EXPECT_NEAR(r.report.peak_load, reference.report.peak_load,
                        1e-8 * reference.report.peak_load)
                << what;
        }
}
