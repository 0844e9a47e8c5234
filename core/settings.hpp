// Plain settings structs of the core. They carry no defaults: every default, unit and accepted
// range is declared once, in config/keys.cpp, which also maps TOML keys onto these fields.
#pragma once

#include <cstdint>
#include <string>

namespace cdem {

struct SpecimenSettings {
    std::string kind;     // "triangular_lattice", "packing" or "file"
    std::string file;     // kind "file": a packing written by `cdem pack`
    std::int64_t columns; // disks in an even row
    std::int64_t rows;
    double disk_radius; // [m]
    double thickness;   // e [m], MODEL.md §1
};

// A phase's micro parameters (MODEL.md §3, §5, §7): what `cdem calibrate` writes to a material
// file and what `[matrix] file = ...` / `[fibre] file = ...` read back.
struct MaterialSettings {
    std::string file;         // material file the other fields were read from ("": inline)
    double density;           // ρ [kg/m³]
    double beam_modulus;      // E_μ [Pa]
    double beam_radius_ratio; // r̃_μ [-], MODEL.md §3
    double strength;          // σ_f^μ [Pa]: RDEF threshold on the particle σ_h (matrix only)
    double youngs_modulus;    // macro E the phase was calibrated to [Pa]: scales the interface
};

// Lubachevsky–Stillinger packing (MODEL.md §2), in reduced units where R̄ = 1 and kT = 1.
struct PackingSettings {
    std::int64_t disks;             // N
    double mean_radius;             // R̄ [m]: mean of the target radius distribution
    double radius_cov;              // target coefficient of variation of the radii
    double truncation;              // the normal is truncated at ±truncation σ
    bool correct_cov;               // widen σ so that the truncated distribution has radius_cov
    double aspect_ratio;            // box width / height
    double target_compacity;        // φ at s = 1
    double growth_rate;             // ds/dt, with a thermal speed of one R̄ per unit time
    double rescale_every;           // collisions per disk between two velocity rescalings
    double jamming_tolerance;       // jammed when φ grows by less than this fraction over a
                                    // window of rescale_every collisions per disk
    double max_collisions_per_disk; // a bound on the work whatever happens
    std::int64_t seed;
};

struct HoleSettings {
    double radius_ratio; // hole radius over specimen width (a/W, MODEL.md §8); 0: no hole
    double x, y;         // centre, as fractions of width and height
};

struct FibreSettings {
    std::string arrangement; // "none", "single", "random", "square", "hexagonal", "dense", "dilute"
    double radius;           // r_f in mean disk radii
    double volume_fraction;  // target V_f
    double min_gap;          // between fibres, in fibre radii
    double edge_gap;         // to the specimen edge, in fibre radii
    double jitter;           // square/hexagonal arrays, in fibre radii
    std::int64_t max_attempts; // random sequential addition
    std::int64_t seed;         // the fibre_layout stream's own seed, independent of the packing
};

struct BondingSettings {
    double gap_tolerance;       // ε: pairs with gap ≤ ε R̄ are bonded, MODEL.md §2
    double target_coordination; // > 0: ε is chosen to reach it instead (packings)
    std::string rattlers;       // disks with < 2 bonds: "bond" to nearest neighbours or "remove"
};

struct Damping {
    double local;   // Cundall local non-viscous coefficient α ∈ [0, 1), MODEL.md §4
    double viscous; // global viscous coefficient c [1/s]: F −= c m v
};

#ifndef CDEM_CHECK_STATE_DEFAULT
#define CDEM_CHECK_STATE_DEFAULT 0
#endif

struct SolverSettings {
    double time_step_safety; // c_Δt, MODEL.md §4
    Damping damping;
    // Whole-state checks during runs (core/state_check.hpp): not a config key, since checking
    // changes no result; `--check-state` on the command line, on by default in builds with
    // CDEM_CHECK_STATE (the sanitizer preset).
    bool check_state = CDEM_CHECK_STATE_DEFAULT != 0;
};

struct StressSettings {
    double grid_cell; // side h of the Love–Weber grid cells, in mean disk diameters (MODEL.md §6)
    std::string particle_volume; // Ω_i of the particle stresses: "compacity" or "voronoi"
    double voronoi_cell;         // spacing of the coarse Voronoi seeds, in mean disk diameters
};

struct BoundarySettings {
    double depth; // a disk belongs to an edge's set if its rim is within depth·D̄ of the edge
};

struct LoadingSettings {
    std::string protocol;      // "elastic" (load, relax, read moduli) or "failure" (MODEL.md §7)
    std::string solver;        // "dynamic" (explicit, damped) or "static" (core/static_solve.hpp)
    double strain;             // imposed nominal strain ε_xx at the end of loading
    double duration;           // loading phase in elastic transit times T = L/c (MODEL.md §4)
    std::int64_t steps;        // > 0: steps of the loading phase, overriding duration
    double ramp_fraction;      // share of the loading spent accelerating (and decelerating)
    std::string ramp_shape;    // "smooth" or "linear" velocity ramps (core/boundary.hpp)
    double relax_duration;     // most time held at the final displacement, in transit times
    std::int64_t relax_steps;  // > 0: most steps held, overriding relax_duration
    double relax_tolerance;    // relaxation ends when the unbalanced force ratio falls below
    std::int64_t record_every; // steps between two samples of the curve
};

// The fibre–matrix interface (DDZM, MODEL.md §7), in macro units: σ_c a traction, G_c an energy
// per unit interface area; runs convert them to each bond's beam units (core/fracture.cpp).
struct InterfaceSettings {
    double strength;        // σ_c [Pa]
    double fracture_energy; // G_c [J/m²]
    double mode_mixity;     // β of δ_eq = √(δ_n² + β² δ_t²)
    std::string softening;  // "exponential" or "bilinear"
    double break_damage;    // the bond breaks at D ≥ this
    std::string beam;       // "series" or "harmonic": the interface bonds' beam (core/bonding.hpp)
};

// Contact between unbonded disks (MODEL.md §4).
struct ContactSettings {
    double stiffness_ratio;  // k_n over the mean axial beam stiffness E S/L0
    double friction;         // μ_c
    double tangential_ratio; // k_t / k_n
    double damping;          // ζ, fraction of critical damping of the normal spring
    double skin;             // Verlet skin [mean radii]
};

// Loading to failure (MODEL.md §7, §9): RDEF checks and the stop criteria.
struct FailureSettings {
    std::int64_t check_every; // n_check: steps between two RDEF snapshots
    double stop_load_drop;    // stop once the load is below this fraction of the peak
    double energy_blowup;     // unstable when kinetic energy exceeds this × the external work
    double crack_link;        // failed disks this close are one crack [mean diameters]
    double debond_arc;        // a fibre is debonded over at least this arc [°]
    double interface_band;    // a crack point this close to a fibre's edge runs along it
                              // [mean diameters]
    double stop_crack_length; // stop once the main crack is this long [specimen heights]; 0: off
};

// The case a failure run loads (MODEL.md §8): uniaxial tension through the boundary sets of
// core/uniaxial_tension.hpp, or rigid tools (core/tools.hpp) pushed down into the specimen at the
// rate of loading.duration (core/fracture.hpp). Lengths are in specimen heights H (of the
// bounding box), so a case keeps its shape at any number of disks.
struct CaseSettings {
    std::string kind;       // "tension", "bending" (3-point) or "indentation"
    double span;            // bending: distance S between the support rollers [H]
    double roller_radius;   // bending: radius of the three rollers [H]
    double indenter_radius; // indentation: radius of the cylinder [H]
    double displacement;    // tools: travel of the loading tool at the end of the loading [H]
};

// Calibration of the beam parameters to macro targets (MODEL.md §5): read by `cdem calibrate`,
// ignored by runs.
struct CalibrationSettings {
    double youngs_modulus;   // target E_M [Pa] (plane stress)
    double poisson_ratio;    // target ν_M
    double tensile_strength; // target σ_t [Pa]; 0: the phase never fails, no strength rescaling
    double radius_ratio_min, radius_ratio_max; // the r̃_μ sweep
    std::int64_t sweep_points;
    std::int64_t packings;      // K packings of the [packing] statistics
    std::int64_t seed;          // packing k uses seeds::derive(seed, calibration_packing, k)
    std::string strain_measure; // "boundary" sets or "affine" least-squares fit
    double poisson_tolerance;   // refinement stops when |ḡ(r̃) − ν| is below
    std::int64_t refine_iterations;
};

// Everything a run needs, resolved: what `cdem run` reads, writes back to its output and what
// `cdem config --defaults` prints.
struct RunSettings {
    SpecimenSettings specimen;
    PackingSettings packing;
    HoleSettings hole;
    FibreSettings fibres;
    MaterialSettings matrix;
    MaterialSettings fibre;
    BondingSettings bonding;
    SolverSettings solver;
    BoundarySettings boundary;
    LoadingSettings loading;
    StressSettings stress;
    CalibrationSettings calibration;
    InterfaceSettings interface;
    ContactSettings contact;
    FailureSettings failure;
    CaseSettings test_case; // [case] ("case" is a C++ keyword)
};

} // namespace cdem
