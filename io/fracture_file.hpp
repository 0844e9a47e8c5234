// The HDF5 file of a failure run (`cdem run` with loading.protocol = "failure"): the particles
// of the initial and final frames (H5MD) with the final particle stresses and the failed flags,
// the bonds with their state and damage, the load–displacement curve with the energy terms,
// the event log and the report (MODEL.md §9). Names are io/layout.hpp's.
#pragma once

#include "core/fracture.hpp"

#include <hdf5.h>

#include <filesystem>
#include <functional>
#include <string>

namespace cdem::io {

// `stamp`, when given, writes more into the open file last (a study's record stamp,
// io/study_file.hpp), inside the same atomic write.
void write_fracture_file(const std::filesystem::path& path, const std::string& resolved_toml,
                         const FractureResult& result,
                         const std::function<void(hid_t)>& stamp = {});

} // namespace cdem::io
