// Voronoi tessellation and its Love–Weber stress (core/voronoi.cpp, MODEL.md §6): cells tile the
// region, every cell point is nearest its seed, the neighbours agree with Boost.Polygon's Voronoi
// builder, every branch is shared exactly once, and the cells sum to the particle stresses.
#include "config/keys.hpp"
#include "core/specimen.hpp"
#include "core/stress.hpp"
#include "core/voronoi.hpp"
#include "test_seed.hpp"
#include "test_support.hpp"

#include <boost/polygon/voronoi.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace {

std::vector<cdem::Point2> random_seeds(cdem::test::Random& rng, int n, double w, double h) {
    std::vector<cdem::Point2> seeds;
    for (int k = 0; k < n; ++k)
        seeds.push_back({rng.uniform(0.0, w), rng.uniform(0.0, h)});
    return seeds;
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
    const auto v = cdem::voronoi_stress(sp.particles, sp.bonds, 1.0, 0.0, 0.0, sp.box.width(),
                                        sp.box.height(), seeds);
    const auto particle =
        cdem::volume_weighted_sum(cdem::particle_stresses(sp.particles, sp.bonds, 1.0, 0.84));
    double xx = 0.0, yy = 0.0, xy = 0.0;
    for (std::size_t c = 0; c < seeds.size(); ++c)
        xx += v.area[c] * v.xx[c], xy += v.area[c] * v.xy[c], yy += v.area[c] * v.yy[c];
    const double scale = std::abs(particle.xx) + std::abs(particle.yy) + std::abs(particle.xy);
    EXPECT_NEAR(xx, particle.xx, 1e-9 * scale);
    EXPECT_NEAR(xy, particle.xy, 1e-9 * scale);
    EXPECT_NEAR(yy, particle.yy, 1e-9 * scale);
}

} // namespace
