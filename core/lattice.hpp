// Regular triangular lattice of equal disks in contact: the deterministic specimen of the
// verification cases and benchmarks (random packings are built by the packing module).
#pragma once

#include "particles.hpp"

#include <cstdint>

namespace cdem {

struct LatticeSpec {
    std::int64_t columns; // disks in an even row; odd rows, shifted by one radius, hold one fewer
    std::int64_t rows;
    double radius;
    double density;
    double thickness;
};

// Row r sits at y = R + r √3 R; even rows start at x = R, odd rows at x = 2R. Disk ids run row by
// row, left to right, so that neighbours in memory are neighbours in space.
Particles triangular_lattice(const LatticeSpec& spec);

// Number of disks of that lattice (for sizing benchmarks and tests).
std::int64_t triangular_lattice_disks(std::int64_t columns, std::int64_t rows);

} // namespace cdem
