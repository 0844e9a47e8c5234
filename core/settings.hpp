// Plain settings structs of the core. They carry no defaults: every default, unit and accepted
// range is declared once, in config/keys.cpp, which also maps TOML keys onto these fields.
#pragma once

#include <cstdint>
#include <string>

namespace cdem {

struct SpecimenSettings {
    std::string kind;     // "triangular_lattice" (random packings come with the packing module)
    std::int64_t columns; // disks in an even row
    std::int64_t rows;
    double disk_radius; // [m]
    double thickness;   // e [m], MODEL.md §1
};

struct MaterialSettings {
    double density;           // ρ [kg/m³]
    double beam_modulus;      // E_μ [Pa]
    double beam_radius_ratio; // r̃_μ [-], MODEL.md §3
};

struct BondingSettings {
    double gap_tolerance; // ε: pairs with gap ≤ ε R̄ are bonded, MODEL.md §2
};

struct Damping {
    double local;   // Cundall local non-viscous coefficient α ∈ [0, 1), MODEL.md §4
    double viscous; // global viscous coefficient c [1/s]: F −= c m v
};

struct SolverSettings {
    double time_step_safety; // c_Δt, MODEL.md §4
    Damping damping;
};

struct BoundarySettings {
    double depth; // a disk belongs to an edge's set if its rim is within depth·D̄ of the edge
};

struct LoadingSettings {
    double strain;             // imposed nominal strain ε_xx at the end of loading
    std::int64_t steps;        // steps of the loading phase
    double ramp_fraction;      // share of the loading spent accelerating (and decelerating)
    std::int64_t relax_steps;  // most steps held at the final displacement
    double relax_tolerance;    // relaxation ends when the unbalanced force ratio falls below
    std::int64_t record_every; // steps between two samples of the curve
};

// Everything a run needs, resolved: what `cdem run` reads, writes back to its output and what
// `cdem config --defaults` prints.
struct RunSettings {
    SpecimenSettings specimen;
    MaterialSettings material;
    BondingSettings bonding;
    SolverSettings solver;
    BoundarySettings boundary;
    LoadingSettings loading;
};

} // namespace cdem
