#include "keys.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <sstream>

namespace cdem::config {

bool Range::contains(double v) const {
    if (!std::isfinite(v))
        return false;
    if (min && (min_open ? !(v > *min) : !(v >= *min)))
        return false;
    if (max && (max_open ? !(v < *max) : !(v <= *max)))
        return false;
    return true;
}

std::string format_number(double v) {
    char buf[64];
    auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
    std::string s(buf, end);
    // Keep floats recognisable as TOML floats.
    if (s.find_first_of(".eEn") == std::string::npos)
        s += ".0";
    return s;
}

std::string Range::describe(bool integer) const {
    auto bound = [&](double v) {
        return integer ? std::to_string(static_cast<std::int64_t>(v)) : format_number(v);
    };
    std::string s;
    if (min)
        s += bound(*min) + (min_open ? " < " : " <= ");
    s += "value";
    if (max)
        s += std::string(max_open ? " < " : " <= ") + bound(*max);
    if (!min && !max)
        s += " finite";
    return integer ? s + ", integer" : s;
}

namespace {
Range at_least(double v) {
    return {v, std::nullopt, false, false};
}
Range above(double v) {
    return {v, std::nullopt, true, false};
}
Range between(double a, double b) {
    return {a, b, false, false};
}
Range from_below(double a, double b) {
    return {a, b, false, true};
} // [a, b)
Range open_closed(double a, double b) {
    return {a, b, true, false};
} // (a, b]

template <class T>
Key number(std::string path, T* field, T value, std::string unit, std::string doc, Range range) {
    return {std::move(path), field, value, std::move(unit), std::move(doc), range, {}};
}
Key choice(std::string path, std::string* field, std::string value, std::string doc,
           std::vector<std::string> choices) {
    return {std::move(path), field, std::move(value), "-", std::move(doc), {}, std::move(choices)};
}
} // namespace

std::vector<Key> declare_keys(RunSettings& s) {
    using std::int64_t;
    return {
        // [specimen] -----------------------------------------------------------------------
        choice("specimen.kind", &s.specimen.kind, "triangular_lattice",
               "specimen builder: a regular triangular lattice of equal disks in contact",
               {"triangular_lattice"}),
        number("specimen.columns", &s.specimen.columns, int64_t{40}, "disks",
               "disks in an even row of the lattice (odd rows hold one fewer)", between(2, 1e6)),
        number("specimen.rows", &s.specimen.rows, int64_t{23}, "rows", "rows of the lattice",
               between(2, 1e6)),
        number("specimen.disk_radius", &s.specimen.disk_radius, 1e-3, "m", "disk radius R",
               above(0.0)),
        number("specimen.thickness", &s.specimen.thickness, 1.0, "m",
               "specimen thickness e; disks are cylinders of this length (MODEL.md §1)",
               above(0.0)),
        // [material] -----------------------------------------------------------------------
        number("material.density", &s.material.density, 3950.0, "kg/m^3",
               "density rho of the disks (alumina, MODEL.md §5)", above(0.0)),
        number("material.beam_modulus", &s.material.beam_modulus, 370e9, "Pa",
               "Young's modulus E_mu of the beams (a micro parameter: calibration maps it to E_M)",
               above(0.0)),
        number("material.beam_radius_ratio", &s.material.beam_radius_ratio, 1.0, "1",
               "beam radius r_mu over the mean radius of its two disks (MODEL.md §3)",
               open_closed(0.0, 2.0)),
        // [bonding] ------------------------------------------------------------------------
        number("bonding.gap_tolerance", &s.bonding.gap_tolerance, 1e-6, "1",
               "pairs with gap <= gap_tolerance * mean radius are bonded (MODEL.md §2); "
               "positive, since disks in contact are only in contact to round-off",
               open_closed(0.0, 1.0)),
        // [solver] -------------------------------------------------------------------------
        number("solver.time_step_safety", &s.solver.time_step_safety, 0.1, "1",
               "c_dt: time step = c_dt * min over bonds of sqrt(m/k_axial), sqrt(J/k_rotation) "
               "(MODEL.md §4); lattices go unstable near 0.67 (tests/test_step.cpp), hence the "
               "bound",
               open_closed(0.0, 0.5)),
        number("solver.local_damping", &s.solver.damping.local, 0.7, "1",
               "Cundall local damping coefficient alpha (MODEL.md §4)", from_below(0.0, 1.0)),
        number("solver.viscous_damping", &s.solver.damping.viscous, 0.0, "1/s",
               "global viscous damping c: force -= c m v, torque -= c J omega", at_least(0.0)),
        // [boundary] -----------------------------------------------------------------------
        number("boundary.depth", &s.boundary.depth, 0.25, "mean diameters",
               "a disk belongs to an edge's set when its rim is within depth of that edge",
               between(0.0, 10.0)),
        // [loading] ------------------------------------------------------------------------
        number("loading.strain", &s.loading.strain, 1e-4, "1",
               "nominal strain imposed on the right edge at the end of the loading",
               open_closed(0.0, 0.1)),
        number("loading.steps", &s.loading.steps, int64_t{20000}, "steps",
               "time steps of the loading phase (sets the loading rate)", between(1, 1e10)),
        number("loading.ramp_fraction", &s.loading.ramp_fraction, 0.2, "1",
               "share of the loading spent accelerating from rest (and decelerating to rest)",
               between(0.0, 0.5)),
        number("loading.relax_steps", &s.loading.relax_steps, int64_t{100000}, "steps",
               "most time steps held at the final displacement before E_M and nu_M are read",
               between(0, 1e10)),
        number("loading.relax_tolerance", &s.loading.relax_tolerance, 1e-8, "1",
               "the relaxation ends when the norm of the unbalanced forces on free disks over the "
               "pulling reaction falls below this (checked every record_every steps)",
               open_closed(0.0, 1.0)),
        number("loading.record_every", &s.loading.record_every, int64_t{100}, "steps",
               "steps between two samples of the load-displacement curve", between(1, 1e10)),
    };
}

RunSettings defaults() {
    RunSettings s{};
    for (auto& key : declare_keys(s))
        std::visit(
            [&](auto* field) {
                *field = std::get<std::remove_pointer_t<decltype(field)>>(key.default_value);
            },
            key.target);
    return s;
}

namespace {
std::string format_value(const Target& t) {
    return std::visit(
        [](auto* field) -> std::string {
            using T = std::remove_pointer_t<decltype(field)>;
            if constexpr (std::is_same_v<T, double>)
                return format_number(*field);
            else if constexpr (std::is_same_v<T, std::int64_t>)
                return std::to_string(*field);
            else {
                std::string q = "\"";
                for (char c : *field) {
                    if (c == '"' || c == '\\')
                        q += '\\';
                    q += c;
                }
                return q + "\"";
            }
        },
        t);
}
} // namespace

std::string to_toml(const RunSettings& settings, bool with_docs) {
    RunSettings copy = settings;
    std::ostringstream out;
    std::string table;
    for (const auto& key : declare_keys(copy)) {
        const auto dot = key.path.find('.');
        const std::string this_table = key.path.substr(0, dot);
        if (this_table != table) {
            out << (table.empty() ? "" : "\n") << "[" << this_table << "]\n";
            table = this_table;
        }
        if (with_docs) {
            out << "# " << key.doc << "\n# unit: " << key.unit << "; accepted: ";
            if (!key.choices.empty()) {
                for (std::size_t c = 0; c < key.choices.size(); ++c)
                    out << (c ? ", " : "") << '"' << key.choices[c] << '"';
            } else if (std::holds_alternative<std::string*>(key.target)) {
                out << "any string";
            } else {
                out << key.range.describe(std::holds_alternative<std::int64_t*>(key.target));
            }
            out << "\n";
        }
        out << key.path.substr(dot + 1) << " = " << format_value(key.target) << "\n";
    }
    return out.str();
}

} // namespace cdem::config
