// Load–displacement envelopes across realisations: the median curve and a quantile band of the
// curves of a study, on a common displacement grid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace cdem::stats {

// At each grid value x[g]: the median and the low/high quantiles of the curves' values there, and
// how many curves contributed.
struct Envelope {
    std::vector<double> x, median, low, high;
    std::vector<std::size_t> count;
};

// Curves one after another as points (x[i], y[i]); curve r is [offsets[r], offsets[r+1])
// (offsets[0] = 0, non-decreasing, offsets.back() = x.size(); the study file's ragged layout).
// Each curve's x must be non-decreasing (a displacement-controlled test), equal values allowed:
// a load drop at fixed displacement is two points at one x.
// At each grid value g the curves whose x range [x_first, x_last] contains g contribute their
// value at g, linearly interpolated as numpy.interp(g, x, y) does it (the last point j with
// x_j ≤ g; y_j when x_j = g, so at a repeated x the value after the drop; otherwise
// y_j + (g − x_j)(y_{j+1} − y_j)/(x_{j+1} − x_j), written as NumPy writes it). Curves are not
// extended beyond their ends: a curve that stopped early (a specimen broken through) does not
// contribute there, so `count` falls with g and the band beyond describes the surviving curves
// only. median, low, high: quantile() (numpy's linear method) at 0.5, low_q and high_q of the
// contributed values; NaN where count = 0. A NaN y (or a NaN grid value) contributes nothing.
// Throws std::invalid_argument when x and y differ in length, on inconsistent offsets, a
// decreasing or NaN x within a curve, or low_q, high_q outside [0, 1].
Envelope curve_envelope(std::span<const double> x, std::span<const double> y,
                        std::span<const std::int64_t> offsets, std::span<const double> grid,
                        double low_q, double high_q);

// `points` values evenly spaced from 0 to the largest x of all curves, inclusive, as
// numpy.linspace(0, max(x), points) (i·step, the last one exactly max(x)); {0} for points = 1,
// empty for points = 0. NaN values of x are ignored; throws std::invalid_argument when no x is
// left.
std::vector<double> envelope_grid(std::span<const double> x, std::size_t points);

} // namespace cdem::stats
