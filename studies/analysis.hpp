// The statistics of a finished study (`cdem stats`, `cdem report`): from the study file
// (io/study_reader.hpp) to the distributions and comparisons across realisations, with the
// estimators of stats/. A pure function of the study data and the options: the same study and
// seed give the same numbers to the bit (bootstrap streams derived from the seed, the cell and
// the quantity, core/seeds.hpp).
//
// What is computed (the estimators are documented in stats/'s headers; what each column means,
// studies/quantities.hpp):
// - per cell (case × variant), over the realisations that ran (status failed or max_strain),
//   every numeric column but bookkeeping: the summary, the BCa bootstrap interval of the mean,
//   the percentile interval of the median, the realisations needed for a relative half-width
//   of the mean's interval, and for the strength-like quantities the Weibull, normal and
//   log-normal fits compared by AIC with the Weibull goodness of fit (parametric bootstrap); the
//   running mean and its interval of the compared quantities;
// - the proportions (the first mechanism, the main dissipation, where the crack starts) with
//   Wilson intervals and the realisations a half-width of the proportion needs;
// - circular statistics of the main crack's orientation (axial) and of the initiation site's
//   polar angle on its inclusion;
// - the damage-probability map and the load–displacement envelope (of the mean of the two
//   edges' reactions: the load and the support load);
// - for nested designs (several packings per fibre layout), the share of the variance from the
//   layout and from the packing;
// - comparisons between cells (the same variant in two cases, two variants of one case) of the
//   compared quantities (Mann–Whitney, two-sample KS, Cohen's d; p-values exact for small
//   samples, as SciPy's defaults), paired by realisation for two variants of a case run on the
//   same packings (Wilcoxon signed-rank), and of the proportions (Fisher's exact test; McNemar's
//   exact test when paired);
// - the two-factor view of a study whose cells form a grid of cases × variants (arrangement ×
//   interface): in each case, whether the variants switch the first mechanism, and whether the
//   variants' paired effect on each compared quantity differs between the cases (Kruskal–Wallis
//   on the per-realisation differences);
// - a cross-check's companion cells against their parents, realisation by realisation: the
//   ratio of the loads and stresses, the difference of the fractions and angles, the agreement
//   of the first mechanism and of the main dissipation, the distance between the initiation
//   sites; companions are left out of the comparisons and of the two-factor grid;
// - a study sized by a precision target: what each cell's rounds reached.
#pragma once

#include "io/study_file.hpp"
#include "io/study_reader.hpp"
#include "stats/bootstrap.hpp"
#include "stats/circular.hpp"
#include "stats/compare.hpp"
#include "stats/convergence.hpp"
#include "stats/descriptive.hpp"
#include "stats/envelope.hpp"
#include "stats/fits.hpp"
#include "stats/goodness.hpp"
#include "stats/interval.hpp"
#include "stats/proportions.hpp"
#include "stats/variance.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cdem::study {

struct AnalysisOptions {
    double level = 0.95;                // of every confidence interval
    std::size_t resamples = 2000;       // bootstrap resamples (intervals and goodness of fit)
    std::uint64_t seed = 1;             // of the bootstrap streams
    double relative_half_width = 0.05;  // the precision realisations_needed aims at (means)
    double proportion_half_width = 0.1; // the same for proportions (absolute)
    std::size_t map_columns = 32;       // damage-map cells across the specimen's width
    std::size_t envelope_points = 101;  // displacement grid of the envelopes
};

struct QuantityStats {
    std::string name;
    stats::Summary summary;
    std::optional<stats::BootstrapCi> mean_ci, median_ci; // n ≥ 3
    // fits and goodness of fit, for positive strength-like quantities with n ≥ 3
    std::optional<stats::FitComparison> fits;
    std::optional<stats::WeibullGof> weibull_gof;
    std::size_t realisations_needed = 0;              // 0: not defined (n < 2, mean 0)
    std::vector<stats::ConvergencePoint> convergence; // for the compared quantities
};

struct ProportionStats {
    std::string name;
    std::int64_t k = 0, n = 0;           // realisations with the event, of those with a value
    double fraction = 0.0;               // NaN when n = 0
    stats::Interval ci;                  // Wilson
    std::size_t realisations_needed = 0; // for ± proportion_half_width at this fraction
};

// The first mechanism's counts (first_mechanism column).
struct OutcomeStats {
    std::int64_t n = 0, matrix_first = 0, interface_first = 0, none = 0;
};

struct CellStats {
    std::string case_name, variant;
    std::string cross_check_of; // a cross-check's companion: its parent's variant; else empty
    std::size_t realisations = 0, ran = 0;
    std::map<std::string, std::int64_t> statuses;
    std::vector<QuantityStats> quantities;
    std::vector<ProportionStats> proportions; // studies/quantities.hpp's proportion_table order
    OutcomeStats outcomes;
    stats::CircularSummary orientation; // main_crack_orientation, period 180°
    stats::CircularSummary polar_angle; // initiation_polar_angle, period 360°
    // nested designs only: per quantity, layouts = distinct fibre seeds
    std::map<std::string, stats::VarianceComponents> variance;
    io::CellStatsArrays arrays; // damage map, envelope, convergence (written to /stats)
};

struct QuantityComparison {
    std::string quantity;
    std::size_t a = 0, b = 0; // cell indices
    std::size_t n_a = 0, n_b = 0;
    double mean_a = 0, mean_b = 0, median_a = 0, median_b = 0;
    std::optional<stats::MannWhitney> mann_whitney;
    std::optional<stats::KsTwoSample> ks;
    double cohen_d = 0.0;
    // paired cells (two variants of a case run on the same packings, paired_variants): the
    // Wilcoxon signed-rank test on the per-realisation differences a − b
    std::optional<stats::Wilcoxon> wilcoxon;
};

struct ProportionComparison {
    std::string proportion;
    std::size_t a = 0, b = 0;
    std::int64_t k_a = 0, n_a = 0, k_b = 0, n_b = 0;
    stats::FisherExact fisher;
    // paired cells: the realisations where exactly one of a, b has the event, and McNemar's p
    std::optional<std::int64_t> only_a, only_b;
    double mcnemar_p = 1.0;
};

// In one case, two variants' effect on the first mechanism.
struct MechanismSwitch {
    std::string case_name;
    std::size_t a = 0, b = 0;   // cells: the case under the two variants
    std::size_t comparison = 0; // index in StudyStats::proportion_comparisons
    bool switches = false;      // the majority first mechanism differs, p < 1 − level
};

// Does the variants' paired effect on a quantity differ between the cases?
struct Interaction {
    std::string quantity;
    std::string variant_a, variant_b;
    std::vector<std::string> cases;
    std::vector<std::size_t> n;            // pairs per case
    std::vector<double> median_difference; // of a − b, per case
    stats::KruskalWallis kruskal;          // of the differences, across the cases
};

struct TwoFactor {
    std::vector<std::string> cases, variants; // the grid
    std::vector<MechanismSwitch> switches;    // per case and pair of variants
    // per pair of variants (variant_a, variant_b): the switch holds in every case
    std::vector<std::pair<std::pair<std::string, std::string>, bool>> switches_in_every_case;
    std::vector<Interaction> interactions; // paired designs only
};

// A cross-check's companion cell against its parent, realisation by realisation (the same
// packing and fibre layout run with the companion's settings, e.g. the explicit solver at a
// slow loading rate against the quasi-static one).
struct PairedQuantity {
    std::string quantity;
    std::vector<double> reference, check; // the pairs where both have a value
    // the mean of check / reference (ratio) or of check − reference (difference) with its
    // Student-t interval (n ≥ 2)
    bool ratio = false;
    double mean = 0.0, low = 0.0, high = 0.0;
};
struct PairedAgreement {
    std::string column; // a text column: first_mechanism, main_dissipation
    std::int64_t agree = 0, n = 0;
    stats::Interval ci; // Wilson
};
struct CrossCheckCell {
    std::string case_name, variant, companion, name;
    std::string solver, companion_solver;            // loading.solver of each
    double duration = 0.0, companion_duration = 0.0; // loading.duration [transit times]
    std::size_t pairs = 0;                           // realisations both ran
    std::vector<PairedQuantity> quantities;
    std::vector<PairedAgreement> agreements;
    // distance between the two runs' initiation sites [m], per pair
    std::vector<double> site_distance;
};

// A study sized by a precision target: the target, and per cell what its rounds reached (the
// runner's record in study.h5).
struct PrecisionCell {
    std::string case_name, variant;
    std::size_t realisations = 0;
    io::CellPrecision outcome;
};
struct PrecisionSummary {
    std::vector<std::string> quantities;
    double relative_half_width = 0.0, proportion_half_width = 0.0, level = 0.0;
    std::int64_t first_round = 0, round = 0, max_realisations = 0;
    std::vector<PrecisionCell> cells;
};

struct StudyStats {
    std::string study_name, study_hash;
    AnalysisOptions options;
    std::vector<CellStats> cells;
    std::vector<QuantityComparison> comparisons;
    std::vector<ProportionComparison> proportion_comparisons;
    std::optional<TwoFactor> two_factor;
    std::vector<CrossCheckCell> cross_checks;
    std::optional<CrossCheckCell> cross_check_pooled; // every companion's pairs together
    std::optional<PrecisionSummary> precision;
};

// The cross-checks of a study, per companion cell, and all their pairs pooled (case, variant
// and companion "all").
std::vector<CrossCheckCell> cross_checks(const io::StudyData& data, double level);
CrossCheckCell pooled_cross_check(const std::vector<CrossCheckCell>& cells, double level);

// The quantities compared between cells and followed for convergence (studies/quantities.hpp).
std::vector<std::string> compared_quantities();

// `progress(done, total)` after each cell, if given.
StudyStats analyse(const io::StudyData& data, const AnalysisOptions& options,
                   const std::function<void(std::size_t, std::size_t)>& progress = {});

// stats.json: the shape documented in the README ("cdem stats"); non-finite numbers as null.
std::string to_json(const StudyStats& s);
// The terminal tables.
std::string to_text(const StudyStats& s);
// quantities.csv, proportions.csv, comparisons.csv, convergence.csv into `folder`; returns their
// paths.
std::vector<std::filesystem::path> write_csv_tables(const StudyStats& s,
                                                    const std::filesystem::path& folder);

} // namespace cdem::study
