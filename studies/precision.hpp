// The precision a study asks of each cell ([study.precision] of a study file): per named
// quantity, the half-width of its confidence interval against a target. A pure function of the
// values of the realisations that ran: the study's rounds (runner.hpp) stop a cell with it, and
// the statistics (analysis.hpp) can say with it which quantities reached their target.
//
// A quantity is a column of the realisations table, that is a /summary attribute of the records:
//   "peak_load"                         numeric: the Student-t interval of the mean,
//                                       x̄ ± t_{n−1,(1+level)/2} s/√n (s: ddof 1), NaN dropped;
//                                       reached when t s/√n ≤ relative_half_width · |x̄|, the
//                                       predicate stats::realisations_needed solves for n
//   "first_mechanism=interface_onset"   text: the proportion of realisations whose column equals
//                                       the value, with Wilson's interval
//                                       (stats::wilson_interval); reached when its half-width
//                                       (high − low)/2 ≤ proportion_half_width
// Fewer than two values (numeric) or none (proportion) never reach a target.
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cdem::io {
struct StudyCellData;
struct StudyData;
} // namespace cdem::io

namespace cdem::study {

struct PrecisionTarget {
    std::vector<std::string> quantities; // "column" or "column=value", in the file's order
    double relative_half_width = 0.05;   // numeric quantities: half-width / |mean|
    double proportion_half_width = 0.10; // proportions: the Wilson interval's half-width
    double level = 0.95;                 // of every interval
    std::int64_t round = 10;             // realisations added per round to a cell not there yet
    std::int64_t max_realisations = 0;   // the cap per cell
};

// A quantity's name taken apart: "first_mechanism=interface_onset" is the proportion of the
// text column first_mechanism equal to "interface_onset"; "peak_load" the mean of a number.
struct QuantityName {
    std::string column, value;
    bool proportion = false;
};
inline QuantityName parse_quantity(const std::string& name) {
    const auto eq = name.find('=');
    if (eq == std::string::npos)
        return {name, "", false};
    return {name.substr(0, eq), name.substr(eq + 1), true};
}

struct QuantityPrecision {
    std::string name; // as the target names it
    bool proportion = false;
    // The column is among the values given, of the quantity's kind; otherwise `problem` says
    // what is wrong ("no such column", "a text column: ...").
    bool found = false;
    std::string problem;
    std::size_t n = 0; // values used: numbers but NaN, or realisations (proportions)
    double estimate = std::numeric_limits<double>::quiet_NaN();   // the mean, or the proportion
    double half_width = std::numeric_limits<double>::quiet_NaN(); // of the interval at `level`
    // the half-width aimed at: relative_half_width · |mean|, or proportion_half_width
    double target = std::numeric_limits<double>::quiet_NaN();
    bool reached = false;
};

// The columns of the realisations that ran, by name (numbers and texts, a value per realisation,
// the realisations in the same order in every column): the caller chooses the realisations.
using NumberColumns = std::map<std::string, std::vector<double>>;
using TextColumns = std::map<std::string, std::vector<std::string>>;

// One entry per quantity of the target, in its order.
std::vector<QuantityPrecision> precision_of(const PrecisionTarget& target,
                                            const NumberColumns& numbers, const TextColumns& texts);

// The same over the realisations of a study.h5 cell that ran (status failed or max_strain).
std::vector<QuantityPrecision> precision_of(const PrecisionTarget& target,
                                            const io::StudyCellData& cell);

// Whether every quantity reached its target (false for none).
bool all_reached(const std::vector<QuantityPrecision>& precision);

// The precision target of a study file (its definition, /provenance study_definition); none when
// the study has none or the file holds no definition. Throws StudyError when the definition does
// not read.
std::optional<PrecisionTarget> precision_target(const io::StudyData& data);

} // namespace cdem::study
