// The material file `cdem calibrate` writes and runs read back (`[matrix] file = ...`): a
// [material] table with the calibrated micro parameters, which config/load.cpp applies, and a
// [calibration] record of how they were obtained — targets, achieved mean ± std over the
// packings, the packing statistics and the curves file — which nothing reads but people.
#pragma once

#include "core/calibration.hpp"
#include "core/settings.hpp"

#include <string>

namespace cdem::config {

struct MaterialRecord {
    std::string name;        // e.g. "alumina"
    std::string command;     // the command line that wrote it
    std::string curves_file; // the HDF5 file with the curves
    double seconds;          // wall time of the calibration
    const RunSettings* settings;
    const CalibrationResult* result;
};

// Numbers in their shortest exact form: the file reads back to the same bits.
std::string material_toml(const MaterialRecord& record);

// The same record as one JSON object (`cdem calibrate --json`).
std::string material_json(const MaterialRecord& record);

} // namespace cdem::config
