#include "study.hpp"

#include "config/keys.hpp"
#include "config/load.hpp"
#include "core/seeds.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <limits>
#include <set>
#include <sstream>

namespace cdem::study {

namespace {

std::string at(const std::string& source, const toml::node& node) {
    const auto& b = node.source().begin;
    return source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column);
}

std::string shown(const toml::node& node) {
    std::ostringstream s;
    if (node.is_string())
        s << '"' << *node.value<std::string>() << '"';
    else if (node.is_table())
        s << "a table";
    else if (node.is_array())
        s << "an array";
    else
        node.visit([&](const auto& v) { s << v; });
    return s.str();
}

constexpr const char* study_keys[] = {"name",       "seed",      "realisations",
                                      "vary",       "layouts",   "paired_variants",
                                      "time_limit", "precision", "cross_check"};
constexpr const char* vary_choices[] = {"packing", "fibre_layout", "both", "nested"};
constexpr const char* precision_keys =
    "quantities, relative_half_width, proportion_half_width, level, round, max_realisations";
// The table's bookkeeping columns (io/study_file.cpp): not results a precision can aim at.
constexpr const char* bookkeeping_columns[] = {
    "realisation", "packing_seed", "fibre_seed", "status", "message", "record", "run_time", "host"};
constexpr std::size_t most_variants = 10'000;
constexpr std::size_t name_length = 64;

bool valid_name(const std::string& n) {
    return !n.empty() && n.size() <= name_length && std::all_of(n.begin(), n.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
}

// A column of the realisations table: a /summary attribute's name.
bool valid_column(const std::string& n) {
    return !n.empty() && n.size() <= name_length && std::all_of(n.begin(), n.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
    });
}

// A text value a proportion counts: printable, without spaces.
bool valid_value(const std::string& v) {
    return !v.empty() && v.size() <= 256 && std::all_of(v.begin(), v.end(), [](char c) {
        return std::isgraph(static_cast<unsigned char>(c)) != 0;
    });
}

std::string joined(const std::vector<std::string>& items, const std::string& separator) {
    std::string out;
    for (const std::string& item : items)
        out += (out.empty() ? "" : separator) + item;
    return out;
}

struct Reader {
    std::string source;

    [[noreturn]] void fail(const toml::node& node, const std::string& key,
                           const std::string& accepted) const {
        throw StudyError(at(source, node) + ": " + key + " = " + shown(node) + ": expected " +
                         accepted);
    }
    std::string text(const toml::node& node, const std::string& key) const {
        if (!node.is_string())
            fail(node, key, "a string");
        return *node.value<std::string>();
    }
    std::string name(const toml::node& node, const std::string& key) const {
        const std::string n = text(node, key);
        if (!valid_name(n))
            fail(node, key, "a name of 1 to 64 characters among a-z, 0-9, '_' and '-'");
        return n;
    }
    std::int64_t integer(const toml::node& node, const std::string& key, std::int64_t min,
                         std::int64_t max) const {
        if (!node.is_integer())
            fail(node, key, "an integer");
        const std::int64_t v = *node.value<std::int64_t>();
        if (v < min || v > max)
            fail(node, key,
                 "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
        return v;
    }
    // A number in (low, high) or [low, high] (closed at a bound when its flag says so).
    double real(const toml::node& node, const std::string& key, double low, double high,
                bool closed_low, bool closed_high, const std::string& accepted) const {
        if (!node.is_number())
            fail(node, key, accepted);
        // value<double>() is empty for an integer beyond 2^53, which no double holds exactly.
        const double v = node.is_integer() ? static_cast<double>(*node.value_exact<std::int64_t>())
                                           : *node.value_exact<double>();
        const bool above = closed_low ? v >= low : v > low;
        const bool below = closed_high ? v <= high : v < high;
        if (!(above && below))
            fail(node, key, accepted);
        return v;
    }
    std::vector<std::string> strings(const toml::node& node, const std::string& key,
                                     const std::string& accepted) const {
        const toml::array* a = node.as_array();
        if (!a || a->empty())
            fail(node, key, accepted);
        std::vector<std::string> out;
        for (const toml::node& item : *a)
            out.push_back(text(item, key + "[]"));
        return out;
    }
    std::vector<std::string> overrides(const toml::node& node, const std::string& key) const {
        const toml::array* a = node.as_array();
        if (!a)
            fail(node, key, "an array of \"key=value\" strings");
        std::vector<std::string> out;
        for (const toml::node& item : *a) {
            const std::string s = text(item, key + "[]");
            if (s.find('=') == std::string::npos || s.front() == '=')
                fail(item, key + "[]", "\"key=value\", as cdem run --set");
            out.push_back(s);
        }
        return out;
    }
};

// study.precision.quantities: "column" or "column=value", each once, no bookkeeping column.
std::vector<std::string> parse_quantities(const toml::node& node, const Reader& r) {
    const std::string key = "study.precision.quantities";
    const std::string accepted =
        "an array of quantities: numeric columns of the realisations table (the records' /summary "
        "attributes, e.g. \"peak_load\") or proportions \"column=value\" (e.g. "
        "\"first_mechanism=interface_onset\")";
    const toml::array* a = node.as_array();
    if (!a || a->empty())
        r.fail(node, key, accepted);
    std::vector<std::string> out;
    for (const toml::node& item : *a) {
        const std::string q = r.text(item, key + "[]");
        const QuantityName parts = parse_quantity(q);
        if (!valid_column(parts.column) || (parts.proportion && !valid_value(parts.value)))
            r.fail(item, key + "[]",
                   "\"column\" or \"column=value\": a column of 1 to 64 characters among a-z, "
                   "0-9 and '_', a value without spaces");
        if (std::find(std::begin(bookkeeping_columns), std::end(bookkeeping_columns),
                      parts.column) != std::end(bookkeeping_columns))
            r.fail(
                item, key + "[]",
                "a result of the realisations, not a bookkeeping column (" +
                    joined({std::begin(bookkeeping_columns), std::end(bookkeeping_columns)}, ", ") +
                    ")");
        if (std::find(out.begin(), out.end(), q) != out.end())
            r.fail(item, key + "[]", "each quantity once");
        out.push_back(q);
    }
    return out;
}

PrecisionTarget parse_precision(const toml::node& node, const Reader& r) {
    const toml::table* t = node.as_table();
    if (!t)
        r.fail(node, "study.precision",
               std::string("a table [study.precision]: ") + precision_keys);
    PrecisionTarget p;
    bool has_quantities = false, has_cap = false;
    constexpr double infinity = std::numeric_limits<double>::infinity();
    for (const auto& [key, value] : *t) {
        const std::string k(key.str());
        const std::string full = "study.precision." + k;
        if (k == "quantities") {
            p.quantities = parse_quantities(value, r);
            has_quantities = true;
        } else if (k == "relative_half_width")
            p.relative_half_width =
                r.real(value, full, 0.0, infinity, false, false, "a number > 0 (0.05: ±5 %)");
        else if (k == "proportion_half_width")
            p.proportion_half_width = r.real(value, full, 0.0, 0.5, false, true,
                                             "a number in (0, 0.5] (an interval of a proportion "
                                             "is at most 1 wide)");
        else if (k == "level")
            p.level = r.real(value, full, 0.0, 1.0, false, false, "a number in (0, 1), e.g. 0.95");
        else if (k == "round")
            p.round = r.integer(value, full, 1, 1'000'000);
        else if (k == "max_realisations") {
            p.max_realisations = r.integer(value, full, 1, 1'000'000);
            has_cap = true;
        } else
            throw StudyError(at(r.source, value) + ": unknown key '" + full +
                             "'; accepted: " + precision_keys);
    }
    if (!has_quantities || !has_cap)
        throw StudyError(at(r.source, node) +
                         ": [study.precision] needs quantities and "
                         "max_realisations (the cap per cell); accepted: " +
                         precision_keys);
    return p;
}

CrossCheck parse_cross_check(const toml::node& node, const Reader& r) {
    const toml::table* t = node.as_table();
    if (!t)
        r.fail(node, "study.cross_check", "a table [study.cross_check]: name, realisations, set");
    CrossCheck c;
    bool has_name = false, has_count = false;
    for (const auto& [key, value] : *t) {
        const std::string k(key.str());
        const std::string full = "study.cross_check." + k;
        if (k == "name") {
            c.name = r.name(value, full);
            has_name = true;
        } else if (k == "realisations") {
            c.realisations = r.integer(value, full, 1, 1'000'000);
            has_count = true;
        } else if (k == "set")
            c.overrides = r.overrides(value, full);
        else
            throw StudyError(at(r.source, value) + ": unknown key '" + full +
                             "'; accepted: name, realisations, set");
    }
    if (!has_name || !has_count)
        throw StudyError(at(r.source, node) +
                         ": [study.cross_check] needs name and realisations (and set)");
    return c;
}

// What the keys of [study] ask together.
void check_definition(const StudyDefinition& d, const std::string& source) {
    const std::string n = std::to_string(d.realisations);
    if (d.vary == "nested" && d.realisations % d.layouts != 0)
        throw StudyError(source + ": study.vary = \"nested\" needs study.realisations (" + n +
                         ") to be a multiple of study.layouts (" + std::to_string(d.layouts) + ")");
    if (d.precision) {
        const PrecisionTarget& p = *d.precision;
        if (p.max_realisations < d.realisations)
            throw StudyError(source + ": study.precision.max_realisations = " +
                             std::to_string(p.max_realisations) +
                             ": expected at least study.realisations (" + n + ", the first round)");
        const std::int64_t block = d.realisations / d.layouts;
        if (d.vary == "nested" && (p.round % block != 0 || p.max_realisations % block != 0))
            throw StudyError(source +
                             ": study.vary = \"nested\" with a precision target needs "
                             "study.precision.round (" +
                             std::to_string(p.round) + ") and max_realisations (" +
                             std::to_string(p.max_realisations) +
                             ") to be multiples of the packings per layout (" +
                             std::to_string(block) + "): every layout gets all its packings");
    }
    if (d.cross_check && d.cross_check->realisations > d.realisations)
        throw StudyError(source + ": study.cross_check.realisations = " +
                         std::to_string(d.cross_check->realisations) +
                         ": expected at most study.realisations (" + n +
                         "): a companion runs realisations its parent always runs");
}

StudyDefinition parse_definition(const toml::table& root, const std::string& source) {
    const Reader r{source};
    StudyDefinition d;
    for (const auto& [key, node] : root) {
        const std::string k(key.str());
        if (k != "study" && k != "case" && k != "variant" && k != "sweep" && k != "cell")
            throw StudyError(at(source, node) + ": unknown table '" + k +
                             "'; accepted: [study], [[case]], [[variant]], [[sweep]]");
    }
    const toml::table* study = root["study"].as_table();
    if (!study)
        throw StudyError(source + ": no [study] table (name, seed, realisations, ...)");
    bool has_name = false;
    for (const auto& [key, node] : *study) {
        const std::string k(key.str());
        const std::string full = "study." + k;
        if (k == "name") {
            d.name = r.name(node, full);
            has_name = true;
        } else if (k == "seed")
            d.seed = r.integer(node, full, 0, 9'000'000'000'000'000'000);
        else if (k == "realisations")
            d.realisations = r.integer(node, full, 1, 1'000'000);
        else if (k == "layouts")
            d.layouts = r.integer(node, full, 1, 1'000'000);
        else if (k == "vary") {
            d.vary = r.text(node, full);
            if (std::find(std::begin(vary_choices), std::end(vary_choices), d.vary) ==
                std::end(vary_choices))
                r.fail(node, full, "one of \"packing\", \"fibre_layout\", \"both\", \"nested\"");
        } else if (k == "paired_variants") {
            if (!node.is_boolean())
                r.fail(node, full, "true or false");
            d.paired_variants = *node.value<bool>();
        } else if (k == "time_limit")
            d.time_limit = r.real(node, full, 0.0, std::numeric_limits<double>::infinity(), true,
                                  true, "a number of seconds >= 0 (0: no limit)");
        else if (k == "precision")
            d.precision = parse_precision(node, r);
        else if (k == "cross_check")
            d.cross_check = parse_cross_check(node, r);
        else
            throw StudyError(at(source, node) + ": unknown key '" + full + "'; accepted: " +
                             joined({std::begin(study_keys), std::end(study_keys)}, ", "));
    }
    if (!has_name)
        throw StudyError(source + ": [study] needs a name (study.name = \"...\")");
    check_definition(d, source);
    return d;
}

std::vector<CaseEntry> parse_cases(const toml::table& root, const std::string& source) {
    const Reader r{source};
    const toml::array* cases = root["case"].as_array();
    if (!cases || cases->empty())
        throw StudyError(source + ": no [[case]] entries (each: name, config, optional set)");
    std::vector<CaseEntry> out;
    std::set<std::string> names;
    for (const toml::node& node : *cases) {
        const toml::table* t = node.as_table();
        if (!t)
            r.fail(node, "case", "[[case]] tables");
        CaseEntry c;
        for (const auto& [key, value] : *t) {
            const std::string k(key.str());
            if (k == "name")
                c.name = r.name(value, "case.name");
            else if (k == "config")
                c.config = r.text(value, "case.config");
            else if (k == "set")
                c.overrides = r.overrides(value, "case.set");
            else
                throw StudyError(at(source, value) + ": unknown key 'case." + k +
                                 "'; accepted: name, config, set");
        }
        if (c.name.empty() || c.config.empty())
            throw StudyError(at(source, node) + ": a [[case]] needs name and config");
        if (!names.insert(c.name).second)
            throw StudyError(at(source, node) + ": case.name = \"" + c.name +
                             "\" given twice: names must be unique");
        out.push_back(std::move(c));
    }
    return out;
}

std::vector<VariantEntry> parse_variants(const toml::table& root, const std::string& source) {
    const Reader r{source};
    std::vector<VariantEntry> out;
    if (const toml::node* node = root.get("variant")) {
        const toml::array* variants = node->as_array();
        if (!variants)
            r.fail(*node, "variant", "[[variant]] tables");
        std::set<std::string> names;
        for (const toml::node& v : *variants) {
            const toml::table* t = v.as_table();
            if (!t)
                r.fail(v, "variant", "[[variant]] tables");
            VariantEntry e;
            for (const auto& [key, value] : *t) {
                const std::string k(key.str());
                if (k == "name")
                    e.name = r.name(value, "variant.name");
                else if (k == "set")
                    e.overrides = r.overrides(value, "variant.set");
                else
                    throw StudyError(at(source, value) + ": unknown key 'variant." + k +
                                     "'; accepted: name, set");
            }
            if (e.name.empty())
                throw StudyError(at(source, v) + ": a [[variant]] needs a name");
            if (!names.insert(e.name).second)
                throw StudyError(at(source, v) + ": variant.name = \"" + e.name +
                                 "\" given twice: names must be unique");
            out.push_back(std::move(e));
        }
    }
    return out;
}

// A sweep value as `set` takes it: numbers in their shortest exact form, strings quoted.
std::string value_text(const toml::node& node) {
    if (node.is_integer())
        return std::to_string(*node.value_exact<std::int64_t>());
    if (node.is_floating_point())
        return config::format_number(*node.value_exact<double>());
    if (node.is_boolean())
        return *node.value_exact<bool>() ? "true" : "false";
    return config::quote_string(*node.value_exact<std::string>());
}

// The variant-name part of a value without a label: the key's last part and the value in
// [a-z0-9_] ("interface.strength" = 1.5e8: "strength_1p5e08").
std::string default_label(const std::string& key, const toml::node& node) {
    std::string out = key.substr(key.rfind('.') + 1) + "_";
    const std::string text = node.is_string() ? *node.value_exact<std::string>() : value_text(node);
    for (const char c : text) {
        const char l = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if ((l >= 'a' && l <= 'z') || (l >= '0' && l <= '9') || l == '_')
            out += l;
        else if (!node.is_string() && c == '.')
            out += 'p';
        else if (!node.is_string() && c == '-')
            out += 'm';
        else if (node.is_string() || c != '+')
            out += '_';
    }
    return out;
}

// sweep.labels: a name per value.
std::vector<std::string> sweep_labels(const toml::node& node, std::size_t values, const Reader& r) {
    const toml::array* l = node.as_array();
    if (!l || l->size() != values)
        r.fail(node, "sweep.labels",
               "an array of " + std::to_string(values) + " names, one per value");
    std::vector<std::string> out;
    for (const toml::node& label : *l)
        out.push_back(r.name(label, "sweep.labels[]"));
    return out;
}

SweepEntry parse_sweep(const toml::node& node, const Reader& r,
                       const std::vector<config::Key>& keys) {
    const toml::table* t = node.as_table();
    if (!t)
        r.fail(node, "sweep", "[[sweep]] tables (key, values, optional labels)");
    SweepEntry e;
    e.at = at(r.source, node);
    const toml::node* values = nullptr;
    const toml::node* labels = nullptr;
    for (const auto& [key, value] : *t) {
        const std::string k(key.str());
        if (k == "key") {
            e.key = r.text(value, "sweep.key");
            if (std::none_of(keys.begin(), keys.end(),
                             [&](const config::Key& c) { return c.path == e.key; }))
                r.fail(value, "sweep.key", "a config key (`cdem config --defaults` lists them)");
            if (e.key == "packing.seed" || e.key == "fibres.seed")
                r.fail(value, "sweep.key",
                       "a key the study does not set itself (each realisation's packing.seed "
                       "and fibres.seed derive from study.seed)");
        } else if (k == "values")
            values = &value;
        else if (k == "labels")
            labels = &value;
        else
            throw StudyError(at(r.source, value) + ": unknown key 'sweep." + k +
                             "'; accepted: key, values, labels");
    }
    if (e.key.empty() || !values)
        throw StudyError(e.at + ": a [[sweep]] needs key and values");
    const toml::array* a = values->as_array();
    if (!a || a->empty())
        r.fail(*values, "sweep.values", "a non-empty array of numbers, strings or booleans");
    for (const toml::node& v : *a) {
        if (!v.is_number() && !v.is_string() && !v.is_boolean())
            r.fail(v, "sweep.values[]", "a number, a string or a boolean");
        e.values.push_back(value_text(v));
        e.labels.push_back(default_label(e.key, v));
    }
    if (labels)
        e.labels = sweep_labels(*labels, a->size(), r);
    for (std::size_t k = 0; k < e.labels.size(); ++k)
        for (std::size_t j = 0; j < k; ++j)
            if (e.labels[j] == e.labels[k])
                r.fail(*a->get(k), "sweep.values[]",
                       "values whose labels differ (\"" + e.labels[k] + "\" is value " +
                           std::to_string(j + 1) + "'s too): give sweep.labels");
    return e;
}

std::vector<SweepEntry> parse_sweeps(const toml::table& root, const std::string& source) {
    const Reader r{source};
    std::vector<SweepEntry> out;
    const toml::node* node = root.get("sweep");
    if (!node)
        return out;
    const toml::array* sweeps = node->as_array();
    if (!sweeps)
        r.fail(*node, "sweep", "[[sweep]] tables (key, values, optional labels)");
    RunSettings settings;
    const std::vector<config::Key> keys = config::declare_keys(settings);
    std::size_t points = 1;
    for (const toml::node& s : *sweeps) {
        SweepEntry e = parse_sweep(s, r, keys);
        for (const SweepEntry& other : out)
            if (other.key == e.key)
                throw StudyError(e.at + ": sweep.key = \"" + e.key +
                                 "\" is swept by the [[sweep]] at " + other.at +
                                 " too: each key once");
        points *= e.values.size();
        if (points > most_variants)
            throw StudyError(e.at + ": the [[sweep]]s' grid has more than " +
                             std::to_string(most_variants) + " points: expected at most that");
        out.push_back(std::move(e));
    }
    return out;
}

// The grid of the sweeps (the first sweep's values varying slowest), each point a variant named
// by its labels joined with '_', its `set` a key=value per sweep.
std::vector<VariantEntry> sweep_grid(const std::vector<SweepEntry>& sweeps) {
    std::vector<VariantEntry> grid{{"", {}, ""}};
    std::string origin;
    for (const SweepEntry& s : sweeps)
        origin += (origin.empty() ? "[[sweep]] at " : ", ") + s.at + " (" + s.key + ")";
    for (const SweepEntry& s : sweeps) {
        std::vector<VariantEntry> next;
        for (const VariantEntry& point : grid)
            for (std::size_t k = 0; k < s.values.size(); ++k) {
                VariantEntry v = point;
                v.name += (v.name.empty() ? "" : "_") + s.labels[k];
                v.overrides.push_back(s.key + "=" + s.values[k]);
                v.origin = origin;
                next.push_back(std::move(v));
            }
        grid = std::move(next);
    }
    return grid;
}

// The variants of a study: the [[variant]]s, the sweeps' grid points, or their product
// ("<variant>_<point>", the variant's set first); "default" when there are neither.
std::vector<VariantEntry> combine_variants(const std::vector<VariantEntry>& written,
                                           const std::vector<SweepEntry>& sweeps,
                                           const std::string& source) {
    if (sweeps.empty())
        return written.empty() ? std::vector<VariantEntry>{{"default", {}, ""}} : written;
    for (const SweepEntry& s : sweeps)
        for (const VariantEntry& v : written)
            for (const std::string& o : v.overrides)
                if (o.rfind(s.key + "=", 0) == 0)
                    throw StudyError(s.at + ": sweep.key = \"" + s.key + "\": [[variant]] '" +
                                     v.name + "' sets it too (\"" + o +
                                     "\"): a key is swept or set by variants, not both");
    const std::vector<VariantEntry> grid = sweep_grid(sweeps);
    if (written.size() * grid.size() > most_variants)
        throw StudyError(source + ": " + std::to_string(written.size()) + " [[variant]]s × " +
                         std::to_string(grid.size()) + " sweep points: expected at most " +
                         std::to_string(most_variants) + " variants");
    std::vector<VariantEntry> out;
    if (written.empty())
        out = grid;
    for (const VariantEntry& v : written)
        for (const VariantEntry& point : grid) {
            VariantEntry e{v.name + "_" + point.name, v.overrides, point.origin};
            e.overrides.insert(e.overrides.end(), point.overrides.begin(), point.overrides.end());
            out.push_back(std::move(e));
        }
    std::set<std::string> names;
    for (const VariantEntry& v : out) {
        if (!valid_name(v.name))
            throw StudyError(v.origin + ": makes the variant name '" + v.name + "' (" +
                             std::to_string(v.name.size()) + " characters): expected at most " +
                             std::to_string(name_length) +
                             " characters among a-z, 0-9, '_' and '-': give shorter sweep.labels");
        if (!names.insert(v.name).second)
            throw StudyError(v.origin + ": makes the variant '" + v.name +
                             "' twice: names must be unique (give sweep.labels)");
    }
    return out;
}

toml::table parse_toml(const std::string& text, const std::string& source) {
    try {
        return toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        const auto& b = e.source().begin;
        throw StudyError(source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                         ": TOML syntax error: " + std::string(e.description()));
    }
}

// SplitMix-based FNV of the text, as 16 hex digits.
std::string hash_of(const std::string& text) {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx",
                  static_cast<unsigned long long>(seeds::splitmix64(seeds::fnv1a(text))));
    return out;
}

toml::array string_array(const std::vector<std::string>& items) {
    toml::array a;
    for (const std::string& item : items)
        a.push_back(item);
    return a;
}

// The self-contained definition: [study] (with what changes which realisations run: the
// precision target, the cross-check's name and count) and every cell's resolved config, in a
// fixed order. Sweeps and a cross-check's `set` are in the cells' configs.
std::string definition_text(const StudyDefinition& d, const std::vector<Cell>& cells) {
    toml::table study{{"name", d.name},
                      {"seed", d.seed},
                      {"realisations", d.realisations},
                      {"vary", d.vary},
                      {"layouts", d.layouts},
                      {"paired_variants", d.paired_variants},
                      {"time_limit", d.time_limit}};
    if (d.precision) {
        const PrecisionTarget& p = *d.precision;
        study.insert("precision", toml::table{{"quantities", string_array(p.quantities)},
                                              {"relative_half_width", p.relative_half_width},
                                              {"proportion_half_width", p.proportion_half_width},
                                              {"level", p.level},
                                              {"round", p.round},
                                              {"max_realisations", p.max_realisations}});
    }
    if (d.cross_check)
        study.insert("cross_check", toml::table{{"name", d.cross_check->name},
                                                {"realisations", d.cross_check->realisations}});
    toml::array cell_array;
    for (const Cell& c : cells) {
        toml::table t{{"case", c.case_name}, {"variant", c.variant}, {"config", c.config_toml}};
        if (!c.cross_check_of.empty())
            t.insert("cross_check_of", c.cross_check_of);
        cell_array.push_back(std::move(t));
    }
    toml::table root{{"study", std::move(study)}, {"cell", std::move(cell_array)}};
    std::ostringstream s;
    s << "# cdem study definition: self-contained (every cell's resolved config, materials\n"
      << "# inlined). Written by `cdem study`; its hash identifies the study.\n"
      << root << "\n";
    return s.str();
}

// A cell's resolved config: the case config under the overrides, checked for a study.
std::string resolve_cell(const std::filesystem::path& config, const std::string& case_name,
                         const VariantEntry& v, const std::vector<std::string>& overrides,
                         const std::string& source) {
    RunSettings s;
    try {
        s = config::load_file(config, overrides);
    } catch (const config::ConfigError& e) {
        throw StudyError(source + ": case '" + case_name + "', variant '" + v.name + "'" +
                         (v.origin.empty() ? "" : " (from the " + v.origin + ")") + ": " +
                         e.what());
    }
    if (s.loading.protocol != "failure")
        throw StudyError(source + ": case '" + case_name + "' (" + config.string() +
                         "): loading.protocol = \"" + s.loading.protocol +
                         "\"; a study runs cases to failure: expected \"failure\"");
    if (s.specimen.kind != "packing")
        throw StudyError(source + ": case '" + case_name + "' (" + config.string() +
                         "): specimen.kind = \"" + s.specimen.kind +
                         "\"; a study varies packings: expected \"packing\"");
    // Materials inlined: the resolved keys hold every value the file gave, so the cell reads
    // back without the material files (and from any folder).
    s.matrix.file.clear();
    s.fibre.file.clear();
    return config::to_toml(s, false);
}

// The cells of a case: each variant, followed by its cross-check companion if any.
void add_case_cells(const CaseEntry& c, const StudyDefinition& d, const std::filesystem::path& base,
                    const std::string& source, std::vector<Cell>& cells) {
    const std::filesystem::path config = base / c.config;
    for (const VariantEntry& v : d.variants) {
        std::vector<std::string> overrides = c.overrides;
        overrides.insert(overrides.end(), v.overrides.begin(), v.overrides.end());
        cells.push_back({c.name, v.name, resolve_cell(config, c.name, v, overrides, source), ""});
        if (!d.cross_check)
            continue;
        const CrossCheck& x = *d.cross_check;
        VariantEntry companion{v.name + "_" + x.name, {}, "[study.cross_check]"};
        if (!valid_name(companion.name))
            throw StudyError(source + ": study.cross_check.name = \"" + x.name +
                             "\" makes the variant name '" + companion.name +
                             "': expected at most " + std::to_string(name_length) +
                             " characters: a shorter name");
        if (std::any_of(d.variants.begin(), d.variants.end(),
                        [&](const VariantEntry& e) { return e.name == companion.name; }))
            throw StudyError(source + ": study.cross_check.name = \"" + x.name +
                             "\": the companion of variant '" + v.name + "' would be '" +
                             companion.name + "', a variant of the study already: another name");
        overrides.insert(overrides.end(), x.overrides.begin(), x.overrides.end());
        cells.push_back({c.name, companion.name,
                         resolve_cell(config, c.name, companion, overrides, source), v.name});
    }
}

} // namespace

ResolvedStudy load_study(const std::filesystem::path& file) {
    std::string text;
    try {
        text = config::read_text(file, "study file");
    } catch (const config::ConfigError& e) {
        throw StudyError(e.what());
    }
    return load_study_text(text, file.string(), file.parent_path());
}

ResolvedStudy load_study_text(const std::string& text, const std::string& source,
                              const std::filesystem::path& base) {
    const toml::table root = parse_toml(text, source);
    if (root.contains("cell"))
        throw StudyError(source + ": [[cell]] belongs to a study folder's study.toml; a study "
                                  "file has [study], [[case]], [[variant]] and [[sweep]]");
    ResolvedStudy out;
    out.source = source;
    StudyDefinition& d = out.definition;
    d = parse_definition(root, source);
    if (d.cross_check && d.cross_check->overrides.empty())
        throw StudyError(source + ": [study.cross_check] needs set = [\"key=value\", ...]: the "
                                  "settings its companion cells change");
    d.cases = parse_cases(root, source);
    d.sweeps = parse_sweeps(root, source);
    d.variants = combine_variants(parse_variants(root, source), d.sweeps, source);
    for (const CaseEntry& c : d.cases)
        add_case_cells(c, d, base, source, out.cells);
    out.text = definition_text(d, out.cells);
    out.hash = hash_of(out.text);
    return out;
}

namespace {

// A [[cell]] of a definition; a companion (cross_check_of) follows a cell of its case and parent
// variant, and the definition's cross-check names it.
Cell read_cell(const toml::node& node, const StudyDefinition& d, const std::vector<Cell>& earlier,
               const Reader& r) {
    const toml::table* t = node.as_table();
    if (!t || !t->contains("case") || !t->contains("variant") || !t->contains("config"))
        r.fail(node, "cell", "[[cell]] tables with case, variant and config");
    Cell c{r.name(*t->get("case"), "cell.case"), r.name(*t->get("variant"), "cell.variant"),
           r.text(*t->get("config"), "cell.config"), ""};
    if (const toml::node* parent = t->get("cross_check_of")) {
        c.cross_check_of = r.name(*parent, "cell.cross_check_of");
        const bool consistent =
            d.cross_check && c.variant == c.cross_check_of + "_" + d.cross_check->name &&
            std::any_of(earlier.begin(), earlier.end(), [&](const Cell& p) {
                return p.case_name == c.case_name && p.variant == c.cross_check_of &&
                       p.cross_check_of.empty();
            });
        if (!consistent)
            r.fail(*parent, "cell.cross_check_of",
                   "the variant of an earlier cell of the case, with [study.cross_check] naming "
                   "the companion");
    }
    return c;
}

} // namespace

ResolvedStudy read_definition(const std::string& text, const std::string& source) {
    const toml::table root = parse_toml(text, source);
    ResolvedStudy out;
    out.source = source;
    out.definition = parse_definition(root, source);
    const Reader r{source};
    const toml::array* cells = root["cell"].as_array();
    if (!cells || cells->empty())
        throw StudyError(source + ": no [[cell]] entries: not a study folder's definition");
    for (const toml::node& node : *cells)
        out.cells.push_back(read_cell(node, out.definition, out.cells, r));
    for (const Cell& c : out.cells) {
        if (std::none_of(out.definition.cases.begin(), out.definition.cases.end(),
                         [&](const CaseEntry& e) { return e.name == c.case_name; }))
            out.definition.cases.push_back({c.case_name, "", {}});
        if (c.cross_check_of.empty() &&
            std::none_of(out.definition.variants.begin(), out.definition.variants.end(),
                         [&](const VariantEntry& e) { return e.name == c.variant; }))
            out.definition.variants.push_back({c.variant, {}, ""});
    }
    // The text `cdem study` wrote, byte for byte (what its hash and the records' stamps are
    // of): anything else is a cut-short, damaged or hand-edited copy, whose cells may not be the
    // study's even when it parses.
    if (definition_text(out.definition, out.cells) != text)
        throw StudyError(source +
                         ": not the definition `cdem study` wrote (truncated, damaged or edited: "
                         "it does not match its own contents); study.h5's /provenance attribute "
                         "study_definition holds a copy");
    out.text = text;
    out.hash = hash_of(text);
    return out;
}

std::int64_t first_round(const StudyDefinition& d, const Cell& cell) {
    return cell.cross_check_of.empty() || !d.cross_check ? d.realisations
                                                         : d.cross_check->realisations;
}

bool sized_by_precision(const StudyDefinition& d, const Cell& cell) {
    return d.precision.has_value() && cell.cross_check_of.empty();
}

std::int64_t most_realisations(const StudyDefinition& d, const Cell& cell) {
    return sized_by_precision(d, cell) ? d.precision->max_realisations : first_round(d, cell);
}

RealisationSeeds realisation_seeds(const StudyDefinition& d, const std::string& case_name,
                                   const std::string& variant, std::int64_t realisation) {
    const std::string key = d.paired_variants ? case_name : case_name + "/" + variant;
    const std::uint64_t cell =
        seeds::derive(static_cast<std::uint64_t>(d.seed), seeds::study_cell, seeds::fnv1a(key));
    const auto r = static_cast<std::uint64_t>(realisation);
    std::uint64_t packing_index = r, layout_index = r;
    if (d.vary == "packing")
        layout_index = 0;
    else if (d.vary == "fibre_layout")
        packing_index = 0;
    else if (d.vary == "nested")
        layout_index = r / static_cast<std::uint64_t>(d.realisations / d.layouts);
    constexpr std::uint64_t key_range = 9'000'000'000'000'000'000ULL; // packing.seed's range
    return {static_cast<std::int64_t>(seeds::derive(cell, seeds::study_packing, packing_index) %
                                      key_range),
            static_cast<std::int64_t>(seeds::derive(cell, seeds::study_fibre_layout, layout_index) %
                                      key_range)};
}

RealisationSeeds realisation_seeds(const StudyDefinition& d, const Cell& cell,
                                   std::int64_t realisation) {
    return realisation_seeds(d, cell.case_name,
                             cell.cross_check_of.empty() ? cell.variant : cell.cross_check_of,
                             realisation);
}

RunSettings realisation_settings(const Cell& cell, const RealisationSeeds& seeds) {
    return config::load_text(cell.config_toml, "study cell " + cell.case_name + "/" + cell.variant,
                             {"packing.seed=" + std::to_string(seeds.packing),
                              "fibres.seed=" + std::to_string(seeds.fibre_layout)});
}

std::string record_path(const Cell& cell, std::int64_t realisation) {
    char name[32];
    std::snprintf(name, sizeof name, "r%06lld.h5", static_cast<long long>(realisation));
    return "records/" + cell.case_name + "/" + cell.variant + "/" + name;
}

} // namespace cdem::study
