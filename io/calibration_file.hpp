// The HDF5 record of a calibration (`cdem calibrate`): resolved config, the f and g curves of
// every packing, the packings' quality and the calibrated parameters with their scatter. Names
// are io/layout.hpp's.
#pragma once

#include "core/calibration.hpp"

#include <filesystem>
#include <string>

namespace cdem::io {

void write_calibration_file(const std::filesystem::path& path, const std::string& resolved_toml,
                            const CalibrationResult& result);

} // namespace cdem::io
