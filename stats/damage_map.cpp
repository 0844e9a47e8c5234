#include "stats/damage_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace cdem::stats {

namespace {

// Edges x0 + i·cell, i = 0 .. count.
std::vector<double> edges(double origin, double cell, std::size_t count) {
    std::vector<double> e(count + 1);
    for (std::size_t i = 0; i <= count; ++i)
        e[i] = origin + static_cast<double>(i) * cell;
    return e;
}

// The bin of v among the edges (edge_i ≤ v < edge_{i+1}, the last edge into the last bin), or
// `none` outside them or for NaN.
constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
std::size_t bin(const std::vector<double>& e, double v) {
    if (!(v >= e.front() && v <= e.back()))
        return none;
    if (v == e.back())
        return e.size() - 2;
    return static_cast<std::size_t>(std::upper_bound(e.begin(), e.end(), v) - e.begin()) - 1;
}

} // namespace

MapGrid map_grid(double x0, double y0, double width, double height, std::size_t columns) {
    if (!std::isfinite(x0) || !std::isfinite(y0) || !(width > 0.0 && std::isfinite(width)) ||
        !(height > 0.0 && std::isfinite(height)) || columns == 0)
        throw std::invalid_argument(
            "map_grid: needs finite x0, y0, positive finite width and height, columns > 0");
    MapGrid g;
    g.x0 = x0;
    g.y0 = y0;
    g.columns = columns;
    g.cell = width / static_cast<double>(columns);
    const double q = height / g.cell;
    const double nearest = std::round(q);
    const double rows = std::abs(q - nearest) <= 1e-9 * q ? nearest : std::ceil(q);
    g.rows = std::max<std::size_t>(1, static_cast<std::size_t>(rows));
    return g;
}

xt::xtensor<double, 2> damage_probability(std::span<const double> xy,
                                          std::span<const std::int64_t> offsets,
                                          const MapGrid& grid) {
    if (grid.columns == 0 || grid.rows == 0 || !(grid.cell > 0.0))
        throw std::invalid_argument("damage_probability: an empty grid");
    if (xy.size() % 2 != 0)
        throw std::invalid_argument("damage_probability: xy holds an odd number of values");
    const auto points = static_cast<std::int64_t>(xy.size() / 2);
    if (offsets.empty() || offsets.front() != 0 || offsets.back() != points)
        throw std::invalid_argument(
            "damage_probability: offsets must run from 0 to the number of points");
    for (std::size_t r = 1; r < offsets.size(); ++r)
        if (offsets[r] < offsets[r - 1])
            throw std::invalid_argument("damage_probability: offsets must be non-decreasing");

    const std::vector<double> xe = edges(grid.x0, grid.cell, grid.columns);
    const std::vector<double> ye = edges(grid.y0, grid.cell, grid.rows);
    const std::size_t realisations = offsets.size() - 1;
    xt::xtensor<double, 2> probability = xt::zeros<double>({grid.rows, grid.columns});
    if (realisations == 0) {
        probability.fill(std::numeric_limits<double>::quiet_NaN());
        return probability;
    }
    // hits(row, column): realisations with a point there; last: the last realisation counted,
    // + 1 (0 for none), so that each realisation counts once per cell without clearing a mask.
    std::vector<std::size_t> hits(grid.rows * grid.columns, 0), last(grid.rows * grid.columns, 0);
    for (std::size_t r = 0; r < realisations; ++r) {
        for (auto p = offsets[r]; p < offsets[r + 1]; ++p) {
            const std::size_t column = bin(xe, xy[2 * static_cast<std::size_t>(p)]);
            const std::size_t row = bin(ye, xy[2 * static_cast<std::size_t>(p) + 1]);
            if (column == none || row == none)
                continue;
            const std::size_t cell = row * grid.columns + column;
            if (last[cell] != r + 1) {
                last[cell] = r + 1;
                ++hits[cell];
            }
        }
    }
    const auto count = static_cast<double>(realisations);
    for (std::size_t row = 0; row < grid.rows; ++row)
        for (std::size_t column = 0; column < grid.columns; ++column)
            probability(row, column) =
                static_cast<double>(hits[row * grid.columns + column]) / count;
    return probability;
}

} // namespace cdem::stats
