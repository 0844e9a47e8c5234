// Bonding (MODEL.md §2): the cell-list search cdem::close_pairs must find exactly the pairs of the
// O(N²) reference on any disk set; the triangular lattice gets exactly its nearest-neighbour
// bonds; add_beams stores the rest state and section of MODEL.md §3.
#include "core/bonding.hpp"
#include "core/bonds.hpp"
#include "core/lattice.hpp"
#include "core/particles.hpp"
#include "tests/test_seed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace {

using cdem::Pair;
using cdem::Particles;
using cdem::test::Random;
constexpr double pi = std::numbers::pi;

// Polydisperse disks (radii uniform in [0.4, 1.6] R̄, the ±2σ range of MODEL.md §2) thrown at
// random, overlaps allowed, in a box sized for the requested area fraction around (cx, cy).
Particles random_disks(Random& rng, std::size_t n, double area_fraction, double r_mean, double cx,
                       double cy) {
    Particles p;
    const double side = std::sqrt(static_cast<double>(n) * pi * r_mean * r_mean / area_fraction);
    for (std::size_t k = 0; k < n; ++k)
        p.add(cx + rng.uniform(-0.5, 0.5) * side, cy + rng.uniform(-0.5, 0.5) * side,
              r_mean * rng.uniform(0.4, 1.6), 1.0, 1.0);
    return p;
}

void expect_sorted_unique(const std::vector<Pair>& pairs) {
    for (std::size_t k = 0; k < pairs.size(); ++k) {
        ASSERT_LT(pairs[k].first, pairs[k].second) << "pair " << k;
        if (k > 0) {
            ASSERT_LT(pairs[k - 1], pairs[k]) << "pair " << k;
        }
    }
}

void expect_same_as_brute_force(const Particles& p, double max_gap) {
    const auto fast = cdem::close_pairs(p, max_gap);
    const auto slow = cdem::close_pairs_brute_force(p, max_gap);
    expect_sorted_unique(fast);
    expect_sorted_unique(slow);
    ASSERT_EQ(fast.size(), slow.size()) << p.size() << " disks, max gap " << max_gap;
    ASSERT_EQ(fast, slow) << p.size() << " disks, max gap " << max_gap;
}

// Gap tolerances in units of R̄: negative (overlaps only), zero, the default 1e-6, the ranges used
// to tune the coordination, and beyond the cell size of 2 R_max.
const std::vector<double> gap_factors = {-0.5, 0.0, 1e-6, 0.05, 0.3, 1.0, 3.0};

TEST(ClosePairs, MatchesBruteForceOnRandomPolydisperseSets) {
    Random rng(cdem::test::test_seed(20240621));
    for (std::size_t n : {2u, 3u, 7u, 50u, 400u, 2000u})
        for (double fraction : {0.05, 0.4, 0.85, 1.5})
            for (double gap : gap_factors) {
                const double r_mean = std::pow(10.0, rng.uniform(-4.0, 0.0));
                const Particles p =
                    random_disks(rng, n, fraction, r_mean, rng.uniform(-10.0, 10.0) * r_mean,
                                 rng.uniform(-10.0, 10.0) * r_mean);
                SCOPED_TRACE(testing::Message() << n << " disks, area fraction " << fraction
                                                << ", gap " << gap << " R̄");
                expect_same_as_brute_force(p, gap * r_mean);
            }
}

// The search must find pairs, not agree on none: dense sets have many.
TEST(ClosePairs, FindsPairsInDenseSets) {
    Random rng(cdem::test::test_seed(20240622));
    const Particles p = random_disks(rng, 1000, 0.85, 1.0, 0.0, 0.0);
    EXPECT_GT(cdem::close_pairs(p, 0.0).size(), 500u);
}

TEST(ClosePairs, EmptyAndSingleDiskSetsHaveNoPairs) {
    Particles none;
    EXPECT_TRUE(cdem::close_pairs(none, 1.0).empty());
    EXPECT_TRUE(cdem::close_pairs_brute_force(none, 1.0).empty());
    Particles one;
    one.add(3.0, -2.0, 0.5, 1.0, 1.0);
    for (double gap : {-1.0, 0.0, 1.0, 100.0}) {
        EXPECT_TRUE(cdem::close_pairs(one, gap).empty());
        EXPECT_TRUE(cdem::close_pairs_brute_force(one, gap).empty());
    }
}

// An independent hand-made check (the brute force shares the distance test with the cell list):
// disks of radius 1 at x = 0, 3, 7 have gaps 1 and 2 (and 5 between the outer ones); a gap equal
// to the tolerance is bonded (≤, MODEL.md §2). All values are exact in binary.
TEST(ClosePairs, GapEqualToToleranceIsIncluded) {
    Particles p;
    for (double x : {0.0, 3.0, 7.0})
        p.add(x, 0.0, 1.0, 1.0, 1.0);
    using V = std::vector<Pair>;
    EXPECT_EQ(cdem::close_pairs(p, 0.5), V{});
    EXPECT_EQ(cdem::close_pairs(p, 1.0), (V{{0, 1}}));
    EXPECT_EQ(cdem::close_pairs(p, 2.0), (V{{0, 1}, {1, 2}}));
    EXPECT_EQ(cdem::close_pairs(p, 4.999), (V{{0, 1}, {1, 2}}));
    EXPECT_EQ(cdem::close_pairs(p, 5.0), (V{{0, 1}, {0, 2}, {1, 2}}));
    // Ids are reported sorted whatever the order of the disks in space.
    Particles q;
    for (double x : {7.0, 0.0, 3.0})
        q.add(x, 0.0, 1.0, 1.0, 1.0);
    EXPECT_EQ(cdem::close_pairs(q, 2.0), (V{{0, 2}, {1, 2}}));
}

// Degenerate bounding boxes: all disks on a line, all at one point, and far from the origin.
TEST(ClosePairs, MatchesBruteForceOnDegenerateLayouts) {
    Random rng(cdem::test::test_seed(20240623));
    for (double gap : gap_factors) {
        Particles line_x, line_y, point, far;
        for (int k = 0; k < 300; ++k) {
            const double r = rng.uniform(0.4, 1.6);
            line_x.add(rng.uniform(0.0, 300.0), 5.0, r, 1.0, 1.0);
            line_y.add(-5.0, rng.uniform(0.0, 300.0), r, 1.0, 1.0);
            point.add(1.0, 1.0, r, 1.0, 1.0);
            far.add(1e6 + rng.uniform(0.0, 30.0), -1e6 + rng.uniform(0.0, 30.0), r, 1.0, 1.0);
        }
        SCOPED_TRACE(testing::Message() << "gap " << gap);
        expect_same_as_brute_force(line_x, gap);
        expect_same_as_brute_force(line_y, gap);
        expect_same_as_brute_force(point, gap);
        expect_same_as_brute_force(far, gap);
        EXPECT_EQ(cdem::close_pairs(point, gap).size(), 300u * 299u / 2u);
    }
}

// A tolerance beyond the size of the set bonds every pair.
TEST(ClosePairs, HugeToleranceBondsEveryPair) {
    Random rng(cdem::test::test_seed(20240624));
    const Particles p = random_disks(rng, 200, 0.5, 1.0, 0.0, 0.0);
    EXPECT_EQ(cdem::close_pairs(p, 100.0).size(), 200u * 199u / 2u);
}

// ---------------------------------------------------------------------------------------------
// Triangular lattice (core/lattice.cpp): even rows hold `columns` disks at x = R, 3R, …, odd rows
// `columns − 1` at x = 2R, 4R, …, rows √3 R apart, so every neighbour is at exactly 2R and the
// next shell at 2√3 R (gap 1.46 R). Nearest-neighbour bonds, for columns ≥ 2:
//   within rows: ⌈rows/2⌉ (columns − 1) + ⌊rows/2⌋ (columns − 2);
//   between each of the rows − 1 pairs of adjacent rows: every odd-row disk touches the two
//   even-row disks beside it, 2 (columns − 1).
std::int64_t lattice_bonds(std::int64_t columns, std::int64_t rows) {
    return (rows + 1) / 2 * (columns - 1) + rows / 2 * (columns - 2) +
           2 * (rows - 1) * (columns - 1);
}

TEST(TriangularLattice, HasTheAnalyticNumberOfBondsAndInteriorCoordinationSix) {
    struct Shape {
        std::int64_t columns, rows;
    };
    for (const Shape s : {Shape{2, 1}, Shape{2, 2}, Shape{5, 1}, Shape{5, 2}, Shape{5, 3},
                          Shape{3, 7}, Shape{10, 10}, Shape{17, 12}, Shape{40, 31}})
        for (double radius : {1e-3, 0.37, 2.0})
            // Tolerances from the default 1e-6 up to just below the next shell (1.46 R).
            for (double eps : {1e-6, 1e-3, 0.1, 1.0, 1.4}) {
                SCOPED_TRACE(testing::Message() << s.columns << " columns, " << s.rows
                                                << " rows, R " << radius << ", ε " << eps);
                const Particles p =
                    cdem::triangular_lattice({s.columns, s.rows, radius, 3950.0, 1.0});
                ASSERT_EQ(static_cast<std::int64_t>(p.size()),
                          cdem::triangular_lattice_disks(s.columns, s.rows));
                const auto pairs = cdem::close_pairs(p, eps * cdem::mean_radius(p));
                ASSERT_EQ(static_cast<std::int64_t>(pairs.size()),
                          lattice_bonds(s.columns, s.rows));
                ASSERT_EQ(pairs, cdem::close_pairs_brute_force(p, eps * cdem::mean_radius(p)));

                std::vector<int> degree(p.size(), 0);
                for (const auto& [i, j] : pairs) {
                    ++degree[static_cast<std::size_t>(i)];
                    ++degree[static_cast<std::size_t>(j)];
                    EXPECT_NEAR(std::hypot(p.x[j] - p.x[i], p.y[j] - p.y[i]), 2.0 * radius,
                                1e-12 * radius);
                }
                // Interior: not in the first or last row, not first or last of its row.
                std::size_t id = 0, interior = 0;
                for (std::int64_t r = 0; r < s.rows; ++r) {
                    const std::int64_t n = (r % 2 == 1) ? s.columns - 1 : s.columns;
                    for (std::int64_t c = 0; c < n; ++c, ++id) {
                        EXPECT_LE(degree[id], 6);
                        if (r == 0 || r == s.rows - 1 || c == 0 || c == n - 1)
                            continue;
                        EXPECT_EQ(degree[id], 6) << "row " << r << " column " << c;
                        ++interior;
                    }
                }
                ASSERT_EQ(id, p.size());
                if (s.rows >= 3 && s.columns >= 4) {
                    EXPECT_GT(interior, 0u);
                }
            }
}

// The lattice's own layout claims (lattice.hpp): row r at y = R + r√3 R, even rows from x = R,
// odd rows from x = 2R, ids row by row.
TEST(TriangularLattice, FollowsTheDocumentedRowLayout) {
    const double R = 0.5;
    const Particles p = cdem::triangular_lattice({4, 3, R, 2.0, 0.1});
    ASSERT_EQ(p.size(), 4u + 3u + 4u);
    const std::vector<double> xs = {R,     3 * R, 5 * R, 7 * R, 2 * R, 4 * R,
                                    6 * R, R,     3 * R, 5 * R, 7 * R};
    for (std::size_t k = 0; k < p.size(); ++k) {
        const int row = k < 4 ? 0 : (k < 7 ? 1 : 2);
        EXPECT_DOUBLE_EQ(p.x[k], xs[k]) << k;
        EXPECT_DOUBLE_EQ(p.y[k], R + row * std::sqrt(3.0) * R) << k;
        EXPECT_EQ(p.radius[k], R);
        // MODEL.md §1: m = ρ π R² e, J = ½ m R².
        EXPECT_DOUBLE_EQ(p.mass[k], 2.0 * pi * R * R * 0.1);
        EXPECT_DOUBLE_EQ(p.inertia[k], 0.5 * p.mass[k] * R * R);
    }
}

// ---------------------------------------------------------------------------------------------
// add_beams: the rest state is the geometry at creation (MODEL.md §3).

TEST(AddBeams, StoresRestStateAndCircularSection) {
    Random rng(cdem::test::test_seed(20240625));
    Particles p = random_disks(rng, 300, 0.85, 1e-3, 0.0, 0.0);
    for (std::size_t k = 0; k < p.size(); ++k)
        p.phi[k] = rng.uniform(-2.0 * pi, 2.0 * pi);
    const auto pairs = cdem::close_pairs(p, 0.1e-3);
    ASSERT_GT(pairs.size(), 100u);
    const cdem::BeamMaterial material{370e9, 0.7};

    cdem::Bonds b;
    // A bond already in the store stays first: add_beams appends.
    cdem::add_beams(p, {pairs.front()}, material, b);
    cdem::add_beams(p, pairs, material, b);
    ASSERT_EQ(b.size(), pairs.size() + 1);
    for (auto* v : {&b.length0, &b.dir0_x, &b.dir0_y, &b.phi_i0, &b.phi_j0, &b.axial_stiffness,
                    &b.bending_stiffness, &b.beam.area, &b.beam.second_moment, &b.beam.modulus})
        ASSERT_EQ(v->size(), b.size());
    ASSERT_EQ(b.j.size(), b.size());
    ASSERT_EQ(b.state.size(), b.size());

    for (std::size_t k = 0; k < b.size(); ++k) {
        const auto [i, j] = k == 0 ? pairs.front() : pairs[k - 1];
        ASSERT_EQ(b.i[k], i);
        ASSERT_EQ(b.j[k], j);
        const double dx = p.x[j] - p.x[i], dy = p.y[j] - p.y[i];
        const double distance = std::hypot(dx, dy);
        EXPECT_NEAR(b.length0[k], distance, 1e-14 * distance);
        EXPECT_NEAR(std::hypot(b.dir0_x[k], b.dir0_y[k]), 1.0, 1e-15);
        EXPECT_NEAR(b.dir0_x[k], dx / distance, 1e-15);
        EXPECT_NEAR(b.dir0_y[k], dy / distance, 1e-15);
        EXPECT_EQ(b.phi_i0[k], p.phi[i]);
        EXPECT_EQ(b.phi_j0[k], p.phi[j]);
        // MODEL.md §3: r_μ = r̃_μ (R_i + R_j)/2, S = π r_μ², I = π r_μ⁴/4.
        const double r = 0.7 * 0.5 * (p.radius[i] + p.radius[j]);
        const double S = pi * r * r, I = 0.25 * pi * std::pow(r, 4);
        EXPECT_NEAR(b.beam.area[k], S, 1e-14 * S);
        EXPECT_NEAR(b.beam.second_moment[k], I, 1e-14 * I);
        EXPECT_EQ(b.beam.modulus[k], 370e9);
        // The law's stiffnesses, E S/L0 and 2 E I/L0, exactly as set_beam makes them.
        EXPECT_NEAR(b.axial_stiffness[k], 370e9 * S / distance, 1e-14 * 370e9 * S / distance);
        EXPECT_NEAR(b.bending_stiffness[k], 2.0 * 370e9 * I / distance,
                    1e-14 * 2.0 * 370e9 * I / distance);
        const cdem::BeamStiffness made = cdem::beam_stiffness(
            {b.beam.modulus[k], b.beam.area[k], b.beam.second_moment[k]}, b.length0[k]);
        EXPECT_EQ(b.axial_stiffness[k], made.axial);
        EXPECT_EQ(b.bending_stiffness[k], made.bending);
        EXPECT_EQ(b.state[k], cdem::BondState::intact);
    }
}

TEST(AddBeams, CircularSectionFollowsTheMeanRadiusConvention) {
    const auto s = cdem::circular_section(0.5, 1.0, 3.0); // r_μ = 0.5 · 2 = 1
    EXPECT_DOUBLE_EQ(s.area, pi);
    EXPECT_DOUBLE_EQ(s.second_moment, 0.25 * pi);
    const auto t = cdem::circular_section(1.0, 2.0, 2.0); // r_μ = 2
    EXPECT_DOUBLE_EQ(t.area, 4.0 * pi);
    EXPECT_DOUBLE_EQ(t.second_moment, 4.0 * pi);
}

TEST(AddBeams, MeanRadius) {
    Particles p;
    EXPECT_EQ(cdem::mean_radius(p), 0.0);
    p.add(0.0, 0.0, 1.0, 1.0, 1.0);
    p.add(5.0, 0.0, 2.0, 1.0, 1.0);
    p.add(9.0, 0.0, 4.5, 1.0, 1.0);
    EXPECT_DOUBLE_EQ(cdem::mean_radius(p), 2.5);
}

} // namespace
