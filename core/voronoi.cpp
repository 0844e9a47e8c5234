#include "voronoi.hpp"

#include "stress.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

// The same clipping into a reused buffer, for the half-plane u·(dx, dy) ≤ c of coordinates
// relative to the cell's own centre.
void clip_into(const std::vector<Point2>& polygon, double dx, double dy, double c,
               std::vector<Point2>& out) {
    out.clear();
    const std::size_t n = polygon.size();
    for (std::size_t k = 0; k < n; ++k) {
        const Point2 a = polygon[k], b = polygon[k + 1 == n ? 0 : k + 1];
        const double sa = a.x * dx + a.y * dy - c, sb = b.x * dx + b.y * dy - c;
        if (sa <= 0.0)
            out.push_back(a);
        if ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0)) {
            const double t = sa / (sa - sb);
            out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
        }
    }
}

double farthest_squared(const std::vector<Point2>& polygon) {
    double r2 = 0.0;
    for (const Point2& v : polygon)
        r2 = std::max(r2, v.x * v.x + v.y * v.y);
    return r2;
}

double squared_distance(Point2 a, Point2 b) {
    return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

// Disks binned on a grid of nx × ny cells over the region (disks outside it go to the nearest
// edge cell), as a counting sort: the disks of cell c are items[start[c], start[c + 1]).
struct CellList {
    double x0, y0, hx, hy;
    std::int32_t nx, ny;
    std::vector<std::int32_t> start, items;

    // Clamped as doubles, so that a disk far outside cannot overflow the conversion.
    [[nodiscard]] std::int32_t column(double x) const {
        return static_cast<std::int32_t>(std::clamp(std::floor((x - x0) / hx), 0.0, nx - 1.0));
    }
    [[nodiscard]] std::int32_t row(double y) const {
        return static_cast<std::int32_t>(std::clamp(std::floor((y - y0) / hy), 0.0, ny - 1.0));
    }
};

CellList bin(std::span<const double> x, std::span<const double> y, const Box& region) {
    const std::size_t n = x.size();
    // About two disks per cell: the first 3 × 3 block then holds the neighbours of most cells.
    const double w = region.width(), h = region.height();
    const double side = std::sqrt(2.0 * w * h / static_cast<double>(n));
    CellList c;
    c.x0 = region.xmin;
    c.y0 = region.ymin;
    // At most n cells along a side, so at most max(n, n/2) cells whatever the aspect ratio.
    const double most = static_cast<double>(std::max<std::size_t>(n, 1));
    c.nx = static_cast<std::int32_t>(std::clamp(std::floor(w / side), 1.0, most));
    c.ny = static_cast<std::int32_t>(std::clamp(std::floor(h / side), 1.0, most));
    c.hx = w / c.nx;
    c.hy = h / c.ny;
    const auto cells = static_cast<std::size_t>(c.nx) * static_cast<std::size_t>(c.ny);
    c.start.assign(cells + 1, 0);
    std::vector<std::int32_t> cell_of(n);
    for (std::size_t k = 0; k < n; ++k) {
        cell_of[k] = c.row(y[k]) * c.nx + c.column(x[k]);
        ++c.start[static_cast<std::size_t>(cell_of[k]) + 1];
    }
    for (std::size_t k = 0; k < cells; ++k)
        c.start[k + 1] += c.start[k];
    c.items.resize(n);
    std::vector<std::int32_t> fill(c.start.begin(), c.start.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
        c.items[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[k])]++)] =
            static_cast<std::int32_t>(k);
    return c;
}

} // namespace

PowerCells radical_voronoi(std::span<const double> x, std::span<const double> y,
                           std::span<const double> radius, const Box& region, bool polygons) {
    const std::size_t n = x.size();
    if (y.size() != n || radius.size() != n)
        throw std::invalid_argument("radical_voronoi: x, y and radius differ in length");
    if (!(region.width() > 0.0) || !(region.height() > 0.0))
        throw std::invalid_argument("radical_voronoi: the region has no area");
    PowerCells out;
    out.area.assign(n, 0.0);
    if (polygons) {
        out.offsets.reserve(n + 1);
        out.offsets.push_back(0);
        out.vertices.reserve(7 * n);
    }
    if (n == 0)
        return out;
    const double r_max = *std::max_element(radius.begin(), radius.end());
    const CellList cells = bin(x, y, region);
    constexpr double none = std::numeric_limits<double>::infinity();

    // Buffers reused by every cell: the polygon, its clipped copy, the candidates of a ring.
    std::vector<Point2> polygon, clipped;
    polygon.reserve(32);
    clipped.reserve(32);
    struct Candidate {
        double d2;
        std::int32_t j;
    };
    std::vector<Candidate> candidates;
    candidates.reserve(64);

    for (std::size_t i = 0; i < n; ++i) {
        const double xi = x[i], yi = y[i], ri2 = radius[i] * radius[i];
        polygon.assign({{region.xmin - xi, region.ymin - yi},
                        {region.xmax - xi, region.ymin - yi},
                        {region.xmax - xi, region.ymax - yi},
                        {region.xmin - xi, region.ymax - yi}});
        double far2 = farthest_squared(polygon);
        const std::int32_t cx = cells.column(xi), cy = cells.row(yi);
        // Rings of cells around (cx, cy) by Chebyshev distance; rings 0 and 1 go together.
        for (std::int32_t ring = 1; !polygon.empty(); ++ring) {
            candidates.clear();
            const std::int32_t inner = ring == 1 ? -1 : ring - 1;
            for (std::int32_t gy = std::max(0, cy - ring); gy <= std::min(cells.ny - 1, cy + ring);
                 ++gy)
                for (std::int32_t gx = std::max(0, cx - ring);
                     gx <= std::min(cells.nx - 1, cx + ring); ++gx) {
                    if (std::max(std::abs(gx - cx), std::abs(gy - cy)) <= inner)
                        continue; // an inner ring, done
                    const auto c = static_cast<std::size_t>(gy * cells.nx + gx);
                    for (auto k = cells.start[c]; k < cells.start[c + 1]; ++k) {
                        const std::int32_t j = cells.items[static_cast<std::size_t>(k)];
                        if (static_cast<std::size_t>(j) == i)
                            continue;
                        const double dx = x[j] - xi, dy = y[j] - yi;
                        candidates.push_back({dx * dx + dy * dy, j});
                    }
                }
            std::sort(candidates.begin(), candidates.end(),
                      [](const Candidate& a, const Candidate& b) {
                          return a.d2 < b.d2 || (a.d2 == b.d2 && a.j < b.j);
                      });
            for (const Candidate& cand : candidates) {
                const auto j = static_cast<std::size_t>(cand.j);
                if (cand.d2 == 0.0)
                    continue; // a coincident centre has no bisector (not a disk packing)
                // Power bisector: u·d ≤ (d² + R_i² − R_j²)/2 with u = x − c_i, d = c_j − c_i.
                // It cuts the cell only if its distance c/|d| is below the farthest vertex.
                const double c = 0.5 * (cand.d2 + ri2 - radius[j] * radius[j]);
                if (c > 0.0 && c * c >= far2 * cand.d2)
                    continue;
                clip_into(polygon, x[j] - xi, y[j] - yi, c, clipped);
                polygon.swap(clipped);
                far2 = farthest_squared(polygon);
                if (polygon.empty())
                    break;
            }
            // Every disk not seen yet is outside the block of rings ≤ ring, so at least `gap`
            // from centre i (a side at the grid's edge has no disk beyond it).
            const double left = cx - ring > 0 ? xi - (cells.x0 + (cx - ring) * cells.hx) : none;
            const double right =
                cx + ring < cells.nx - 1 ? cells.x0 + (cx + ring + 1) * cells.hx - xi : none;
            const double bottom = cy - ring > 0 ? yi - (cells.y0 + (cy - ring) * cells.hy) : none;
            const double top =
                cy + ring < cells.ny - 1 ? cells.y0 + (cy + ring + 1) * cells.hy - yi : none;
            const double gap = std::min({left, right, bottom, top});
            if (gap == none)
                break;
            // The nearest possible bisector, (gap² + R_i² − R_max²)/(2 gap), beyond the
            // farthest vertex: nothing left can cut the cell.
            if (gap * gap + ri2 - r_max * r_max >= 2.0 * gap * std::sqrt(far2))
                break;
        }
        out.area[i] = polygon_area(std::span<const Point2>(polygon));
        if (polygons) {
            for (const Point2& v : polygon)
                out.vertices.push_back({v.x + xi, v.y + yi});
            out.offsets.push_back(static_cast<std::int64_t>(out.vertices.size()));
        }
    }
    return out;
}

std::vector<double> radical_voronoi_areas(const Particles& p, const Box& region) {
    return radical_voronoi(p.x, p.y, p.radius, region).area;
}

std::vector<Point2> voronoi_cell(const std::vector<Point2>& seeds, std::size_t k, double x0,
                                 double y0, double w, double h) {
    std::vector<Point2> cell{{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}};
    for (std::size_t j = 0; j < seeds.size() && !cell.empty(); ++j)
        if (j != k)
            cell = clip(cell, seeds[k], seeds[j]);
    return cell;
}

double polygon_area(std::span<const Point2> polygon) {
    double twice = 0.0;
    for (std::size_t k = 0; k < polygon.size(); ++k) {
        const Point2 a = polygon[k], b = polygon[k + 1 == polygon.size() ? 0 : k + 1];
        twice += a.x * b.y - b.x * a.y;
    }
    return 0.5 * twice;
}

double polygon_area(const std::vector<Point2>& polygon) {
    return polygon_area(std::span<const Point2>(polygon));
}

std::vector<Point2> lattice_seeds(const Box& region, double spacing) {
    if (!(spacing > 0.0))
        throw std::invalid_argument("lattice_seeds: the spacing must be positive");
    const double w = region.width(), h = region.height();
    const auto columns = static_cast<std::int64_t>(std::max(1.0, std::round(w / spacing)));
    const auto rows =
        static_cast<std::int64_t>(std::max(1.0, std::round(h / (spacing * std::sqrt(0.75)))));
    const double dx = w / static_cast<double>(columns), dy = h / static_cast<double>(rows);
    std::vector<Point2> seeds;
    for (std::int64_t j = 0; j < rows; ++j) {
        const double y = region.ymin + (static_cast<double>(j) + 0.5) * dy;
        if (j % 2 == 0)
            for (std::int64_t i = 0; i < columns; ++i)
                seeds.push_back({region.xmin + (static_cast<double>(i) + 0.5) * dx, y});
        else
            for (std::int64_t i = 0; i <= columns; ++i)
                seeds.push_back({region.xmin + static_cast<double>(i) * dx, y});
    }
    return seeds;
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

VoronoiStress voronoi_stress(const Particles& p, const Bonds& b, double thickness,
                             const Box& region, const std::vector<Point2>& seeds) {
    VoronoiStress v;
    v.seeds = seeds;
    std::vector<double> sx, sy;
    sx.reserve(seeds.size());
    sy.reserve(seeds.size());
    for (const Point2& s : seeds)
        sx.push_back(s.x), sy.push_back(s.y);
    // Zero radii: the radical cells are the ordinary Voronoi cells.
    v.cells = radical_voronoi(sx, sy, std::vector<double>(seeds.size(), 0.0), region, true);
    love_weber_stress(
        p, b, thickness, v.cells.area,
        [&](std::int32_t i, std::int32_t j) {
            return segment_voronoi_fractions({p.x[i], p.y[i]}, {p.x[j], p.y[j]}, seeds);
        },
        v.xx, v.xy, v.yy);
    return v;
}

} // namespace cdem
