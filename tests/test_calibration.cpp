// Calibration (core/calibration.cpp, MODEL.md §5): the affine fit, linearity in E_μ, the
// inversion reaching its targets, an unreachable target reported with the curves kept, and a
// seeded small calibration against its committed reference values
// (tests/data/calibration_small.txt; regenerate with CDEM_REGENERATE=1).
#include "config/keys.hpp"
#include "core/calibration.hpp"
#include "core/verification.hpp"
#include "test_seed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace {

cdem::RunSettings small_calibration() {
    auto s = cdem::config::defaults();
    s.specimen.kind = "packing";
    s.packing.disks = 400;
    s.loading.solver = "static";
    s.calibration.packings = 2;
    s.calibration.sweep_points = 6;
    return s;
}

TEST(Calibration, AffineFitRecoversAnAffineDisplacementField) {
    cdem::test::Random random(cdem::test::test_seed(11));
    cdem::Particles p;
    for (int k = 0; k < 200; ++k)
        p.add(random.uniform(0.0, 1.0), random.uniform(0.0, 2.0), 0.01, 1.0, 1.0);
    const double A[2][2] = {{1e-3, -2e-4}, {3e-4, -5e-4}};
    for (std::size_t k = 0; k < p.size(); ++k) {
        p.x[k] += A[0][0] * p.x0[k] + A[0][1] * p.y0[k] + 0.1;
        p.y[k] += A[1][0] * p.x0[k] + A[1][1] * p.y0[k] - 0.2;
    }
    const auto fit = cdem::affine_displacement_fit(p);
    EXPECT_NEAR(fit.xx, A[0][0], 1e-12);
    EXPECT_NEAR(fit.xy, A[0][1], 1e-12);
    EXPECT_NEAR(fit.yx, A[1][0], 1e-12);
    EXPECT_NEAR(fit.yy, A[1][1], 1e-12);
}

TEST(Calibration, SampleStatisticsUseTheUnbiasedVariance) {
    const auto s = cdem::statistic({1.0, 2.0, 4.0});
    EXPECT_DOUBLE_EQ(s.mean, 7.0 / 3.0);
    EXPECT_NEAR(s.std, std::sqrt(7.0 / 3.0), 1e-15); // Σ(x − x̄)² / (n − 1) = 14/3 / 2
    EXPECT_EQ(cdem::statistic({5.0}).std, 0.0);
}

// MODEL.md §5: for a fixed packing E_M = E_μ f(r̃) and ν_M = g(r̃), so the calibrated E_μ scales
// the macro modulus and nothing else.
TEST(Calibration, MacroModulusIsLinearInTheBeamModulus) {
    auto s = small_calibration();
    const cdem::Specimen specimen = cdem::build_specimen(s);
    auto measure = [&](double modulus) {
        cdem::Specimen sp = specimen;
        cdem::set_beams(sp.bonds, sp.particles, modulus, 0.6);
        return cdem::elastic_response(cdem::run_uniaxial_tension(s, sp));
    };
    const auto a = measure(1e14), b = measure(3e14);
    EXPECT_NEAR(b.youngs_modulus / a.youngs_modulus, 3.0, 3e-8);
    EXPECT_NEAR(b.poisson_ratio, a.poisson_ratio, 1e-8);
    EXPECT_NEAR(b.strength_factor, a.strength_factor, 1e-8 * a.strength_factor);
    EXPECT_NEAR(a.youngs_modulus_affine / a.youngs_modulus, 1.0, 0.05); // two strain measures
}

TEST(Calibration, ReachesItsTargetsOnTheCalibrationPackings) {
    auto s = small_calibration();
    const auto r = cdem::calibrate(s);
    ASSERT_TRUE(r.ok) << r.failure;
    // E_μ is set from the mean f, so the mean achieved E_M is the target up to round-off.
    EXPECT_NEAR(r.youngs_modulus.mean / s.calibration.youngs_modulus, 1.0, 1e-12);
    EXPECT_LE(std::abs(r.poisson_ratio.mean - s.calibration.poisson_ratio),
              s.calibration.poisson_tolerance);
    EXPECT_NEAR(r.tensile_strength.mean / s.calibration.tensile_strength, 1.0, 1e-12);
    EXPECT_GT(r.youngs_modulus.std, 0.0); // packing-to-packing scatter is reported, not hidden
    ASSERT_EQ(r.packings.size(), 2u);
    EXPECT_NE(r.packings[0].seed, r.packings[1].seed);
    EXPECT_EQ(r.sweep.radius_ratio.size(), 6u);
    EXPECT_EQ(r.sweep.poisson_ratio.size(), 12u); // [point, packing]
    // g falls as the beams thicken (bending stiffness grows faster than axial, MODEL.md §3)
    for (std::size_t q = 0; q + 1 < 6; ++q)
        EXPECT_GT(r.sweep.poisson_ratio[2 * q], r.sweep.poisson_ratio[2 * (q + 1)]);
}

TEST(Calibration, UnreachablePoissonRatioFailsWithTheCurvesKept) {
    auto s = small_calibration();
    s.calibration.poisson_ratio = 0.9;
    const auto r = cdem::calibrate(s);
    EXPECT_FALSE(r.ok);
    EXPECT_NE(r.failure.find("outside the swept range"), std::string::npos) << r.failure;
    EXPECT_NE(r.failure.find("calibration.radius_ratio_min"), std::string::npos) << r.failure;
    EXPECT_EQ(r.sweep.modulus_ratio.size(), 12u);
}

TEST(Calibration, ThreadCountDoesNotChangeTheResult) {
    auto s = small_calibration();
    const auto a = cdem::calibrate(s);
    // One thread against the default team: packings are independent and write their own slots.
#ifdef _OPENMP
    omp_set_num_threads(1);
#endif
    const auto b = cdem::calibrate(s);
#ifdef _OPENMP
    omp_set_num_threads(omp_get_num_procs());
#endif
    EXPECT_EQ(a.beam_modulus, b.beam_modulus);
    EXPECT_EQ(a.radius_ratio, b.radius_ratio);
    EXPECT_EQ(a.strength, b.strength);
    EXPECT_EQ(a.sweep.poisson_ratio, b.sweep.poisson_ratio);
}

// --- seeded regression ------------------------------------------------------------------------

const std::string data_file = std::string(CDEM_SOURCE_DIR) + "/tests/data/calibration_small.txt";

TEST(Calibration, SmallSeededCalibrationMatchesItsReference) {
    const auto s = small_calibration();
    const auto r = cdem::calibrate(s);
    ASSERT_TRUE(r.ok) << r.failure;
    const std::map<std::string, double> measured{
        {"beam_radius_ratio", r.radius_ratio},
        {"beam_modulus_over_target", r.beam_modulus / s.calibration.youngs_modulus},
        {"strength_over_target", r.strength / s.calibration.tensile_strength},
        {"poisson_ratio_mean", r.poisson_ratio.mean},
        {"poisson_ratio_std", r.poisson_ratio.std},
        {"youngs_modulus_std_over_target", r.youngs_modulus.std / s.calibration.youngs_modulus},
        {"tensile_strength_std_over_target",
         r.tensile_strength.std / s.calibration.tensile_strength},
    };
    constexpr double tolerance = 1e-9; // relative: same code and flags give the same bits
    if (std::getenv("CDEM_REGENERATE")) {
        std::ofstream out(data_file);
        out << "# Seeded calibration of tests/test_calibration.cpp (2 packings of 400 disks, 6 "
               "sweep points, defaults otherwise).\n# name = value; relative tolerance "
            << tolerance
            << ". Regenerate: CDEM_REGENERATE=1 build/release/tests/test_calibration\n";
        out.precision(17);
        for (const auto& [name, value] : measured)
            out << name << " = " << value << "\n";
        GTEST_SKIP() << "regenerated " << data_file;
    }
    std::ifstream in(data_file);
    ASSERT_TRUE(in) << data_file;
    std::map<std::string, double> reference;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#')
            continue;
        std::istringstream fields(line);
        std::string name, eq;
        double value;
        if (fields >> name >> eq >> value)
            reference[name] = value;
    }
    ASSERT_EQ(reference.size(), measured.size());
    for (const auto& [name, value] : measured) {
        std::cout << name << " = " << value << " (reference " << reference[name] << ")\n";
        EXPECT_NEAR(value, reference[name], tolerance * std::abs(reference[name])) << name;
    }
}

// `cdem validate calibration` at CI size: calibrate, then 5 fresh packings hit the targets.
TEST(Calibration, FreshPackingsHitTheTargets) {
    const auto results = cdem::verify_calibration(
        cdem::reduced_calibration_settings(cdem::config::defaults()), true, 5);
    ASSERT_EQ(results.size(), 2u);
    for (const auto& r : results) {
        std::cout << r.name << ": " << r.quantity << " " << r.measured << " (target " << r.reference
                  << ")\n";
        EXPECT_TRUE(r.pass) << r.name;
    }
}

} // namespace
