#include "analysis.hpp"

#include "core/seeds.hpp"
#include "stats/damage_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>

namespace cdem::study {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Columns that are bookkeeping, not outcomes of the physics: left out of the statistics.
const std::set<std::string>& bookkeeping() {
    static const std::set<std::string> s{
        "realisation", "packing_seed",   "fibre_seed",      "run_time",     "time_step",
        "steps",       "contact_builds", "initiation_step", "initiation_x", "initiation_y"};
    return s;
}

// Strength-like quantities (positive, the weakest-link picture of MODEL.md §1): fitted by
// Weibull, normal and log-normal laws. Angles, counts and fractions are summarised only.
bool fitted(const std::string& name) {
    return name.ends_with("_load") || name == "displacement_at_peak" || name == "fracture_energy" ||
           name == "interface_energy";
}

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
    if (x.size() >= 3) {
        q.mean_ci =
            stats::bootstrap_ci(x, mean_statistic, o.level, o.resamples,
                                stream_seed(o.seed, cell, name + ".mean"), stats::CiMethod::bca);
        q.median_ci = stats::bootstrap_ci(x, median_statistic, o.level, o.resamples,
                                          stream_seed(o.seed, cell, name + ".median"),
                                          stats::CiMethod::percentile);
        const bool positive = std::all_of(x.begin(), x.end(), [](double v) { return v > 0.0; });
        const bool spread = q.summary.max > q.summary.min;
        if (fitted(name) && positive && spread) {
            q.fits = stats::compare_fits(x);
            q.weibull_gof = stats::weibull_gof_bootstrap(x, o.resamples,
                                                         stream_seed(o.seed, cell, name + ".gof"));
        }
    }
    if (x.size() >= 2)
        q.realisations_needed = stats::realisations_needed(q.summary.mean, q.summary.std,
                                                           o.relative_half_width, o.level);
    return q;
}

// The values of a numeric column over the realisations that ran.
std::vector<double> ran_values(const io::StudyCellData& c, const std::string& column) {
    std::vector<double> v;
    const auto it = c.numbers.find(column);
    const auto& status = c.texts.at("status");
    for (std::size_t r = 0; r < c.realisations; ++r)
        if (ran(status[r]))
            v.push_back(it == c.numbers.end() ? nan : it->second[r]);
    return v;
}

// A ragged group restricted to the realisations that ran, with its offsets renumbered.
struct RaggedSubset {
    std::vector<std::int64_t> offsets{0};
    std::map<std::string, std::vector<double>> columns;
};
RaggedSubset ran_subset(const io::StudyCellData& c, const io::RaggedColumns& g,
                        const std::vector<std::string>& names, std::size_t width) {
    RaggedSubset s;
    const auto& status = c.texts.at("status");
    for (const auto& n : names)
        s.columns[n];
    for (std::size_t r = 0; r < c.realisations; ++r) {
        if (!ran(status[r]))
            continue;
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

CellStats cell_stats(const io::StudyCellData& c, const AnalysisOptions& o) {
    CellStats s;
    s.case_name = c.case_name;
    s.variant = c.variant;
    s.realisations = c.realisations;
    const std::string cell = c.case_name + '/' + c.variant;
    const auto& status = c.texts.at("status");
    for (const std::string& st : status) {
        ++s.statuses[st];
        s.ran += ran(st) ? 1 : 0;
    }

    const auto& compared = compared_quantities();
    for (const std::string& name : c.column_order) {
        if (!c.numbers.contains(name) || bookkeeping().contains(name))
            continue;
        std::vector<double> values = ran_values(c, name);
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

    // the first mechanism
    if (c.texts.contains("first_mechanism")) {
        const auto& first = c.texts.at("first_mechanism");
        for (std::size_t r = 0; r < c.realisations; ++r) {
            if (!ran(status[r]))
                continue;
            ++s.outcomes.n;
            if (first[r] == "matrix_failure")
                ++s.outcomes.matrix_first;
            else if (first[r] == "interface_onset")
                ++s.outcomes.interface_first;
            else
                ++s.outcomes.none;
        }
    }
    if (s.outcomes.n > 0) {
        s.outcomes.matrix_ci =
            stats::wilson_interval(s.outcomes.matrix_first, s.outcomes.n, o.level);
        s.outcomes.interface_ci =
            stats::wilson_interval(s.outcomes.interface_first, s.outcomes.n, o.level);
    } else {
        s.outcomes.matrix_ci = s.outcomes.interface_ci = {nan, nan};
    }

    // crack paths: orientations are axial (a crack has no direction), polar angles around the
    // inclusion are directions
    s.orientation = stats::circular_summary(ran_values(c, "main_crack_orientation"), 180.0);
    s.polar_angle = stats::circular_summary(ran_values(c, "initiation_polar_angle"), 360.0);

    // nested design: some fibre layouts carry several packings
    {
        const std::vector<double> layout = ran_values(c, "fibre_seed");
        const std::set<double> distinct(layout.begin(), layout.end());
        if (distinct.size() >= 2 && distinct.size() < layout.size()) {
            std::vector<std::int64_t> group;
            for (const double v : layout)
                group.push_back(
                    static_cast<std::int64_t>(std::distance(distinct.begin(), distinct.find(v))));
            for (const std::string& name : compared) {
                if (!c.numbers.contains(name))
                    continue;
                const std::vector<double> v = ran_values(c, name);
                // NaN rows are dropped by nested_variance together with their group ids
                s.variance[name] = stats::nested_variance(v, group);
            }
        }
    }

    // damage map over the specimen
    io::CellStatsArrays& a = s.arrays;
    a.case_name = c.case_name;
    a.variant = c.variant;
    const RaggedSubset failed = ran_subset(c, c.failed, {"xy"}, 2);
    a.map_realisations = static_cast<std::int64_t>(failed.offsets.size() - 1);
    if (c.box_width > 0.0 && c.box_height > 0.0 && o.map_columns > 0) {
        const stats::MapGrid grid =
            stats::map_grid(0.0, 0.0, c.box_width, c.box_height, o.map_columns);
        const auto p = stats::damage_probability(failed.columns.at("xy"), failed.offsets, grid);
        a.map_rows = grid.rows;
        a.map_columns = grid.columns;
        a.map_x0 = grid.x0;
        a.map_y0 = grid.y0;
        a.map_cell = grid.cell;
        a.damage_probability.assign(p.begin(), p.end());
    }

    // load–displacement envelope
    const RaggedSubset curves = ran_subset(c, c.curves, {"displacement", "load"}, 1);
    const auto& x = curves.columns.at("displacement");
    const auto& y = curves.columns.at("load");
    if (!x.empty() && x.size() == y.size()) {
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
    return s;
}

const QuantityStats* find_quantity(const CellStats& c, const std::string& name) {
    for (const auto& q : c.quantities)
        if (q.name == name)
            return &q;
    return nullptr;
}

// Two variants of one case on the same packings and fibre layouts, realisation by realisation
// (a study with paired_variants): their comparison can be paired.
bool paired(const io::StudyCellData& a, const io::StudyCellData& b) {
    return a.case_name == b.case_name && a.realisations == b.realisations && a.realisations > 0 &&
           a.numbers.contains("packing_seed") && b.numbers.contains("packing_seed") &&
           a.numbers.at("packing_seed") == b.numbers.at("packing_seed") &&
           a.numbers.at("fibre_seed") == b.numbers.at("fibre_seed");
}

// Pairs of cells compared: the same variant in two cases (arrangements), and two variants of
// one case; in cell order.
std::vector<std::pair<std::size_t, std::size_t>> compared_pairs(const std::vector<CellStats>& c) {
    std::vector<std::pair<std::size_t, std::size_t>> pairs;
    for (std::size_t i = 0; i < c.size(); ++i)
        for (std::size_t j = i + 1; j < c.size(); ++j)
            if ((c[i].variant == c[j].variant) != (c[i].case_name == c[j].case_name))
                pairs.emplace_back(i, j);
    return pairs;
}

} // namespace

const std::vector<std::string>& compared_quantities() {
    static const std::vector<std::string> q{"initiation_load", "first_matrix_failure_load",
                                            "peak_load", "first_interface_onset_load"};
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
        const io::StudyCellData& ca = data.cells[i];
        const io::StudyCellData& cb = data.cells[j];
        for (const std::string& name : compared_quantities()) {
            if (!ca.numbers.contains(name) || !cb.numbers.contains(name))
                continue;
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
            if (paired(ca, cb)) {
                // realisation r of both variants ran on the same packing: the differences
                // (NaN where either did not run or has no value, dropped by the test)
                std::vector<double> x, y;
                const auto &sa = ca.texts.at("status"), &sb = cb.texts.at("status");
                for (std::size_t r = 0; r < ca.realisations; ++r) {
                    const bool both = ran(sa[r]) && ran(sb[r]);
                    x.push_back(both ? ca.numbers.at(name)[r] : nan);
                    y.push_back(both ? cb.numbers.at(name)[r] : nan);
                }
                const stats::Wilcoxon w = stats::wilcoxon_signed_rank(x, y);
                if (w.n > 0)
                    q.wilcoxon = w;
            }
            s.comparisons.push_back(q);
        }
        const OutcomeStats& oa = s.cells[i].outcomes;
        const OutcomeStats& ob = s.cells[j].outcomes;
        OutcomeComparison oc;
        oc.a = i, oc.b = j;
        oc.n_a = oa.interface_first + oa.matrix_first;
        oc.n_b = ob.interface_first + ob.matrix_first;
        oc.interface_first_a = oa.interface_first;
        oc.interface_first_b = ob.interface_first;
        if (oc.n_a > 0 && oc.n_b > 0)
            oc.fisher = stats::fisher_exact(oa.interface_first, oa.matrix_first, ob.interface_first,
                                            ob.matrix_first);
        else
            oc.fisher = {nan, nan};
        s.outcome_comparisons.push_back(oc);
    }
    return s;
}

// --- JSON --------------------------------------------------------------------------------

namespace {

// v by a printf format taking a precision ("%.*g", "%.*f"), or `missing` when it is not finite:
// JSON's null, an empty CSV cell, a dash in the tables.
std::string printed(double v, const char* format, int precision, const char* missing) {
    if (!std::isfinite(v))
        return missing;
    char buf[48];
    std::snprintf(buf, sizeof buf, format, precision, v);
    return buf;
}

// Every digit that tells doubles apart, so the JSON and CSV read back to the same values.
constexpr int round_trip_digits = 17;

std::string number(double v) {
    return printed(v, "%.*g", round_trip_digits, "null");
}

std::string quoted(const std::string& s) {
    std::string out = "\"";
    for (const char ch : s) {
        switch (ch) {
        case '"':
            out += "\\\"";
            break;
        case '\\':
            out += "\\\\";
            break;
        case '\n':
            out += "\\n";
            break;
        case '\t':
            out += "\\t";
            break;
        case '\r':
            out += "\\r";
            break;
        default:
            if (static_cast<unsigned char>(ch) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", ch);
                out += buf;
            } else {
                out += ch;
            }
        }
    }
    return out + "\"";
}

std::string pair(double low, double high) {
    std::string out = "[";
    out += number(low);
    out += ", ";
    out += number(high);
    out += "]";
    return out;
}

std::string interval(const std::optional<stats::BootstrapCi>& ci) {
    return ci ? pair(ci->low, ci->high) : "[null, null]";
}

std::string quantity_json(const QuantityStats& q) {
    const stats::Summary& m = q.summary;
    std::ostringstream o;
    o << "{\"n\": " << m.n << ", \"dropped\": " << m.dropped << ", \"mean\": " << number(m.mean)
      << ", \"std\": " << number(m.std) << ", \"cov\": " << number(m.cov)
      << ", \"median\": " << number(m.median) << ", \"q05\": " << number(m.q05)
      << ", \"q25\": " << number(m.q25) << ", \"q75\": " << number(m.q75)
      << ", \"q95\": " << number(m.q95) << ", \"min\": " << number(m.min)
      << ", \"max\": " << number(m.max) << ", \"skewness\": " << number(m.skewness)
      << ", \"ci95\": " << interval(q.mean_ci) << ", \"median_ci95\": " << interval(q.median_ci);
    if (q.fits) {
        const stats::FitComparison& f = *q.fits;
        o << ", \"weibull\": {\"modulus\": " << number(f.weibull.modulus)
          << ", \"scale\": " << number(f.weibull.scale)
          << ", \"modulus_ci95\": " << pair(f.weibull.modulus_ci.low, f.weibull.modulus_ci.high)
          << ", \"scale_ci95\": " << pair(f.weibull.scale_ci.low, f.weibull.scale_ci.high)
          << ", \"aic\": " << number(f.aic_weibull);
        if (q.weibull_gof)
            o << ", \"ks\": " << number(q.weibull_gof->ks)
              << ", \"ad\": " << number(q.weibull_gof->ad)
              << ", \"p_ks\": " << number(q.weibull_gof->ks_p)
              << ", \"p_ad\": " << number(q.weibull_gof->ad_p);
        o << "}, \"normal\": {\"mean\": " << number(f.normal.mean)
          << ", \"std\": " << number(f.normal.sigma) << ", \"aic\": " << number(f.aic_normal)
          << "}, \"lognormal\": {\"mu\": " << number(f.lognormal.mu)
          << ", \"sigma\": " << number(f.lognormal.sigma)
          << ", \"aic\": " << number(f.aic_lognormal)
          << "}, \"best_fit\": " << quoted(std::string(stats::family_name(f.best)));
    } else {
        o << ", \"weibull\": null, \"normal\": null, \"lognormal\": null, \"best_fit\": null";
    }
    o << ", \"realisations_needed\": "
      << (q.realisations_needed > 0 ? std::to_string(q.realisations_needed) : "null") << "}";
    return o.str();
}

std::string circular_json(const stats::CircularSummary& c, double period) {
    std::ostringstream o;
    o << "{\"period\": " << number(period) << ", \"n\": " << c.n
      << ", \"mean_direction\": " << number(c.mean_direction)
      << ", \"resultant_length\": " << number(c.resultant_length)
      << ", \"circular_std\": " << number(c.circular_std)
      << ", \"rayleigh_p\": " << number(c.rayleigh_p) << "}";
    return o.str();
}

std::string cell_ref(const CellStats& c) {
    return "{\"case\": " + quoted(c.case_name) + ", \"variant\": " + quoted(c.variant) + "}";
}

} // namespace

std::string to_json(const StudyStats& s) {
    std::ostringstream o;
    const AnalysisOptions& op = s.options;
    o << "{\"study\": {\"name\": " << quoted(s.study_name) << ", \"hash\": " << quoted(s.study_hash)
      << ", \"level\": " << number(op.level) << ", \"resamples\": " << op.resamples
      << ", \"seed\": " << op.seed
      << ", \"relative_half_width\": " << number(op.relative_half_width) << "},\n \"cases\": [";
    for (std::size_t k = 0; k < s.cells.size(); ++k) {
        const CellStats& c = s.cells[k];
        o << (k ? ",\n  " : "\n  ") << "{\"case\": " << quoted(c.case_name)
          << ", \"variant\": " << quoted(c.variant) << ", \"n\": " << c.ran
          << ", \"realisations\": " << c.realisations << ", \"statuses\": {";
        bool first = true;
        for (const auto& [st, n] : c.statuses) {
            o << (first ? "" : ", ") << quoted(st) << ": " << n;
            first = false;
        }
        o << "},\n   \"quantities\": {";
        for (std::size_t q = 0; q < c.quantities.size(); ++q)
            o << (q ? ",\n    " : "\n    ") << quoted(c.quantities[q].name) << ": "
              << quantity_json(c.quantities[q]);
        const OutcomeStats& u = c.outcomes;
        const auto fraction = [&](std::int64_t k) {
            return u.n > 0 ? static_cast<double>(k) / static_cast<double>(u.n) : nan;
        };
        o << "},\n   \"outcomes\": {\"n\": " << u.n << ", \"matrix_failure\": " << u.matrix_first
          << ", \"interface_onset\": " << u.interface_first << ", \"none\": " << u.none
          << ", \"matrix_first\": {\"fraction\": " << number(fraction(u.matrix_first))
          << ", \"ci95\": " << pair(u.matrix_ci.low, u.matrix_ci.high) << "}"
          << ", \"interface_first\": {\"fraction\": " << number(fraction(u.interface_first))
          << ", \"ci95\": " << pair(u.interface_ci.low, u.interface_ci.high) << "}},\n"
          << "   \"angles\": {\"main_crack_orientation\": " << circular_json(c.orientation, 180.0)
          << ", \"initiation_polar_angle\": " << circular_json(c.polar_angle, 360.0) << "},\n"
          << "   \"variance\": ";
        if (c.variance.empty()) {
            o << "null";
        } else {
            o << "{";
            bool f = true;
            for (const auto& [name, v] : c.variance) {
                o << (f ? "" : ", ") << quoted(name) << ": {\"layouts\": " << v.groups
                  << ", \"n\": " << v.n << ", \"share_layout\": " << number(v.share_between)
                  << ", \"share_packing\": " << number(v.share_within)
                  << ", \"layout_variance\": " << number(v.between)
                  << ", \"packing_variance\": " << number(v.within)
                  << ", \"F\": " << number(v.f_statistic) << ", \"p\": " << number(v.p_value)
                  << "}";
                f = false;
            }
            o << "}";
        }
        o << "}";
    }
    o << "],\n \"comparisons\": [";
    bool first = true;
    for (const QuantityComparison& q : s.comparisons) {
        o << (first ? "\n  " : ",\n  ") << "{\"quantity\": " << quoted(q.quantity)
          << ", \"a\": " << cell_ref(s.cells[q.a]) << ", \"b\": " << cell_ref(s.cells[q.b])
          << ", \"n_a\": " << q.n_a << ", \"n_b\": " << q.n_b
          << ", \"mean_a\": " << number(q.mean_a) << ", \"mean_b\": " << number(q.mean_b)
          << ", \"median_a\": " << number(q.median_a) << ", \"median_b\": " << number(q.median_b);
        if (q.mann_whitney)
            o << ", \"mann_whitney\": {\"U\": " << number(q.mann_whitney->u)
              << ", \"p\": " << number(q.mann_whitney->p_value_auto)
              << ", \"exact\": " << (std::isnan(q.mann_whitney->p_exact) ? "false" : "true")
              << ", \"p_asymptotic\": " << number(q.mann_whitney->p_value)
              << ", \"common_language\": " << number(q.mann_whitney->cles)
              << ", \"rank_biserial\": " << number(q.mann_whitney->rank_biserial) << "}";
        else
            o << ", \"mann_whitney\": null";
        if (q.ks)
            o << ", \"ks\": {\"D\": " << number(q.ks->d)
              << ", \"p\": " << number(q.ks->p_value_auto)
              << ", \"exact\": " << (std::isnan(q.ks->p_exact) ? "false" : "true")
              << ", \"p_asymptotic\": " << number(q.ks->p_value) << "}";
        else
            o << ", \"ks\": null";
        o << ", \"cohen_d\": " << number(q.cohen_d);
        if (q.wilcoxon)
            o << ", \"wilcoxon\": {\"n\": " << q.wilcoxon->n << ", \"W\": " << number(q.wilcoxon->w)
              << ", \"p\": " << number(q.wilcoxon->p_value)
              << ", \"exact\": " << (q.wilcoxon->exact ? "true" : "false")
              << ", \"matched_rank_biserial\": " << number(q.wilcoxon->matched_rank_biserial)
              << ", \"median_difference\": " << number(q.wilcoxon->median_difference) << "}";
        else
            o << ", \"wilcoxon\": null";
        o << "}";
        first = false;
    }
    for (const OutcomeComparison& q : s.outcome_comparisons) {
        o << (first ? "\n  " : ",\n  ")
          << "{\"quantity\": \"first_mechanism\", \"a\": " << cell_ref(s.cells[q.a])
          << ", \"b\": " << cell_ref(s.cells[q.b]) << ", \"n_a\": " << q.n_a
          << ", \"n_b\": " << q.n_b << ", \"interface_first_a\": " << q.interface_first_a
          << ", \"interface_first_b\": " << q.interface_first_b
          << ", \"fisher\": {\"p\": " << number(q.fisher.p_value)
          << ", \"odds_ratio\": " << number(q.fisher.odds_ratio) << "}}";
        first = false;
    }
    o << "]}\n";
    return o.str();
}

// --- terminal tables and CSV ---------------------------------------------------------------

namespace {

// A load in kN, a displacement in µm, others as they are, for the terminal.
std::pair<double, const char*> display_scale(const std::string& name) {
    if (name.ends_with("_load"))
        return {1e-3, "kN"};
    if (name == "displacement_at_peak" || name.ends_with("_length") || name.ends_with("_distance"))
        return {1e6, "um"};
    if (name.ends_with("_energy"))
        return {1e3, "mJ"};
    if (name.ends_with("_angle") || name.ends_with("_orientation"))
        return {1.0, "deg"};
    return {1.0, ""};
}

std::string cell_name(const CellStats& c) {
    return c.case_name + "/" + c.variant;
}

std::string fixed(double v, int precision) {
    return printed(v, "%.*f", precision, "-");
}

std::string general(double v) {
    return printed(v, "%.*g", 3, "-");
}

std::string padded(const std::string& s, std::size_t w) {
    return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' ');
}

std::string csv_number(double v) {
    return printed(v, "%.*g", round_trip_digits, "");
}

} // namespace

std::string to_text(const StudyStats& s) {
    std::ostringstream o;
    const int pct = static_cast<int>(std::lround(100.0 * s.options.level));
    o << "study '" << s.study_name << "' (hash " << s.study_hash << "): " << s.cells.size()
      << " cells, " << pct << " % intervals (" << s.options.resamples
      << " bootstrap resamples, seed " << s.options.seed << ")\n";
    const std::vector<std::string> shown{"initiation_load",
                                         "first_matrix_failure_load",
                                         "peak_load",
                                         "first_interface_onset_load",
                                         "main_crack_tortuosity",
                                         "main_crack_length"};
    for (const CellStats& c : s.cells) {
        o << "\n" << cell_name(c) << ": " << c.ran << " of " << c.realisations << " ran (";
        bool first = true;
        for (const auto& [st, n] : c.statuses) {
            o << (first ? "" : ", ") << st << " " << n;
            first = false;
        }
        o << ")\n";
        o << "  " << padded("quantity", 28) << padded("n", 4) << padded("mean", 10)
          << padded("CI of mean", 20) << padded("std", 9) << padded("CoV", 7)
          << padded("median", 10) << padded("Weibull m [CI]", 22) << padded("scale", 10)
          << padded("best fit", 10) << "needed\n";
        for (const std::string& name : shown) {
            const QuantityStats* q = find_quantity(c, name);
            if (!q)
                continue;
            const auto [k, unit] = display_scale(name);
            const stats::Summary& m = q->summary;
            const std::string label = name + (unit[0] ? std::string(" [") + unit + "]" : "");
            std::string ci = "-";
            if (q->mean_ci)
                ci = fixed(k * q->mean_ci->low, 1) + " - " + fixed(k * q->mean_ci->high, 1);
            std::string weibull = "-", scale = "-", best = "-";
            if (q->fits) {
                const auto& w = q->fits->weibull;
                weibull = fixed(w.modulus, 1) + " [" + fixed(w.modulus_ci.low, 1) + ", " +
                          fixed(w.modulus_ci.high, 1) + "]";
                scale = fixed(k * w.scale, 1);
                best = std::string(stats::family_name(q->fits->best));
            }
            o << "  " << padded(label, 28) << padded(std::to_string(m.n), 4)
              << padded(fixed(k * m.mean, unit[0] ? 1 : 3), 10) << padded(ci, 20)
              << padded(fixed(k * m.std, unit[0] ? 1 : 3), 9) << padded(fixed(m.cov, 3), 7)
              << padded(fixed(k * m.median, unit[0] ? 1 : 3), 10) << padded(weibull, 22)
              << padded(scale, 10) << padded(best, 10)
              << (q->realisations_needed ? std::to_string(q->realisations_needed) : "-") << "\n";
        }
        const OutcomeStats& u = c.outcomes;
        o << "  first mechanism: matrix failure " << u.matrix_first << "/" << u.n << " ["
          << fixed(u.matrix_ci.low, 2) << ", " << fixed(u.matrix_ci.high, 2)
          << "], interface debonding " << u.interface_first << "/" << u.n << " ["
          << fixed(u.interface_ci.low, 2) << ", " << fixed(u.interface_ci.high, 2) << "]"
          << (u.none ? ", none " + std::to_string(u.none) : "") << "\n";
        o << "  main crack orientation (axial): mean " << fixed(c.orientation.mean_direction, 1)
          << " deg to the load axis, R " << fixed(c.orientation.resultant_length, 2)
          << ", circular std " << fixed(c.orientation.circular_std, 1) << " deg, Rayleigh p "
          << general(c.orientation.rayleigh_p) << "\n";
        o << "  initiation polar angle on the inclusion: mean "
          << fixed(c.polar_angle.mean_direction, 1) << " deg, R "
          << fixed(c.polar_angle.resultant_length, 2) << " (n " << c.polar_angle.n << ")\n";
        for (const auto& [name, v] : c.variance)
            o << "  variance of " << name << ": layout " << fixed(100.0 * v.share_between, 0)
              << " %, packing " << fixed(100.0 * v.share_within, 0) << " % (" << v.groups
              << " layouts, F " << general(v.f_statistic) << ", p " << general(v.p_value) << ")\n";
    }
    if (!s.comparisons.empty()) {
        o << "\ncomparisons (Mann-Whitney U, two-sample KS, Cohen's d, effect sizes first; "
             "p-values exact for small samples; variants on the same packings also paired):\n";
        o << "  " << padded("quantity", 28) << padded("a vs b", 44) << padded("median a/b", 18)
          << padded("P(a>b)", 8) << padded("rank-biserial", 14) << padded("d", 7)
          << padded("p (MW)", 9) << padded("D (KS)", 8) << padded("p (KS)", 9) << "\n";
        for (const QuantityComparison& q : s.comparisons) {
            const auto [k, unit] = display_scale(q.quantity);
            const std::string ab = cell_name(s.cells[q.a]) + " vs " + cell_name(s.cells[q.b]);
            o << "  " << padded(q.quantity, 28) << padded(ab, 44)
              << padded(fixed(k * q.median_a, 1) + "/" + fixed(k * q.median_b, 1) + " " + unit, 18);
            if (q.mann_whitney)
                o << padded(fixed(q.mann_whitney->cles, 2), 8)
                  << padded(fixed(q.mann_whitney->rank_biserial, 2), 14)
                  << padded(fixed(q.cohen_d, 2), 7)
                  << padded(general(q.mann_whitney->p_value_auto), 9)
                  << padded(fixed(q.ks->d, 2), 8) << padded(general(q.ks->p_value_auto), 9);
            else
                o << "(too few values)";
            if (q.wilcoxon)
                o << "paired: Wilcoxon p " << general(q.wilcoxon->p_value) << ", r "
                  << fixed(q.wilcoxon->matched_rank_biserial, 2) << " (n " << q.wilcoxon->n << ")";
            o << "\n";
        }
        for (const OutcomeComparison& q : s.outcome_comparisons) {
            const std::string ab = cell_name(s.cells[q.a]) + " vs " + cell_name(s.cells[q.b]);
            o << "  " << padded("interface first", 28) << padded(ab, 44) << q.interface_first_a
              << "/" << q.n_a << " vs " << q.interface_first_b << "/" << q.n_b << ", Fisher p "
              << general(q.fisher.p_value) << ", odds ratio " << general(q.fisher.odds_ratio)
              << "\n";
        }
    }
    return o.str();
}

std::vector<std::filesystem::path> write_csv_tables(const StudyStats& s,
                                                    const std::filesystem::path& folder) {
    std::filesystem::create_directories(folder);
    std::vector<std::filesystem::path> written;
    auto open = [&](const char* name) {
        written.push_back(folder / name);
        std::ofstream f(written.back());
        if (!f)
            throw std::runtime_error(written.back().string() + ": cannot write");
        return f;
    };
    {
        std::ofstream f = open("quantities.csv");
        f << "case,variant,quantity,n,dropped,mean,std,cov,median,q05,q25,q75,q95,min,max,"
             "skewness,mean_ci_low,mean_ci_high,median_ci_low,median_ci_high,weibull_modulus,"
             "weibull_modulus_low,weibull_modulus_high,weibull_scale,weibull_scale_low,"
             "weibull_scale_high,aic_weibull,aic_normal,aic_lognormal,best_fit,weibull_ks,"
             "weibull_ks_p,weibull_ad,weibull_ad_p,realisations_needed\n";
        for (const CellStats& c : s.cells)
            for (const QuantityStats& q : c.quantities) {
                const stats::Summary& m = q.summary;
                f << c.case_name << ',' << c.variant << ',' << q.name << ',' << m.n << ','
                  << m.dropped;
                for (double v : {m.mean, m.std, m.cov, m.median, m.q05, m.q25, m.q75, m.q95, m.min,
                                 m.max, m.skewness})
                    f << ',' << csv_number(v);
                for (const auto& ci : {q.mean_ci, q.median_ci})
                    f << ',' << csv_number(ci ? ci->low : nan) << ','
                      << csv_number(ci ? ci->high : nan);
                if (q.fits) {
                    const auto& w = q.fits->weibull;
                    for (double v : {w.modulus, w.modulus_ci.low, w.modulus_ci.high, w.scale,
                                     w.scale_ci.low, w.scale_ci.high, q.fits->aic_weibull,
                                     q.fits->aic_normal, q.fits->aic_lognormal})
                        f << ',' << csv_number(v);
                    f << ',' << stats::family_name(q.fits->best);
                } else {
                    f << ",,,,,,,,,,";
                }
                if (q.weibull_gof)
                    f << ',' << csv_number(q.weibull_gof->ks) << ','
                      << csv_number(q.weibull_gof->ks_p) << ',' << csv_number(q.weibull_gof->ad)
                      << ',' << csv_number(q.weibull_gof->ad_p);
                else
                    f << ",,,,";
                f << ',' << (q.realisations_needed ? std::to_string(q.realisations_needed) : "")
                  << '\n';
            }
    }
    {
        std::ofstream f = open("outcomes.csv");
        f << "case,variant,n,matrix_first,interface_first,none,matrix_first_low,"
             "matrix_first_high,interface_first_low,interface_first_high\n";
        for (const CellStats& c : s.cells) {
            const OutcomeStats& u = c.outcomes;
            f << c.case_name << ',' << c.variant << ',' << u.n << ',' << u.matrix_first << ','
              << u.interface_first << ',' << u.none << ',' << csv_number(u.matrix_ci.low) << ','
              << csv_number(u.matrix_ci.high) << ',' << csv_number(u.interface_ci.low) << ','
              << csv_number(u.interface_ci.high) << '\n';
        }
    }
    {
        std::ofstream f = open("comparisons.csv");
        f << "quantity,case_a,variant_a,case_b,variant_b,n_a,n_b,mean_a,mean_b,median_a,"
             "median_b,mann_whitney_u,mann_whitney_p,common_language,rank_biserial,ks_d,ks_p,"
             "cohen_d,wilcoxon_n,wilcoxon_w,wilcoxon_p,matched_rank_biserial,median_difference,"
             "interface_first_a,interface_first_b,fisher_p,odds_ratio\n";
        for (const QuantityComparison& q : s.comparisons) {
            const CellStats &a = s.cells[q.a], &b = s.cells[q.b];
            f << q.quantity << ',' << a.case_name << ',' << a.variant << ',' << b.case_name << ','
              << b.variant << ',' << q.n_a << ',' << q.n_b;
            for (double v : {q.mean_a, q.mean_b, q.median_a, q.median_b})
                f << ',' << csv_number(v);
            if (q.mann_whitney)
                for (double v :
                     {q.mann_whitney->u, q.mann_whitney->p_value_auto, q.mann_whitney->cles,
                      q.mann_whitney->rank_biserial, q.ks->d, q.ks->p_value_auto})
                    f << ',' << csv_number(v);
            else
                f << ",,,,,,";
            f << ',' << csv_number(q.cohen_d);
            if (q.wilcoxon)
                f << ',' << q.wilcoxon->n << ',' << csv_number(q.wilcoxon->w) << ','
                  << csv_number(q.wilcoxon->p_value) << ','
                  << csv_number(q.wilcoxon->matched_rank_biserial) << ','
                  << csv_number(q.wilcoxon->median_difference);
            else
                f << ",,,,,";
            f << ",,,,\n";
        }
        for (const OutcomeComparison& q : s.outcome_comparisons) {
            const CellStats &a = s.cells[q.a], &b = s.cells[q.b];
            f << "first_mechanism," << a.case_name << ',' << a.variant << ',' << b.case_name << ','
              << b.variant << ',' << q.n_a << ',' << q.n_b << ",,,,,,,,,,,,,,,,,"
              << q.interface_first_a << ',' << q.interface_first_b << ','
              << csv_number(q.fisher.p_value) << ',' << csv_number(q.fisher.odds_ratio) << '\n';
        }
    }
    {
        std::ofstream f = open("convergence.csv");
        f << "case,variant,quantity,n,mean,low,high\n";
        for (const CellStats& c : s.cells)
            for (const QuantityStats& q : c.quantities)
                for (const auto& p : q.convergence)
                    f << c.case_name << ',' << c.variant << ',' << q.name << ',' << p.n << ','
                      << csv_number(p.mean) << ',' << csv_number(p.low) << ',' << csv_number(p.high)
                      << '\n';
    }
    return written;
}

} // namespace cdem::study
