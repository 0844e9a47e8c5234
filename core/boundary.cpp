#include "boundary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace cdem {

double motion_fraction(const BoundaryMotion& m, double t) {
    if (m.duration <= 0.0 || t >= m.duration)
        return 1.0;
    if (t <= 0.0)
        return 0.0;
    // Ramps of length r·T, each covering v t_r/2: the cruise velocity v satisfies v (T − r T) = 1.
    const double T = m.duration;
    const double tr = std::clamp(m.ramp_fraction, 0.0, 0.5) * T;
    const double v = 1.0 / (T - tr);
    // Distance covered from rest after a time s < t_r of ramp.
    auto ramp = [&](double s) {
        if (m.ramp == RampShape::linear)
            return 0.5 * v * s * s / tr;
        // ∫ v (u − sin(2πu)/2π) = v t_r (u² − (sin(πu)/π)²)/2 = v t_r g (2u − g)/2 with
        // g = u − sin(πu)/π, summed as its series where the difference would cancel.
        constexpr double pi = std::numbers::pi;
        const double u = s / tr;
        double g;
        if (u < 1e-2) {
            const double p2 = pi * pi * u * u;
            g = u * p2 / 6.0 * (1.0 - p2 / 20.0 * (1.0 - p2 / 42.0 * (1.0 - p2 / 72.0)));
        } else {
            g = u - std::sin(pi * u) / pi;
        }
        return 0.5 * v * tr * g * (2.0 * u - g);
    };
    if (tr > 0.0 && t < tr)
        return ramp(t);
    if (tr > 0.0 && t > T - tr)
        return 1.0 - ramp(T - t);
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
