#include "precision.hpp"

#include "io/study_reader.hpp"
#include "stats/descriptive.hpp"
#include "stats/proportions.hpp"
#include "study.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>

namespace cdem::study {

namespace {

bool ran(const std::string& status) {
    return status == "failed" || status == "max_strain";
}

// The mean's t-interval (numbers with NaN dropped first).
void numeric_precision(const PrecisionTarget& t, const std::vector<double>& column,
                       QuantityPrecision& q) {
    const std::vector<double> values = stats::drop_nan(column);
    q.n = values.size();
    if (values.empty())
        return;
    q.estimate = stats::mean(values);
    q.target = t.relative_half_width * std::abs(q.estimate);
    if (values.size() < 2)
        return;
    const auto n = static_cast<double>(values.size());
    const double critical = boost::math::quantile(
        boost::math::students_t_distribution<double>(n - 1.0), 0.5 + 0.5 * t.level);
    // the expression of stats::realisations_needed's predicate, so that the two agree on n
    q.half_width = critical * stats::standard_deviation(values) / std::sqrt(n);
    q.reached = q.half_width <= q.target;
}

// The proportion of `column` equal to `value`, Wilson's interval.
void proportion_precision(const PrecisionTarget& t, const std::vector<std::string>& column,
                          const std::string& value, QuantityPrecision& q) {
    q.n = column.size();
    q.target = t.proportion_half_width;
    if (column.empty())
        return;
    const auto k = std::count(column.begin(), column.end(), value);
    const auto n = static_cast<long long>(column.size());
    q.estimate = static_cast<double>(k) / static_cast<double>(n);
    const stats::Interval ci = stats::wilson_interval(k, n, t.level);
    q.half_width = 0.5 * (ci.high - ci.low);
    q.reached = q.half_width <= q.target;
}

} // namespace

std::vector<QuantityPrecision> precision_of(const PrecisionTarget& target,
                                            const NumberColumns& numbers,
                                            const TextColumns& texts) {
    std::vector<QuantityPrecision> out;
    for (const std::string& name : target.quantities) {
        const QuantityName parts = parse_quantity(name);
        QuantityPrecision q;
        q.name = name;
        q.proportion = parts.proportion;
        const auto number = numbers.find(parts.column);
        const auto text = texts.find(parts.column);
        if (!parts.proportion && number != numbers.end()) {
            q.found = true;
            numeric_precision(target, number->second, q);
        } else if (parts.proportion && text != texts.end()) {
            q.found = true;
            proportion_precision(target, text->second, parts.value, q);
        } else if (text != texts.end()) {
            q.problem = "a text column: name a proportion, \"" + parts.column + "=VALUE\"";
        } else if (number != numbers.end()) {
            q.problem = "a numeric column: name it alone (\"" + parts.column + "\") for its mean";
        } else {
            q.problem = "no such column";
        }
        out.push_back(std::move(q));
    }
    return out;
}

std::vector<QuantityPrecision> precision_of(const PrecisionTarget& target,
                                            const io::StudyCellData& cell) {
    const std::vector<std::string>& status = cell.texts.at("status");
    std::vector<std::size_t> rows;
    for (std::size_t r = 0; r < cell.realisations; ++r)
        if (ran(status[r]))
            rows.push_back(r);
    // every column of the table, with no values when none ran
    NumberColumns numbers;
    TextColumns texts;
    for (const auto& [name, column] : cell.numbers) {
        std::vector<double>& values = numbers[name];
        for (const std::size_t r : rows)
            values.push_back(column[r]);
    }
    for (const auto& [name, column] : cell.texts) {
        std::vector<std::string>& values = texts[name];
        for (const std::size_t r : rows)
            values.push_back(column[r]);
    }
    return precision_of(target, numbers, texts);
}

bool all_reached(const std::vector<QuantityPrecision>& precision) {
    return !precision.empty() && std::all_of(precision.begin(), precision.end(),
                                             [](const QuantityPrecision& q) { return q.reached; });
}

std::optional<PrecisionTarget> precision_target(const io::StudyData& data) {
    const std::string text = data.provenance_value("study_definition");
    if (text.empty())
        return std::nullopt;
    return read_definition(text, data.file.string() + " (/provenance study_definition)")
        .definition.precision;
}

} // namespace cdem::study
