// The statistics of a study (studies/analysis.hpp) on study data built here: which realisations
// count, the cells compared, the nested design, the outcome counts, determinism and
// independence from the order of the cells, the JSON. The estimators themselves are
// tests/test_stats.cpp's (against SciPy); the whole path from a study file through `cdem
// stats` is tests/check_stats.py's.
#include "studies/analysis.hpp"

#include "io/study_reader.hpp"
#include "stats/descriptive.hpp"
#include "stats/proportions.hpp"
#include "stats/variance.hpp"
#include "test_seed.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

using namespace cdem;
using study::analyse;
using study::AnalysisOptions;

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

// A cell with `rows` realisations: peak and initiation loads drawn around `load` (seeded),
// statuses cycling through `statuses`, first mechanisms through `mechanisms`, one failed disk
// per realisation at a known place, a straight load–displacement curve per realisation.
io::StudyCellData cell(const std::string& case_name, const std::string& variant, std::size_t rows,
                       double load, std::uint64_t seed,
                       const std::vector<std::string>& statuses = {"failed"},
                       const std::vector<std::string>& mechanisms = {"matrix_failure"}) {
    io::StudyCellData c;
    c.case_name = case_name;
    c.variant = variant;
    c.realisations = rows;
    c.box_width = c.box_height = 1e-3;
    c.column_order = {"realisation",     "packing_seed",
                      "fibre_seed",      "status",
                      "first_mechanism", "peak_load",
                      "initiation_load", "initiation_stress",
                      "peak_stress",     "main_crack_orientation"};
    boost::random::mt19937_64 rng(seed);
    boost::random::normal_distribution<double> noise(0.0, 0.1 * load);
    c.curves.offsets = {0};
    c.failed.offsets = {0};
    c.main_crack.offsets.assign(rows + 1, 0);
    for (std::size_t r = 0; r < rows; ++r) {
        c.numbers["realisation"].push_back(static_cast<double>(r));
        c.numbers["packing_seed"].push_back(static_cast<double>(1000 + r));
        c.numbers["fibre_seed"].push_back(static_cast<double>(2000 + r));
        c.texts["status"].push_back(statuses[r % statuses.size()]);
        c.texts["first_mechanism"].push_back(mechanisms[r % mechanisms.size()]);
        const double peak = load + noise(rng);
        c.numbers["peak_load"].push_back(peak);
        c.numbers["initiation_load"].push_back(0.8 * peak);
        c.numbers["initiation_stress"].push_back(0.8 * peak / 1e-3);
        c.numbers["peak_stress"].push_back(peak / 1e-3);
        c.numbers["main_crack_orientation"].push_back(85.0 + static_cast<double>(r % 3));
        for (const double d : {0.0, 1e-6, 2e-6}) {
            c.curves.columns["displacement"].push_back(d);
            c.curves.columns["load"].push_back(peak * d / 2e-6);
        }
        c.curves.offsets.push_back(c.curves.offsets.back() + 3);
        c.failed.columns["xy"].insert(c.failed.columns["xy"].end(), {0.25e-3, 0.75e-3});
        c.failed.offsets.push_back(c.failed.offsets.back() + 1);
    }
    return c;
}

const study::QuantityStats& quantity(const study::CellStats& c, const std::string& name) {
    for (const auto& q : c.quantities)
        if (q.name == name)
            return q;
    throw std::runtime_error("no quantity " + name);
}

AnalysisOptions fast() {
    AnalysisOptions o;
    o.resamples = 400; // the intervals' values are not under test here
    return o;
}

} // namespace

// Realisations that did not run (error, time_limit, missing) are left out of every statistic;
// NaN values of those that ran are dropped and counted; bookkeeping columns are not quantities.
TEST(StudyAnalysis, CountsOnlyTheRealisationsThatRan) {
    io::StudyData d;
    d.cells.push_back(
        cell("single_fibre", "default", 8, 1e5, 1, {"failed", "error", "max_strain", "missing"}));
    d.cells[0].numbers["initiation_load"][2] = not_a_number; // ran, but no initiation
    const study::StudyStats s = analyse(d, fast());
    ASSERT_EQ(s.cells.size(), 1u);
    const study::CellStats& c = s.cells[0];
    EXPECT_EQ(c.realisations, 8u);
    EXPECT_EQ(c.ran, 4u);
    EXPECT_EQ(c.statuses.at("error"), 2);
    EXPECT_EQ(c.statuses.at("missing"), 2);
    std::vector<double> peaks;
    for (std::size_t r = 0; r < 8; ++r)
        if (r % 4 == 0 || r % 4 == 2)
            peaks.push_back(d.cells[0].numbers["peak_load"][r]);
    EXPECT_EQ(quantity(c, "peak_load").summary.n, 4u);
    EXPECT_EQ(quantity(c, "peak_load").summary.mean, stats::mean(peaks));
    EXPECT_EQ(quantity(c, "initiation_load").summary.n, 3u);
    EXPECT_EQ(quantity(c, "initiation_load").summary.dropped, 1u);
    for (const auto& q : c.quantities)
        EXPECT_TRUE(q.name != "realisation" && q.name != "packing_seed" && q.name != "fibre_seed")
            << q.name;
    // loads are fitted, angles are not
    EXPECT_TRUE(quantity(c, "peak_load").fits.has_value());
    EXPECT_FALSE(quantity(c, "main_crack_orientation").fits.has_value());
    EXPECT_EQ(c.orientation.n, 4u);
    EXPECT_EQ(c.arrays.map_realisations, 4);
    EXPECT_EQ(quantity(c, "peak_stress").convergence.size(), 3u); // compared: n = 2, 3, 4
    EXPECT_TRUE(quantity(c, "peak_load").convergence.empty());    // not compared
}

const study::ProportionStats& proportion(const study::CellStats& c, const std::string& name) {
    for (const auto& p : c.proportions)
        if (p.name == name)
            return p;
    throw std::runtime_error("no proportion " + name);
}

// The proportions: a text column equal to a value, or a numeric one at least a threshold (NaN
// left out of the count), each with its Wilson interval at the level asked for.
TEST(StudyAnalysis, ProportionsWithWilsonIntervals) {
    io::StudyData d;
    d.cells.push_back(cell("dense_array", "default", 9, 1e5, 2, {"failed"},
                           {"matrix_failure", "interface_onset", "none"}));
    d.cells[0].column_order.push_back("initiation_angle");
    d.cells[0].numbers["initiation_angle"] = {10, 50, 80, 45, not_a_number, 30, 44.9, 90, 0};
    AnalysisOptions o = fast();
    o.level = 0.9;
    const study::CellStats c = analyse(d, o).cells[0];
    EXPECT_EQ(c.outcomes.n, 9);
    EXPECT_EQ(c.outcomes.matrix_first, 3);
    EXPECT_EQ(c.outcomes.interface_first, 3);
    EXPECT_EQ(c.outcomes.none, 3);
    const study::ProportionStats& first = proportion(c, "interface_first");
    EXPECT_EQ(first.k, 3);
    EXPECT_EQ(first.n, 9);
    const stats::Interval w = stats::wilson_interval(3, 9, 0.9);
    EXPECT_EQ(first.ci.low, w.low);
    EXPECT_EQ(first.ci.high, w.high);
    EXPECT_EQ(first.realisations_needed,
              stats::proportion_realisations_needed(1.0 / 3.0, 0.1, 0.9));
    const study::ProportionStats& equator = proportion(c, "initiation_near_equator");
    EXPECT_EQ(equator.k, 4); // 50, 80, 45, 90
    EXPECT_EQ(equator.n, 8); // the NaN left out
}

// Cells are compared when they differ in the case only (arrangements) or in the variant only.
TEST(StudyAnalysis, ComparesArrangementsAndVariantsNotBoth) {
    io::StudyData d;
    d.cells.push_back(cell("dense_array", "strong", 6, 1.0e5, 3));
    d.cells.push_back(cell("dense_array", "weak", 6, 0.9e5, 4));
    d.cells.push_back(cell("dilute_array", "strong", 6, 1.2e5, 5));
    d.cells.push_back(cell("dilute_array", "weak", 6, 1.1e5, 6));
    const study::StudyStats s = analyse(d, fast());
    std::set<std::pair<std::size_t, std::size_t>> pairs;
    for (const auto& c : s.proportion_comparisons)
        pairs.emplace(c.a, c.b);
    const std::set<std::pair<std::size_t, std::size_t>> expected{{0, 1}, {0, 2}, {1, 3}, {2, 3}};
    EXPECT_EQ(pairs, expected);
    // a comparison of every compared quantity the cells have (initiation load and stress, peak
    // stress here; not the peak load)
    EXPECT_EQ(s.comparisons.size(), 3 * expected.size());
    for (const auto& c : s.comparisons) {
        ASSERT_TRUE(c.mann_whitney.has_value());
        EXPECT_EQ(c.n_a, 6u);
        EXPECT_TRUE(std::isfinite(c.cohen_d));
    }
}

// The two-factor view of a grid of cases × variants on the same packings: a variant that turns
// every realisation's first mechanism switches it (McNemar's exact p = 2/2⁶ < 0.05 with six
// discordant pairs); in a case where it does not, "in every case" fails. No grid, no view.
TEST(StudyAnalysis, TwoFactorViewSaysWhetherTheVariantSwitchesTheMechanism) {
    io::StudyData d;
    d.cells.push_back(cell("dense_array", "strong", 6, 1.0e5, 3, {"failed"}, {"matrix_failure"}));
    d.cells.push_back(cell("dense_array", "weak", 6, 0.9e5, 4, {"failed"}, {"interface_onset"}));
    d.cells.push_back(cell("dilute_array", "strong", 6, 1.2e5, 5, {"failed"}, {"matrix_failure"}));
    d.cells.push_back(cell("dilute_array", "weak", 6, 1.1e5, 6, {"failed"}, {"interface_onset"}));
    study::StudyStats s = analyse(d, fast());
    ASSERT_TRUE(s.two_factor.has_value());
    ASSERT_EQ(s.two_factor->switches.size(), 2u);
    for (const auto& m : s.two_factor->switches) {
        EXPECT_TRUE(m.switches) << m.case_name;
        const auto& q = s.proportion_comparisons[m.comparison];
        EXPECT_EQ(q.proportion, "interface_first");
        EXPECT_EQ(q.mcnemar_p, 2.0 / 64.0);
    }
    ASSERT_EQ(s.two_factor->switches_in_every_case.size(), 1u);
    EXPECT_TRUE(s.two_factor->switches_in_every_case[0].second);
    // the interaction of every compared quantity: Kruskal–Wallis over the two cases' differences
    ASSERT_FALSE(s.two_factor->interactions.empty());
    EXPECT_EQ(s.two_factor->interactions[0].kruskal.groups, 2u);
    EXPECT_EQ(s.two_factor->interactions[0].n, (std::vector<std::size_t>{6, 6}));

    d.cells[3].texts["first_mechanism"].assign(6, "matrix_failure");
    s = analyse(d, fast());
    EXPECT_FALSE(s.two_factor->switches[1].switches);
    EXPECT_FALSE(s.two_factor->switches_in_every_case[0].second);

    d.cells.pop_back(); // not a grid any more
    EXPECT_FALSE(analyse(d, fast()).two_factor.has_value());
}

// The variance decomposition appears when fibre layouts carry several packings, and then equals
// stats::nested_variance on the values grouped by layout.
TEST(StudyAnalysis, NestedDesignGetsItsVarianceShares) {
    io::StudyData d;
    d.cells.push_back(cell("dense_array", "default", 12, 1e5, 7));
    EXPECT_TRUE(analyse(d, fast()).cells[0].variance.empty()); // one layout per realisation
    std::vector<std::int64_t> group;
    for (std::size_t r = 0; r < 12; ++r) {
        d.cells[0].numbers["fibre_seed"][r] = static_cast<double>(50 + r / 3); // 4 layouts
        group.push_back(static_cast<std::int64_t>(r / 3));
    }
    const study::CellStats c = analyse(d, fast()).cells[0];
    ASSERT_TRUE(c.variance.contains("peak_stress"));
    const auto reference = stats::nested_variance(d.cells[0].numbers["peak_stress"], group);
    EXPECT_EQ(c.variance.at("peak_stress").groups, 4u);
    EXPECT_EQ(c.variance.at("peak_stress").share_between, reference.share_between);
    EXPECT_EQ(c.variance.at("peak_stress").within, reference.within);
}

// The same data and seed give the same JSON; a cell's numbers do not depend on the other cells
// (bootstrap streams by cell and quantity name).
TEST(StudyAnalysis, DeterministicAndIndependentOfTheOtherCells) {
    const std::uint64_t seed = cdem::test::test_seed(20261216);
    io::StudyData d;
    d.cells.push_back(cell("dense_array", "default", 7, 1.0e5, seed));
    d.cells.push_back(cell("dilute_array", "default", 7, 1.2e5, seed + 1));
    const std::string a = study::to_json(analyse(d, fast()));
    EXPECT_EQ(a, study::to_json(analyse(d, fast())));
    io::StudyData one;
    one.cells.push_back(d.cells[1]);
    const auto both = analyse(d, fast()), alone = analyse(one, fast());
    const auto& q2 = quantity(both.cells[1], "peak_load");
    const auto& q1 = quantity(alone.cells[0], "peak_load");
    ASSERT_TRUE(q1.mean_ci && q2.mean_ci);
    EXPECT_EQ(q1.mean_ci->low, q2.mean_ci->low);
    EXPECT_EQ(q1.mean_ci->high, q2.mean_ci->high);
    // another seed moves the intervals, not the estimates
    AnalysisOptions other = fast();
    other.seed = 2;
    const auto moved = quantity(analyse(one, other).cells[0], "peak_load");
    EXPECT_EQ(moved.summary.mean, q1.summary.mean);
    EXPECT_NE(moved.mean_ci->low, q1.mean_ci->low);
}

// Non-finite numbers are null in the JSON (a cell where nothing debonded, a fit not made).
TEST(StudyAnalysis, JsonWritesNullForWhatIsNotDefined) {
    io::StudyData d;
    d.cells.push_back(cell("single_fibre", "default", 2, 1e5, 8));
    const std::string j = study::to_json(analyse(d, fast()));
    EXPECT_EQ(j.find("nan"), std::string::npos) << j;
    EXPECT_EQ(j.find("inf"), std::string::npos) << j;
    EXPECT_NE(j.find("\"skewness\": null"), std::string::npos); // n = 2
    EXPECT_NE(j.find("\"weibull\": null"), std::string::npos);  // n < 3: no fit
    EXPECT_NE(j.find("\"variance\": null"), std::string::npos);
}
