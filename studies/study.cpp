#include "study.hpp"

#include "config/keys.hpp"
#include "config/load.hpp"
#include "core/seeds.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cstdio>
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

constexpr const char* study_keys[] = {
    "name", "seed", "realisations", "vary", "layouts", "paired_variants", "time_limit"};
constexpr const char* vary_choices[] = {"packing", "fibre_layout", "both", "nested"};

bool valid_name(const std::string& n) {
    return !n.empty() && n.size() <= 64 && std::all_of(n.begin(), n.end(), [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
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

StudyDefinition parse_definition(const toml::table& root, const std::string& source) {
    const Reader r{source};
    StudyDefinition d;
    for (const auto& [key, node] : root) {
        const std::string k(key.str());
        if (k != "study" && k != "case" && k != "variant" && k != "cell")
            throw StudyError(at(source, node) + ": unknown table '" + k +
                             "'; accepted: [study], [[case]], [[variant]]");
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
        } else if (k == "time_limit") {
            if (!node.is_number())
                r.fail(node, full, "a number of seconds >= 0 (0: no limit)");
            // value<double>() is empty for an integer beyond 2^53, which no double holds exactly.
            d.time_limit = node.is_integer()
                               ? static_cast<double>(*node.value_exact<std::int64_t>())
                               : *node.value_exact<double>();
            if (!(d.time_limit >= 0.0))
                r.fail(node, full, "a number of seconds >= 0 (0: no limit)");
        } else {
            std::string accepted;
            for (const char* s : study_keys)
                accepted += std::string(accepted.empty() ? "" : ", ") + s;
            throw StudyError(at(source, node) + ": unknown key '" + full +
                             "'; accepted: " + accepted);
        }
    }
    if (!has_name)
        throw StudyError(source + ": [study] needs a name (study.name = \"...\")");
    if (d.vary == "nested" && d.realisations % d.layouts != 0)
        throw StudyError(source + ": study.vary = \"nested\" needs study.realisations (" +
                         std::to_string(d.realisations) + ") to be a multiple of study.layouts (" +
                         std::to_string(d.layouts) + ")");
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
    if (out.empty())
        out.push_back({"default", {}});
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

// The self-contained definition: [study] and every cell's resolved config, in a fixed order.
std::string definition_text(const StudyDefinition& d, const std::vector<Cell>& cells) {
    toml::table study{{"name", d.name},
                      {"seed", d.seed},
                      {"realisations", d.realisations},
                      {"vary", d.vary},
                      {"layouts", d.layouts},
                      {"paired_variants", d.paired_variants},
                      {"time_limit", d.time_limit}};
    toml::array cell_array;
    for (const Cell& c : cells)
        cell_array.push_back(
            toml::table{{"case", c.case_name}, {"variant", c.variant}, {"config", c.config_toml}});
    toml::table root{{"study", std::move(study)}, {"cell", std::move(cell_array)}};
    std::ostringstream s;
    s << "# cdem study definition: self-contained (every cell's resolved config, materials\n"
      << "# inlined). Written by `cdem study`; its hash identifies the study.\n"
      << root << "\n";
    return s.str();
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
                                  "file has [study], [[case]] and [[variant]]");
    ResolvedStudy out;
    out.source = source;
    out.definition = parse_definition(root, source);
    out.definition.cases = parse_cases(root, source);
    out.definition.variants = parse_variants(root, source);
    for (const CaseEntry& c : out.definition.cases) {
        const std::filesystem::path config = base / c.config;
        for (const VariantEntry& v : out.definition.variants) {
            std::vector<std::string> overrides = c.overrides;
            overrides.insert(overrides.end(), v.overrides.begin(), v.overrides.end());
            RunSettings s;
            try {
                s = config::load_file(config, overrides);
            } catch (const config::ConfigError& e) {
                throw StudyError(source + ": case '" + c.name + "', variant '" + v.name +
                                 "': " + e.what());
            }
            if (s.loading.protocol != "failure")
                throw StudyError(source + ": case '" + c.name + "' (" + config.string() +
                                 "): loading.protocol = \"" + s.loading.protocol +
                                 "\"; a study runs cases to failure: expected \"failure\"");
            if (s.specimen.kind != "packing")
                throw StudyError(source + ": case '" + c.name + "' (" + config.string() +
                                 "): specimen.kind = \"" + s.specimen.kind +
                                 "\"; a study varies packings: expected \"packing\"");
            // Materials inlined: the resolved keys hold every value the file gave, so the cell
            // reads back without the material files (and from any folder).
            s.matrix.file.clear();
            s.fibre.file.clear();
            out.cells.push_back({c.name, v.name, config::to_toml(s, false)});
        }
    }
    out.text = definition_text(out.definition, out.cells);
    out.hash = hash_of(out.text);
    return out;
}

ResolvedStudy read_definition(const std::string& text, const std::string& source) {
    const toml::table root = parse_toml(text, source);
    ResolvedStudy out;
    out.source = source;
    out.definition = parse_definition(root, source);
    const Reader r{source};
    const toml::array* cells = root["cell"].as_array();
    if (!cells || cells->empty())
        throw StudyError(source + ": no [[cell]] entries: not a study folder's definition");
    for (const toml::node& node : *cells) {
        const toml::table* t = node.as_table();
        if (!t || !t->contains("case") || !t->contains("variant") || !t->contains("config"))
            r.fail(node, "cell", "[[cell]] tables with case, variant and config");
        out.cells.push_back({r.name(*t->get("case"), "cell.case"),
                             r.name(*t->get("variant"), "cell.variant"),
                             r.text(*t->get("config"), "cell.config")});
    }
    for (const Cell& c : out.cells) {
        if (std::none_of(out.definition.cases.begin(), out.definition.cases.end(),
                         [&](const CaseEntry& e) { return e.name == c.case_name; }))
            out.definition.cases.push_back({c.case_name, "", {}});
        if (std::none_of(out.definition.variants.begin(), out.definition.variants.end(),
                         [&](const VariantEntry& e) { return e.name == c.variant; }))
            out.definition.variants.push_back({c.variant, {}});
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
