#include "quantities.hpp"

namespace cdem::study {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
} // namespace

// clang-format off
const std::vector<QuantityInfo>& quantity_table() {
    static const std::vector<QuantityInfo> table{
        // name, label, unit, display unit, scale, bookkeeping, fitted, compared, definition
        {"initiation_stress", "crack initiation stress", "Pa", "MPa", 1e-6, false, true, true,
         "Nominal stress (load / nominal area) at the step the main crack started to grow: the "
         "main crack's origin, its earliest failure once isolated failures that the crack only "
         "absorbed later are set aside (when two clusters of failures merge, the larger keeps "
         "its origin). Failures elsewhere come earlier, so it is at least the first matrix "
         "failure stress."},
        {"initiation_load", "crack initiation load", "N", "kN", 1e-3, false, true, true,
         "The load when the main crack started to grow (see crack initiation stress), per metre "
         "of the 2D specimen's thickness."},
        {"first_matrix_failure_stress", "first matrix failure stress", "Pa", "MPa", 1e-6, false,
         true, true,
         "Nominal stress when the first matrix disk failed anywhere (its hydrostatic particle "
         "stress reached the matrix strength, RDEF), whether or not the main crack grows from "
         "it."},
        {"first_matrix_failure_load", "first matrix failure load", "N", "kN", 1e-3, false, true,
         false, "The load at the first matrix failure (see first matrix failure stress)."},
        {"first_interface_onset_stress", "first interface damage stress", "Pa", "MPa", 1e-6,
         false, true, true,
         "Nominal stress when the first fibre-matrix interface bond reached its strength and "
         "began to soften (damage onset of the cohesive law)."},
        {"first_interface_onset_load", "first interface damage load", "N", "kN", 1e-3, false,
         true, false, "The load at the first interface damage onset."},
        {"first_interface_break_load", "first interface break load", "N", "kN", 1e-3, false,
         true, false,
         "The load when the first interface bond broke (damage 0.99, its fracture energy "
         "spent); often after the peak."},
        {"peak_stress", "peak stress", "Pa", "MPa", 1e-6, false, true, true,
         "Nominal stress at the peak load: the specimen's strength."},
        {"peak_load", "peak load", "N", "kN", 1e-3, false, true, false,
         "The largest load of the run."},
        {"displacement_at_peak", "displacement at the peak", "m", "um", 1e6, false, true, false,
         "Displacement of the loaded edge (or tool) at the peak load."},
        {"fracture_energy", "matrix fracture energy", "J", "mJ", 1e3, false, true, false,
         "Strain energy released by the matrix failures (the bonds RDEF broke), per metre of "
         "thickness."},
        {"interface_energy", "interface debonding energy", "J", "mJ", 1e3, false, true, false,
         "Energy dissipated by the cohesive law of the interface bonds, per metre of "
         "thickness."},
        {"energy_partition", "interface share of the fracture work", "1", "", 1.0, false, false,
         true,
         "Interface debonding energy / (interface debonding + matrix fracture energy): above "
         "0.5 the interfaces took most of the work of fracture."},
        {"debonded_fraction_at_peak", "debonded fraction at the peak", "1", "", 1.0, false,
         false, true, "Broken interface bonds / all interface bonds at the peak load."},
        {"debonded_fraction_at_end", "debonded fraction at the end", "1", "", 1.0, false, false,
         true, "Broken interface bonds / all interface bonds when the run stopped."},
        {"damaged_interface_fraction", "damaged interface fraction", "1", "", 1.0, false, false,
         false,
         "Interface bonds damaged (softening) or broken / all interface bonds at the end."},
        {"debonded_fibres", "debonded fibres", "", "", 1.0, false, false, true,
         "Fibres whose longest run of consecutive broken interface bonds spans at least "
         "failure.debond_arc (30 degrees by default) of their circumference."},
        {"largest_debonded_arc", "largest debonded arc", "deg", "deg", 1.0, false, false, false,
         "The longest debonded arc over the fibres."},
        {"main_crack_interface_fraction", "main crack along interfaces", "1", "", 1.0, false,
         false, true,
         "Fraction of the main crack's path length within failure.interface_band (one mean disk "
         "diameter) of a fibre's edge: the crack deflected along the interfaces; the rest runs "
         "through the matrix."},
        {"main_crack_fibres", "fibres linked by the main crack", "", "", 1.0, false, false,
         true, "Fibres whose interface band the main crack's path enters."},
        {"main_crack_length", "main crack length", "m", "um", 1e6, false, false, false,
         "Length of the main crack's path: the trunk of the minimum spanning tree of its failed "
         "disks and broken bonds, simplified at one mean radius."},
        {"main_crack_tortuosity", "main crack tortuosity", "1", "", 1.0, false, false, false,
         "Path length / end-to-end distance of the main crack (1: straight)."},
        {"main_crack_angle", "main crack angle", "deg", "deg", 1.0, false, false, true,
         "Length-weighted mean orientation of the main crack's path to the load axis, folded to "
         "[0, 90] degrees (90: across the load, mode I)."},
        {"main_crack_orientation", "main crack orientation", "deg", "deg", 1.0, false, false,
         false, "The same orientation signed, in (-90, 90] degrees (axial data)."},
        {"main_crack_disks", "failed disks of the main crack", "", "", 1.0, false, false, false,
         "Failed matrix disks in the main crack."},
        {"main_crack_bonds", "broken bonds of the main crack", "", "", 1.0, false, false, false,
         "Broken bonds in the main crack."},
        {"initiation_angle", "initiation angle on the fibre", "deg", "deg", 1.0, false, false,
         true,
         "Polar angle of the main crack's origin around the nearest fibre (or hole), from the "
         "load axis, folded to [0, 90] degrees: 0 at the pole on the load axis, where the "
         "interface's radial stress peaks; 90 at the equator, where the matrix hoop stress "
         "peaks."},
        {"initiation_distance", "initiation distance from the interface", "m", "um", 1e6, false,
         false, true,
         "Distance of the main crack's origin from the edge of that fibre (or hole)."},
        {"initiation_polar_angle", "initiation polar angle", "deg", "deg", 1.0, false, false,
         false, "The origin's polar angle around its fibre, signed, in (-180, 180] degrees."},
        {"cracks", "cracks", "", "", 1.0, false, false, false,
         "Groups of connected failures (failed disks and broken bonds) at the end."},
        {"failed_disks", "failed disks", "", "", 1.0, false, false, false,
         "Matrix disks that failed (RDEF) in the run."},
        {"broken_matrix_bonds", "broken matrix bonds", "", "", 1.0, false, false, false,
         "Matrix bonds broken (all bonds of a failed disk break)."},
        {"broken_interface_bonds", "broken interface bonds", "", "", 1.0, false, false, false,
         "Interface bonds broken by the cohesive law or by a failed matrix disk."},
        {"broken_fibre_bonds", "broken fibre bonds", "", "", 1.0, false, false, false,
         "Bonds between fibre disks broken (fibres do not fail by default)."},
        {"energy_balance_error", "energy balance error", "1", "", 1.0, true, false, false,
         "|W_ext - (U + K + dissipated)| / W_ext at the end: a check of the run, not physics."},
        {"nominal_area", "nominal area", "m2", "m2", 1.0, true, false, false,
         "The area loads are divided by for the nominal stress: the specimen's height times its "
         "thickness (1 m in 2D) in tension."},
        {"realisation", "realisation", "", "", 1.0, true, false, false, "Realisation id."},
        {"packing_seed", "packing seed", "", "", 1.0, true, false, false, "Seed of the packing."},
        {"fibre_seed", "fibre layout seed", "", "", 1.0, true, false, false,
         "Seed of the fibre layout."},
        {"run_time", "run time", "s", "s", 1.0, true, false, false, "Wall time of the run."},
        {"time_step", "time step", "s", "s", 1.0, true, false, false, "Explicit time step."},
        {"steps", "steps", "", "", 1.0, true, false, false,
         "Time steps (explicit) or linear solves (quasi-static)."},
        {"contact_builds", "contact list builds", "", "", 1.0, true, false, false,
         "Rebuilds of the contact neighbour list."},
        {"initiation_step", "initiation step", "", "", 1.0, true, false, false,
         "Step of the main crack's origin."},
        {"initiation_x", "initiation x", "m", "um", 1e6, true, false, false,
         "Position of the main crack's origin."},
        {"initiation_y", "initiation y", "m", "um", 1e6, true, false, false,
         "Position of the main crack's origin."},
    };
    return table;
}

const std::vector<ProportionInfo>& proportion_table() {
    static const std::vector<ProportionInfo> table{
        {"interface_first", "interface damage first", "first_mechanism", "interface_onset", nan,
         "The first damage event of the run is an interface bond reaching its strength, before "
         "any matrix disk fails (the debonding-first outcome)."},
        {"matrix_first", "matrix failure first", "first_mechanism", "matrix_failure", nan,
         "The first damage event is a matrix disk's failure."},
        {"debonding_dissipates_most", "debonding dissipates most", "main_dissipation",
         "debonding", nan,
         "The interfaces dissipated more energy than the matrix failures (energy partition above "
         "0.5)."},
        {"initiation_near_equator", "crack starts near the equator", "initiation_angle", nullptr,
         45.0,
         "The main crack's origin lies in the equatorial half of its fibre (initiation angle of "
         "45 degrees or more) rather than near a pole."},
    };
    return table;
}
// clang-format on

const QuantityInfo* quantity_info(const std::string& name) {
    for (const QuantityInfo& q : quantity_table())
        if (name == q.name)
            return &q;
    return nullptr;
}

} // namespace cdem::study
