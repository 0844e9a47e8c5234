#include "voronoi.hpp"

#include "stress.hpp"

#include <cmath>
#include <limits>

namespace cdem {

namespace {

// Sutherland–Hodgman against the half-plane of points at least as close to `s` as to `o`:
// (x − m)·(o − s) ≤ 0 with m the midpoint.
std::vector<Point2> clip(const std::vector<Point2>& polygon, Point2 s, Point2 o) {
    const double nx = o.x - s.x, ny = o.y - s.y;
    const double mx = 0.5 * (s.x + o.x), my = 0.5 * (s.y + o.y);
    auto side = [&](Point2 p) { return (p.x - mx) * nx + (p.y - my) * ny; };
    std::vector<Point2> out;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
        const Point2 a = polygon[k], b = polygon[(k + 1) % polygon.size()];
        const double sa = side(a), sb = side(b);
        if (sa <= 0.0)
            out.push_back(a);
        if ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0)) {
            const double t = sa / (sa - sb);
            out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        }
    }
    return out;
}

double squared_distance(Point2 a, Point2 b) {
    return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

} // namespace

std::vector<Point2> voronoi_cell(const std::vector<Point2>& seeds, std::size_t k, double x0,
                                 double y0, double w, double h) {
    std::vector<Point2> cell{{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}};
    for (std::size_t j = 0; j < seeds.size() && !cell.empty(); ++j)
        if (j != k)
            cell = clip(cell, seeds[k], seeds[j]);
    return cell;
}

double polygon_area(const std::vector<Point2>& polygon) {
    double twice = 0.0;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
        const Point2 a = polygon[k], b = polygon[(k + 1) % polygon.size()];
        twice += a.x * b.y - b.x * a.y;
    }
    return 0.5 * twice;
}

std::vector<std::pair<std::int32_t, double>>
segment_voronoi_fractions(Point2 a, Point2 b, const std::vector<Point2>& seeds) {
    // The owner of a point is its nearest seed; along the segment the owner changes where the
    // segment crosses the bisector with a nearer seed: x(t)·(s − c)·2 = |s|² − |c|².
    std::int32_t owner = 0;
    for (std::size_t k = 1; k < seeds.size(); ++k)
        if (squared_distance(a, seeds[k]) <
            squared_distance(a, seeds[static_cast<std::size_t>(owner)]))
            owner = static_cast<std::int32_t>(k);
    std::vector<std::pair<std::int32_t, double>> out;
    double t = 0.0;
    const double dx = b.x - a.x, dy = b.y - a.y;
    while (t < 1.0) {
        const Point2 c = seeds[static_cast<std::size_t>(owner)];
        double next = 1.0;
        std::int32_t next_owner = owner;
        for (std::size_t k = 0; k < seeds.size(); ++k) {
            if (static_cast<std::int32_t>(k) == owner)
                continue;
            const Point2 s = seeds[k];
            const double rate = 2.0 * (dx * (s.x - c.x) + dy * (s.y - c.y));
            if (rate <= 0.0)
                continue; // moving away from s relative to c
            const double level = s.x * s.x + s.y * s.y - c.x * c.x - c.y * c.y -
                                 2.0 * (a.x * (s.x - c.x) + a.y * (s.y - c.y));
            const double crossing = level / rate;
            if (crossing > t && crossing < next)
                next = crossing, next_owner = static_cast<std::int32_t>(k);
        }
        if (!out.empty() && out.back().first == owner)
            out.back().second += next - t;
        else
            out.emplace_back(owner, next - t);
        t = next;
        owner = next_owner;
    }
    return out;
}

VoronoiStress voronoi_stress(const Particles& p, const Bonds& b, double thickness, double x0,
                             double y0, double w, double h, const std::vector<Point2>& seeds) {
    VoronoiStress v;
    v.seeds = seeds;
    const std::size_t n = seeds.size();
    v.area.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        v.cells.push_back(voronoi_cell(seeds, k, x0, y0, w, h));
        v.area[k] = polygon_area(v.cells.back());
    }
    love_weber_stress(
        p, b, thickness, v.area,
        [&](std::int32_t i, std::int32_t j) {
            return segment_voronoi_fractions({p.x[i], p.y[i]}, {p.x[j], p.y[j]}, seeds);
        },
        v.xx, v.xy, v.yy);
    return v;
}

} // namespace cdem
