#include "keys.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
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

bool Range::contains_integer(std::int64_t v) const {
    // A double bound b compares with v exactly as the integer ceil(b) (min) or floor(b) (max);
    // bounds beyond the int64 range cannot be reached by v.
    constexpr double two_63 = 9223372036854775808.0;
    if (min) {
        const double b = min_open ? std::floor(*min) + 1.0 : std::ceil(*min);
        if (b >= two_63 || (b > -two_63 && v < static_cast<std::int64_t>(b)))
            return false;
    }
    if (max) {
        const double b = max_open ? std::ceil(*max) - 1.0 : std::floor(*max);
        if (b < -two_63 || (b < two_63 && v > static_cast<std::int64_t>(b)))
            return false;
    }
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

std::string quote_string(std::string_view text) {
    std::string q = "\"";
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            q += '\\';
            q += c;
        } else if (c == '\n') {
            q += "\\n";
        } else if (c == '\t') {
            q += "\\t";
        } else if (u < 0x20 || u == 0x7f) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", u);
            q += buf;
        } else {
            q += c; // UTF-8 bytes pass through: the text was read as valid UTF-8
        }
    }
    return q + "\"";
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
Key flag(std::string path, bool* field, bool value, std::string doc) {
    return {std::move(path), field, value, "-", std::move(doc), {}, {}};
}
Key text(std::string path, std::string* field, std::string value, std::string doc) {
    return {std::move(path), field, std::move(value), "-", std::move(doc), {}, {}};
}
Key choice(std::string path, std::string* field, std::string value, std::string doc,
           std::vector<std::string> choices) {
    return {std::move(path), field, std::move(value), "-", std::move(doc), {}, std::move(choices)};
}
} // namespace

namespace {
struct PhaseDefaults {
    double density, modulus, radius_ratio, strength, youngs_modulus;
    std::string what;
};

// The keys of one phase's material (MODEL.md §3, §5): inline values, or a material file written
// by `cdem calibrate` whose [material] table fills them (config/load.cpp), explicit keys winning.
std::vector<Key> phase_keys(const std::string& phase, MaterialSettings& m, const PhaseDefaults& d) {
    return {
        text(phase + ".file", &m.file, "",
             d.what + ". A material file written by `cdem calibrate` (relative to the config "
                      "file); its [material] table sets the keys below unless they are given here"),
        number(phase + ".density", &m.density, d.density, "kg/m^3", "density rho of the disks",
               above(0.0)),
        number(phase + ".beam_modulus", &m.beam_modulus, d.modulus, "Pa",
               "Young's modulus E_mu of the beams: a micro parameter, which calibration maps to "
               "E_M",
               above(0.0)),
        number(phase + ".beam_radius_ratio", &m.beam_radius_ratio, d.radius_ratio, "1",
               "beam radius r_mu over the mean radius of its two disks (MODEL.md §3)",
               open_closed(0.0, 2.0)),
        number(phase + ".strength", &m.strength, d.strength, "Pa",
               "sigma_f^mu: a disk fails when its particle sigma_h exceeds it (RDEF, MODEL.md §7); "
               "set by calibration; 0: never fails",
               at_least(0.0)),
        number(phase + ".youngs_modulus", &m.youngs_modulus, d.youngs_modulus, "Pa",
               "the macro Young's modulus the beams were calibrated to (written by calibration); "
               "it converts the interface's sigma_c and G_c to beam units (MODEL.md §7)",
               above(0.0)),
    };
}
} // namespace

std::vector<Key> declare_keys(RunSettings& s) {
    using std::int64_t;
    std::vector<Key> keys{
        // [specimen] -----------------------------------------------------------------------
        choice("specimen.kind", &s.specimen.kind, "triangular_lattice",
               "specimen builder: a regular triangular lattice of equal disks in contact, a "
               "random packing of [packing] (MODEL.md §2), or a packing file",
               {"triangular_lattice", "packing", "file"}),
        text("specimen.file", &s.specimen.file, "",
             "kind = \"file\": the packing file (written by `cdem pack`) to bond and load, "
             "relative to the working directory"),
        number("specimen.columns", &s.specimen.columns, int64_t{40}, "disks",
               "disks in an even row of the lattice (odd rows hold one fewer)", between(2, 1e6)),
        number("specimen.rows", &s.specimen.rows, int64_t{23}, "rows", "rows of the lattice",
               between(2, 1e6)),
        number("specimen.disk_radius", &s.specimen.disk_radius, 1e-3, "m", "disk radius R",
               above(0.0)),
        number("specimen.thickness", &s.specimen.thickness, 1.0, "m",
               "specimen thickness e; disks are cylinders of this length (MODEL.md §1)",
               above(0.0)),
        // [packing] ------------------------------------------------------------------------
        number("packing.disks", &s.packing.disks, int64_t{10000}, "disks",
               "number of disks N of the Lubachevsky-Stillinger packing", between(2, 1e7)),
        number("packing.mean_radius", &s.packing.mean_radius, 1e-3, "m",
               "mean R of the target radius distribution", above(0.0)),
        number("packing.radius_cov", &s.packing.radius_cov, 0.3, "1",
               "coefficient of variation of the Gaussian radii (MODEL.md §1)", between(0.0, 0.45)),
        number("packing.truncation", &s.packing.truncation, 2.0, "sigma",
               "the Gaussian is truncated at +-truncation standard deviations", between(0.5, 5.0)),
        flag("packing.correct_cov", &s.packing.correct_cov, false,
             "widen the Gaussian so that the truncated radii have radius_cov (else the realised "
             "CoV is lower: 0.26 for 0.3 at 2 sigma)"),
        number("packing.aspect_ratio", &s.packing.aspect_ratio, 1.0, "1", "box width over height",
               between(0.01, 100.0)),
        number("packing.target_compacity", &s.packing.target_compacity, 0.85, "1",
               "area fraction at which growth stops (the box is sized for it)",
               open_closed(0.0, 0.9069)),
        number("packing.growth_rate", &s.packing.growth_rate, 0.01, "R/(R/v)",
               "growth rate ds/dt of the radius scale, with unit thermal speed; slower packs "
               "denser before jamming (MODEL.md §2)",
               open_closed(0.0, 10.0)),
        number("packing.rescale_every", &s.packing.rescale_every, 10.0, "collisions/disk",
               "collisions per disk between two velocity rescalings to kT = 1", between(0.1, 1e6)),
        number("packing.jamming_tolerance", &s.packing.jamming_tolerance, 1e-4, "1",
               "jammed when the area fraction grows by less than this over a rescaling window",
               between(0.0, 1.0)),
        number("packing.max_collisions_per_disk", &s.packing.max_collisions_per_disk, 1e5,
               "collisions/disk", "bound on the work of one packing", above(0.0)),
        number("packing.seed", &s.packing.seed, int64_t{1}, "-",
               "seed of the packing's streams (radii, positions, velocities)", between(0, 9e18)),
        // [hole] ---------------------------------------------------------------------------
        number("hole.radius_ratio", &s.hole.radius_ratio, 0.0, "1",
               "radius of a circular hole over the specimen width (a/W, MODEL.md §8); disks whose "
               "centres fall in it are removed; 0: no hole",
               from_below(0.0, 0.5)),
        number("hole.x", &s.hole.x, 0.5, "1", "hole centre, as a fraction of the width",
               between(0.0, 1.0)),
        number("hole.y", &s.hole.y, 0.5, "1", "hole centre, as a fraction of the height",
               between(0.0, 1.0)),
        // [fibres] -------------------------------------------------------------------------
        choice("fibres.arrangement", &s.fibres.arrangement, "none",
               "fibre layout (MODEL.md §8): none, one centred fibre, random sequential addition, "
               "square or hexagonal arrays, or the dense/dilute presets (random, their own V_f "
               "and gaps)",
               {"none", "single", "random", "square", "hexagonal", "dense", "dilute"}),
        number("fibres.radius", &s.fibres.radius, 10.0, "mean disk radii",
               "fibre radius r_f; at least two mean disk diameters, since a smaller fibre holds "
               "too few disks (about 13 at 4 radii) to be a phase with its own stiffness and an "
               "interface around it",
               between(4.0, 1e6)),
        number("fibres.volume_fraction", &s.fibres.volume_fraction, 0.15, "1",
               "target fibre area fraction V_f (random, square, hexagonal)", between(0.0, 0.9)),
        number("fibres.min_gap", &s.fibres.min_gap, 0.2, "fibre radii",
               "smallest gap between two fibres", at_least(0.0)),
        number("fibres.edge_gap", &s.fibres.edge_gap, 0.2, "fibre radii",
               "smallest gap between a fibre and the specimen edge", at_least(0.0)),
        number("fibres.jitter", &s.fibres.jitter, 0.0, "fibre radii",
               "random displacement of square/hexagonal array positions", at_least(0.0)),
        number("fibres.max_attempts", &s.fibres.max_attempts, int64_t{1000000}, "attempts",
               "placement attempts of random sequential addition before V_f is declared "
               "unreachable",
               between(1, 1e10)),
        number("fibres.seed", &s.fibres.seed, int64_t{1}, "-",
               "seed of the fibre layout stream, independent of packing.seed", between(0, 9e18)),
    };
    for (auto& key : phase_keys("matrix", s.matrix,
                                {3950.0, 370e9, 1.0, 0.0, 370e9,
                                 "the matrix: alumina by default (MODEL.md §5); disks outside "
                                 "fibres and beams between them"}))
        keys.push_back(std::move(key));
    for (auto& key : phase_keys("fibre", s.fibre,
                                {2700.0, 70e9, 1.0, 0.0, 70e9,
                                 "the fibres: aluminium by default, never failing (MODEL.md §5, "
                                 "§7); disks inside fibre circles and beams between them"}))
        keys.push_back(std::move(key));
    const std::vector<Key> after{
        // [bonding] ------------------------------------------------------------------------
        number("bonding.gap_tolerance", &s.bonding.gap_tolerance, 1e-6, "1",
               "pairs with gap <= gap_tolerance * mean radius are bonded (MODEL.md §2); "
               "positive, since disks in contact are only in contact to round-off",
               open_closed(0.0, 1.0)),
        number("bonding.target_coordination", &s.bonding.target_coordination, 4.5, "bonds/disk",
               "packings: the gap tolerance is chosen so that the mean coordination reaches this "
               "(MODEL.md §2); 0: use gap_tolerance; lattices always use gap_tolerance",
               between(0.0, 6.0)),
        choice("bonding.rattlers", &s.bonding.rattlers, "bond",
               "disks left with fewer than 2 bonds: bond them to their nearest neighbours, or "
               "remove them (MODEL.md §2)",
               {"bond", "remove"}),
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
        choice("loading.protocol", &s.loading.protocol, "elastic",
               "elastic: load, relax and read E_M, nu_M; failure: load at the same rate until "
               "the specimen fails (RDEF, DDZM, contact; MODEL.md §7) or loading.strain is reached",
               {"elastic", "failure"}),
        choice("loading.solver", &s.loading.solver, "dynamic",
               "dynamic: the explicit solver, damped dynamics through the loading and relaxation "
               "(elastic and failure runs); static: the elastic equilibrium at the final strain, "
               "solved directly (sparse LDL^T and modified Newton to loading.relax_tolerance), "
               "what calibration uses (MODEL.md §5; elastic runs); quasi-static: failure runs of "
               "case.kind tension or bending as a sequence of linear solves, one per failure "
               "event, the load factor of the next matrix failure or interface tooth explicit "
               "(no inertia, no contact; core/quasi_static.hpp)",
               {"dynamic", "static", "quasi-static"}),
        number("loading.strain", &s.loading.strain, 1e-4, "1",
               "nominal strain imposed on the right edge at the end of the loading",
               open_closed(0.0, 0.1)),
        number("loading.duration", &s.loading.duration, 30.0, "transit times",
               "length of the loading phase, which sets the loading rate, in elastic transit "
               "times T = L/c: L the specimen length along the load, c = sqrt(E_est/rho_eff) with "
               "E_est the affine (Voigt) modulus of the bonds along the load and rho_eff the disk "
               "mass over the bounding box (core/uniaxial_tension.hpp); the loading lasts "
               "ceil(duration T / time step) steps, so they grow with the specimen. The default "
               "keeps the reactions on opposite edges within 0.4 % of each other (MODEL.md §4 asks "
               "2 %) for lattices and packings of 1e3..1e4 disks (scripts/loading_rate.py)",
               above(0.0)),
        number("loading.steps", &s.loading.steps, int64_t{0}, "steps",
               "0: the loading lasts loading.duration; > 0: it lasts this many time steps instead "
               "(an explicit loading rate, whatever the specimen)",
               between(0, 1e10)),
        number("loading.ramp_fraction", &s.loading.ramp_fraction, 0.5, "1",
               "share of the loading spent accelerating from rest (and as much decelerating to "
               "rest); 0.5: no cruise, the velocity rises and falls in one bump",
               between(0.0, 0.5)),
        choice("loading.ramp_shape", &s.loading.ramp_shape, "smooth",
               "velocity ramps: smooth (the acceleration rises and falls as 1 - cos, so it has no "
               "jump and excites the specimen's elastic vibrations far less) or linear (constant "
               "acceleration: a trapezoidal velocity); both cruise at the same speed",
               {"smooth", "linear"}),
        number("loading.relax_duration", &s.loading.relax_duration, 200.0, "transit times",
               "longest hold at the final displacement before E_M and nu_M are read, in elastic "
               "transit times (see loading.duration); packings need 50..90 to reach "
               "relax_tolerance 1e-8, lattices 20..30; 0: no relaxation",
               at_least(0.0)),
        number("loading.relax_steps", &s.loading.relax_steps, int64_t{0}, "steps",
               "0: the hold lasts at most loading.relax_duration; > 0: at most this many time "
               "steps instead",
               between(0, 1e10)),
        number("loading.relax_tolerance", &s.loading.relax_tolerance, 1e-8, "1",
               "the relaxation ends when the norm of the unbalanced forces on free disks over the "
               "pulling reaction falls below this (checked every record_every steps)",
               open_closed(0.0, 1.0)),
        number("loading.record_every", &s.loading.record_every, int64_t{100}, "steps",
               "steps between two samples of the load-displacement curve", between(1, 1e10)),
        // [calibration] --------------------------------------------------------------------
        number("calibration.youngs_modulus", &s.calibration.youngs_modulus, 370e9, "Pa",
               "target macro Young's modulus E_M, read as a plane-stress modulus (alumina, "
               "MODEL.md §5)",
               above(0.0)),
        number("calibration.poisson_ratio", &s.calibration.poisson_ratio, 0.22, "1",
               "target macro Poisson ratio nu_M (plane stress)", open_closed(-1.0, 1.0)),
        number("calibration.tensile_strength", &s.calibration.tensile_strength, 300e6, "Pa",
               "target tensile strength: the macro stress at the first RDEF failure in uniaxial "
               "tension (MODEL.md §5 step 3, §7); 0: the phase never fails (fibres)",
               at_least(0.0)),
        number("calibration.radius_ratio_min", &s.calibration.radius_ratio_min, 0.1, "1",
               "smallest beam radius ratio r_mu of the sweep", open_closed(0.0, 2.0)),
        number("calibration.radius_ratio_max", &s.calibration.radius_ratio_max, 1.2, "1",
               "largest beam radius ratio r_mu of the sweep", open_closed(0.0, 2.0)),
        number("calibration.sweep_points", &s.calibration.sweep_points, int64_t{12}, "points",
               "evenly spaced r_mu values of the sweep that draws the curves f and g",
               between(2, 1000)),
        number("calibration.packings", &s.calibration.packings, int64_t{5}, "packings",
               "K packings of the [packing] statistics every point is measured on",
               between(1, 10000)),
        number("calibration.seed", &s.calibration.seed, int64_t{1}, "-",
               "base seed of the calibration packings (stream calibration.packing); packings "
               "from index K on are the fresh ones that verify the result",
               between(0, 9e18)),
        choice("calibration.strain_measure", &s.calibration.strain_measure, "boundary",
               "macro strains from the mean displacements of the boundary sets, or from a "
               "least-squares affine fit of all displacements (MODEL.md §5 step 1)",
               {"boundary", "affine"}),
        number("calibration.poisson_tolerance", &s.calibration.poisson_tolerance, 1e-3, "1",
               "the refinement of r_mu stops when |mean g(r_mu) - nu| falls below this",
               open_closed(0.0, 1.0)),
        number("calibration.refine_iterations", &s.calibration.refine_iterations, int64_t{8},
               "iterations", "most regula-falsi refinements of r_mu after the sweep",
               between(0, 100)),
        // [case] ---------------------------------------------------------------------------
        choice("case.kind", &s.test_case.kind, "tension",
               "what a loading.protocol = \"failure\" run loads (MODEL.md §8, core/fracture.hpp; "
               "elastic runs are always tension): "
               "tension pulls the right edge along x to loading.strain (boundary sets); bending "
               "is 3-point bending on three rigid rollers, two fixed under the bottom face at "
               "mid-length +- span/2 and one pushed down on the top face at mid-span, with the x "
               "of the disk under it held against rigid sliding; indentation pushes a rigid "
               "cylinder down into the top centre of a block whose bottom edge set is held in x "
               "and y. Tools start just touching and move down by case.displacement over "
               "loading.duration (loading.strain is not read; the transit time T = L/c is that of "
               "the length L along x in every case); load = the loading tool's vertical reaction, "
               "displacement = its travel",
               {"tension", "bending", "indentation"}),
        number("case.span", &s.test_case.span, 4.0, "specimen heights",
               "bending: span S between the two support rollers (MODEL.md §8: S = 4H); it must "
               "fit in the specimen's length (packing.aspect_ratio > span)",
               open_closed(0.0, 100.0)),
        number("case.roller_radius", &s.test_case.roller_radius, 0.25, "specimen heights",
               "bending: radius of the three rigid rollers", open_closed(0.0, 10.0)),
        number("case.indenter_radius", &s.test_case.indenter_radius, 0.5, "specimen heights",
               "indentation: radius of the rigid cylinder", open_closed(0.0, 100.0)),
        number("case.displacement", &s.test_case.displacement, 0.015, "specimen heights",
               "bending, indentation: how far the loading tool has moved down at the end of the "
               "loading (the tools' loading.strain): the run stops there (status max_strain) if "
               "the load has not dropped before",
               open_closed(0.0, 1.0)),
        // [interface] ----------------------------------------------------------------------
        number("interface.strength", &s.interface.strength, 150e6, "Pa",
               "sigma_c: interface traction at damage onset (MODEL.md §7; weak ~0.5, strong ~1.5 "
               "sigma_t of the matrix)",
               above(0.0)),
        number("interface.fracture_energy", &s.interface.fracture_energy, 30.0, "J/m^2",
               "G_c: energy per unit interface area dissipated to break (MODEL.md §7: 10-50)",
               above(0.0)),
        number("interface.mode_mixity", &s.interface.mode_mixity, 1.0, "1",
               "beta of the equivalent opening sqrt(dn^2 + beta^2 dt^2)", at_least(0.0)),
        choice("interface.softening", &s.interface.softening, "exponential",
               "damage law after onset (MODEL.md §7)", {"exponential", "bilinear"}),
        number("interface.break_damage", &s.interface.break_damage, 0.99, "1",
               "an interface bond breaks when its damage reaches this; delta_f is set so that "
               "the work to the break is G_c",
               open_closed(0.0, 1.0)),
        choice("interface.beam", &s.interface.beam, "series",
               "the beam of a fibre-matrix bond: series, the beam equivalent to a matrix and a "
               "fibre half-beam in series (each with its phase's E_mu and r_mu; exact axially "
               "and under a pure moment or end shear); harmonic, E = 2 E_m E_f/(E_m + E_f) of "
               "the beam moduli on the matrix's r_mu, 1.7x stiffer axially and 3.2x in bending "
               "for alumina/aluminium. series is the default: it keeps the fibre arrays' modulus "
               "within the Hashin-Shtrikman bounds, which harmonic exceeds (README). sigma_c and "
               "G_c act on the same interface area under both",
               {"series", "harmonic"}),
        // [contact] ------------------------------------------------------------------------
        number("contact.stiffness_ratio", &s.contact.stiffness_ratio, 1.0, "1",
               "normal contact stiffness k_n over the mean axial beam stiffness E S/L0 (MODEL.md "
               "§4)",
               above(0.0)),
        number("contact.friction", &s.contact.friction, 0.0, "1", "Coulomb coefficient mu_c",
               at_least(0.0)),
        number("contact.tangential_ratio", &s.contact.tangential_ratio, 0.5, "1",
               "tangential over normal contact stiffness (used with friction)", above(0.0)),
        number("contact.damping", &s.contact.damping, 0.0, "1",
               "fraction of critical damping of the normal contact spring", between(0.0, 1.0)),
        number("contact.skin", &s.contact.skin, 0.4, "mean radii",
               "Verlet skin of the contact neighbour list", above(0.0)),
        // [failure] ------------------------------------------------------------------------
        number("failure.check_every", &s.failure.check_every, int64_t{10}, "steps",
               "n_check: steps between two RDEF snapshots of the particle stresses (MODEL.md §7)",
               between(1, 1e9)),
        number("failure.stop_load_drop", &s.failure.stop_load_drop, 0.3, "1",
               "the run stops once the load falls below this fraction of its peak",
               between(0.0, 1.0)),
        number("failure.stop_crack_length", &s.failure.stop_crack_length, 0.0, "specimen heights",
               "the run also stops (status failed) once its main crack (core/crack.hpp: the "
               "largest group of failures, failed disks within failure.crack_link joined) is this "
               "long, for loadings whose load does not fall when a crack forms (indentation: the "
               "failed disks carry it by contact); 0 = off",
               between(0.0, 1e3)),
        number("failure.crack_link", &s.failure.crack_link, 3.0, "mean diameters",
               "failed disks whose centres are at most this far apart belong to one crack "
               "(core/crack.hpp), besides those the broken bonds join: a crack that skips a disk "
               "or two stays one crack; 0 = the bonds alone",
               between(0.0, 1e3)),
        number("failure.debond_arc", &s.failure.debond_arc, 30.0, "deg",
               "a fibre counts as debonded when its longest run of broken interface bonds "
               "spans at least this arc of its circumference (core/debonding.hpp)",
               between(0.0, 360.0)),
        number("failure.interface_band", &s.failure.interface_band, 1.0, "mean diameters",
               "a point of the main crack's path this close to a fibre's edge runs along the "
               "interface, farther out through the matrix (core/debonding.hpp): the broken "
               "interface bonds and the first row of matrix disks lie within one diameter",
               between(0.0, 1e3)),
        number("failure.energy_blowup", &s.failure.energy_blowup, 10.0, "1",
               "the run is unstable (status, not a crash) when the kinetic energy exceeds this "
               "times the external work",
               above(0.0)),
        // [stress] -------------------------------------------------------------------------
        number("stress.grid_cell", &s.stress.grid_cell, 5.0, "mean diameters",
               "side h of the square cells of the mesoscale Love-Weber stress written with a "
               "run's final frame (MODEL.md §6)",
               between(0.5, 1e4)),
        choice("stress.particle_volume", &s.stress.particle_volume, "compacity",
               "volume V_i = Omega_i e of the particle stresses (MODEL.md §6): Omega_i = pi R_i^2 "
               "/ phi with phi the compacity of the bounding box, or the radical (power-diagram) "
               "Voronoi cell of disk i clipped to the bounding box of the final frame",
               {"compacity", "voronoi"}),
        number("stress.voronoi_cell", &s.stress.voronoi_cell, 10.0, "mean diameters",
               "spacing of the coarse seeds of the mesoscale Love-Weber stress on Voronoi cells "
               "written with a run's final frame: a triangular lattice fitted to the bounding "
               "box, so hexagonal cells (MODEL.md §6)",
               between(1.0, 1e4)),
    };
    keys.insert(keys.end(), after.begin(), after.end());
    return keys;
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
            else if constexpr (std::is_same_v<T, bool>)
                return *field ? "true" : "false";
            else
                return quote_string(*field);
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
            } else if (std::holds_alternative<bool*>(key.target)) {
                out << "true, false";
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
