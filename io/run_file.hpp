// The file `cdem run` writes: resolved config, load–displacement curve, summary and the initial
// and final particle states in H5MD (layout.hpp has every name), plus an XDMF file beside it that
// ParaView opens.
#pragma once

#include "core/uniaxial_tension.hpp"
#include "particles_h5.hpp"

#include <filesystem>
#include <string>

namespace cdem::io {

// Writes to `path` through a temporary file in the same folder that is renamed at the end, so an
// interrupted or failed write leaves no partial file under the final name. Throws on failure
// (and removes the temporary).
void write_run_file(const std::filesystem::path& path, const std::string& resolved_toml,
                    const TensionResult& result);

} // namespace cdem::io
