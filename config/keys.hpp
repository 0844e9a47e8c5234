// Every configuration key of cdem, declared once: its TOML path, the field it sets, its default,
// unit, accepted range or choices, and its documentation. Parsing, validation, the resolved config
// written to outputs and `cdem config --defaults` are all generated from this one list, so the
// documentation cannot drift from the code (the deal.II ParameterHandler idea).
#pragma once

#include "core/settings.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace cdem::config {

struct Range {
    std::optional<double> min, max;
    bool min_open = false, max_open = false; // strict bound when true
    [[nodiscard]] bool contains(double v) const;
    // Exact for integer keys, whose bounds are integers: 9000000000000000001 rounds to the double
    // 9e18, yet is above a bound of 9e18.
    [[nodiscard]] bool contains_integer(std::int64_t v) const;
    // e.g. "0.0 <= value < 1.0"; integer bounds as integers ("2 <= value <= 1000000, integer")
    [[nodiscard]] std::string describe(bool integer = false) const;
};

using Value = std::variant<double, std::int64_t, std::string, bool>;
using Target = std::variant<double*, std::int64_t*, std::string*, bool*>;

struct Key {
    std::string path; // "solver.local_damping"
    Target target;
    Value default_value;
    std::string unit; // "1" for dimensionless
    std::string doc;
    Range range;                      // numbers
    std::vector<std::string> choices; // strings
};

// The keys bound to the fields of `s`.
std::vector<Key> declare_keys(RunSettings& s);

// Settings with every key at its default.
RunSettings defaults();

// Shortest text that reads back to the same double, always with a decimal point or exponent.
std::string format_number(double v);

// `text` as a TOML basic string, which is also a JSON string: quotes and backslashes escaped, and
// control characters (a string read from "\n" or "\u0001" holds them), which neither format
// accepts raw.
std::string quote_string(std::string_view text);

// The settings as TOML: every key, in declaration order; with_docs adds unit, range and doc as
// comments. Numbers are written in their shortest exact form, so reading the text back gives the
// same bits.
std::string to_toml(const RunSettings& s, bool with_docs);

} // namespace cdem::config
