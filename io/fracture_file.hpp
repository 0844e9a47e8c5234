// The HDF5 file of a failure run (`cdem run` with loading.protocol = "failure"): the particles
// of the initial and final frames (H5MD) with the final particle stresses and the failed flags,
// the bonds with their state and damage, the load–displacement curve with the energy terms,
// the event log and the report (MODEL.md §9). Names are io/layout.hpp's.
#pragma once

#include "core/fracture.hpp"

#include <filesystem>
#include <string>

namespace cdem::io {

void write_fracture_file(const std::filesystem::path& path, const std::string& resolved_toml,
                         const FractureResult& result);

} // namespace cdem::io
