// A cross-check's companion cells against their parents (analysis.hpp, CrossCheckCell): the
// same packings and fibre layouts run with other settings, compared realisation by realisation.
#include "analysis.hpp"

#include "config/load.hpp"

#include <cmath>
#include <limits>

namespace cdem::study {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The paired quantities: loads and stresses as ratios (the check's relative to the reference),
// fractions and angles as differences.
struct PairedSpec {
    const char* quantity;
    bool ratio;
};
constexpr PairedSpec paired_specs[] = {
    {"initiation_stress", true},
    {"first_matrix_failure_stress", true},
    {"peak_stress", true},
    {"energy_partition", false},
    {"debonded_fraction_at_peak", false},
    {"debonded_fraction_at_end", false},
    {"main_crack_interface_fraction", false},
    {"main_crack_angle", false},
    {"initiation_angle", false},
};

bool ran(const std::string& status) {
    return status == "failed" || status == "max_strain";
}

// The rows both ran on the same seeds.
std::vector<std::size_t> common_rows(const io::StudyCellData& reference,
                                     const io::StudyCellData& check) {
    std::vector<std::size_t> rows;
    const auto &sr = reference.texts.at("status"), &sc = check.texts.at("status");
    const std::size_t n = std::min(reference.realisations, check.realisations);
    for (std::size_t r = 0; r < n; ++r)
        if (ran(sr[r]) && ran(sc[r]) &&
            reference.numbers.at("packing_seed")[r] == check.numbers.at("packing_seed")[r] &&
            reference.numbers.at("fibre_seed")[r] == check.numbers.at("fibre_seed")[r])
            rows.push_back(r);
    return rows;
}

// The mean of check / reference (ratio) or check − reference with its t-interval.
void summarise_pairs(PairedQuantity& q, double level) {
    q.mean = q.low = q.high = nan;
    std::vector<double> relation;
    for (std::size_t k = 0; k < q.reference.size(); ++k)
        relation.push_back(q.ratio ? q.check[k] / q.reference[k] : q.check[k] - q.reference[k]);
    if (relation.empty())
        return;
    q.mean = stats::mean(relation);
    const std::vector<stats::ConvergencePoint> ci = stats::running_mean_ci(relation, level);
    if (!ci.empty())
        q.low = ci.back().low, q.high = ci.back().high;
}

PairedQuantity paired_quantity(const io::StudyCellData& reference, const io::StudyCellData& check,
                               const std::vector<std::size_t>& rows, const PairedSpec& spec,
                               double level) {
    PairedQuantity q;
    q.quantity = spec.quantity;
    q.ratio = spec.ratio;
    if (reference.numbers.contains(spec.quantity) && check.numbers.contains(spec.quantity))
        for (const std::size_t r : rows) {
            const double a = reference.numbers.at(spec.quantity)[r];
            const double b = check.numbers.at(spec.quantity)[r];
            if (std::isnan(a) || std::isnan(b) || (spec.ratio && a == 0.0))
                continue;
            q.reference.push_back(a);
            q.check.push_back(b);
        }
    summarise_pairs(q, level);
    return q;
}

PairedAgreement agreement(const io::StudyCellData& reference, const io::StudyCellData& check,
                          const std::vector<std::size_t>& rows, const std::string& column,
                          double level) {
    PairedAgreement a;
    a.column = column;
    a.ci = {nan, nan};
    if (!reference.texts.contains(column) || !check.texts.contains(column))
        return a;
    for (const std::size_t r : rows) {
        ++a.n;
        a.agree += reference.texts.at(column)[r] == check.texts.at(column)[r] ? 1 : 0;
    }
    if (a.n > 0)
        a.ci = stats::wilson_interval(a.agree, a.n, level);
    return a;
}

const io::StudyCellData* parent_of(const io::StudyData& data, const io::StudyCellData& c) {
    for (const io::StudyCellData& p : data.cells)
        if (p.case_name == c.case_name && p.variant == c.cross_check_of)
            return &p;
    return nullptr;
}

void loading_of(const io::StudyCellData& c, std::string& solver, double& duration) {
    const RunSettings s = config::load_text(c.config_toml, "study cell " + c.variant, {});
    solver = s.loading.solver;
    duration = s.loading.duration;
}

} // namespace

std::vector<CrossCheckCell> cross_checks(const io::StudyData& data, double level) {
    std::vector<CrossCheckCell> out;
    for (const io::StudyCellData& c : data.cells) {
        if (c.cross_check_of.empty())
            continue;
        const io::StudyCellData* parent = parent_of(data, c);
        if (!parent)
            continue;
        CrossCheckCell x;
        x.case_name = c.case_name;
        x.variant = parent->variant;
        x.companion = c.variant;
        x.name = c.cross_check_name;
        loading_of(*parent, x.solver, x.duration);
        loading_of(c, x.companion_solver, x.companion_duration);
        const std::vector<std::size_t> rows = common_rows(*parent, c);
        x.pairs = rows.size();
        for (const PairedSpec& spec : paired_specs)
            x.quantities.push_back(paired_quantity(*parent, c, rows, spec, level));
        for (const char* column : {"first_mechanism", "main_dissipation"})
            x.agreements.push_back(agreement(*parent, c, rows, column, level));
        const auto &px = parent->numbers, &cx = c.numbers;
        if (px.contains("initiation_x") && cx.contains("initiation_x"))
            for (const std::size_t r : rows) {
                const double d = std::hypot(px.at("initiation_x")[r] - cx.at("initiation_x")[r],
                                            px.at("initiation_y")[r] - cx.at("initiation_y")[r]);
                if (!std::isnan(d))
                    x.site_distance.push_back(d);
            }
        out.push_back(std::move(x));
    }
    return out;
}

CrossCheckCell pooled_cross_check(const std::vector<CrossCheckCell>& cells, double level) {
    CrossCheckCell all;
    all.case_name = all.variant = all.companion = "all";
    if (cells.empty())
        return all;
    all.name = cells.front().name;
    all.solver = cells.front().solver, all.duration = cells.front().duration;
    all.companion_solver = cells.front().companion_solver;
    all.companion_duration = cells.front().companion_duration;
    all.quantities = cells.front().quantities;
    all.agreements = cells.front().agreements;
    for (PairedQuantity& q : all.quantities)
        q.reference.clear(), q.check.clear();
    for (PairedAgreement& a : all.agreements)
        a.agree = a.n = 0;
    for (const CrossCheckCell& x : cells) {
        all.pairs += x.pairs;
        for (std::size_t k = 0; k < x.quantities.size(); ++k) {
            const PairedQuantity& q = x.quantities[k];
            all.quantities[k].reference.insert(all.quantities[k].reference.end(),
                                               q.reference.begin(), q.reference.end());
            all.quantities[k].check.insert(all.quantities[k].check.end(), q.check.begin(),
                                           q.check.end());
        }
        for (std::size_t k = 0; k < x.agreements.size(); ++k) {
            all.agreements[k].agree += x.agreements[k].agree;
            all.agreements[k].n += x.agreements[k].n;
        }
        all.site_distance.insert(all.site_distance.end(), x.site_distance.begin(),
                                 x.site_distance.end());
    }
    for (PairedQuantity& q : all.quantities)
        summarise_pairs(q, level);
    for (PairedAgreement& a : all.agreements)
        a.ci = a.n > 0 ? stats::wilson_interval(a.agree, a.n, level) : stats::Interval{nan, nan};
    return all;
}

} // namespace cdem::study
