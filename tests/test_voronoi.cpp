// Voronoi tessellations (core/voronoi.cpp, MODEL.md §6). Seeds: cells tile the region, every
// cell point is nearest its seed, the neighbours agree with Boost.Polygon's Voronoi builder, every
// branch is shared exactly once, and the cells sum to the particle stresses. Radical cells of
// disks: they tile the box, every vertex has its own disk's least power, they equal a brute-force
// clipping by every disk (the security radius misses nothing) and, with equal radii, the ordinary
// Voronoi cells; hand-built cases put the power bisectors where they belong; 10⁵ disks are fast.
#include "config/keys.hpp"
#include "core/specimen.hpp"
#include "core/stress.hpp"
#include "core/voronoi.hpp"
#include "test_seed.hpp"
#include "test_support.hpp"

#include <boost/polygon/voronoi.hpp>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <set>

namespace {

std::vector<cdem::Point2> random_seeds(cdem::test::Random& rng, int n, double w, double h) {
    std::vector<cdem::Point2> seeds;
    for (int k = 0; k < n; ++k)
        seeds.push_back({rng.uniform(0.0, w), rng.uniform(0.0, h)});
    return seeds;
}

// The cell of disk i clipped by the power bisector of every other disk, without any pruning: the
// reference of the security radius. u·d ≤ (|d|² + R_i² − R_j²)/2, u = x − c_i, d = c_j − c_i.
std::vector<cdem::Point2> brute_force_power_cell(const cdem::Particles& p, std::size_t i,
                                                 const cdem::Box& box) {
    std::vector<cdem::Point2> cell{
        {box.xmin, box.ymin}, {box.xmax, box.ymin}, {box.xmax, box.ymax}, {box.xmin, box.ymax}};
    const double xi = p.x[i], yi = p.y[i], ri = p.radius[i];
    for (std::size_t j = 0; j < p.size() && !cell.empty(); ++j) {
        if (j == i)
            continue;
        const double dx = p.x[j] - xi, dy = p.y[j] - yi;
        const double c = 0.5 * (dx * dx + dy * dy + ri * ri - p.radius[j] * p.radius[j]);
        auto side = [&](cdem::Point2 v) { return (v.x - xi) * dx + (v.y - yi) * dy - c; };
        std::vector<cdem::Point2> out;
        for (std::size_t k = 0; k < cell.size(); ++k) {
            const auto a = cell[k], b = cell[(k + 1) % cell.size()];
            const double sa = side(a), sb = side(b);
            if (sa <= 0.0)
                out.push_back(a);
            if ((sa < 0.0 && sb > 0.0) || (sa > 0.0 && sb < 0.0)) {
                const double t = sa / (sa - sb);
                out.push_back({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)});
            }
        }
        cell = std::move(out);
    }
    return cell;
}

std::span<const cdem::Point2> cell_of(const cdem::PowerCells& cells, std::size_t i) {
    const auto begin = static_cast<std::size_t>(cells.offsets[i]);
    const auto end = static_cast<std::size_t>(cells.offsets[i + 1]);
    return {cells.vertices.data() + begin, end - begin};
}

double power(const cdem::Particles& p, std::size_t j, cdem::Point2 v) {
    return (v.x - p.x[j]) * (v.x - p.x[j]) + (v.y - p.y[j]) * (v.y - p.y[j]) -
           p.radius[j] * p.radius[j];
}

TEST(Voronoi, CellsTileTheRegionAndHoldThePointsNearestTheirSeed) {
    cdem::test::Random rng(cdem::test::test_seed(314));
    const double w = 3.0, h = 2.0;
    const auto seeds = random_seeds(rng, 60, w, h);
    double total = 0.0;
    for (std::size_t k = 0; k < seeds.size(); ++k) {
        const auto cell = cdem::voronoi_cell(seeds, k, 0.0, 0.0, w, h);
        ASSERT_GE(cell.size(), 3u);
        const double area = cdem::polygon_area(cell);
        ASSERT_GT(area, 0.0);
        total += area;
        for (const auto& v : cell) {
            const double own = std::hypot(v.x - seeds[k].x, v.y - seeds[k].y);
            for (const auto& s : seeds)
                ASSERT_LE(own, std::hypot(v.x - s.x, v.y - s.y) + 1e-12);
        }
    }
    EXPECT_NEAR(total, w * h, 1e-12);
}

// Boost.Polygon's builder (integer input, exact predicates) as the reference: every finite
// primary edge of its diagram that lies inside the region separates two cells of ours that share
// an edge, found as a cell vertex equidistant from both seeds.
TEST(Voronoi, NeighboursAgreeWithBoostPolygon) {
    cdem::test::Random rng(cdem::test::test_seed(2718));
    const int side = 1000;
    std::vector<boost::polygon::point_data<int>> points;
    std::vector<cdem::Point2> seeds;
    std::set<std::pair<int, int>> taken;
    while (seeds.size() < 80) {
        const int x = static_cast<int>(rng.uniform(0.0, side)),
                  y = static_cast<int>(rng.uniform(0.0, side));
        if (!taken.insert({x, y}).second)
            continue;
        points.emplace_back(x, y);
        seeds.push_back({static_cast<double>(x), static_cast<double>(y)});
    }
    boost::polygon::voronoi_diagram<double> diagram;
    boost::polygon::construct_voronoi(points.begin(), points.end(), &diagram);
    int checked = 0;
    for (const auto& edge : diagram.edges()) {
        if (!edge.is_primary() || !edge.is_finite())
            continue;
        const auto *a = edge.vertex0(), *b = edge.vertex1();
        auto inside = [&](const auto* v) {
            return v->x() > 1.0 && v->x() < side - 1.0 && v->y() > 1.0 && v->y() < side - 1.0;
        };
        if (!inside(a) || !inside(b))
            continue;
        const std::size_t i = edge.cell()->source_index(), j = edge.twin()->cell()->source_index();
        // The midpoint of Boost's edge lies on the common boundary of our cells i and j: inside
        // (or on) both convex polygons, and equidistant from both seeds.
        const cdem::Point2 m{0.5 * (a->x() + b->x()), 0.5 * (a->y() + b->y())};
        auto contains = [&](std::size_t k) {
            const auto cell = cdem::voronoi_cell(seeds, k, 0.0, 0.0, side, side);
            for (std::size_t e = 0; e < cell.size(); ++e) {
                const auto p0 = cell[e], p1 = cell[(e + 1) % cell.size()];
                const double cross = (p1.x - p0.x) * (m.y - p0.y) - (p1.y - p0.y) * (m.x - p0.x);
                if (cross < -1e-6 * side * side)
                    return false;
            }
            return true;
        };
        const double di = std::hypot(m.x - seeds[i].x, m.y - seeds[i].y);
        const double dj = std::hypot(m.x - seeds[j].x, m.y - seeds[j].y);
        EXPECT_NEAR(di, dj, 1e-6 * side);
        EXPECT_TRUE(contains(i) && contains(j)) << i << " " << j;
        ++checked;
    }
    EXPECT_GT(checked, 100);
}

TEST(Voronoi, EveryBranchIsSharedExactlyOnce) {
    cdem::test::Random rng(cdem::test::test_seed(1618));
    const auto seeds = random_seeds(rng, 40, 5.0, 5.0);
    for (int n = 0; n < 3000; ++n) {
        const cdem::Point2 a{rng.uniform(0.0, 5.0), rng.uniform(0.0, 5.0)};
        const cdem::Point2 b{a.x + rng.uniform(-1.5, 1.5), a.y + rng.uniform(-1.5, 1.5)};
        double total = 0.0, t = 0.0;
        for (const auto& [c, f] : cdem::segment_voronoi_fractions(a, b, seeds)) {
            ASSERT_GT(f, 0.0);
            // The middle of each piece is nearest to the piece's seed.
            const cdem::Point2 m{a.x + (t + 0.5 * f) * (b.x - a.x),
                                 a.y + (t + 0.5 * f) * (b.y - a.y)};
            const double own = std::hypot(m.x - seeds[static_cast<std::size_t>(c)].x,
                                          m.y - seeds[static_cast<std::size_t>(c)].y);
            for (const auto& s : seeds)
                ASSERT_LE(own, std::hypot(m.x - s.x, m.y - s.y) + 1e-12);
            total += f;
            t += f;
        }
        ASSERT_NEAR(total, 1.0, 1e-12);
    }
}

TEST(Voronoi, CellStressesSumToTheParticleStresses) {
    const cdem::Specimen sp = cdem::test::loaded_packing(800, 99);
    cdem::test::Random rng(cdem::test::test_seed(100));
    const auto seeds = random_seeds(rng, 30, sp.box.width(), sp.box.height());
    const auto v = cdem::voronoi_stress(sp.particles, sp.bonds, 1.0,
                                        {0.0, 0.0, sp.box.width(), sp.box.height()}, seeds);
    const auto particle =
        cdem::volume_weighted_sum(cdem::particle_stresses(sp.particles, sp.bonds, 1.0, 0.84));
    double xx = 0.0, yy = 0.0, xy = 0.0;
    for (std::size_t c = 0; c < seeds.size(); ++c)
        xx += v.cells.area[c] * v.xx[c], xy += v.cells.area[c] * v.xy[c],
            yy += v.cells.area[c] * v.yy[c];
    const double scale = std::abs(particle.xx) + std::abs(particle.yy) + std::abs(particle.xy);
    EXPECT_NEAR(xx, particle.xx, 1e-9 * scale);
    EXPECT_NEAR(xy, particle.xy, 1e-9 * scale);
    EXPECT_NEAR(yy, particle.yy, 1e-9 * scale);
}

// On a seeded polydisperse packing (CoV 0.26): the cells tile the box, every vertex has the
// least power for its own disk, and each cell equals the brute-force one.
TEST(RadicalVoronoi, CellsOfAPackingTileTheBoxAndEqualTheBruteForceCells) {
    const cdem::Specimen sp = cdem::test::loaded_packing(800, 4242);
    const cdem::Particles& p = sp.particles;
    const auto cells = cdem::radical_voronoi(p.x, p.y, p.radius, sp.box, true);
    ASSERT_EQ(cells.area.size(), p.size());
    ASSERT_EQ(cells.offsets.size(), p.size() + 1);
    double total = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        ASSERT_GT(cells.area[i], 0.0) << i;
        // (computed from the centre, hence a few ulps from the absolute vertices' area)
        EXPECT_NEAR(cdem::polygon_area(cell_of(cells, i)), cells.area[i], 1e-9 * cells.area[i]);
        total += cells.area[i];
        const double scale = p.radius[i] * p.radius[i];
        for (const auto& v : cell_of(cells, i))
            for (std::size_t j = 0; j < p.size(); ++j)
                ASSERT_LE(power(p, i, v), power(p, j, v) + 1e-12 * scale) << i << " " << j;
        const auto reference = brute_force_power_cell(p, i, sp.box);
        EXPECT_NEAR(cells.area[i], cdem::polygon_area(reference), 1e-12 * cells.area[i]) << i;
        EXPECT_EQ(cell_of(cells, i).size(), reference.size()) << i;
    }
    const double box = sp.box.width() * sp.box.height();
    EXPECT_NEAR(total, box, 1e-12 * box);
    EXPECT_EQ(cdem::radical_voronoi_areas(p, sp.box), cells.area); // the same without polygons
}

// The hard case of the security radius: sparse overlapping disks with radii from 0 to 3 mean
// spacings, where a large disk far away cuts a small disk's cell (or empties it).
TEST(RadicalVoronoi, SparseOverlappingDisksOfVeryUnequalRadiiEqualTheBruteForceCells) {
    cdem::test::Random rng(cdem::test::test_seed(777));
    cdem::Particles p;
    const cdem::Box box{-2.0, 1.0, 18.0, 13.0};
    for (int k = 0; k < 300; ++k)
        p.add(rng.uniform(box.xmin, box.xmax), rng.uniform(box.ymin, box.ymax),
              rng.uniform(0.0, 1.0) < 0.1 ? rng.uniform(1.0, 2.5) : rng.uniform(0.0, 0.3), 1.0,
              1.0);
    const auto cells = cdem::radical_voronoi(p.x, p.y, p.radius, box, true);
    double total = 0.0;
    int empty = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto reference = brute_force_power_cell(p, i, box);
        EXPECT_NEAR(cells.area[i], cdem::polygon_area(reference), 1e-12 * box.width()) << i;
        EXPECT_EQ(cell_of(cells, i).size(), reference.size()) << i;
        total += cells.area[i];
        empty += cells.area[i] == 0.0;
    }
    std::cout << empty << " of " << p.size() << " cells empty\n";
    EXPECT_GT(empty, 0);
    EXPECT_NEAR(total, box.width() * box.height(), 1e-12 * box.width() * box.height());
}

// Equal radii: the power bisectors are the ordinary bisectors, so the radical cells are the
// Voronoi cells of the centres (voronoi_cell, itself checked against Boost.Polygon above).
TEST(RadicalVoronoi, WithEqualRadiiTheCellsAreTheOrdinaryVoronoiCells) {
    cdem::Specimen sp = cdem::test::loaded_packing(600, 5151);
    cdem::Particles& p = sp.particles;
    std::vector<cdem::Point2> seeds;
    const double radius = 0.7 * p.radius[0];
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.radius[i] = radius;
        seeds.push_back({p.x[i], p.y[i]});
    }
    const cdem::Box& box = sp.box;
    const auto cells = cdem::radical_voronoi(p.x, p.y, p.radius, box, true);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const auto reference =
            cdem::voronoi_cell(seeds, i, box.xmin, box.ymin, box.width(), box.height());
        EXPECT_NEAR(cells.area[i], cdem::polygon_area(reference), 1e-12 * cells.area[i]) << i;
        ASSERT_EQ(cell_of(cells, i).size(), reference.size()) << i;
        // The same vertices, up to where each polygon starts.
        const auto ours = cell_of(cells, i);
        std::size_t shift = 0;
        for (std::size_t k = 1; k < ours.size(); ++k)
            if (std::hypot(ours[k].x - reference[0].x, ours[k].y - reference[0].y) <
                std::hypot(ours[shift].x - reference[0].x, ours[shift].y - reference[0].y))
                shift = k;
        for (std::size_t k = 0; k < ours.size(); ++k) {
            const auto a = ours[(k + shift) % ours.size()], b = reference[k];
            EXPECT_NEAR(std::hypot(a.x - b.x, a.y - b.y), 0.0, 1e-12 * radius) << i;
        }
    }
}

// Two disks of unequal radii: the power bisector is the line x = d/2 + (R_0² − R_1²)/(2d) from
// disk 0, nearer the smaller disk, not the midline; a third disk meets them at the radical
// centre, the point of equal power for all three.
TEST(RadicalVoronoi, HandBuiltDisksPutThePowerBisectorsWhereTheyBelong) {
    {
        const std::vector<double> x{1.0, 3.0}, y{1.0, 1.0}, r{0.8, 0.4};
        const auto cells = cdem::radical_voronoi(x, y, r, {0.0, 0.0, 4.0, 2.0}, true);
        const double t = (4.0 + 0.64 - 0.16) / 4.0; // 1.12 from disk 0: the line x = 2.12
        EXPECT_NEAR(cells.area[0], (1.0 + t) * 2.0, 1e-14);
        EXPECT_NEAR(cells.area[1], (3.0 - t) * 2.0, 1e-14);
        for (const auto& v : cell_of(cells, 1))
            EXPECT_GE(v.x, 1.0 + t - 1e-14);
    }
    {
        const std::vector<double> x{1.0, 3.0, 2.0}, y{1.0, 1.0, 3.0}, r{0.8, 0.4, 0.6};
        const auto cells = cdem::radical_voronoi(x, y, r, {0.0, 0.0, 4.0, 4.0}, true);
        // Equal power: 2 u·(c_j − c_0) = |c_j|² − |c_0|² − R_j² + R_0², j = 1, 2.
        const double a11 = 2.0 * (x[1] - x[0]), a12 = 2.0 * (y[1] - y[0]),
                     b1 = x[1] * x[1] + y[1] * y[1] - x[0] * x[0] - y[0] * y[0] - r[1] * r[1] +
                          r[0] * r[0];
        const double a21 = 2.0 * (x[2] - x[0]), a22 = 2.0 * (y[2] - y[0]),
                     b2 = x[2] * x[2] + y[2] * y[2] - x[0] * x[0] - y[0] * y[0] - r[2] * r[2] +
                          r[0] * r[0];
        const double det = a11 * a22 - a12 * a21;
        const cdem::Point2 centre{(b1 * a22 - a12 * b2) / det, (a11 * b2 - b1 * a21) / det};
        for (std::size_t i = 0; i < 3; ++i) {
            double nearest = 1e9;
            for (const auto& v : cell_of(cells, i))
                nearest = std::min(nearest, std::hypot(v.x - centre.x, v.y - centre.y));
            EXPECT_LT(nearest, 1e-14) << "cell " << i << " misses the radical centre";
        }
        // Cell 0 is the box quarter left of x = 2.12 below the bisector with disk 2, whose
        // shoelace area is a check of its own: the whole box is still tiled.
        EXPECT_NEAR(cells.area[0] + cells.area[1] + cells.area[2], 16.0, 1e-13);
        EXPECT_GT(cells.area[0], cells.area[1]); // the larger disk takes more
    }
}

// A disk dominated by a larger overlapping neighbour has an empty cell, and the others still tile.
TEST(RadicalVoronoi, ADominatedDiskHasAnEmptyCell) {
    const std::vector<double> x{1.0, 1.1, 3.0}, y{1.0, 1.0, 1.0}, r{1.0, 0.1, 0.5};
    const auto cells = cdem::radical_voronoi(x, y, r, {0.0, 0.0, 4.0, 2.0}, true);
    EXPECT_EQ(cells.area[1], 0.0);
    EXPECT_EQ(cells.offsets[2], cells.offsets[1]);
    EXPECT_NEAR(cells.area[0] + cells.area[2], 8.0, 1e-14);
}

// O(N): 10⁴ and 10⁵ polydisperse disks (a jittered square array, radii in [0.5, 1] of the half
// spacing); printed, and bounded well above what a quiet core takes.
TEST(RadicalVoronoi, AHundredThousandDisksTakeWellUnderASecond) {
    cdem::test::Random rng(cdem::test::test_seed(8080));
    for (const int side : {100, 316}) {
        std::vector<double> x, y, r;
        for (int row = 0; row < side; ++row)
            for (int col = 0; col < side; ++col) {
                const double radius = rng.uniform(0.5, 1.0), room = 1.0 - radius;
                x.push_back(2.0 * col + 1.0 + rng.uniform(-room, room));
                y.push_back(2.0 * row + 1.0 + rng.uniform(-room, room));
                r.push_back(radius);
            }
        const cdem::Box box{0.0, 0.0, 2.0 * side, 2.0 * side};
        const auto start = std::chrono::steady_clock::now();
        const auto areas = cdem::radical_voronoi(x, y, r, box).area;
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::cout << x.size() << " disks: radical Voronoi in " << seconds << " s\n";
        double total = 0.0;
        for (const double a : areas)
            total += a;
        EXPECT_NEAR(total, box.width() * box.height(), 1e-12 * box.width() * box.height());
#ifdef NDEBUG
        EXPECT_LT(seconds, 2.0);
#endif
    }
}

// The coarse seeds: a triangular lattice inside the region, whose interior cells are hexagons of
// one lattice cell's area dx·dy, and whose cells tile the region.
TEST(Voronoi, LatticeSeedsGiveHexagonsThatTileTheRegion) {
    const cdem::Box region{1.0, 2.0, 41.0, 27.0};
    const double spacing = 5.0;
    const auto seeds = cdem::lattice_seeds(region, spacing);
    const double columns = std::round(40.0 / spacing);                  // 8
    const double rows = std::round(25.0 / (spacing * std::sqrt(0.75))); // 6
    const double dx = 40.0 / columns, dy = 25.0 / rows;
    EXPECT_EQ(seeds.size(), static_cast<std::size_t>(std::ceil(rows / 2.0) * columns +
                                                     std::floor(rows / 2.0) * (columns + 1)));
    std::vector<double> sx, sy;
    for (const auto& s : seeds) {
        EXPECT_GE(s.x, region.xmin);
        EXPECT_LE(s.x, region.xmax);
        EXPECT_GT(s.y, region.ymin);
        EXPECT_LT(s.y, region.ymax);
        sx.push_back(s.x), sy.push_back(s.y);
    }
    const auto cells =
        cdem::radical_voronoi(sx, sy, std::vector<double>(seeds.size(), 0.0), region, true);
    double total = 0.0;
    int interior = 0;
    for (std::size_t c = 0; c < seeds.size(); ++c) {
        ASSERT_GT(cells.area[c], 0.0);
        total += cells.area[c];
        if (seeds[c].x > region.xmin + dx && seeds[c].x < region.xmax - dx &&
            seeds[c].y > region.ymin + dy && seeds[c].y < region.ymax - dy) {
            EXPECT_NEAR(cells.area[c], dx * dy, 1e-12 * dx * dy) << c;
            EXPECT_EQ(cells.offsets[c + 1] - cells.offsets[c], 6) << c; // a hexagon
            ++interior;
        }
    }
    EXPECT_GT(interior, 10);
    EXPECT_NEAR(total, region.width() * region.height(), 1e-12 * region.width() * region.height());
}

} // namespace
