// The statistics of a study written out: stats.json (nlohmann::json, the shape the README's
// "cdem stats" documents), the terminal tables and the CSV tables.
#include "analysis.hpp"
#include "quantities.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cdem::study {

namespace {

using Json = nlohmann::ordered_json;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Non-finite numbers as null (nlohmann writes NaN as null; infinities too).
Json number(double v) {
    return std::isfinite(v) ? Json(v) : Json(nullptr);
}

Json pair(double low, double high) {
    return Json::array({number(low), number(high)});
}

Json interval(const std::optional<stats::BootstrapCi>& ci) {
    return ci ? pair(ci->low, ci->high) : pair(nan, nan);
}

Json quantity_json(const QuantityStats& q) {
    const stats::Summary& m = q.summary;
    Json o{{"n", m.n},
           {"dropped", m.dropped},
           {"mean", number(m.mean)},
           {"std", number(m.std)},
           {"cov", number(m.cov)},
           {"median", number(m.median)},
           {"q05", number(m.q05)},
           {"q25", number(m.q25)},
           {"q75", number(m.q75)},
           {"q95", number(m.q95)},
           {"min", number(m.min)},
           {"max", number(m.max)},
           {"skewness", number(m.skewness)},
           {"ci", interval(q.mean_ci)},
           {"median_ci", interval(q.median_ci)}};
    if (q.fits) {
        const stats::FitComparison& f = *q.fits;
        Json w{{"modulus", number(f.weibull.modulus)},
               {"scale", number(f.weibull.scale)},
               {"modulus_ci", pair(f.weibull.modulus_ci.low, f.weibull.modulus_ci.high)},
               {"scale_ci", pair(f.weibull.scale_ci.low, f.weibull.scale_ci.high)},
               {"aic", number(f.aic_weibull)}};
        if (q.weibull_gof) {
            w["ks"] = number(q.weibull_gof->ks);
            w["ad"] = number(q.weibull_gof->ad);
            w["p_ks"] = number(q.weibull_gof->ks_p);
            w["p_ad"] = number(q.weibull_gof->ad_p);
        }
        o["weibull"] = w;
        o["normal"] = {{"mean", number(f.normal.mean)},
                       {"std", number(f.normal.sigma)},
                       {"aic", number(f.aic_normal)}};
        o["lognormal"] = {{"mu", number(f.lognormal.mu)},
                          {"sigma", number(f.lognormal.sigma)},
                          {"aic", number(f.aic_lognormal)}};
        o["best_fit"] = std::string(stats::family_name(f.best));
    } else {
        o["weibull"] = o["normal"] = o["lognormal"] = o["best_fit"] = nullptr;
    }
    o["realisations_needed"] =
        q.realisations_needed > 0 ? Json(q.realisations_needed) : Json(nullptr);
    return o;
}

Json proportion_json(const ProportionStats& p) {
    return {{"k", p.k},
            {"n", p.n},
            {"fraction", number(p.fraction)},
            {"ci", pair(p.ci.low, p.ci.high)},
            {"realisations_needed",
             p.realisations_needed > 0 ? Json(p.realisations_needed) : Json(nullptr)}};
}

Json circular_json(const stats::CircularSummary& c, double period) {
    return {{"period", period},
            {"n", c.n},
            {"mean_direction", number(c.mean_direction)},
            {"resultant_length", number(c.resultant_length)},
            {"circular_std", number(c.circular_std)},
            {"rayleigh_p", number(c.rayleigh_p)}};
}

Json cell_json(const CellStats& c) {
    Json o{{"case", c.case_name},
           {"variant", c.variant},
           {"n", c.ran},
           {"realisations", c.realisations},
           {"cross_check_of", c.cross_check_of.empty() ? Json(nullptr) : Json(c.cross_check_of)}};
    Json statuses = Json::object();
    for (const auto& [st, n] : c.statuses)
        statuses[st] = n;
    o["statuses"] = statuses;
    Json quantities = Json::object();
    for (const QuantityStats& q : c.quantities)
        quantities[q.name] = quantity_json(q);
    o["quantities"] = quantities;
    Json proportions = Json::object();
    for (const ProportionStats& p : c.proportions)
        proportions[p.name] = proportion_json(p);
    o["proportions"] = proportions;
    const OutcomeStats& u = c.outcomes;
    o["outcomes"] = {{"n", u.n},
                     {"matrix_failure", u.matrix_first},
                     {"interface_onset", u.interface_first},
                     {"none", u.none}};
    o["angles"] = {{"main_crack_orientation", circular_json(c.orientation, 180.0)},
                   {"initiation_polar_angle", circular_json(c.polar_angle, 360.0)}};
    if (c.variance.empty()) {
        o["variance"] = nullptr;
    } else {
        Json v = Json::object();
        for (const auto& [name, x] : c.variance)
            v[name] = {{"layouts", x.groups},
                       {"n", x.n},
                       {"share_layout", number(x.share_between)},
                       {"share_packing", number(x.share_within)},
                       {"layout_variance", number(x.between)},
                       {"packing_variance", number(x.within)},
                       {"F", number(x.f_statistic)},
                       {"p", number(x.p_value)}};
        o["variance"] = v;
    }
    return o;
}

Json cell_ref(const CellStats& c) {
    return {{"case", c.case_name}, {"variant", c.variant}};
}

Json comparison_json(const StudyStats& s, const QuantityComparison& q) {
    Json o{{"quantity", q.quantity},
           {"a", cell_ref(s.cells[q.a])},
           {"b", cell_ref(s.cells[q.b])},
           {"n_a", q.n_a},
           {"n_b", q.n_b},
           {"mean_a", number(q.mean_a)},
           {"mean_b", number(q.mean_b)},
           {"median_a", number(q.median_a)},
           {"median_b", number(q.median_b)}};
    if (q.mann_whitney)
        o["mann_whitney"] = {{"U", number(q.mann_whitney->u)},
                             {"p", number(q.mann_whitney->p_value_auto)},
                             {"exact", !std::isnan(q.mann_whitney->p_exact)},
                             {"p_asymptotic", number(q.mann_whitney->p_value)},
                             {"common_language", number(q.mann_whitney->cles)},
                             {"rank_biserial", number(q.mann_whitney->rank_biserial)}};
    else
        o["mann_whitney"] = nullptr;
    if (q.ks)
        o["ks"] = {{"D", number(q.ks->d)},
                   {"p", number(q.ks->p_value_auto)},
                   {"exact", !std::isnan(q.ks->p_exact)},
                   {"p_asymptotic", number(q.ks->p_value)}};
    else
        o["ks"] = nullptr;
    o["cohen_d"] = number(q.cohen_d);
    if (q.wilcoxon)
        o["wilcoxon"] = {{"n", q.wilcoxon->n},
                         {"W", number(q.wilcoxon->w)},
                         {"p", number(q.wilcoxon->p_value)},
                         {"exact", q.wilcoxon->exact},
                         {"matched_rank_biserial", number(q.wilcoxon->matched_rank_biserial)},
                         {"median_difference", number(q.wilcoxon->median_difference)}};
    else
        o["wilcoxon"] = nullptr;
    return o;
}

double fraction(std::int64_t k, std::int64_t n) {
    return n > 0 ? static_cast<double>(k) / static_cast<double>(n) : nan;
}

Json proportion_comparison_json(const StudyStats& s, const ProportionComparison& q) {
    const double fa = fraction(q.k_a, q.n_a), fb = fraction(q.k_b, q.n_b);
    Json o{
        {"proportion", q.proportion},
        {"a", cell_ref(s.cells[q.a])},
        {"b", cell_ref(s.cells[q.b])},
        {"k_a", q.k_a},
        {"n_a", q.n_a},
        {"k_b", q.k_b},
        {"n_b", q.n_b},
        {"fraction_a", number(fa)},
        {"fraction_b", number(fb)},
        {"difference", number(fa - fb)},
        {"fisher", {{"p", number(q.fisher.p_value)}, {"odds_ratio", number(q.fisher.odds_ratio)}}}};
    if (q.only_a)
        o["paired"] = {{"only_a", *q.only_a}, {"only_b", *q.only_b}, {"mcnemar_p", q.mcnemar_p}};
    else
        o["paired"] = nullptr;
    return o;
}

Json two_factor_json(const StudyStats& s, const TwoFactor& t) {
    Json mechanism = Json::array();
    for (const MechanismSwitch& m : t.switches) {
        const ProportionComparison& q = s.proportion_comparisons[m.comparison];
        mechanism.push_back({{"case", m.case_name},
                             {"variant_a", s.cells[m.a].variant},
                             {"variant_b", s.cells[m.b].variant},
                             {"interface_first_a", number(fraction(q.k_a, q.n_a))},
                             {"interface_first_b", number(fraction(q.k_b, q.n_b))},
                             {"test", q.only_a ? "mcnemar" : "fisher"},
                             {"p", number(q.only_a ? q.mcnemar_p : q.fisher.p_value)},
                             {"switches", m.switches}});
    }
    Json every = Json::array();
    for (const auto& [variants, holds] : t.switches_in_every_case)
        every.push_back(
            {{"variant_a", variants.first}, {"variant_b", variants.second}, {"holds", holds}});
    Json interactions = Json::array();
    for (const Interaction& it : t.interactions) {
        Json cases = Json::array();
        for (std::size_t k = 0; k < it.cases.size(); ++k)
            cases.push_back({{"case", it.cases[k]},
                             {"n", it.n[k]},
                             {"median_difference", number(it.median_difference[k])}});
        interactions.push_back({{"quantity", it.quantity},
                                {"variant_a", it.variant_a},
                                {"variant_b", it.variant_b},
                                {"cases", cases},
                                {"kruskal",
                                 {{"groups", it.kruskal.groups},
                                  {"n", it.kruskal.n},
                                  {"H", number(it.kruskal.h)},
                                  {"p", number(it.kruskal.p_value)}}}});
    }
    return {{"cases", t.cases},
            {"variants", t.variants},
            {"mechanism", mechanism},
            {"switches_in_every_case", every},
            {"interactions", interactions}};
}

Json cross_check_json(const CrossCheckCell& x) {
    Json quantities = Json::object();
    for (const PairedQuantity& q : x.quantities) {
        Json reference = Json::array(), check = Json::array();
        for (std::size_t k = 0; k < q.reference.size(); ++k) {
            reference.push_back(number(q.reference[k]));
            check.push_back(number(q.check[k]));
        }
        quantities[q.quantity] = {{"relation", q.ratio ? "ratio" : "difference"},
                                  {"n", q.reference.size()},
                                  {"mean", number(q.mean)},
                                  {"ci", pair(q.low, q.high)},
                                  {"reference", reference},
                                  {"check", check}};
    }
    Json agreements = Json::object();
    for (const PairedAgreement& a : x.agreements)
        agreements[a.column] = {{"agree", a.agree},
                                {"n", a.n},
                                {"fraction", number(fraction(a.agree, a.n))},
                                {"ci", pair(a.ci.low, a.ci.high)}};
    Json sites = Json::array();
    for (const double d : x.site_distance)
        sites.push_back(number(d));
    return {{"case", x.case_name},
            {"variant", x.variant},
            {"companion", x.companion},
            {"name", x.name},
            {"solver", x.solver},
            {"duration", number(x.duration)},
            {"companion_solver", x.companion_solver},
            {"companion_duration", number(x.companion_duration)},
            {"pairs", x.pairs},
            {"quantities", quantities},
            {"agreements", agreements},
            {"site_distance", sites}};
}

Json precision_json(const PrecisionSummary& p) {
    Json cells = Json::array();
    for (const PrecisionCell& c : p.cells) {
        Json quantities = Json::array();
        const io::CellPrecision& o = c.outcome;
        for (std::size_t k = 0; k < o.quantities.size(); ++k)
            quantities.push_back({{"quantity", o.quantities[k]},
                                  {"n", o.n[k]},
                                  {"estimate", number(o.estimate[k])},
                                  {"half_width", number(o.half_width[k])},
                                  {"target", number(o.target[k])},
                                  {"reached", o.reached[k] != 0}});
        cells.push_back({{"case", c.case_name},
                         {"variant", c.variant},
                         {"realisations", c.realisations},
                         {"stopped", o.stopped},
                         {"rounds", o.rounds},
                         {"quantities", quantities}});
    }
    return {{"quantities", p.quantities},
            {"relative_half_width", p.relative_half_width},
            {"proportion_half_width", p.proportion_half_width},
            {"level", p.level},
            {"first_round", p.first_round},
            {"round", p.round},
            {"max_realisations", p.max_realisations},
            {"cells", cells}};
}

// What the columns and proportions mean (studies/quantities.hpp): the report's labels, units
// and glossary.
Json glossary_json() {
    Json quantities = Json::object();
    for (const QuantityInfo& q : quantity_table())
        quantities[q.name] = {{"label", q.label},
                              {"unit", q.unit},
                              {"display_unit", q.display_unit},
                              {"display_scale", q.display_scale},
                              {"bookkeeping", q.bookkeeping},
                              {"fitted", q.fitted},
                              {"compared", q.compared},
                              {"definition", q.definition}};
    Json proportions = Json::object();
    for (const ProportionInfo& p : proportion_table()) {
        Json e{{"label", p.label}, {"column", p.column}};
        if (p.equals)
            e["equals"] = p.equals;
        else
            e["at_least"] = p.at_least;
        e["definition"] = p.definition;
        proportions[p.name] = e;
    }
    return {{"quantities", quantities}, {"proportions", proportions}};
}

} // namespace

std::string to_json(const StudyStats& s) {
    const AnalysisOptions& op = s.options;
    Json o;
    o["study"] = {{"name", s.study_name},
                  {"hash", s.study_hash},
                  {"level", op.level},
                  {"resamples", op.resamples},
                  {"seed", op.seed},
                  {"relative_half_width", op.relative_half_width},
                  {"proportion_half_width", op.proportion_half_width}};
    o["glossary"] = glossary_json();
    Json cells = Json::array();
    for (const CellStats& c : s.cells)
        cells.push_back(cell_json(c));
    o["cases"] = cells;
    Json comparisons = Json::array();
    for (const QuantityComparison& q : s.comparisons)
        comparisons.push_back(comparison_json(s, q));
    o["comparisons"] = comparisons;
    Json proportions = Json::array();
    for (const ProportionComparison& q : s.proportion_comparisons)
        proportions.push_back(proportion_comparison_json(s, q));
    o["proportion_comparisons"] = proportions;
    o["two_factor"] = s.two_factor ? two_factor_json(s, *s.two_factor) : Json(nullptr);
    if (s.cross_checks.empty()) {
        o["cross_check"] = nullptr;
    } else {
        Json cells = Json::array();
        for (const CrossCheckCell& x : s.cross_checks)
            cells.push_back(cross_check_json(x));
        o["cross_check"] = {{"cells", cells}, {"pooled", cross_check_json(*s.cross_check_pooled)}};
    }
    o["precision"] = s.precision ? precision_json(*s.precision) : Json(nullptr);
    return o.dump(1) + "\n";
}

// --- terminal tables and CSV ---------------------------------------------------------------

namespace {

// v by a printf format taking a precision ("%.*g", "%.*f"), or `missing` when it is not finite:
// an empty CSV cell, a dash in the tables.
std::string printed(double v, const char* format, int precision, const char* missing) {
    if (!std::isfinite(v))
        return missing;
    char buf[48];
    std::snprintf(buf, sizeof buf, format, precision, v);
    return buf;
}

// Every digit that tells doubles apart, so the CSV reads back to the same values.
constexpr int round_trip_digits = 17;

struct Display {
    double scale;
    std::string unit;
};
Display display_of(const std::string& name) {
    const QuantityInfo* q = quantity_info(name);
    return q ? Display{q->display_scale, q->display_unit} : Display{1.0, ""};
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

// A shown value: three significant digits, or one decimal above 100.
std::string shown(double v) {
    return std::isfinite(v) && std::abs(v) >= 100.0 ? fixed(v, 1) : general(v);
}

std::string padded(const std::string& s, std::size_t w) {
    return s.size() >= w ? s + " " : s + std::string(w - s.size(), ' ');
}

std::string csv_number(double v) {
    return printed(v, "%.*g", round_trip_digits, "");
}

const QuantityStats* find_quantity(const CellStats& c, const std::string& name) {
    for (const auto& q : c.quantities)
        if (q.name == name)
            return &q;
    return nullptr;
}

// The rows of a cell's table: the compared quantities, then the strength-like ones.
std::vector<std::string> shown_quantities() {
    std::vector<std::string> out;
    for (const QuantityInfo& q : quantity_table())
        if (q.compared || (q.fitted && !std::string(q.unit).empty() && std::string(q.unit) != "N"))
            out.emplace_back(q.name);
    return out;
}

void cell_text(std::ostringstream& o, const CellStats& c) {
    o << "\n" << cell_name(c) << ": " << c.ran << " of " << c.realisations << " ran (";
    bool first = true;
    for (const auto& [st, n] : c.statuses) {
        o << (first ? "" : ", ") << st << " " << n;
        first = false;
    }
    o << ")\n";
    o << "  " << padded("quantity", 44) << padded("n", 4) << padded("mean", 9)
      << padded("CI of mean", 18) << padded("CoV", 7) << padded("median", 9)
      << padded("Weibull m [CI]", 20) << "needed\n";
    for (const std::string& name : shown_quantities()) {
        const QuantityStats* q = find_quantity(c, name);
        if (!q)
            continue;
        const Display d = display_of(name);
        const stats::Summary& m = q->summary;
        const std::string label = name + (d.unit.empty() ? "" : " [" + d.unit + "]");
        const std::string ci = q->mean_ci ? shown(d.scale * q->mean_ci->low) + " - " +
                                                shown(d.scale * q->mean_ci->high)
                                          : "-";
        std::string weibull = "-";
        if (q->fits) {
            const auto& w = q->fits->weibull;
            weibull = fixed(w.modulus, 1) + " [" + fixed(w.modulus_ci.low, 1) + ", " +
                      fixed(w.modulus_ci.high, 1) + "]";
        }
        o << "  " << padded(label, 44) << padded(std::to_string(m.n), 4)
          << padded(shown(d.scale * m.mean), 9) << padded(ci, 18) << padded(fixed(m.cov, 3), 7)
          << padded(shown(d.scale * m.median), 9) << padded(weibull, 20)
          << (q->realisations_needed ? std::to_string(q->realisations_needed) : "-") << "\n";
    }
    for (const ProportionStats& p : c.proportions)
        o << "  " << padded(p.name, 44) << p.k << "/" << p.n << " = " << fixed(p.fraction, 2)
          << " [" << fixed(p.ci.low, 2) << ", " << fixed(p.ci.high, 2) << "]"
          << (p.realisations_needed ? ", needs " + std::to_string(p.realisations_needed) : "")
          << "\n";
    o << "  main crack orientation (axial): mean " << fixed(c.orientation.mean_direction, 1)
      << " deg to the load axis, R " << fixed(c.orientation.resultant_length, 2)
      << ", circular std " << fixed(c.orientation.circular_std, 1) << " deg, Rayleigh p "
      << general(c.orientation.rayleigh_p) << "\n";
    for (const auto& [name, v] : c.variance)
        o << "  variance of " << name << ": layout " << fixed(100.0 * v.share_between, 0)
          << " %, packing " << fixed(100.0 * v.share_within, 0) << " % (" << v.groups
          << " layouts, F " << general(v.f_statistic) << ", p " << general(v.p_value) << ")\n";
}

void comparisons_text(std::ostringstream& o, const StudyStats& s) {
    if (s.comparisons.empty())
        return;
    o << "\ncomparisons (Mann-Whitney U, two-sample KS, Cohen's d, effect sizes first; "
         "p-values exact for small samples; variants on the same packings also paired):\n";
    o << "  " << padded("quantity", 31) << padded("a vs b", 40) << padded("median a/b", 20)
      << padded("P(a>b)", 8) << padded("d", 7) << padded("p (MW)", 9) << padded("p (KS)", 9)
      << "\n";
    for (const QuantityComparison& q : s.comparisons) {
        const Display d = display_of(q.quantity);
        const std::string ab = cell_name(s.cells[q.a]) + " vs " + cell_name(s.cells[q.b]);
        o << "  " << padded(q.quantity, 31) << padded(ab, 40)
          << padded(shown(d.scale * q.median_a) + "/" + shown(d.scale * q.median_b) + " " + d.unit,
                    20);
        if (q.mann_whitney)
            o << padded(fixed(q.mann_whitney->cles, 2), 8) << padded(fixed(q.cohen_d, 2), 7)
              << padded(general(q.mann_whitney->p_value_auto), 9)
              << padded(general(q.ks->p_value_auto), 9);
        else
            o << "(too few values) ";
        if (q.wilcoxon)
            o << "paired: Wilcoxon p " << general(q.wilcoxon->p_value) << " (n " << q.wilcoxon->n
              << ")";
        o << "\n";
    }
    for (const ProportionComparison& q : s.proportion_comparisons) {
        const std::string ab = cell_name(s.cells[q.a]) + " vs " + cell_name(s.cells[q.b]);
        o << "  " << padded(q.proportion, 31) << padded(ab, 40) << q.k_a << "/" << q.n_a << " vs "
          << q.k_b << "/" << q.n_b << ", Fisher p " << general(q.fisher.p_value);
        if (q.only_a)
            o << ", paired: McNemar p " << general(q.mcnemar_p) << " (" << *q.only_a << " vs "
              << *q.only_b << " discordant)";
        o << "\n";
    }
}

void two_factor_text(std::ostringstream& o, const StudyStats& s) {
    if (!s.two_factor)
        return;
    const TwoFactor& t = *s.two_factor;
    o << "\ntwo factors: cases x variants; does the variant switch the first mechanism?\n";
    for (const MechanismSwitch& m : t.switches) {
        const ProportionComparison& q = s.proportion_comparisons[m.comparison];
        o << "  " << padded(m.case_name, 16) << s.cells[m.a].variant << " " << q.k_a << "/" << q.n_a
          << " vs " << s.cells[m.b].variant << " " << q.k_b << "/" << q.n_b << " interface first, "
          << (q.only_a ? "McNemar" : "Fisher") << " p "
          << general(q.only_a ? q.mcnemar_p : q.fisher.p_value) << ": "
          << (m.switches ? "switches" : "does not switch") << "\n";
    }
    for (const auto& [variants, holds] : t.switches_in_every_case)
        o << "  " << variants.first << " vs " << variants.second << ": "
          << (holds ? "switches the first mechanism in every case"
                    : "does not switch it in every case")
          << "\n";
    for (const Interaction& it : t.interactions)
        o << "  interaction " << padded(it.quantity, 31) << "does " << it.variant_a << " - "
          << it.variant_b << " (paired) differ between the cases? Kruskal-Wallis p "
          << general(it.kruskal.p_value) << "\n";
}

void cross_check_text(std::ostringstream& o, const StudyStats& s) {
    std::vector<CrossCheckCell> shown = s.cross_checks;
    if (s.cross_check_pooled)
        shown.push_back(*s.cross_check_pooled);
    for (const CrossCheckCell& x : shown) {
        if (&x == &shown.back() && s.cross_check_pooled) {
            o << "\ncross-check, every cell's pairs pooled (" << x.pairs << " pairs):\n";
        } else {
            o << "\ncross-check " << x.case_name << "/" << x.companion << " ("
              << x.companion_solver << ", " << general(x.companion_duration) << " T) against "
              << x.case_name << "/" << x.variant << " (" << x.solver << "), " << x.pairs
              << " pairs:\n";
        }
        for (const PairedQuantity& q : x.quantities)
            o << "  " << padded(q.quantity, 31) << (q.ratio ? "ratio " : "difference ")
              << general(q.mean) << " [" << general(q.low) << ", " << general(q.high) << "] (n "
              << q.reference.size() << ")\n";
        for (const PairedAgreement& a : x.agreements)
            o << "  " << padded(a.column, 31) << "agrees " << a.agree << "/" << a.n << " ["
              << fixed(a.ci.low, 2) << ", " << fixed(a.ci.high, 2) << "]\n";
    }
}

void precision_text(std::ostringstream& o, const StudyStats& s) {
    if (!s.precision)
        return;
    o << "\nprecision targets (rounds of " << s.precision->round << " up to "
      << s.precision->max_realisations << " per cell):\n";
    for (const PrecisionCell& c : s.precision->cells) {
        o << "  " << padded(c.case_name + "/" + c.variant, 30) << c.realisations
          << " realisations, " << c.outcome.stopped << ":";
        for (std::size_t k = 0; k < c.outcome.quantities.size(); ++k)
            o << " " << c.outcome.quantities[k] << " +-" << general(c.outcome.half_width[k])
              << (c.outcome.reached[k] ? " (reached)" : " (not reached)");
        o << "\n";
    }
}

} // namespace

std::string to_text(const StudyStats& s) {
    std::ostringstream o;
    const int pct = static_cast<int>(std::lround(100.0 * s.options.level));
    o << "study '" << s.study_name << "' (hash " << s.study_hash << "): " << s.cells.size()
      << " cells, " << pct << " % intervals (" << s.options.resamples
      << " bootstrap resamples, seed " << s.options.seed << ")\n";
    for (const CellStats& c : s.cells)
        cell_text(o, c);
    comparisons_text(o, s);
    two_factor_text(o, s);
    cross_check_text(o, s);
    precision_text(o, s);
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
        f << "case,variant,quantity,unit,n,dropped,mean,std,cov,median,q05,q25,q75,q95,min,max,"
             "skewness,mean_ci_low,mean_ci_high,median_ci_low,median_ci_high,weibull_modulus,"
             "weibull_modulus_low,weibull_modulus_high,weibull_scale,weibull_scale_low,"
             "weibull_scale_high,aic_weibull,aic_normal,aic_lognormal,best_fit,weibull_ks,"
             "weibull_ks_p,weibull_ad,weibull_ad_p,realisations_needed\n";
        for (const CellStats& c : s.cells)
            for (const QuantityStats& q : c.quantities) {
                const stats::Summary& m = q.summary;
                const QuantityInfo* info = quantity_info(q.name);
                f << c.case_name << ',' << c.variant << ',' << q.name << ','
                  << (info ? info->unit : "") << ',' << m.n << ',' << m.dropped;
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
        std::ofstream f = open("proportions.csv");
        f << "case,variant,proportion,k,n,fraction,low,high,realisations_needed\n";
        for (const CellStats& c : s.cells)
            for (const ProportionStats& p : c.proportions)
                f << c.case_name << ',' << c.variant << ',' << p.name << ',' << p.k << ',' << p.n
                  << ',' << csv_number(p.fraction) << ',' << csv_number(p.ci.low) << ','
                  << csv_number(p.ci.high) << ','
                  << (p.realisations_needed ? std::to_string(p.realisations_needed) : "") << '\n';
    }
    {
        std::ofstream f = open("comparisons.csv");
        f << "quantity,case_a,variant_a,case_b,variant_b,n_a,n_b,mean_a,mean_b,median_a,"
             "median_b,mann_whitney_u,mann_whitney_p,common_language,rank_biserial,ks_d,ks_p,"
             "cohen_d,wilcoxon_n,wilcoxon_w,wilcoxon_p,matched_rank_biserial,median_difference\n";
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
            f << '\n';
        }
    }
    {
        std::ofstream f = open("proportion_comparisons.csv");
        f << "proportion,case_a,variant_a,case_b,variant_b,k_a,n_a,k_b,n_b,fisher_p,odds_ratio,"
             "only_a,only_b,mcnemar_p\n";
        for (const ProportionComparison& q : s.proportion_comparisons) {
            const CellStats &a = s.cells[q.a], &b = s.cells[q.b];
            f << q.proportion << ',' << a.case_name << ',' << a.variant << ',' << b.case_name << ','
              << b.variant << ',' << q.k_a << ',' << q.n_a << ',' << q.k_b << ',' << q.n_b << ','
              << csv_number(q.fisher.p_value) << ',' << csv_number(q.fisher.odds_ratio) << ',';
            if (q.only_a)
                f << *q.only_a << ',' << *q.only_b << ',' << csv_number(q.mcnemar_p);
            else
                f << ",,";
            f << '\n';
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
