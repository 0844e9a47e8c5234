#include "analysis.hpp"

#include "core/seeds.hpp"
#include "quantities.hpp"
#include "stats/damage_map.hpp"
#include "study.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

namespace cdem::study {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

bool ran(const std::string& status) {
    return status == "failed" || status == "max_strain";
}

// The seed of one bootstrap stream: study seed, then the cell and the quantity by name, so that
// a number does not change when other cells or quantities are added.
std::uint64_t stream_seed(std::uint64_t seed, const std::string& cell, const std::string& what) {
    return seeds::derive(seeds::derive(seed, seeds::stats_bootstrap, seeds::fnv1a(cell)), what);
}

double mean_statistic(std::span<const double> s) {
    return stats::mean(s);
}
double median_statistic(std::span<const double> s) {
    return stats::median(s);
}

QuantityStats quantity_stats(const std::string& cell, const std::string& name,
                             const std::vector<double>& values, const AnalysisOptions& o) {
    QuantityStats q;
    q.name = name;
    q.summary = stats::summarise(values);
    const std::vector<double> x = stats::drop_nan(values);
    const QuantityInfo* info = quantity_info(name);
    if (x.size() >= 3) {
        q.mean_ci =
            stats::bootstrap_ci(x, mean_statistic, o.level, o.resamples,
                                stream_seed(o.seed, cell, name + ".mean"), stats::CiMethod::bca);
        q.median_ci = stats::bootstrap_ci(x, median_statistic, o.level, o.resamples,
                                          stream_seed(o.seed, cell, name + ".median"),
                                          stats::CiMethod::percentile);
        const bool positive = std::all_of(x.begin(), x.end(), [](double v) { return v > 0.0; });
        const bool spread = q.summary.max > q.summary.min;
        if (info && info->fitted && positive && spread) {
            q.fits = stats::compare_fits(x, o.level);
            q.weibull_gof = stats::weibull_gof_bootstrap(x, o.resamples,
                                                         stream_seed(o.seed, cell, name + ".gof"));
        }
    }
    if (x.size() >= 2)
        q.realisations_needed = stats::realisations_needed(q.summary.mean, q.summary.std,
                                                           o.relative_half_width, o.level);
    return q;
}

// The rows of the realisations that ran.
std::vector<std::size_t> ran_rows(const io::StudyCellData& c) {
    std::vector<std::size_t> rows;
    const auto& status = c.texts.at("status");
    for (std::size_t r = 0; r < c.realisations; ++r)
        if (ran(status[r]))
            rows.push_back(r);
    return rows;
}

// The values of a numeric column over the realisations that ran.
std::vector<double> ran_values(const io::StudyCellData& c, const std::string& column) {
    std::vector<double> v;
    const auto it = c.numbers.find(column);
    for (const std::size_t r : ran_rows(c))
        v.push_back(it == c.numbers.end() ? nan : it->second[r]);
    return v;
}

// Whether realisation `row` has the event of proportion p: 1, 0, or −1 when it has no value.
int has_event(const io::StudyCellData& c, const ProportionInfo& p, std::size_t row) {
    if (p.equals) {
        const auto it = c.texts.find(p.column);
        if (it == c.texts.end())
            return -1;
        return it->second[row] == p.equals ? 1 : 0;
    }
    const auto it = c.numbers.find(p.column);
    if (it == c.numbers.end() || std::isnan(it->second[row]))
        return -1;
    return it->second[row] >= p.at_least ? 1 : 0;
}

ProportionStats proportion_stats(const io::StudyCellData& c, const ProportionInfo& p,
                                 const AnalysisOptions& o) {
    ProportionStats s;
    s.name = p.name;
    for (const std::size_t r : ran_rows(c)) {
        const int e = has_event(c, p, r);
        s.n += e >= 0 ? 1 : 0;
        s.k += e > 0 ? 1 : 0;
    }
    if (s.n == 0) {
        s.fraction = nan;
        s.ci = {nan, nan};
        return s;
    }
    s.fraction = static_cast<double>(s.k) / static_cast<double>(s.n);
    s.ci = stats::wilson_interval(s.k, s.n, o.level);
    s.realisations_needed =
        stats::proportion_realisations_needed(s.fraction, o.proportion_half_width, o.level);
    return s;
}

// A ragged group restricted to the realisations that ran, with its offsets renumbered.
struct RaggedSubset {
    std::vector<std::int64_t> offsets{0};
    std::map<std::string, std::vector<double>> columns;
};
RaggedSubset ran_subset(const io::StudyCellData& c, const io::RaggedColumns& g,
                        const std::vector<std::string>& names, std::size_t width) {
    RaggedSubset s;
    for (const auto& n : names)
        s.columns[n];
    for (const std::size_t r : ran_rows(c)) {
        const auto a = static_cast<std::size_t>(g.offsets[r]),
                   b = static_cast<std::size_t>(g.offsets[r + 1]);
        for (const auto& n : names) {
            const auto it = g.columns.find(n);
            if (it == g.columns.end())
                continue;
            s.columns[n].insert(s.columns[n].end(),
                                it->second.begin() + static_cast<std::ptrdiff_t>(a * width),
                                it->second.begin() + static_cast<std::ptrdiff_t>(b * width));
        }
        s.offsets.push_back(s.offsets.back() + static_cast<std::int64_t>(b - a));
    }
    return s;
}

OutcomeStats outcome_counts(const io::StudyCellData& c) {
    OutcomeStats u;
    if (!c.texts.contains("first_mechanism"))
        return u;
    const auto& first = c.texts.at("first_mechanism");
    for (const std::size_t r : ran_rows(c)) {
        ++u.n;
        if (first[r] == "matrix_failure")
            ++u.matrix_first;
        else if (first[r] == "interface_onset")
            ++u.interface_first;
        else
            ++u.none;
    }
    return u;
}

// Nested design: some fibre layouts carry several packings.
void nested_variance(const io::StudyCellData& c, CellStats& s) {
    const std::vector<double> layout = ran_values(c, "fibre_seed");
    const std::set<double> distinct(layout.begin(), layout.end());
    if (distinct.size() < 2 || distinct.size() >= layout.size())
        return;
    std::vector<std::int64_t> group;
    for (const double v : layout)
        group.push_back(
            static_cast<std::int64_t>(std::distance(distinct.begin(), distinct.find(v))));
    for (const std::string& name : compared_quantities())
        if (c.numbers.contains(name)) // NaN rows are dropped with their group ids
            s.variance[name] = stats::nested_variance(ran_values(c, name), group);
}

void damage_map(const io::StudyCellData& c, const AnalysisOptions& o, io::CellStatsArrays& a) {
    const RaggedSubset failed = ran_subset(c, c.failed, {"xy"}, 2);
    a.map_realisations = static_cast<std::int64_t>(failed.offsets.size() - 1);
    if (!(c.box_width > 0.0 && c.box_height > 0.0 && o.map_columns > 0))
        return;
    const stats::MapGrid grid = stats::map_grid(0.0, 0.0, c.box_width, c.box_height, o.map_columns);
    const auto p = stats::damage_probability(failed.columns.at("xy"), failed.offsets, grid);
    a.map_rows = grid.rows;
    a.map_columns = grid.columns;
    a.map_x0 = grid.x0;
    a.map_y0 = grid.y0;
    a.map_cell = grid.cell;
    a.damage_probability.assign(p.begin(), p.end());
}

// The envelope of the load–displacement curves, the load being the mean of the loaded edge's
// and the supports' reactions: in an explicit run the two differ by the specimen's inertia (a
// stress wave crossing it at the start), their mean is the material's response.
void envelope(const io::StudyCellData& c, const AnalysisOptions& o, io::CellStatsArrays& a) {
    const RaggedSubset curves =
        ran_subset(c, c.curves, {"displacement", "load", "support_load"}, 1);
    const auto& x = curves.columns.at("displacement");
    std::vector<double> y = curves.columns.at("load");
    const auto& support = curves.columns.at("support_load");
    if (support.size() == y.size())
        for (std::size_t k = 0; k < y.size(); ++k)
            y[k] = 0.5 * (y[k] + support[k]);
    if (x.empty() || x.size() != y.size())
        return;
    const std::vector<double> grid = stats::envelope_grid(x, o.envelope_points);
    const stats::Envelope e = stats::curve_envelope(
        x, y, curves.offsets, grid, a.envelope_low_quantile, a.envelope_high_quantile);
    a.envelope_displacement = e.x;
    a.envelope_median = e.median;
    a.envelope_low = e.low;
    a.envelope_high = e.high;
    for (const std::size_t n : e.count)
        a.envelope_count.push_back(static_cast<std::int64_t>(n));
}

CellStats cell_stats(const io::StudyCellData& c, const AnalysisOptions& o) {
    CellStats s;
    s.case_name = c.case_name;
    s.variant = c.variant;
    s.cross_check_of = c.cross_check_of;
    s.realisations = c.realisations;
    const std::string cell = c.case_name + '/' + c.variant;
    for (const std::string& st : c.texts.at("status")) {
        ++s.statuses[st];
        s.ran += ran(st) ? 1 : 0;
    }
    const std::vector<std::string> compared = compared_quantities();
    for (const std::string& name : c.column_order) {
        const QuantityInfo* info = quantity_info(name);
        if (!c.numbers.contains(name) || (info && info->bookkeeping))
            continue;
        const std::vector<double> values = ran_values(c, name);
        QuantityStats q = quantity_stats(cell, name, values, o);
        if (std::find(compared.begin(), compared.end(), name) != compared.end()) {
            q.convergence = stats::running_mean_ci(values, o.level);
            io::CellStatsArrays::Convergence k;
            k.quantity = name;
            for (const auto& p : q.convergence) {
                k.n.push_back(static_cast<std::int64_t>(p.n));
                k.mean.push_back(p.mean);
                k.low.push_back(p.low);
                k.high.push_back(p.high);
            }
            s.arrays.convergence.push_back(std::move(k));
        }
        s.quantities.push_back(std::move(q));
    }
    for (const ProportionInfo& p : proportion_table())
        s.proportions.push_back(proportion_stats(c, p, o));
    s.outcomes = outcome_counts(c);
    // crack paths: orientations are axial (a crack has no direction), polar angles around the
    // inclusion are directions
    s.orientation = stats::circular_summary(ran_values(c, "main_crack_orientation"), 180.0);
    s.polar_angle = stats::circular_summary(ran_values(c, "initiation_polar_angle"), 360.0);
    nested_variance(c, s);
    s.arrays.case_name = c.case_name;
    s.arrays.variant = c.variant;
    damage_map(c, o, s.arrays);
    envelope(c, o, s.arrays);
    return s;
}

// The rows where two variants of one case ran on the same packing and fibre layout (a study
// with paired_variants): realisation r of both, with equal seeds.
std::vector<std::size_t> paired_rows(const io::StudyCellData& a, const io::StudyCellData& b) {
    std::vector<std::size_t> rows;
    if (a.case_name != b.case_name || !a.numbers.contains("packing_seed") ||
        !b.numbers.contains("packing_seed"))
        return rows;
    const std::size_t n = std::min(a.realisations, b.realisations);
    for (std::size_t r = 0; r < n; ++r)
        if (a.numbers.at("packing_seed")[r] != b.numbers.at("packing_seed")[r] ||
            a.numbers.at("fibre_seed")[r] != b.numbers.at("fibre_seed")[r])
            return {};
    for (std::size_t r = 0; r < n; ++r)
        rows.push_back(r);
    return rows;
}

// Pairs of cells compared: the same variant in two cases (arrangements), and two variants of
// one case; in cell order. A cross-check's companions are compared with their parents only
// (cross_checks).
std::vector<std::pair<std::size_t, std::size_t>> compared_pairs(const std::vector<CellStats>& c) {
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < c.size(); ++i)
        for (std::size_t j = i + 1; j < c.size(); ++j)
            if ((c[i].variant == c[j].variant) != (c[i].case_name == c[j].case_name) &&
                c[i].cross_check_of.empty() && c[j].cross_check_of.empty())
                pairs.emplace_back(i, j);
    return pairs;
}

QuantityComparison compare_quantity(const io::StudyCellData& ca, const io::StudyCellData& cb,
                                    const std::string& name, std::size_t i, std::size_t j) {
    const std::vector<double> a = stats::drop_nan(ran_values(ca, name)),
                              b = stats::drop_nan(ran_values(cb, name));
    QuantityComparison q;
    q.quantity = name;
    q.a = i, q.b = j;
    q.n_a = a.size(), q.n_b = b.size();
    q.mean_a = a.empty() ? nan : stats::mean(a);
    q.mean_b = b.empty() ? nan : stats::mean(b);
    q.median_a = a.empty() ? nan : stats::median(a);
    q.median_b = b.empty() ? nan : stats::median(b);
    q.cohen_d = nan;
    if (a.size() >= 2 && b.size() >= 2) {
        q.mann_whitney = stats::mann_whitney(a, b);
        q.ks = stats::ks_two_sample(a, b);
        q.cohen_d = stats::cohen_d(a, b);
    }
    const std::vector<std::size_t> rows = paired_rows(ca, cb);
    if (!rows.empty()) {
        // the differences of the realisations both ran (NaN elsewhere, dropped by the test)
        std::vector<double> x, y;
        const auto &sa = ca.texts.at("status"), &sb = cb.texts.at("status");
        for (const std::size_t r : rows) {
            const bool both = ran(sa[r]) && ran(sb[r]);
            x.push_back(both ? ca.numbers.at(name)[r] : nan);
            y.push_back(both ? cb.numbers.at(name)[r] : nan);
        }
        bool pair = false;
        for (std::size_t k = 0; k < x.size(); ++k)
            pair = pair || (!std::isnan(x[k]) && !std::isnan(y[k]));
        if (pair) // all differences zero: n = 0, p = 1 (no evidence of a difference)
            q.wilcoxon = stats::wilcoxon_signed_rank(x, y);
    }
    return q;
}

ProportionComparison compare_proportion(const io::StudyCellData& ca, const io::StudyCellData& cb,
                                        const ProportionStats& pa, const ProportionStats& pb,
                                        const ProportionInfo& info, std::size_t i, std::size_t j) {
    ProportionComparison q;
    q.proportion = info.name;
    q.a = i, q.b = j;
    q.k_a = pa.k, q.n_a = pa.n, q.k_b = pb.k, q.n_b = pb.n;
    q.fisher = pa.n > 0 && pb.n > 0 ? stats::fisher_exact(pa.k, pa.n - pa.k, pb.k, pb.n - pb.k)
                                    : stats::FisherExact{nan, nan};
    const std::vector<std::size_t> rows = paired_rows(ca, cb);
    if (!rows.empty()) {
        std::int64_t only_a = 0, only_b = 0;
        const auto &sa = ca.texts.at("status"), &sb = cb.texts.at("status");
        for (const std::size_t r : rows) {
            if (!ran(sa[r]) || !ran(sb[r]))
                continue;
            const int ea = has_event(ca, info, r), eb = has_event(cb, info, r);
            only_a += ea == 1 && eb == 0 ? 1 : 0;
            only_b += ea == 0 && eb == 1 ? 1 : 0;
        }
        q.only_a = only_a;
        q.only_b = only_b;
        q.mcnemar_p = stats::mcnemar_exact_p(only_a, only_b);
    }
    return q;
}

// The cells' grid of cases × variants, when every case has every variant (≥ 2 of each).
bool full_grid(const std::vector<CellStats>& cells, std::vector<std::string>& cases,
               std::vector<std::string>& variants) {
    std::size_t grid_cells = 0;
    for (const CellStats& c : cells) {
        if (!c.cross_check_of.empty())
            continue;
        ++grid_cells;
        if (std::find(cases.begin(), cases.end(), c.case_name) == cases.end())
            cases.push_back(c.case_name);
        if (std::find(variants.begin(), variants.end(), c.variant) == variants.end())
            variants.push_back(c.variant);
    }
    return cases.size() >= 2 && variants.size() >= 2 &&
           grid_cells == cases.size() * variants.size();
}

std::size_t cell_index(const std::vector<CellStats>& cells, const std::string& case_name,
                       const std::string& variant) {
    for (std::size_t k = 0; k < cells.size(); ++k)
        if (cells[k].case_name == case_name && cells[k].variant == variant)
            return k;
    return cells.size();
}

const ProportionStats& proportion_of(const CellStats& c, const std::string& name) {
    for (const ProportionStats& p : c.proportions)
        if (p.name == name)
            return p;
    throw std::logic_error("no proportion " + name);
}

// The majority first mechanism differs between the variants, and significantly so (McNemar's
// test when the variants ran on the same packings, Fisher's otherwise).
bool mechanism_switches(const StudyStats& s, const ProportionComparison& q) {
    const ProportionStats& a = proportion_of(s.cells[q.a], "interface_first");
    const ProportionStats& b = proportion_of(s.cells[q.b], "interface_first");
    const double p = q.only_a ? q.mcnemar_p : q.fisher.p_value;
    return (a.fraction > 0.5) != (b.fraction > 0.5) && p < 1.0 - s.options.level;
}

Interaction interaction(const io::StudyData& data, const StudyStats& s, const std::string& quantity,
                        const std::string& va, const std::string& vb,
                        const std::vector<std::string>& cases) {
    Interaction it;
    it.quantity = quantity;
    it.variant_a = va, it.variant_b = vb;
    std::vector<std::vector<double>> groups;
    for (const std::string& c : cases) {
        const io::StudyCellData& a = data.cells[cell_index(s.cells, c, va)];
        const io::StudyCellData& b = data.cells[cell_index(s.cells, c, vb)];
        std::vector<double> d;
        if (a.numbers.contains(quantity) && b.numbers.contains(quantity)) {
            const auto &sa = a.texts.at("status"), &sb = b.texts.at("status");
            for (const std::size_t r : paired_rows(a, b)) {
                const double x = a.numbers.at(quantity)[r], y = b.numbers.at(quantity)[r];
                if (ran(sa[r]) && ran(sb[r]) && !std::isnan(x) && !std::isnan(y))
                    d.push_back(x - y);
            }
        }
        it.cases.push_back(c);
        it.n.push_back(d.size());
        it.median_difference.push_back(d.empty() ? nan : stats::median(d));
        groups.push_back(std::move(d));
    }
    it.kruskal = stats::kruskal_wallis(groups);
    return it;
}

std::optional<TwoFactor> two_factor(const io::StudyData& data, const StudyStats& s) {
    TwoFactor t;
    if (!full_grid(s.cells, t.cases, t.variants))
        return std::nullopt;
    for (std::size_t va = 0; va < t.variants.size(); ++va)
        for (std::size_t vb = va + 1; vb < t.variants.size(); ++vb) {
            bool every = true, paired = true;
            for (const std::string& c : t.cases) {
                MechanismSwitch m;
                m.case_name = c;
                m.a = cell_index(s.cells, c, t.variants[va]);
                m.b = cell_index(s.cells, c, t.variants[vb]);
                for (std::size_t k = 0; k < s.proportion_comparisons.size(); ++k) {
                    const ProportionComparison& q = s.proportion_comparisons[k];
                    if (q.proportion == "interface_first" && q.a == m.a && q.b == m.b)
                        m.comparison = k;
                }
                const ProportionComparison& q = s.proportion_comparisons[m.comparison];
                m.switches = mechanism_switches(s, q);
                every = every && m.switches;
                paired = paired && q.only_a.has_value();
                t.switches.push_back(m);
            }
            t.switches_in_every_case.push_back({{t.variants[va], t.variants[vb]}, every});
            if (paired)
                for (const std::string& q : compared_quantities())
                    t.interactions.push_back(
                        interaction(data, s, q, t.variants[va], t.variants[vb], t.cases));
        }
    return t;
}

std::optional<PrecisionSummary> precision_summary(const io::StudyData& data) {
    const std::string text = data.provenance_value("study_definition");
    if (text.empty())
        return std::nullopt;
    const StudyDefinition definition =
        read_definition(text, data.file.string() + " (/provenance study_definition)").definition;
    const std::optional<PrecisionTarget>& target = definition.precision;
    if (!target)
        return std::nullopt;
    PrecisionSummary p;
    p.quantities = target->quantities;
    p.relative_half_width = target->relative_half_width;
    p.proportion_half_width = target->proportion_half_width;
    p.level = target->level;
    p.round = target->round;
    p.max_realisations = target->max_realisations;
    p.first_round = definition.realisations;
    for (const io::StudyCellData& c : data.cells)
        if (c.precision)
            p.cells.push_back({c.case_name, c.variant, c.realisations, *c.precision});
    return p;
}

} // namespace

std::vector<std::string> compared_quantities() {
    std::vector<std::string> q;
    for (const QuantityInfo& info : quantity_table())
        if (info.compared)
            q.emplace_back(info.name);
    return q;
}

StudyStats analyse(const io::StudyData& data, const AnalysisOptions& options,
                   const std::function<void(std::size_t, std::size_t)>& progress) {
    StudyStats s;
    s.study_name = data.provenance_value("study_name");
    s.study_hash = data.provenance_value("study_hash");
    s.options = options;
    for (const io::StudyCellData& c : data.cells) {
        s.cells.push_back(cell_stats(c, options));
        if (progress)
            progress(s.cells.size(), data.cells.size());
    }
    for (const auto& [i, j] : compared_pairs(s.cells)) {
        const io::StudyCellData &ca = data.cells[i], &cb = data.cells[j];
        for (const std::string& name : compared_quantities())
            if (ca.numbers.contains(name) && cb.numbers.contains(name))
                s.comparisons.push_back(compare_quantity(ca, cb, name, i, j));
        const auto& table = proportion_table();
        for (std::size_t p = 0; p < table.size(); ++p)
            s.proportion_comparisons.push_back(compare_proportion(
                ca, cb, s.cells[i].proportions[p], s.cells[j].proportions[p], table[p], i, j));
    }
    s.two_factor = two_factor(data, s);
    s.cross_checks = cross_checks(data, options.level);
    if (!s.cross_checks.empty())
        s.cross_check_pooled = pooled_cross_check(s.cross_checks, options.level);
    s.precision = precision_summary(data);
    return s;
}

} // namespace cdem::study
