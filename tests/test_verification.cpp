// The analytic verification cases of `cdem validate` (core/verification.cpp), run as tests: the
// command and the suite call the same code, so what users see verified is what CI checks.
#include "config/keys.hpp"
#include "config/load.hpp"
#include "core/verification.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace {

std::vector<cdem::VerificationResult> run_case(const std::string& name) {
    cdem::VerificationOptions options;
    for (const char* c : {"single_fibre", "plate_with_hole", "three_point_bending"})
        options.cases.emplace(c, cdem::config::load_file(std::string(CDEM_SOURCE_DIR) +
                                                         "/configs/cases/" + c + ".toml"));
    const auto cases = cdem::verification_cases(cdem::config::defaults(), options);
    const auto it =
        std::find_if(cases.begin(), cases.end(), [&](auto& c) { return c.name == name; });
    if (it == cases.end())
        throw std::runtime_error("no verification case " + name);
    return it->run();
}

TEST(Verification, CantileverTipDeflectionMatchesEulerBernoulli) {
    const auto r = run_case("cantilever").at(0);
    std::cout << "tip deflection " << r.measured << " vs F L^3/(3EI) = " << r.reference << "\n";
    EXPECT_TRUE(r.pass);
    EXPECT_LE(std::abs(r.measured - r.reference) / r.reference, 5e-3);
    EXPECT_GT(r.measured, 0.0); // deflects along the force
}

TEST(Verification, TwoDiskEnergyDoesNotDrift) {
    const auto r = run_case("two_disk_energy").at(0);
    std::cout << "relative energy drift over 1e4 steps " << r.measured << "\n";
    EXPECT_TRUE(r.pass);
    EXPECT_LT(r.measured, 1e-6);
}

// The packing targets at the defaults, on the CI-sized packing `cdem validate packing` builds.
TEST(Verification, PackingMeetsItsTargets) {
    const auto results = run_case("packing");
    ASSERT_EQ(results.size(), 4u);
    for (const auto& r : results) {
        std::cout << r.name << ": " << r.measured << " (reference " << r.reference << ", tolerance "
                  << r.tolerance << ")\n";
        EXPECT_TRUE(r.pass) << r.name;
    }
}

// The failure checks of `cdem validate` (MODEL.md §7, §8) at CI size; quasi_static_agreement
// (20 explicit runs at half the cases' rate) is left to `cdem validate`.
TEST(Verification, FailureChecksHold) {
    for (const char* name : {"ddzm_bond", "energy_balance", "fibre_competition", "bending_crack"}) {
        const auto results = run_case(name);
        ASSERT_FALSE(results.empty()) << name;
        for (const auto& r : results) {
            std::cout << r.name << ": " << r.quantity << " " << r.measured << "\n";
            EXPECT_TRUE(r.pass) << r.name;
        }
    }
}

// `cdem validate plate_hole_crack` at CI size, 6 plates of 2500 disks (a test of its own: 100 s
// under the sanitizers, beside the others); its full size is tests/test_full_size.cpp's.
TEST(Verification, PlateWithAHoleCracksAcrossTheLoad) {
    const auto results = run_case("plate_hole_crack");
    ASSERT_EQ(results.size(), 2u);
    cdem::test::expect_every_check_passes(results);
    EXPECT_GT(results[1].reference, 0.0); // the path is judged, not only reported
}

// `cdem validate cell_size`: the spread of the mesoscale stress falls as the cells grow.
TEST(Verification, CellStressSpreadFallsWithCellSize) {
    const auto results = run_case("cell_size");
    ASSERT_EQ(results.size(), 7u);
    for (const auto& r : results)
        std::cout << r.name << ": " << r.measured << "\n";
    EXPECT_TRUE(results.back().pass) << results.back().name;
}

// `cdem validate kirsch` at CI size (3 plates of 4000 disks, a ≈ 6 mean diameters).
TEST(Verification, PlateWithAHoleConcentratesAsKirsch) {
    const auto results = run_case("kirsch");
    ASSERT_EQ(results.size(), 8u);
    double grid_scatter = 0.0, particle_scatter = 0.0;
    for (const auto& r : results) {
        std::cout << r.name << ": " << r.quantity << " " << r.measured << "\n";
        EXPECT_TRUE(r.pass) << r.name;
        if (r.name == "kirsch.grid.scatter")
            grid_scatter = r.measured;
        if (r.name == "kirsch.particle.scatter")
            particle_scatter = r.measured;
    }
    // The particle scale is the noisier one (MODEL.md §6): the grid averages it.
    EXPECT_GT(particle_scatter, grid_scatter);
}

// The counts a seeded claim is held to (core/verification.hpp), against SciPy: the one-sided
// 95 % Clopper-Pearson bound scipy.stats.beta.ppf(0.05, x, m - x + 1) and the largest k with
// scipy.stats.binom.sf(k - 1, n, bound) >= 0.95 (bench/validate_rates.py prints the same).
TEST(Verification, RequiredCountsFollowTheRatesLowerBound) {
    // 20 of 20: bound 0.8609; 6 seeds reach 4 with probability 0.961, 5 with 0.80
    EXPECT_EQ(cdem::required_count({20, 20}, 6), 4);
    EXPECT_EQ(cdem::required_count({20, 20}, 10), 7);
    EXPECT_EQ(cdem::required_count({19, 20}, 10), 6); // bound 0.7839
    EXPECT_EQ(cdem::required_count({19, 20}, 8), 4);
    EXPECT_EQ(cdem::required_count({8, 20}, 6), 0); // bound 0.2171: 6 seeds show nothing
    EXPECT_EQ(cdem::required_count({8, 20}, 20), 2);
    EXPECT_EQ(cdem::required_count({0, 20}, 10), 0);
    // never more than the seeds, and more seeds never require fewer
    for (std::int64_t n = 1; n <= 40; ++n) {
        EXPECT_LE(cdem::required_count({20, 20}, n), n);
        EXPECT_LE(cdem::required_count({20, 20}, n), cdem::required_count({20, 20}, n + 1));
    }
}

TEST(Verification, EveryCaseHasAUniqueNameAndFiniteResults) {
    const auto cases = cdem::verification_cases(cdem::config::defaults());
    for (std::size_t a = 0; a < cases.size(); ++a)
        for (std::size_t b = a + 1; b < cases.size(); ++b)
            EXPECT_NE(cases[a].name, cases[b].name);
    for (const auto& c : cases) {
        if (c.name == "packing" || c.name == "calibration" || c.name == "kirsch" ||
            c.name == "cell_size" || c.name == "energy_balance" || c.name == "fibre_competition" ||
            c.name == "plate_hole_crack")
            continue; // run by their own tests; seconds each
        for (const auto& r : c.run()) {
            EXPECT_EQ(r.name.rfind(c.name, 0), 0u) << r.name << " of " << c.name;
            EXPECT_TRUE(std::isfinite(r.measured)) << r.name;
            EXPECT_GT(r.tolerance, 0.0) << r.name;
        }
    }
}

} // namespace
