#include "boundary.hpp"

#include <algorithm>
#include <limits>

namespace cdem {

double motion_fraction(const BoundaryMotion& m, double t) {
    if (m.duration <= 0.0 || t >= m.duration)
        return 1.0;
    if (t <= 0.0)
        return 0.0;
    // Trapezoidal velocity with ramps of length r·T: peak velocity v satisfies v (T − r T) = 1.
    const double T = m.duration;
    const double tr = std::clamp(m.ramp_fraction, 0.0, 0.5) * T;
    const double v = 1.0 / (T - tr);
    if (tr > 0.0 && t < tr)
        return 0.5 * v * t * t / tr;
    if (tr > 0.0 && t > T - tr) {
        const double s = T - t;
        return 1.0 - 0.5 * v * s * s / tr;
    }
    return v * (t - 0.5 * tr);
}

Bounds specimen_bounds(const Particles& p) {
    constexpr double inf = std::numeric_limits<double>::infinity();
    Bounds b{inf, -inf, inf, -inf};
    for (std::size_t k = 0; k < p.size(); ++k) {
        b.xmin = std::min(b.xmin, p.x[k] - p.radius[k]);
        b.xmax = std::max(b.xmax, p.x[k] + p.radius[k]);
        b.ymin = std::min(b.ymin, p.y[k] - p.radius[k]);
        b.ymax = std::max(b.ymax, p.y[k] + p.radius[k]);
    }
    return b;
}

std::vector<std::int32_t> select_near_edge(const Particles& p, Edge edge, double depth) {
    const Bounds b = specimen_bounds(p);
    std::vector<std::int32_t> members;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double r = p.radius[k];
        double gap = 0.0;
        switch (edge) {
        case Edge::left:
            gap = (p.x[k] - r) - b.xmin;
            break;
        case Edge::right:
            gap = b.xmax - (p.x[k] + r);
            break;
        case Edge::bottom:
            gap = (p.y[k] - r) - b.ymin;
            break;
        case Edge::top:
            gap = b.ymax - (p.y[k] + r);
            break;
        }
        if (gap <= depth)
            members.push_back(static_cast<std::int32_t>(k));
    }
    return members;
}

void hold(const BoundarySet& set, Particles& p) {
    for (auto k : set.members)
        p.held[k] |= set.held;
}

Vec2 mean_displacement(const Particles& p, const std::vector<std::int32_t>& members) {
    Vec2 u{0.0, 0.0};
    for (auto k : members) {
        u.x += p.x[k] - p.x0[k];
        u.y += p.y[k] - p.y0[k];
    }
    const double n = members.empty() ? 1.0 : static_cast<double>(members.size());
    return {u.x / n, u.y / n};
}

Vec2 mean_reference_position(const Particles& p, const std::vector<std::int32_t>& members) {
    Vec2 c{0.0, 0.0};
    for (auto k : members) {
        c.x += p.x0[k];
        c.y += p.y0[k];
    }
    const double n = members.empty() ? 1.0 : static_cast<double>(members.size());
    return {c.x / n, c.y / n};
}

} // namespace cdem
