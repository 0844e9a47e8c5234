// Loading to failure (MODEL.md §7, §8, §9) of one of three cases (case.kind):
// - tension: the uniaxial tension protocol's specimen and boundary sets, the right edge pulled
//   along x at the rate of loading.duration to loading.strain; load = the right set's x reaction,
//   displacement = the pulled edge's;
// - bending (3-point): two fixed rigid disk rollers under the bottom face at mid-length ± S/2 and
//   a loading roller on the top face at mid-length, moving down; load = the loading roller's
//   vertical reaction, displacement = its travel;
// - indentation: a rigid cylinder pushed down into the top centre of a block whose bottom edge
//   set is held; load and displacement those of the cylinder.
// The specimen fails by RDEF on a snapshot every failure.check_every steps, the DDZM law on
// interface bonds, and contact between disks whose bonds broke (and with the tools). Everything
// that happens is recorded as events, in a deterministic order; energies are booked for the
// balance W_ext = U + K + D_damping + D_fracture + D_interface + D_contact.
#pragma once

#include "crack.hpp"
#include "interface.hpp"
#include "mesoscale.hpp"
#include "settings.hpp"
#include "specimen.hpp"
#include "stress.hpp"
#include "uniaxial_tension.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace cdem {

struct FailureEvent {
    enum class Kind : std::uint8_t { matrix_failure = 0, interface_onset = 1, interface_break = 2 };
    Kind kind;
    std::int64_t step;
    double time;
    std::int32_t id;     // disk (matrix failure) or bond (interface events)
    double x, y;         // disk centre, or bond midpoint [m]
    double value;        // σ_h [Pa] (matrix failure) or damage D (interface)
    double load;         // macro load: the pulling reaction, or the loading tool's [N]
    double displacement; // of the pulled edge, or the loading tool's travel [m]
};
const char* event_kind_name(FailureEvent::Kind k);

struct FractureSample {
    std::int64_t step;
    double time, displacement, load; // [s], [m], [N]
    // What the supports carry, with the load's sign: the fixed edge's pull (tension), the two
    // rollers' upward push (bending), the held base's (indentation). Quasi-static loading keeps
    // it equal to the load; the gap is the specimen's inertia.
    double support_load;     // [N]
    double kinetic, elastic; // K; U of beams, interface bonds, contacts and tools [J]
    double external_work, damping_work, fracture_energy, interface_energy, contact_work; // [J]
};

struct FractureReport {
    // "failed" (the load fell below failure.stop_load_drop of its peak, or the main crack
    // reached failure.stop_crack_length), "max_strain" (the loading reached its end:
    // loading.strain, or case.displacement for the tools), "unstable"
    std::string status;
    std::string message;                    // why a failed or unstable run stopped
    double peak_load, displacement_at_peak; // [N], [m]
    double first_matrix_failure_load;       // NaN when none
    double first_interface_onset_load, first_interface_break_load;
    std::string first_mechanism;  // "matrix_failure", "interface_onset", or "none"
    std::string main_dissipation; // "matrix_failure" or "debonding" (larger dissipated energy)
    std::int64_t failed_disks, broken_matrix_bonds, broken_interface_bonds, broken_fibre_bonds;
    double fracture_energy, interface_energy; // dissipated per mechanism [J]
    double debonded_fraction_at_peak;  // broken / all interface bonds at the peak (NaN: none)
    double debonded_fraction_at_end;   // the same at the end of the run
    double damaged_interface_fraction; // damaged (D > 0) or broken at the end
    // interface_energy / (interface_energy + fracture_energy): the share of the fracture work
    // the interfaces took (NaN when nothing was dissipated)
    double energy_partition;
    // The fibres' debonding and the main crack's relation to them (core/debonding.hpp): fibres
    // debonded over at least failure.debond_arc, the longest debonded arc [°], the fraction of
    // the main crack's path within failure.interface_band of a fibre's edge and the fibres its
    // path links (NaN and 0 with no main crack).
    std::int64_t debonded_fibres;
    double largest_debonded_arc;
    double main_crack_interface_fraction;
    std::int64_t main_crack_fibres;
    // The loads as nominal stresses: load / nominal_area [Pa], with nominal_area [m²] the
    // specimen's section across the load (height × thickness) in tension, 2 e H²/(3 S) in
    // 3-point bending (beam theory's largest stress 3 F S/(2 e H²)), width × thickness under the
    // indenter.
    double nominal_area;
    double peak_stress, first_matrix_failure_stress, first_interface_onset_stress,
        initiation_stress;
    double energy_balance_error; // |W − (U + K + D)| / W at the end
    std::int64_t steps, contact_builds;
    // The crack geometry (core/crack.hpp) of the main crack, cracks[0] of the pattern: the
    // largest connected group of failed disks and broken bonds. NaN (and 0 counts) if nothing
    // broke. The initiation site is the main crack's earliest failure, placed on the nearest
    // fibre, or hole (initiation_angle from the load axis, folded to [0°, 90°]).
    std::int64_t cracks, main_crack_disks, main_crack_bonds;
    double main_crack_length, main_crack_tortuosity, main_crack_angle; // [m], [-], [°]
    double main_crack_orientation; // [°] signed, (−90, 90] (Crack::orientation)
    double initiation_x, initiation_y, initiation_load; // [m], [m], [N]
    std::int64_t initiation_step;
    std::string initiation_on;                    // "fibre", "hole" or "none"
    double initiation_angle, initiation_distance; // [°], [m] from that inclusion's edge
    double initiation_polar_angle; // [°] signed, (−180, 180] (Crack::initiation_polar_angle)
};

// A state of the specimen worth looking at (the pictures, MODEL.md §9): the last
// recorded sample before the first failure event, the step of that event (with σ_h as RDEF saw
// it, before the failed disks lose their bonds), and the end of the run.
struct FractureSnapshot {
    std::string name; // "before_initiation", "initiation", "final"
    std::int64_t step;
    double time, load, displacement;
    Particles particles;
    std::vector<BondState> bond_state;
    std::vector<double> bond_damage;
    std::vector<std::uint8_t> failed; // per disk, at that step
    ParticleStresses stresses;
    GridStress grid; // Love–Weber stress on cells of stress.grid_cell over the initial box
};

struct FractureResult {
    std::vector<FractureSample> curve;
    std::vector<FailureEvent> events;
    FractureReport report;
    std::vector<FractureSnapshot> snapshots; // in time order, "final" last
    ParticleStresses stresses;               // of the final frame
    std::vector<std::uint8_t> failed;        // per disk
    CrackInput failure_steps; // per disk and bond, when it failed or broke (−1: never)
    CrackPattern cracks;      // the final crack pattern, largest crack first
    LoadingSchedule schedule;
    double time_step, width, height;
    Model final_state;
};

// The case of case.kind; throws std::invalid_argument for an unknown name.
enum class LoadCase : std::uint8_t { tension, bending, indentation };
LoadCase load_case(const std::string& kind);

// The model of a tool case (bending, indentation): the specimen's stores, Δt and damping as
// build_tension_model sets them, and the tools in m.contact.tools, loading tool first:
// - bending: "loading_roller" at the mid-length x_c above the top face, "support_left" and
//   "support_right" under the bottom face at x_c ∓ S/2 (S = case.span H, it must fit in the
//   specimen's length), all of radius case.roller_radius H. One boundary set, "anchor": the
//   disk the loading roller touches, held in x only. Contact alone cannot remove the rigid
//   sliding along x of a frictionless beam; the x of the mid-span disk is zero by symmetry and
//   that disk sits in the compressive zone, away from where the crack starts.
// - indentation: "indenter" of radius case.indenter_radius H above the top centre; one set,
//   "base": the bottom edge (boundary.depth), held in x and y.
// Each tool is placed tangent to the one disk that limits it (no initial overlap, a gap of
// 1e-9 of that disk's radius), so the response starts at zero displacement. The loading tool
// moves down by case.displacement H following loading.duration, loading.ramp_fraction and
// loading.ramp_shape, timed with this Δt as the tension's pulled edge is. Supports and sets are
// fixed, so the external work is the loading tool's RigidTool::work.
Model build_tool_model(const RunSettings& s, Specimen specimen);

// Pure in (settings, specimen): same inputs, same bytes. loading.solver = "quasi-static" runs
// the sequentially linear solver of core/quasi_static.hpp instead of the explicit dynamics
// ("dynamic", the default; "static" is an elastic-protocol solver and runs the explicit one here).
FractureResult run_to_failure(const RunSettings& s, Specimen specimen,
                              const Progress& progress = {});

// Shared by the explicit and the quasi-static runs (core/quasi_static.cpp):
// MODEL.md §7's interface law in beam units: σ_c and G_c, per unit interface area, scaled by
// λ = A_b/S (interface_area_per_section of family_materials(s) and the macro moduli), so that an
// interface bond breaks under σ_c A_b and takes up G_c A_b under either interface.beam rule
// (throws std::invalid_argument for an unknown interface.softening or interface.beam).
InterfaceLaw interface_law_in_beam_units(const RunSettings& s);
// The crack pattern of the final state `m` (out.failure_steps and out.events filled) and the main
// crack's scalars in out.report.
void describe_cracks(FractureResult& out, const RunSettings& s, const Model& m, LoadCase kind,
                     const std::vector<Circle>& holes, const std::vector<Circle>& fibres);
// The report and the per-disk and per-bond failure records before anything has happened (both
// solvers start from it): status "max_strain", no first-event loads (NaN), mechanism "none",
// no disk failed, no bond broken.
void start_record(FractureResult& out, std::size_t disks, std::size_t bonds);
// The debonding–matrix competition of the final state `m` (core/debonding.hpp) and the loads as
// nominal stresses, in out.report; after describe_cracks (it reads the main crack's path).
void describe_competition(FractureResult& out, const RunSettings& s, const Model& m, LoadCase kind,
                          const std::vector<Circle>& fibres);
// The stop criteria of a failure run, both solvers'. Each returns true once its criterion holds,
// and then sets the report's status to "failed" and its message to the reason.
// failure.stop_load_drop: the load below that fraction of its peak, once something has failed.
bool load_dropped(FractureReport& r, const RunSettings& s, double load, bool has_failed);
// failure.stop_crack_length (> 0): the main crack of the failures recorded in `when` so far
// (core/crack.hpp's grouping and polyline length, failed disks within failure.crack_link
// joined) at least that many specimen heights long. A load that does not fall as a crack forms
// (indentation: failed disks carry it by contact) needs it; tension and bending lose their
// load first. Always false when the key is 0 (off). O(disks + bonds) and the MST of each crack:
// the solvers call it only when a failure happened since their last call.
bool crack_formed(FractureReport& r, const RunSettings& s, const Model& m, const CrackInput& when,
                  double height);
// The report's totals from the last curve sample and the final bond states: energy balance,
// energies per mechanism, broken bonds per family, failed disks, debonded fraction at the peak,
// steps and contact builds.
void finish_report(FractureResult& out, const Model& m, std::int64_t interface_bonds,
                   std::int64_t broken_interface_at_peak);

} // namespace cdem
