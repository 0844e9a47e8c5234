// Damage-probability maps: where the realisations crack. Each realisation's damage (broken-bond
// midpoints, crack-tip positions) is a set of points; the map gives, per cell of a grid over the
// specimen, the fraction of realisations with damage in that cell.
#pragma once

#include <xtensor/xtensor.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

namespace cdem::stats {

// A grid of square cells, `columns` across and `rows` up, its lower-left corner at (x0, y0).
// Column c spans [x0 + c·cell, x0 + (c+1)·cell), row r spans [y0 + r·cell, y0 + (r+1)·cell),
// each edge computed as x0 + c·cell (the same doubles as numpy's x0 + np.arange(columns+1)·cell).
struct MapGrid {
    double x0 = 0, y0 = 0, cell = 0;
    std::size_t columns = 0, rows = 0;
};

// A grid covering [x0, x0 + width] × [y0, y0 + height] with `columns` cells across the width:
// cell = width/columns, rows = ceil(height/cell), except that a quotient height/cell within
// 10⁻⁹ (relative) of an integer counts as that integer, so that rounding in width/columns does
// not add a row of cells a hair high; at least one row. The top edge y0 + rows·cell may thus lie
// above y0 + height (by less than a cell), or below it by ~10⁻⁹ cell. Throws
// std::invalid_argument unless width and height are positive and finite, x0 and y0 finite and
// columns > 0.
MapGrid map_grid(double x0, double y0, double width, double height, std::size_t columns);

// probability(row, column) = the fraction of realisations with at least one point in that cell
// (rows × columns, row 0 at y0; numpy.histogram2d's binning, transposed: H.T).
// - xy: the points of all realisations one after another, interleaved x, y (xy.size() = 2 ×
//   points); realisation r owns points [offsets[r], offsets[r+1]) (offsets.size() =
//   realisations + 1, the ragged layout of the study file; offsets[0] = 0, non-decreasing,
//   offsets.back() = points).
// - Cells: a point at x goes to the column c with edge_c ≤ x < edge_{c+1}, so a point on an
//   inner edge goes to the upper/right cell; a point on the last edge (x = x0 + columns·cell)
//   clamps into the last column; the same for y and rows (numpy.histogram2d's rule). Points
//   outside the grid, and points with a NaN coordinate, are ignored (counted nowhere).
// - A realisation without points counts as undamaged everywhere; with no realisations
//   (offsets = {0}) every cell is NaN.
// Throws std::invalid_argument on an odd xy.size(), inconsistent offsets, or an empty grid.
xt::xtensor<double, 2> damage_probability(std::span<const double> xy,
                                          std::span<const std::int64_t> offsets,
                                          const MapGrid& grid);

} // namespace cdem::stats
