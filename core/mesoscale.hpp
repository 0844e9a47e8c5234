// Mesoscale Love–Weber stress on a square grid (MODEL.md §6): the stress of cell c is
// σ_c = 1/(|Ω_c| e) Σ_{bonds} w_c sym(l ⊗ f), with l the branch vector x_j − x_i, f the force on
// i, and w_c the fraction of the branch that lies in c — so a bond crossing cells is shared, and
// over all cells every branch is counted exactly once: Σ_c |Ω_c| e σ_c = Σ_bonds sym(l ⊗ f).
// Voronoi cells of coarse seeds, the other tessellation of the scale study, are in voronoi.hpp.
#pragma once

#include "bonds.hpp"
#include "particles.hpp"

#include <cstdint>
#include <vector>

namespace cdem {

struct GridStress {
    double x0, y0;                  // lower-left corner of the grid [m]
    double cell;                    // side h [m]
    std::int32_t nx, ny;            // cells along x and y; cell (ix, iy) is at index iy·nx + ix
    std::vector<double> area;       // |Ω_c|: the cell clipped to the region [m²]
    std::vector<double> xx, xy, yy; // [Pa]; 0 in cells with no branch
};

// The region [x0, x0 + width] × [y0, y0 + height] cut into cells of side `cell` (the last row and
// column clipped to the region).
GridStress grid_stress(const Particles& p, const Bonds& b, double thickness, double x0, double y0,
                       double width, double height, double cell);

// Fractions of the segment from (ax, ay) to (bx, by) in each grid cell it crosses, as
// (cell index, fraction) pairs summing to 1 (exposed for tests).
std::vector<std::pair<std::int32_t, double>> segment_cells(double ax, double ay, double bx,
                                                           double by, const GridStress& grid);

} // namespace cdem
