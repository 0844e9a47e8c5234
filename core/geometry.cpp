#include "geometry.hpp"

#include "seeds.hpp"

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace cdem {

namespace {

constexpr double pi = std::numbers::pi;
constexpr double inf = std::numeric_limits<double>::infinity();

// Random sequential addition of equal disks in the plane jams at an area fraction of 0.5472
// (Feder 1980; Hinrichsen, Feder & Jøssang 1986), approached as t^(-1/2): no number of attempts
// takes RSA past it. Used in messages only: a small box can exceed it (one disk fills a box).
constexpr double rsa_jamming_fraction = 0.547;
// Fejes Tóth: n non-overlapping disks of radius ρ inside a convex polygon with at most six sides
// (a rectangle is one) need an area of at least n · 2√3 ρ². The rigorous up-front bound.
constexpr double hexagonal_area_per_disk = 2.0 * std::numbers::sqrt3; // × ρ²
// Redraws of one jittered centre before the jitter is declared too large for the spacing.
constexpr int jitter_redraws = 1000;
// A grid of more cells than this means a box absurdly large for the fibre radius.
constexpr double max_grid_cells = 5e7;

std::string num(double v) {
    std::ostringstream out;
    out << std::setprecision(6) << v;
    return out.str();
}

std::string describe(const FibreLayoutSettings& s, const Box& box) {
    return "fibre layout '" + s.arrangement + "' (fibre radius " + num(s.radius) + ", min_gap " +
           num(s.min_gap) + ", edge_gap " + num(s.edge_gap) + ", box " + num(box.width()) + " x " +
           num(box.height()) + ")";
}

// boost::random::uniform_real_distribution(a, a) never returns (it rejects results ≥ max):
// a degenerate range is the point itself, without a draw.
template <class Engine>
double draw(Engine& engine, double lo, double hi) {
    if (!(hi > lo))
        return lo;
    return boost::random::uniform_real_distribution<double>(lo, hi)(engine);
}

void validate(const FibreLayoutSettings& s, const Box& box) {
    auto bad = [&](const std::string& what) {
        throw std::invalid_argument("fibre layout '" + s.arrangement + "': " + what);
    };
    if (std::find(fibre_arrangements.begin(), fibre_arrangements.end(), s.arrangement) ==
        fibre_arrangements.end()) {
        std::string names;
        for (const auto n : fibre_arrangements)
            names += (names.empty() ? "" : ", ") + std::string(n);
        bad("unknown arrangement; accepted: " + names);
    }
    if (!(box.width() > 0.0) || !(box.height() > 0.0) || !std::isfinite(box.width()) ||
        !std::isfinite(box.height()))
        bad("the box must have a positive, finite width and height, got " + num(box.width()) +
            " x " + num(box.height()));
    if (s.arrangement == "none")
        return;
    if (!(s.radius > 0.0) || !std::isfinite(s.radius))
        bad("radius must be > 0, got " + num(s.radius));
    if (!(s.min_gap >= 0.0) || !std::isfinite(s.min_gap))
        bad("min_gap must be >= 0, got " + num(s.min_gap));
    if (!(s.edge_gap >= 0.0) || !std::isfinite(s.edge_gap))
        bad("edge_gap must be >= 0, got " + num(s.edge_gap));
    if (s.arrangement == "single")
        return;
    if (!(s.volume_fraction > 0.0 && s.volume_fraction < 1.0))
        bad("volume_fraction must be in (0, 1), got " + num(s.volume_fraction));
    if (s.arrangement == "random" && s.max_attempts < 1)
        bad("max_attempts must be >= 1, got " + std::to_string(s.max_attempts));
    if (s.arrangement != "random" && (!(s.jitter >= 0.0) || !std::isfinite(s.jitter)))
        bad("jitter must be >= 0, got " + num(s.jitter));
}

// Centres at distance ≥ d_min = 2r + min_gap on a grid of cell d_min/√2 (shrunk by 1e-9 so that
// rounding cannot let two such centres share a cell): each cell holds at most one centre, and any
// centre closer than d_min lies within two cells. A gap check reads at most 25 cells, whatever
// the number of fibres, and the grid is one int per cell.
class GapGrid {
  public:
    GapGrid(const std::vector<Circle>& circles, double x0, double y0, double x1, double y1,
            double min_centre_distance, double min_gap, const std::string& context)
        : circles_(circles), x0_(x0), y0_(y0), min_gap_(min_gap) {
        cell_ = min_centre_distance / std::numbers::sqrt2 * (1.0 - 1e-9);
        const double nx = std::floor((x1 - x0) / cell_) + 1.0;
        const double ny = std::floor((y1 - y0) / cell_) + 1.0;
        if (nx * ny > max_grid_cells)
            throw LayoutError(context + ": the box is too large for the fibre radius (" +
                              num(nx * ny) + " grid cells); use a larger radius or smaller box");
        nx_ = static_cast<std::int64_t>(nx);
        ny_ = static_cast<std::int64_t>(ny);
        cells_.assign(static_cast<std::size_t>(nx_ * ny_), -1);
    }

    // True when c keeps min_gap to every stored circle but `self`, and its cell is free.
    [[nodiscard]] bool fits(const Circle& c, std::int32_t self) const {
        const auto [cx, cy] = cell_of(c.x, c.y);
        const std::int32_t own = cells_[index(cx, cy)];
        if (own >= 0 && own != self)
            return false;
        for (std::int64_t gy = std::max<std::int64_t>(cy - 2, 0);
             gy <= std::min<std::int64_t>(cy + 2, ny_ - 1); ++gy)
            for (std::int64_t gx = std::max<std::int64_t>(cx - 2, 0);
                 gx <= std::min<std::int64_t>(cx + 2, nx_ - 1); ++gx) {
                const std::int32_t other = cells_[index(gx, gy)];
                if (other >= 0 && other != self &&
                    circle_gap(c, circles_[static_cast<std::size_t>(other)]) < min_gap_)
                    return false;
            }
        return true;
    }

    void insert(std::int32_t id) {
        const auto& c = circles_[static_cast<std::size_t>(id)];
        const auto [cx, cy] = cell_of(c.x, c.y);
        auto& slot = cells_[index(cx, cy)];
        if (slot >= 0 && slot != id)
            throw std::logic_error("GapGrid: two centres closer than the minimum in one cell");
        slot = id;
    }

    void erase(std::int32_t id) {
        const auto& c = circles_[static_cast<std::size_t>(id)];
        const auto [cx, cy] = cell_of(c.x, c.y);
        auto& slot = cells_[index(cx, cy)];
        if (slot == id)
            slot = -1;
    }

  private:
    [[nodiscard]] std::pair<std::int64_t, std::int64_t> cell_of(double x, double y) const {
        const double fx = std::clamp(std::floor((x - x0_) / cell_), 0.0, double(nx_ - 1));
        const double fy = std::clamp(std::floor((y - y0_) / cell_), 0.0, double(ny_ - 1));
        return {static_cast<std::int64_t>(fx), static_cast<std::int64_t>(fy)};
    }
    [[nodiscard]] std::size_t index(std::int64_t cx, std::int64_t cy) const {
        return static_cast<std::size_t>(cy * nx_ + cx);
    }

    const std::vector<Circle>& circles_;
    double x0_, y0_, cell_ = 0.0, min_gap_;
    std::int64_t nx_ = 0, ny_ = 0;
    std::vector<std::int32_t> cells_;
};

// The region where a centre keeps edge_gap to the box: [lo, hi] on each axis (empty if lo > hi).
struct CentreRegion {
    double xlo, ylo, xhi, yhi;
};
CentreRegion centre_region(const FibreLayoutSettings& s, const Box& box) {
    const double m = s.radius + s.edge_gap;
    return {box.xmin + m, box.ymin + m, box.xmax - m, box.ymax - m};
}

void require_fit(const FibreLayoutSettings& s, const Box& box) {
    const auto r = centre_region(s, box);
    if (r.xlo > r.xhi || r.ylo > r.yhi)
        throw LayoutError(describe(s, box) + ": one fibre does not fit the box: it needs " +
                          num(2.0 * (s.radius + s.edge_gap)) +
                          " = 2 (radius + edge_gap) along each side; enlarge the box or lower "
                          "the radius or edge_gap");
}

// A box holding more than 10⁸ fibres is a unit mistake, not a specimen (and would overflow the
// rounding to an integer count).
void require_countable(const FibreLayoutSettings& s, const Box& box) {
    const double cell = s.radius * s.radius * pi / s.volume_fraction; // box area per fibre
    const double side = s.radius * std::sqrt(pi / s.volume_fraction);
    if (!(box.width() * box.height() / cell < 1e8) || !(box.width() / side < 1e8) ||
        !(box.height() / side < 1e8))
        throw LayoutError(describe(s, box) + ": the box would hold more than 1e8 fibres at V_f = " +
                          num(s.volume_fraction) + "; check the units of the radius and the box");
}

// The number of circles random sequential addition places: round(V_f · area / (π r²)).
std::int64_t random_target(const FibreLayoutSettings& s, const Box& box) {
    return std::llround(s.volume_fraction * box.width() * box.height() /
                        (pi * s.radius * s.radius));
}

// What random sequential addition cannot do whatever its attempts, known before the first
// draw. Effective disks of radius ρ = r + min_gap/2 do not overlap and lie in the centre region
// grown by ρ (the hull): Fejes Tóth bounds how many such disks the hull holds at all, and RSA
// saturates at the area fraction rsa_jamming_fraction of the hull (slowly, ∝ t^(-1/2)), so a
// target above it is never reached.
void require_random_reachable(const FibreLayoutSettings& s, const Box& box) {
    const double r = s.radius, area = box.width() * box.height();
    const double circle_area = pi * r * r;
    const auto target = random_target(s, box);
    if (target == 0)
        throw LayoutError(describe(s, box) + ": target V_f = " + num(s.volume_fraction) +
                          " is less than half a fibre (" + num(circle_area / area) +
                          " per fibre) in this box; raise volume_fraction or the box, or use "
                          "arrangement \"none\"");
    const auto region = centre_region(s, box);
    const double rho = r + 0.5 * s.min_gap;
    const double hull =
        (region.xhi - region.xlo + 2.0 * rho) * (region.yhi - region.ylo + 2.0 * rho);
    const double most = std::floor(hull / (hexagonal_area_per_disk * rho * rho));
    if (static_cast<double>(target) > most)
        throw LayoutError(
            describe(s, box) + ": target V_f = " + num(s.volume_fraction) + " needs " +
            std::to_string(target) +
            " fibres, but no packing of disks of effective radius r + min_gap/2 = " + num(rho) +
            " holds more than " + num(most) +
            " in this box (hexagonal close packing, V_f <= " + num(most * circle_area / area) +
            "); lower volume_fraction or min_gap, or enlarge the box");
    const double effective = static_cast<double>(target) * pi * rho * rho / hull;
    if (effective > rsa_jamming_fraction)
        throw LayoutError(
            describe(s, box) + ": target V_f = " + num(s.volume_fraction) + " needs " +
            std::to_string(target) + " fibres of effective radius r + min_gap/2 = " + num(rho) +
            ", an area fraction of " + num(effective) +
            " of the region they can occupy; random sequential addition saturates at " +
            num(rsa_jamming_fraction) +
            " whatever max_attempts. Lower volume_fraction or min_gap, or use arrangement "
            "\"hexagonal\" or \"square\" with jitter");
}

// Square and hexagonal arrays: the nearest neighbours of a fibre are at the pitch, so the pitch
// the target V_f gives must leave min_gap.
double array_pitch(const FibreLayoutSettings& s) {
    return s.arrangement == "hexagonal"
               ? s.radius * std::sqrt(2.0 * pi / (std::numbers::sqrt3 * s.volume_fraction))
               : s.radius * std::sqrt(pi / s.volume_fraction);
}
void require_array_pitch(const FibreLayoutSettings& s, const Box& box) {
    const double r = s.radius, pitch = array_pitch(s);
    if (pitch - 2.0 * r < s.min_gap) {
        const double d = 2.0 * r + s.min_gap;
        const double vmax = s.arrangement == "hexagonal"
                                ? 2.0 * pi * r * r / (std::numbers::sqrt3 * d * d)
                                : pi * r * r / (d * d);
        throw LayoutError(describe(s, box) + ": target V_f = " + num(s.volume_fraction) +
                          " gives a pitch of " + num(pitch) + ", a gap of " + num(pitch - 2.0 * r) +
                          " < min_gap = " + num(s.min_gap) + "; a " + s.arrangement +
                          " array with this gap holds at most V_f = " + num(vmax) +
                          ": lower volume_fraction or min_gap");
    }
}

// Random sequential addition (MODEL.md §8): candidate centres uniform in the centre region, kept
// when min_gap holds to every placed circle (GapGrid). Whole circles only, so the realised V_f is
// the target to within half a circle's area (the count is rounded). check_layout_feasible has
// ruled out the impossible targets.
std::vector<Circle> random_layout(const FibreLayoutSettings& s, const Box& box,
                                  boost::random::mt19937_64& engine) {
    const double r = s.radius, area = box.width() * box.height();
    const double circle_area = pi * r * r;
    const auto target = random_target(s, box);
    const auto region = centre_region(s, box);
    const double target_effective =
        s.volume_fraction * (1.0 + 0.5 * s.min_gap / r) * (1.0 + 0.5 * s.min_gap / r);

    std::vector<Circle> circles;
    GapGrid grid(circles, region.xlo, region.ylo, region.xhi, region.yhi, 2.0 * r + s.min_gap,
                 s.min_gap, describe(s, box));
    circles.reserve(static_cast<std::size_t>(target));
    std::int64_t attempts = 0;
    while (static_cast<std::int64_t>(circles.size()) < target) {
        if (attempts == s.max_attempts) {
            const double reached = static_cast<double>(circles.size()) * circle_area / area;
            throw LayoutError(
                describe(s, box) + ": random sequential addition placed " +
                std::to_string(circles.size()) + " of " + std::to_string(target) +
                " fibres (reached V_f = " + num(reached) +
                ", target V_f = " + num(s.volume_fraction) + ") in " + std::to_string(attempts) +
                " attempts (max_attempts = " + std::to_string(s.max_attempts) +
                "). It saturates near an area fraction of " + num(rsa_jamming_fraction) +
                " of disks of effective radius r + min_gap/2; this target asks for " +
                num(target_effective) +
                ". Lower volume_fraction or min_gap, raise max_attempts, or use arrangement "
                "\"hexagonal\" or \"square\" with jitter");
        }
        ++attempts;
        // Two statements: the x draw comes first, whatever the compiler's argument order.
        const double x = draw(engine, region.xlo, region.xhi);
        const double y = draw(engine, region.ylo, region.yhi);
        const Circle c{x, y, r};
        // The draw is inside the region; the edge check only catches rounding at its border.
        if (edge_gap(c, box) < s.edge_gap || !grid.fits(c, -1))
            continue;
        circles.push_back(c);
        grid.insert(static_cast<std::int32_t>(circles.size() - 1));
    }
    return circles;
}

// Centred positions c + (i − (n−1)/2) p, i = 0..n−1, along one axis.
double centred(double centre, double pitch, std::int64_t i, std::int64_t n) {
    return centre + (static_cast<double>(i) - 0.5 * static_cast<double>(n - 1)) * pitch;
}

// Number of positions along an axis [lo, hi] at `pitch`: round(cells) — each fibre owns one cell,
// so the count follows the target V_f — reduced while the extreme circles, centred, would break
// edge_gap (checked on the positions themselves, with the expressions of edge_gap()).
std::int64_t count_along(double lo, double hi, double pitch, double cells, double r, double gap) {
    auto n = std::max<std::int64_t>(1, std::llround(cells));
    const double centre = 0.5 * (lo + hi);
    for (; n > 1; --n) {
        const double first = centred(centre, pitch, 0, n), last = centred(centre, pitch, n - 1, n);
        if (first - r - lo >= gap && hi - last - r >= gap)
            break;
    }
    return n;
}

// Square or hexagonal array (MODEL.md §8). Hexagonal: the x positions of all fibres lie on a
// half-pitch grid, even rows on even half-columns, odd rows on odd ones; K half-columns hold K/2
// fibres per row on average, so K = round(2 W / a) follows the target V_f.
std::vector<Circle> regular_layout(const FibreLayoutSettings& s, const Box& box,
                                   boost::random::mt19937_64& engine) {
    const bool hexagonal = s.arrangement == "hexagonal";
    const double r = s.radius;
    const double pitch = array_pitch(s);
    const double row_pitch = hexagonal ? pitch * std::numbers::sqrt3 / 2.0 : pitch;
    const double column_pitch = hexagonal ? pitch / 2.0 : pitch;
    const double cx = 0.5 * (box.xmin + box.xmax), cy = 0.5 * (box.ymin + box.ymax);
    std::int64_t columns =
        count_along(box.xmin, box.xmax, column_pitch, box.width() / column_pitch, r, s.edge_gap);
    const std::int64_t rows =
        count_along(box.ymin, box.ymax, row_pitch, box.height() / row_pitch, r, s.edge_gap);
    // A single hexagonal row uses the even half-columns only: with K even the last one is empty
    // and the row would sit a/4 off centre; K − 1 holds the same fibres, centred.
    if (hexagonal && rows == 1 && columns % 2 == 0)
        columns -= 1;

    std::vector<Circle> circles;
    for (std::int64_t j = 0; j < rows; ++j)
        for (std::int64_t k = 0; k < columns; ++k)
            if (!hexagonal || (j + k) % 2 == 0)
                circles.push_back(
                    {centred(cx, column_pitch, k, columns), centred(cy, row_pitch, j, rows), r});

    if (s.jitter > 0.0) {
        // Each centre in turn moves uniformly within a disk of radius jitter around its lattice
        // site, against the current positions of all others; a move breaking a gap is re-drawn.
        // With jitter ≤ (a − 2r − min_gap)/2 and within the edge margin no re-draw is ever needed.
        const auto region = centre_region(s, box);
        GapGrid grid(circles, region.xlo, region.ylo, region.xhi, region.yhi, 2.0 * r + s.min_gap,
                     s.min_gap, describe(s, box));
        for (std::size_t id = 0; id < circles.size(); ++id)
            grid.insert(static_cast<std::int32_t>(id));
        for (std::size_t id = 0; id < circles.size(); ++id) {
            const auto self = static_cast<std::int32_t>(id);
            const Circle site = circles[id];
            bool moved = false;
            for (int attempt = 0; attempt < jitter_redraws && !moved; ++attempt) {
                double u = 0.0, v = 0.0;
                do { // uniform in the unit disk, by rejection from the square
                    u = draw(engine, -1.0, 1.0);
                    v = draw(engine, -1.0, 1.0);
                } while (u * u + v * v > 1.0);
                const Circle c{site.x + s.jitter * u, site.y + s.jitter * v, r};
                if (edge_gap(c, box) >= s.edge_gap && grid.fits(c, self)) {
                    grid.erase(self);
                    circles[id] = c;
                    grid.insert(self);
                    moved = true;
                }
            }
            if (!moved)
                throw LayoutError(
                    describe(s, box) + ": jitter = " + num(s.jitter) + " broke a gap in " +
                    std::to_string(jitter_redraws) + " draws for fibre " + std::to_string(id) +
                    " (pitch " + num(pitch) + "); jitter <= (pitch - 2 radius - min_gap)/2 = " +
                    num(0.5 * (pitch - 2.0 * r - s.min_gap)) + " never breaks one: lower jitter");
        }
    }
    return circles;
}

// Disk-in-circle queries for many points against a few hundred circles: circles binned by centre
// on a grid of cells at least as large as the largest radius, so a point reads 3 × 3 cells.
class CircleIndex {
  public:
    explicit CircleIndex(const std::vector<Circle>& circles) : circles_(circles) {
        if (circles.empty())
            return;
        double xmin = circles[0].x, xmax = xmin, ymin = circles[0].y, ymax = ymin, rmax = 0.0;
        for (const auto& c : circles) {
            xmin = std::min(xmin, c.x);
            xmax = std::max(xmax, c.x);
            ymin = std::min(ymin, c.y);
            ymax = std::max(ymax, c.y);
            rmax = std::max(rmax, c.radius);
        }
        // At most 2048 cells a side, whatever the spread of the centres.
        cell_ = std::max({rmax, (xmax - xmin) / 2048.0, (ymax - ymin) / 2048.0});
        if (!(cell_ > 0.0))
            cell_ = 1.0;
        x0_ = xmin;
        y0_ = ymin;
        nx_ = static_cast<std::int64_t>((xmax - xmin) / cell_) + 1;
        ny_ = static_cast<std::int64_t>((ymax - ymin) / cell_) + 1;
        start_.assign(static_cast<std::size_t>(nx_ * ny_ + 1), 0);
        for (const auto& c : circles)
            ++start_[cell_index(c) + 1];
        for (std::size_t k = 1; k < start_.size(); ++k)
            start_[k] += start_[k - 1];
        sorted_.resize(circles.size());
        std::vector<std::int32_t> fill(start_.begin(), start_.end() - 1);
        for (std::size_t k = 0; k < circles.size(); ++k)
            sorted_[static_cast<std::size_t>(fill[cell_index(circles[k])]++)] =
                static_cast<std::int32_t>(k);
    }

    // Calls f(k) for every circle k that contains (x, y), in increasing k within a cell.
    template <class F>
    void for_each_containing(double x, double y, F&& f) const {
        if (circles_.empty())
            return;
        const double fx = std::floor((x - x0_) / cell_), fy = std::floor((y - y0_) / cell_);
        if (!(fx >= -1.0 && fx <= double(nx_) && fy >= -1.0 && fy <= double(ny_)))
            return; // farther than one cell from every centre, or NaN
        const auto cx = static_cast<std::int64_t>(fx), cy = static_cast<std::int64_t>(fy);
        for (std::int64_t gy = std::max<std::int64_t>(cy - 1, 0);
             gy <= std::min<std::int64_t>(cy + 1, ny_ - 1); ++gy)
            for (std::int64_t gx = std::max<std::int64_t>(cx - 1, 0);
                 gx <= std::min<std::int64_t>(cx + 1, nx_ - 1); ++gx) {
                const auto c = static_cast<std::size_t>(gy * nx_ + gx);
                for (auto s = start_[c]; s < start_[c + 1]; ++s) {
                    const auto k = sorted_[static_cast<std::size_t>(s)];
                    if (contains(circles_[static_cast<std::size_t>(k)], x, y))
                        f(k);
                }
            }
    }

    [[nodiscard]] bool any_contains(double x, double y) const {
        bool found = false;
        for_each_containing(x, y, [&](std::int32_t) { found = true; });
        return found;
    }

  private:
    [[nodiscard]] std::size_t cell_index(const Circle& c) const {
        const auto cx = std::min(static_cast<std::int64_t>((c.x - x0_) / cell_), nx_ - 1);
        const auto cy = std::min(static_cast<std::int64_t>((c.y - y0_) / cell_), ny_ - 1);
        return static_cast<std::size_t>(cy * nx_ + cx);
    }

    const std::vector<Circle>& circles_;
    double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
    std::int64_t nx_ = 0, ny_ = 0;
    std::vector<std::int32_t> start_, sorted_;
};

} // namespace

// Presets for the fibre arrays of MODEL.md §8. A random array is RSA of effective hard disks of
// radius ρ = r + min_gap/2 (two fibres keep min_gap exactly when their effective disks do not
// overlap); edge_gap = min_gap/2 makes the box a hard wall for the effective disks too, so a box
// tiled with copies of itself keeps min_gap across the seams. What RSA can reach is the effective
// fraction V_f (ρ/r)², below the jamming limit 0.547 (the approach is slow, ∝ t^(-1/2), and walls
// lower it further):
// - dense: V_f = 0.40, min_gap = 0.1 r → ρ = 1.05 r, effective 0.441 = 81 % of jamming. A
//   30 r × 30 r box (115 fibres) needs ~3·10³ attempts, while V_f = 0.46 already fails for some
//   seeds with 10⁶: 0.40 keeps the margin that lets a study of many realisations never fail on
//   one seed. The gap, a tenth of a radius, still leaves matrix between neighbours; V_f ≥ 0.5
//   (industrial composites) needs a packing algorithm or an array with jitter, not RSA.
// - dilute: V_f = 0.10, min_gap = 1.0 r → ρ = 1.5 r, effective 0.225, far from jamming: fibres
//   interact little (mean centre spacing ≈ 5.6 r), the low end of the Hashin–Shtrikman
//   comparison; ~60 attempts for 29 fibres in the same box.
// max_attempts = 10⁶: the dense preset needs ~12 attempts per fibre, so this covers ~10⁵ fibres,
// and an impossible request gives up in ~0.1 s.
FibreLayoutSettings fibre_preset(std::string_view name, double fibre_radius) {
    if (!(fibre_radius > 0.0) || !std::isfinite(fibre_radius))
        throw std::invalid_argument("fibre preset '" + std::string(name) +
                                    "': fibre radius must be > 0, got " + num(fibre_radius));
    const double r = fibre_radius;
    if (name == "dense")
        return {"random", r, 0.40, 0.1 * r, 0.05 * r, 0.0, 1'000'000};
    if (name == "dilute")
        return {"random", r, 0.10, 1.0 * r, 0.5 * r, 0.0, 1'000'000};
    std::string names;
    for (const auto n : fibre_preset_names)
        names += (names.empty() ? "" : ", ") + std::string(n);
    throw std::invalid_argument("unknown fibre preset '" + std::string(name) +
                                "'; accepted: " + names);
}

FibreLayoutSettings fibre_layout_settings(const FibreSettings& f, double mean_radius) {
    const double r_f = f.radius * mean_radius;
    if (f.arrangement == "dense" || f.arrangement == "dilute")
        return fibre_preset(f.arrangement, r_f);
    return {f.arrangement,  r_f,           f.volume_fraction, f.min_gap * r_f, f.edge_gap * r_f,
            f.jitter * r_f, f.max_attempts};
}

double circle_gap(const Circle& a, const Circle& b) {
    const double dx = b.x - a.x, dy = b.y - a.y;
    return std::sqrt(dx * dx + dy * dy) - a.radius - b.radius;
}

double edge_gap(const Circle& c, const Box& box) {
    return std::min({c.x - c.radius - box.xmin, box.xmax - c.x - c.radius,
                     c.y - c.radius - box.ymin, box.ymax - c.y - c.radius});
}

FibreLayout measure_layout(std::vector<Circle> fibres, const Box& box) {
    FibreLayout out{std::move(fibres), 0.0, inf, inf};
    const auto& f = out.fibres;
    double area = 0.0, rmax = 0.0;
    for (const auto& c : f) {
        area += pi * c.radius * c.radius;
        rmax = std::max(rmax, c.radius);
        out.min_edge_gap = std::min(out.min_edge_gap, edge_gap(c, box));
    }
    out.fraction_of_box = area / (box.width() * box.height());
    // Sweep in x: once x_b − x_a − r_a − r_max exceeds the best gap, no later b can beat it.
    std::vector<std::int32_t> order(f.size());
    for (std::size_t k = 0; k < f.size(); ++k)
        order[k] = static_cast<std::int32_t>(k);
    std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
        return f[std::size_t(a)].x < f[std::size_t(b)].x ||
               (f[std::size_t(a)].x == f[std::size_t(b)].x && a < b);
    });
    for (std::size_t ia = 0; ia < order.size(); ++ia) {
        const auto& a = f[std::size_t(order[ia])];
        for (std::size_t ib = ia + 1; ib < order.size(); ++ib) {
            const auto& b = f[std::size_t(order[ib])];
            if (b.x - a.x - a.radius - rmax >= out.min_gap)
                break;
            out.min_gap = std::min(out.min_gap, circle_gap(a, b));
        }
    }
    return out;
}

void check_layout_feasible(const FibreLayoutSettings& s, const Box& box) {
    validate(s, box);
    if (s.arrangement == "none")
        return;
    require_fit(s, box);
    if (s.arrangement == "single")
        return;
    require_countable(s, box);
    if (s.arrangement == "random")
        require_random_reachable(s, box);
    else
        require_array_pitch(s, box);
}

FibreLayout generate_fibre_layout(const FibreLayoutSettings& s, const Box& box,
                                  std::uint64_t seed) {
    check_layout_feasible(s, box);
    boost::random::mt19937_64 engine(seeds::derive(seed, seeds::fibre_layout));
    std::vector<Circle> circles;
    if (s.arrangement == "single") {
        circles.push_back({0.5 * (box.xmin + box.xmax), 0.5 * (box.ymin + box.ymax), s.radius});
    } else if (s.arrangement == "random") {
        circles = random_layout(s, box, engine);
    } else if (s.arrangement == "square" || s.arrangement == "hexagonal") {
        circles = regular_layout(s, box, engine);
    }
    return measure_layout(std::move(circles), box);
}

void assign_fibre_phase(Particles& p, const std::vector<Circle>& fibres) {
    const CircleIndex index(fibres);
    for (std::size_t k = 0; k < p.size(); ++k)
        p.phase[k] = index.any_contains(p.x[k], p.y[k]) ? Phase::fibre : Phase::matrix;
}

Particles remove_disks_in_holes(const Particles& p, const std::vector<Circle>& holes) {
    const CircleIndex index(holes);
    std::vector<char> keep(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        keep[k] = !index.any_contains(p.x[k], p.y[k]);
    return p.subset(keep);
}

PhaseReport phase_report(const Particles& p, const std::vector<Circle>& fibres) {
    PhaseReport report{0.0, 0, static_cast<std::int64_t>(fibres.size()), 0, 0};
    double fibre_area = 0.0, all_area = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double a = pi * p.radius[k] * p.radius[k];
        all_area += a;
        if (p.phase[k] == Phase::fibre) {
            fibre_area += a;
            ++report.fibre_disks;
        }
    }
    report.fibre_fraction_disks = all_area > 0.0 ? fibre_area / all_area : 0.0;
    std::vector<std::int64_t> per_fibre(fibres.size(), 0);
    const CircleIndex index(fibres);
    for (std::size_t k = 0; k < p.size(); ++k)
        index.for_each_containing(p.x[k], p.y[k],
                                  [&](std::int32_t f) { ++per_fibre[std::size_t(f)]; });
    if (!per_fibre.empty())
        report.min_disks_per_fibre = *std::min_element(per_fibre.begin(), per_fibre.end());
    report.empty_fibres = std::count(per_fibre.begin(), per_fibre.end(), std::int64_t{0});
    return report;
}

} // namespace cdem
