// Reading settings: a TOML file (toml++) and `--set key=value` overrides onto the declared keys.
// Every failure is a ConfigError whose message names the file (or the --set argument), the line
// and column, the key, the value and what is accepted.
#pragma once

#include "core/settings.hpp"

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace cdem::config {

class ConfigError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// The text of a config, material or study file; `what` names it in messages ("config file").
// A folder, or anything longer than max_file_bytes (/dev/zero, a wrong path), is a ConfigError
// rather than a read that never ends.
inline constexpr std::size_t max_file_bytes = 16 << 20;
std::string read_text(const std::filesystem::path& file, const std::string& what);

// Defaults, then the file's keys, then the overrides in order; then the requests the keys make
// together are checked (core/feasibility.hpp: a packing denser than disks jam, a hole or fibres
// the specimen cannot hold, a fibre layout no placement reaches), each a ConfigError.
RunSettings load_file(const std::filesystem::path& file,
                      const std::vector<std::string>& overrides = {});
// The same from text; `source` names it in messages, `base` is the folder relative material
// file paths are taken from.
//
// Material files: when [matrix] or [fibre] sets `file`, the [material] table of that file (as
// `cdem calibrate` writes it) is applied first, so keys given in the config or by --set win. The
// resolved settings keep the file's path (normalised, relative to the working directory when
// `base` is).
RunSettings load_text(std::string_view text, std::string_view source,
                      const std::vector<std::string>& overrides = {},
                      const std::filesystem::path& base = {});

} // namespace cdem::config
