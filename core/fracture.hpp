// Loading to failure (MODEL.md §7, §9): the uniaxial tension protocol's specimen and boundary
// sets, pulled at the rate of loading.duration until the specimen fails, with RDEF matrix
// failure on a snapshot every failure.check_every steps, the DDZM law on interface bonds, and
// contact between disks whose bonds broke. Everything that happens is recorded as events, in a
// deterministic order; energies are booked for the balance W_ext = U + K + D_damping +
// D_fracture + D_interface + D_contact.
#pragma once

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
    double load;         // macro load: the pulling reaction [N]
    double displacement; // of the pulled edge [m]
};
const char* event_kind_name(FailureEvent::Kind k);

struct FractureSample {
    std::int64_t step;
    double time, displacement, load; // [s], [m], [N]
    double kinetic, elastic;         // K; U of beams, interface bonds and contacts [J]
    double external_work, damping_work, fracture_energy, interface_energy, contact_work; // [J]
};

struct FractureReport {
    std::string status;  // "failed" (load fell below the stop fraction), "max_strain", "unstable"
    std::string message; // why, for unstable runs
    double peak_load, displacement_at_peak; // [N], [m]
    double first_matrix_failure_load;       // NaN when none
    double first_interface_onset_load, first_interface_break_load;
    std::string first_mechanism;  // "matrix_failure", "interface_onset", or "none"
    std::string main_dissipation; // "matrix_failure" or "debonding" (larger dissipated energy)
    std::int64_t failed_disks, broken_matrix_bonds, broken_interface_bonds, broken_fibre_bonds;
    double fracture_energy, interface_energy; // dissipated per mechanism [J]
    double debonded_fraction_at_peak;         // broken / all interface bonds at the peak
    double energy_balance_error;              // |W − (U + K + D)| / W at the end
    std::int64_t steps, contact_builds;
};

struct FractureResult {
    std::vector<FractureSample> curve;
    std::vector<FailureEvent> events;
    FractureReport report;
    ParticleStresses stresses;        // of the final frame
    std::vector<std::uint8_t> failed; // per disk
    LoadingSchedule schedule;
    double time_step, width, height;
    Model final_state;
};

// Pure in (settings, specimen): same inputs, same bytes.
FractureResult run_to_failure(const RunSettings& s, Specimen specimen,
                              const Progress& progress = {});

} // namespace cdem
