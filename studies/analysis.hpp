// The statistics of a finished study (`cdem stats`, `cdem report`): from the study file
// (io/study_reader.hpp) to the distributions and comparisons across realisations, with the
// estimators of stats/. A pure function of the study data and the options: the same study and
// seed give the same numbers to the bit (bootstrap streams derived from the seed, the cell and
// the quantity, core/seeds.hpp).
//
// What is computed (issue 7; the estimators are documented in stats/'s headers):
// - per cell (case × variant), over the realisations that ran (status failed or max_strain),
//   every numeric column of the realisations table but bookkeeping (seeds, steps, times, sites):
//   the summary, the BCa bootstrap interval of the mean, the percentile interval of the median,
//   and for loads, displacements and energies the Weibull, normal and log-normal fits compared
//   by AIC with the Weibull goodness of fit (parametric bootstrap), the running mean and its
//   interval, and the realisations needed for a requested relative half-width;
// - the first mechanism (matrix failure or interface debonding first) with Wilson intervals;
// - circular statistics of the main crack's orientation (axial) and of the initiation site's
//   polar angle on its inclusion;
// - the damage-probability map and the load–displacement envelope;
// - for nested designs (several packings per fibre layout), the share of the variance from the
//   layout and from the packing;
// - comparisons of the loads between cells (Mann–Whitney, two-sample KS, Cohen's d; p-values
//   exact for small samples, as SciPy's defaults), paired by realisation for two variants of a
//   case run on the same packings (Wilcoxon signed-rank), and of the first mechanism (Fisher's
//   exact test).
#pragma once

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
    double level = 0.95;               // of every confidence interval
    std::size_t resamples = 2000;      // bootstrap resamples (intervals and goodness of fit)
    std::uint64_t seed = 1;            // of the bootstrap streams
    double relative_half_width = 0.05; // the precision realisations_needed aims at
    std::size_t map_columns = 32;      // damage-map cells across the specimen's width
    std::size_t envelope_points = 101; // displacement grid of the envelopes
};

struct QuantityStats {
    std::string name;
    stats::Summary summary;
    std::optional<stats::BootstrapCi> mean_ci, median_ci; // n ≥ 3
    // fits and goodness of fit, for positive strength-like quantities with n ≥ 3
    std::optional<stats::FitComparison> fits;
    std::optional<stats::WeibullGof> weibull_gof;
    std::size_t realisations_needed = 0;              // 0: not defined (n < 2, mean 0)
    std::vector<stats::ConvergencePoint> convergence; // for the convergence quantities
};

struct OutcomeStats {
    std::int64_t n = 0, matrix_first = 0, interface_first = 0, none = 0;
    stats::Interval matrix_ci, interface_ci; // Wilson
};

struct CellStats {
    std::string case_name, variant;
    std::size_t realisations = 0, ran = 0;
    std::map<std::string, std::int64_t> statuses;
    std::vector<QuantityStats> quantities;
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

struct OutcomeComparison {
    std::size_t a = 0, b = 0;
    std::int64_t n_a = 0, n_b = 0, interface_first_a = 0, interface_first_b = 0;
    stats::FisherExact fisher;
};

struct StudyStats {
    std::string study_name, study_hash;
    AnalysisOptions options;
    std::vector<CellStats> cells;
    std::vector<QuantityComparison> comparisons;
    std::vector<OutcomeComparison> outcome_comparisons;
};

// The quantities compared between cells and followed for convergence.
const std::vector<std::string>& compared_quantities();

// `progress(done, total)` after each cell, if given.
StudyStats analyse(const io::StudyData& data, const AnalysisOptions& options,
                   const std::function<void(std::size_t, std::size_t)>& progress = {});

// stats.json: the shape documented in the README ("cdem stats"); non-finite numbers as null.
std::string to_json(const StudyStats& s);
// The terminal tables.
std::string to_text(const StudyStats& s);
// quantities.csv, outcomes.csv, comparisons.csv, convergence.csv into `folder`; returns their
// paths.
std::vector<std::filesystem::path> write_csv_tables(const StudyStats& s,
                                                    const std::filesystem::path& folder);

} // namespace cdem::study
