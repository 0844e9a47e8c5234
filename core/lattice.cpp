#include "lattice.hpp"

#include <cmath>

namespace cdem {

std::int64_t triangular_lattice_disks(std::int64_t columns, std::int64_t rows) {
    return (rows + 1) / 2 * columns + rows / 2 * (columns - 1);
}

Particles triangular_lattice(const LatticeSpec& spec) {
    Particles p;
    const double R = spec.radius;
    const double row_pitch = std::sqrt(3.0) * R;
    for (std::int64_t r = 0; r < spec.rows; ++r) {
        const bool odd = (r % 2) == 1;
        const std::int64_t n = odd ? spec.columns - 1 : spec.columns;
        const double x_first = odd ? 2.0 * R : R;
        for (std::int64_t c = 0; c < n; ++c)
            p.add(x_first + 2.0 * R * static_cast<double>(c),
                  R + row_pitch * static_cast<double>(r), R, spec.density, spec.thickness);
    }
    return p;
}

} // namespace cdem
