#include "stats/envelope.hpp"

#include "stats/descriptive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cdem::stats {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// numpy.interp(g, x, y) for x_first ≤ g ≤ x_last (numpy/core/src/multiarray/compiled_base.c):
// j the last index with x_j ≤ g.
double interpolate(std::span<const double> x, std::span<const double> y, double g) {
    const std::size_t j =
        static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), g) - x.begin()) - 1;
    if (j == x.size() - 1 || x[j] == g)
        return y[j];
    const double slope = (y[j + 1] - y[j]) / (x[j + 1] - x[j]);
    double v = slope * (g - x[j]) + y[j];
    if (std::isnan(v)) { // as NumPy: from the other end, then the common value of a flat piece
        v = slope * (g - x[j + 1]) + y[j + 1];
        if (std::isnan(v) && y[j] == y[j + 1])
            v = y[j];
    }
    return v;
}

} // namespace

Envelope curve_envelope(std::span<const double> x, std::span<const double> y,
                        std::span<const std::int64_t> offsets, std::span<const double> grid,
                        double low_q, double high_q) {
    if (x.size() != y.size())
        throw std::invalid_argument("curve_envelope: x and y differ in length");
    if (!(low_q >= 0.0 && low_q <= 1.0 && high_q >= 0.0 && high_q <= 1.0))
        throw std::invalid_argument("curve_envelope: quantiles must lie in [0, 1]");
    if (offsets.empty() || offsets.front() != 0 ||
        offsets.back() != static_cast<std::int64_t>(x.size()))
        throw std::invalid_argument(
            "curve_envelope: offsets must run from 0 to the number of points");
    const std::size_t curves = offsets.size() - 1;
    for (std::size_t r = 0; r < curves; ++r)
        if (offsets[r + 1] < offsets[r])
            throw std::invalid_argument("curve_envelope: offsets must be non-decreasing");
    for (std::size_t r = 0; r < curves; ++r) {
        for (auto i = offsets[r]; i < offsets[r + 1]; ++i) {
            const auto u = static_cast<std::size_t>(i);
            if (std::isnan(x[u]) || (i > offsets[r] && x[u] < x[u - 1]))
                throw std::invalid_argument("curve_envelope: a curve's x decreases or is NaN");
        }
    }
    Envelope e;
    e.x.assign(grid.begin(), grid.end());
    e.median.assign(grid.size(), nan);
    e.low.assign(grid.size(), nan);
    e.high.assign(grid.size(), nan);
    e.count.assign(grid.size(), 0);
    std::vector<double> values;
    values.reserve(curves);
    for (std::size_t k = 0; k < grid.size(); ++k) {
        const double g = grid[k];
        values.clear();
        for (std::size_t r = 0; r < curves; ++r) {
            const auto begin = static_cast<std::size_t>(offsets[r]);
            const auto end = static_cast<std::size_t>(offsets[r + 1]);
            if (begin == end || !(x[begin] <= g && g <= x[end - 1]))
                continue;
            const double v =
                interpolate(x.subspan(begin, end - begin), y.subspan(begin, end - begin), g);
            if (!std::isnan(v))
                values.push_back(v);
        }
        e.count[k] = values.size();
        if (values.empty())
            continue;
        std::sort(values.begin(), values.end());
        e.median[k] = quantile_sorted(values, 0.5);
        e.low[k] = quantile_sorted(values, low_q);
        e.high[k] = quantile_sorted(values, high_q);
    }
    return e;
}

std::vector<double> envelope_grid(std::span<const double> x, std::size_t points) {
    double top = -std::numeric_limits<double>::infinity();
    bool any = false;
    for (const double v : x)
        if (!std::isnan(v)) {
            top = std::max(top, v);
            any = true;
        }
    if (!any)
        throw std::invalid_argument("envelope_grid: no x values");
    std::vector<double> g(points);
    if (points == 0)
        return g;
    if (points == 1) {
        g[0] = 0.0;
        return g;
    }
    // numpy.linspace(0, top, points): step = (top − 0)/(points − 1), i·step + 0, the last = top.
    const double step = top / static_cast<double>(points - 1);
    for (std::size_t i = 0; i < points; ++i)
        g[i] = static_cast<double>(i) * step + 0.0;
    g[points - 1] = top;
    return g;
}

} // namespace cdem::stats
