#include "load.hpp"

#include "keys.hpp"

#include "core/feasibility.hpp"

#define TOML_EXCEPTIONS 1
#include <toml++/toml.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <tuple>

namespace cdem::config {

namespace {

std::string where(std::string_view source, const toml::source_region& region) {
    std::ostringstream s;
    s << source;
    if (region.begin.line)
        s << ":" << region.begin.line << ":" << region.begin.column;
    return s.str();
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j)
        row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
            diagonal = up;
        }
    }
    return row[b.size()];
}

std::string unknown_key_message(const std::string& path, const std::vector<Key>& keys) {
    std::ostringstream s;
    s << "unknown key '" << path << "'";
    const Key* nearest = nullptr;
    std::size_t best = 4; // suggest only close spellings
    for (const auto& k : keys) {
        // The difference of the lengths bounds the distance from below: a long unknown key is
        // not compared letter by letter with every key (quadratic work in its length).
        const std::size_t length_gap =
            path.size() > k.path.size() ? path.size() - k.path.size() : k.path.size() - path.size();
        if (length_gap >= best)
            continue;
        const std::size_t d = edit_distance(path, k.path);
        if (d < best)
            best = d, nearest = &k;
    }
    if (nearest)
        s << " (did you mean '" << nearest->path << "'?)";
    s << "; accepted keys:";
    for (const auto& k : keys)
        s << " " << k.path;
    return s.str();
}

std::string describe_node(const toml::node& node) {
    std::ostringstream s;
    switch (node.type()) {
    case toml::node_type::string:
        s << "string \"" << *node.value<std::string>() << "\"";
        break;
    case toml::node_type::integer:
        s << "integer " << *node.value<std::int64_t>();
        break;
    case toml::node_type::floating_point:
        s << "float " << format_number(*node.value<double>());
        break;
    case toml::node_type::boolean:
        s << "boolean " << (*node.value<bool>() ? "true" : "false");
        break;
    case toml::node_type::array:
        s << "an array";
        break;
    case toml::node_type::table:
        s << "a table";
        break;
    default:
        s << "a date or time";
        break;
    }
    return s.str();
}

// Writes one TOML value into the key's field, or throws with the location and what is accepted.
void assign(const Key& key, const toml::node& node, const std::string& at) {
    auto fail = [&](const std::string& what) {
        throw ConfigError(at + ": key '" + key.path + "' " + what);
    };
    std::visit(
        [&](auto* field) {
            using T = std::remove_pointer_t<decltype(field)>;
            if constexpr (std::is_same_v<T, std::string>) {
                const auto v = node.value_exact<std::string>();
                if (!v)
                    fail("expects a string, got " + describe_node(node));
                if (!key.choices.empty() &&
                    std::find(key.choices.begin(), key.choices.end(), *v) == key.choices.end()) {
                    std::string accepted;
                    for (const auto& c : key.choices)
                        accepted += (accepted.empty() ? "\"" : ", \"") + c + "\"";
                    fail("= \"" + *v + "\" is not accepted; accepted: " + accepted);
                }
                *field = *v;
            } else if constexpr (std::is_same_v<T, bool>) {
                const auto v = node.value_exact<bool>();
                if (!v)
                    fail("expects a boolean (true or false), got " + describe_node(node));
                *field = *v;
            } else {
                double number = 0.0;
                if (const auto i = node.value_exact<std::int64_t>()) {
                    number = static_cast<double>(*i);
                    if constexpr (std::is_same_v<T, std::int64_t>)
                        *field = *i;
                    else
                        *field = number;
                } else if (const auto f = node.value_exact<double>()) {
                    if constexpr (std::is_same_v<T, std::int64_t>)
                        fail("expects an integer, got " + describe_node(node));
                    number = *f;
                    *field = static_cast<T>(number);
                } else {
                    fail(std::string("expects ") +
                         (std::is_same_v<T, std::int64_t> ? "an integer" : "a number") + ", got " +
                         describe_node(node));
                }
                const bool in_range = [&] {
                    if constexpr (std::is_same_v<T, std::int64_t>)
                        return key.range.contains_integer(*field);
                    else
                        return key.range.contains(number);
                }();
                if (!in_range) {
                    const std::string text = describe_node(node);
                    const bool dimensionless = key.unit == "1" || key.unit == "-";
                    fail("= " + text.substr(text.find(' ') + 1) +
                         (dimensionless ? "" : " " + key.unit) + " is out of range; accepted: " +
                         key.range.describe(std::is_same_v<T, std::int64_t>));
                }
            }
        },
        key.target);
}

// Walks a parsed table: every leaf must be a declared key.
void apply_table(const toml::table& table, const std::string& prefix, std::string_view source,
                 const std::vector<Key>& keys) {
    for (const auto& [name, node] : table) {
        const std::string path =
            prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
        const std::string at = where(source, node.source());
        const std::string key_at = where(source, name.source());
        const auto key =
            std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return k.path == path; });
        if (key != keys.end()) {
            assign(*key, node, at);
            continue;
        }
        const bool is_table_prefix = std::any_of(keys.begin(), keys.end(), [&](const Key& k) {
            return k.path.rfind(path + ".", 0) == 0;
        });
        if (is_table_prefix && node.is_table()) {
            apply_table(*node.as_table(), path, source, keys);
            continue;
        }
        if (is_table_prefix)
            throw ConfigError(key_at + ": '" + path + "' must be a table [" + path + "], got " +
                              describe_node(node));
        throw ConfigError(key_at + ": " + unknown_key_message(path, keys));
    }
}

toml::table parse(std::string_view text, std::string_view source) {
    try {
        return toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        throw ConfigError(where(source, e.source()) +
                          ": TOML syntax error: " + std::string(e.description()));
    }
}

void apply_override(const std::string& assignment, const std::vector<Key>& keys) {
    const std::string source = "--set " + assignment;
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw ConfigError(source + ": expected key=value, e.g. --set solver.local_damping=0.5");
    const std::string path = assignment.substr(0, eq);
    const std::string value = assignment.substr(eq + 1);
    const auto key =
        std::find_if(keys.begin(), keys.end(), [&](const Key& k) { return k.path == path; });
    if (key == keys.end())
        throw ConfigError(source + ": " + unknown_key_message(path, keys));
    // The value is read as a TOML value; a bare word is taken as a string, so that
    // --set specimen.kind=triangular_lattice needs no quotes.
    toml::table parsed;
    try {
        parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
        parsed = parse("v = \"" + value + "\"", source);
    }
    assign(*key, *parsed.get("v"), source);
}

// The [material] table of a material file (written by `cdem calibrate`) onto the keys of
// `phase`; its other tables (the calibration record) are provenance and are not read.
void apply_material_file(const std::filesystem::path& file, const std::string& phase,
                         const std::string& named_by, const std::vector<Key>& keys) {
    std::string text;
    try {
        text = read_text(file, "material file");
    } catch (const ConfigError& e) {
        throw ConfigError(named_by + ": " + e.what() +
                          " (written by `cdem calibrate`; a relative path is taken from the "
                          "config file's folder)");
    }
    const std::string source = file.string();
    const toml::table table = parse(text, source);
    const toml::node* material = table.get("material");
    if (!material || !material->is_table())
        throw ConfigError(source + ": a material file needs a [material] table (density, "
                                   "beam_modulus, beam_radius_ratio, strength), as `cdem "
                                   "calibrate` writes");
    for (const auto& [name, node] : *material->as_table())
        if (name.str() == "file")
            throw ConfigError(where(source, name.source()) +
                              ": 'file' is not accepted in a material file's [material] table");
    apply_table(*material->as_table(), phase, source, keys);
}

bool overridden(const std::vector<std::string>& overrides, const std::string& path) {
    return std::any_of(overrides.begin(), overrides.end(),
                       [&](const std::string& o) { return o.rfind(path + "=", 0) == 0; });
}

} // namespace

RunSettings load_text(std::string_view text, std::string_view source,
                      const std::vector<std::string>& overrides,
                      const std::filesystem::path& base) {
    const toml::table table = parse(text, source);
    // Which material files are asked for: the config and the overrides, read once for that.
    RunSettings probe = defaults();
    {
        const auto probe_keys = declare_keys(probe);
        apply_table(table, "", source, probe_keys);
        for (const auto& o : overrides)
            apply_override(o, probe_keys);
    }
    // Then the layers, lowest first: defaults, material files, the config, the overrides.
    RunSettings s = defaults();
    const auto keys = declare_keys(s);
    std::vector<std::pair<std::string*, std::string>> resolved_files;
    for (auto [phase, probed, field] :
         {std::tuple{"matrix", &probe.matrix, &s.matrix}, {"fibre", &probe.fibre, &s.fibre}}) {
        if (probed->file.empty())
            continue;
        const std::string path = std::string(phase) + ".file";
        // A path from --set is the shell's, relative to the working directory; one from the
        // config file is relative to that file.
        std::filesystem::path file(probed->file);
        if (file.is_relative() && !overridden(overrides, path))
            file = base / file;
        file = file.lexically_normal();
        apply_material_file(file, phase, std::string(source) + ": " + path, keys);
        resolved_files.emplace_back(&field->file, file.generic_string());
    }
    apply_table(table, "", source, keys);
    for (const auto& o : overrides)
        apply_override(o, keys);
    for (auto& [field, file] : resolved_files)
        *field = file;
    // The keys are each in range; what they ask together may still be impossible
    // (core/feasibility.hpp): refused here, before any work.
    const auto findings = infeasible_requests(s);
    if (!findings.empty()) {
        std::string message;
        for (const std::string& finding : findings) {
            if (!message.empty())
                message += '\n';
            message.append(source).append(": impossible request: ").append(finding);
        }
        throw ConfigError(message);
    }
    return s;
}

std::string read_text(const std::filesystem::path& file, const std::string& what) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw ConfigError(file.string() + ": is a folder, not a " + what);
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw ConfigError(file.string() + ": cannot open the " + what);
    // Read in bounded chunks: a device or pipe that never ends must not take all the memory.
    std::string text;
    char chunk[1 << 16];
    while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
        text.append(chunk, static_cast<std::size_t>(in.gcount()));
        if (text.size() > max_file_bytes)
            throw ConfigError(file.string() + ": longer than " +
                              std::to_string(max_file_bytes >> 20) + " MiB: not a " + what);
    }
    if (in.bad())
        throw ConfigError(file.string() + ": cannot read the " + what);
    return text;
}

RunSettings load_file(const std::filesystem::path& file,
                      const std::vector<std::string>& overrides) {
    return load_text(read_text(file, "config file"), file.string(), overrides, file.parent_path());
}

} // namespace cdem::config
