// What each column of a study's realisations table means, in one declarative table: its label
// and unit, how it is shown, whether it is bookkeeping or an outcome of the physics, fitted by
// the strength laws, compared between cells; and the proportions built from the table (the
// first mechanism, the main dissipation, where the crack starts on its fibre). The statistics
// (analysis.cpp) decide from it what to compute, and write it into stats.json, where the report
// (report.py) reads the labels, units and the glossary instead of guessing them from names.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace cdem::study {

struct QuantityInfo {
    const char* name;
    const char* label;        // short, for tables and axes
    const char* unit;         // of the column (SI), "" for counts
    const char* display_unit; // how it is shown
    double display_scale;     // value × display_scale is in display_unit
    bool bookkeeping;         // seeds, steps, positions, times: not statistics of the physics
    bool fitted;              // positive strength-like: Weibull, normal, log-normal fits
    bool compared;            // between cells, and followed for convergence
    const char* definition;   // the glossary's sentence
};

// A proportion of realisations: a text column equal to a value, or a numeric column at least
// a threshold (NaN values left out of the count).
struct ProportionInfo {
    const char* name;
    const char* label;
    const char* column;
    const char* equals; // the text value counted; nullptr: numeric, at_least
    double at_least;
    const char* definition;
};

const std::vector<QuantityInfo>& quantity_table();
const std::vector<ProportionInfo>& proportion_table();

// The entry of a column; nullptr for a column the table does not know (summarised as a result,
// neither fitted nor compared).
const QuantityInfo* quantity_info(const std::string& name);

} // namespace cdem::study
