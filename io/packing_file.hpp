// The file `cdem pack` writes and `cdem run` can start from: the disks in H5MD (one frame, with
// radius, phase as species and coordination), the bonds, the fibre circles, the packing's quality
// report and statistics, the resolved config and the seeds (names in layout.hpp).
#pragma once

#include "core/specimen.hpp"

#include <filesystem>
#include <stdexcept>
#include <string>

namespace cdem::io {

void write_packing_file(const std::filesystem::path& path, const std::string& resolved_toml,
                        const Specimen& specimen, const SpecimenQuality& quality,
                        std::int64_t packing_seed, std::int64_t fibre_seed);

class FileError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

struct LoadedPacking {
    Particles particles; // positions, radii and phases; masses from the caller's density
    std::vector<Pair> pairs;
    double width, height;
};
// Reads a packing file; throws FileError naming the file and what is wrong (not HDF5, another
// schema or version, a missing or misshapen dataset).
LoadedPacking read_packing_file(const std::filesystem::path& path, double density,
                                double thickness);

} // namespace cdem::io
