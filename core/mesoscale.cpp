#include "mesoscale.hpp"

#include "stress.hpp"

#include <algorithm>
#include <cmath>

namespace cdem {

std::vector<std::pair<std::int32_t, double>> segment_cells(double ax, double ay, double bx,
                                                           double by, const GridStress& g) {
    // Parameters t ∈ [0, 1] where the segment crosses a grid line, then one piece per interval,
    // assigned to the cell of its midpoint.
    std::vector<double> cuts{0.0, 1.0};
    auto crossings = [&](double a, double b, double origin) {
        if (a == b)
            return;
        const double lo = std::min(a, b), hi = std::max(a, b);
        for (double k = std::ceil((lo - origin) / g.cell); origin + k * g.cell < hi; ++k) {
            const double t = (origin + k * g.cell - a) / (b - a);
            if (t > 0.0 && t < 1.0)
                cuts.push_back(t);
        }
    };
    crossings(ax, bx, g.x0);
    crossings(ay, by, g.y0);
    std::sort(cuts.begin(), cuts.end());
    std::vector<std::pair<std::int32_t, double>> out;
    for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
        const double w = cuts[k + 1] - cuts[k];
        if (w <= 0.0)
            continue;
        const double t = 0.5 * (cuts[k] + cuts[k + 1]);
        const auto ix = std::clamp(static_cast<std::int32_t>((ax + t * (bx - ax) - g.x0) / g.cell),
                                   0, g.nx - 1);
        const auto iy = std::clamp(static_cast<std::int32_t>((ay + t * (by - ay) - g.y0) / g.cell),
                                   0, g.ny - 1);
        const std::int32_t c = iy * g.nx + ix;
        if (!out.empty() && out.back().first == c)
            out.back().second += w;
        else
            out.emplace_back(c, w);
    }
    return out;
}

GridStress grid_stress(const Particles& p, const Bonds& b, double thickness, double x0, double y0,
                       double width, double height, double cell) {
    GridStress g;
    g.x0 = x0;
    g.y0 = y0;
    g.cell = cell;
    g.nx = std::max<std::int32_t>(1, static_cast<std::int32_t>(std::ceil(width / cell)));
    g.ny = std::max<std::int32_t>(1, static_cast<std::int32_t>(std::ceil(height / cell)));
    const auto cells = static_cast<std::size_t>(g.nx) * static_cast<std::size_t>(g.ny);
    g.area.assign(cells, 0.0);
    for (std::int32_t iy = 0; iy < g.ny; ++iy)
        for (std::int32_t ix = 0; ix < g.nx; ++ix) {
            const double w = std::min(cell, width - ix * cell),
                         h = std::min(cell, height - iy * cell);
            g.area[static_cast<std::size_t>(iy * g.nx + ix)] = w * h;
        }
    love_weber_stress(
        p, b, thickness, g.area,
        [&](std::int32_t i, std::int32_t j) {
            return segment_cells(p.x[i], p.y[i], p.x[j], p.y[j], g);
        },
        g.xx, g.xy, g.yy);
    return g;
}

} // namespace cdem
