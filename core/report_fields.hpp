// The fields of a failure run's report (FractureReport) as one declarative table: name, unit,
// meaning and where the value lives. Every writer of the report walks this table — the record's
// /summary attributes (io/fracture_file.cpp), the `cdem run --json` object — so a new field is
// added here once, and the study table (one column per /summary attribute) follows.
#pragma once

#include "fracture.hpp"

#include <cstdint>
#include <string>
#include <variant>
#include <vector>

namespace cdem {

struct ReportField {
    const char* name;
    const char* unit; // SI, "1" for a ratio, "" for a text or a count
    std::variant<double FractureReport::*, std::int64_t FractureReport::*,
                 std::string FractureReport::*>
        member;
};

inline const std::vector<ReportField>& report_fields() {
    using R = FractureReport;
    static const std::vector<ReportField> fields{
        {"status", "", &R::status},
        {"message", "", &R::message},
        {"peak_load", "N", &R::peak_load},
        {"displacement_at_peak", "m", &R::displacement_at_peak},
        {"first_matrix_failure_load", "N", &R::first_matrix_failure_load},
        {"first_interface_onset_load", "N", &R::first_interface_onset_load},
        {"first_interface_break_load", "N", &R::first_interface_break_load},
        {"first_mechanism", "", &R::first_mechanism},
        {"main_dissipation", "", &R::main_dissipation},
        {"failed_disks", "", &R::failed_disks},
        {"broken_matrix_bonds", "", &R::broken_matrix_bonds},
        {"broken_interface_bonds", "", &R::broken_interface_bonds},
        {"broken_fibre_bonds", "", &R::broken_fibre_bonds},
        {"fracture_energy", "J", &R::fracture_energy},
        {"interface_energy", "J", &R::interface_energy},
        {"energy_partition", "1", &R::energy_partition},
        {"debonded_fraction_at_peak", "1", &R::debonded_fraction_at_peak},
        {"debonded_fraction_at_end", "1", &R::debonded_fraction_at_end},
        {"damaged_interface_fraction", "1", &R::damaged_interface_fraction},
        {"debonded_fibres", "", &R::debonded_fibres},
        {"largest_debonded_arc", "deg", &R::largest_debonded_arc},
        {"energy_balance_error", "1", &R::energy_balance_error},
        {"steps", "", &R::steps},
        {"cracks", "", &R::cracks},
        {"main_crack_disks", "", &R::main_crack_disks},
        {"main_crack_bonds", "", &R::main_crack_bonds},
        {"main_crack_length", "m", &R::main_crack_length},
        {"main_crack_tortuosity", "1", &R::main_crack_tortuosity},
        {"main_crack_angle", "deg", &R::main_crack_angle},
        {"main_crack_orientation", "deg", &R::main_crack_orientation},
        {"main_crack_interface_fraction", "1", &R::main_crack_interface_fraction},
        {"main_crack_fibres", "", &R::main_crack_fibres},
        {"initiation_x", "m", &R::initiation_x},
        {"initiation_y", "m", &R::initiation_y},
        {"initiation_load", "N", &R::initiation_load},
        {"initiation_step", "", &R::initiation_step},
        {"initiation_on", "", &R::initiation_on},
        {"initiation_angle", "deg", &R::initiation_angle},
        {"initiation_distance", "m", &R::initiation_distance},
        {"initiation_polar_angle", "deg", &R::initiation_polar_angle},
        {"nominal_area", "m2", &R::nominal_area},
        {"peak_stress", "Pa", &R::peak_stress},
        {"first_matrix_failure_stress", "Pa", &R::first_matrix_failure_stress},
        {"first_interface_onset_stress", "Pa", &R::first_interface_onset_stress},
        {"initiation_stress", "Pa", &R::initiation_stress},
    };
    return fields;
}

} // namespace cdem
