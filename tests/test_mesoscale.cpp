// Mesoscale Love–Weber stress on a square grid (core/mesoscale.cpp, MODEL.md §6): branch
// bookkeeping, the exact sum rule against the particle stresses, a uniformly strained lattice, and
// the spread of the cell stress falling as the cells grow.
#include "config/keys.hpp"
#include "core/bonding.hpp"
#include "core/lattice.hpp"
#include "core/mesoscale.hpp"
#include "core/specimen.hpp"
#include "core/stress.hpp"
#include "test_seed.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

constexpr double R = 1e-3, E = 370e9, density = 3950.0, thickness = 1.0;

cdem::GridStress empty_grid(double cell, std::int32_t nx, std::int32_t ny) {
    return {0.0, 0.0, cell, nx, ny, {}, {}, {}, {}};
}

TEST(Mesoscale, SegmentIsSharedByTheLengthInEachCell) {
    const auto g = empty_grid(1.0, 4, 3);
    const auto pieces = cdem::segment_cells(0.5, 0.5, 2.5, 0.5, g);
    ASSERT_EQ(pieces.size(), 3u);
    EXPECT_EQ(pieces[0].first, 0);
    EXPECT_NEAR(pieces[0].second, 0.25, 1e-15);
    EXPECT_EQ(pieces[1].first, 1);
    EXPECT_NEAR(pieces[1].second, 0.5, 1e-15);
    EXPECT_EQ(pieces[2].first, 2);
    EXPECT_NEAR(pieces[2].second, 0.25, 1e-15);
    const auto diagonal = cdem::segment_cells(0.5, 0.5, 1.5, 1.5, g); // through a corner
    ASSERT_EQ(diagonal.size(), 2u);
    EXPECT_EQ(diagonal[0].first, 0);
    EXPECT_EQ(diagonal[1].first, 5);
}

TEST(Mesoscale, EveryBranchIsCountedExactlyOnce) {
    cdem::test::Random rng(cdem::test::test_seed(5150));
    const auto g = empty_grid(0.37, 12, 9);
    for (int n = 0; n < 5000; ++n) {
        const double ax = rng.uniform(0.0, 4.44), ay = rng.uniform(0.0, 3.33);
        const double bx = ax + rng.uniform(-1.0, 1.0), by = ay + rng.uniform(-1.0, 1.0);
        double total = 0.0;
        for (const auto& [c, w] : cdem::segment_cells(ax, ay, bx, by, g)) {
            ASSERT_GE(c, 0);
            ASSERT_LT(c, g.nx * g.ny);
            ASSERT_GT(w, 0.0);
            total += w;
        }
        ASSERT_NEAR(total, 1.0, 1e-12) << ax << " " << ay << " " << bx << " " << by;
    }
}

// Σ_c |Ω_c| e σ_c = Σ_bonds sym(l ⊗ f) = Σ_i V_i σ_i: the two scales carry the same total, on a
// loaded random packing and for every cell size.
TEST(Mesoscale, CellStressesSumToTheParticleStresses) {
    const cdem::Specimen sp = cdem::test::loaded_packing(800, 77);
    const auto particle =
        cdem::volume_weighted_sum(cdem::particle_stresses(sp.particles, sp.bonds, thickness, 0.84));
    for (const double h : {1.0, 3.0, 7.5}) {
        const auto g = cdem::grid_stress(sp.particles, sp.bonds, thickness, sp.box.xmin,
                                         sp.box.ymin, sp.box.width(), sp.box.height(), h * 2.0 * R);
        double xx = 0.0, xy = 0.0, yy = 0.0;
        for (std::size_t c = 0; c < g.area.size(); ++c) {
            xx += g.area[c] * thickness * g.xx[c];
            xy += g.area[c] * thickness * g.xy[c];
            yy += g.area[c] * thickness * g.yy[c];
        }
        const double scale = std::abs(particle.xx) + std::abs(particle.yy) + std::abs(particle.xy);
        EXPECT_NEAR(xx, particle.xx, 1e-9 * scale) << h;
        EXPECT_NEAR(xy, particle.xy, 1e-9 * scale) << h;
        EXPECT_NEAR(yy, particle.yy, 1e-9 * scale) << h;
    }
}

// A lattice under uniform strain: cells far from the edges carry the continuum stress exactly
// when they hold whole rows. Cells 8 row pitches tall with edges midway between rows hold 8 rows
// of horizontal branches (split by length along x) and the inclined branches in proportion; an
// arbitrary h makes cells alternate between 9 and 10 rows, ±6 % (seen when this was first written).
TEST(Mesoscale, UniformlyStrainedLatticeCellsCarryTheContinuumStress) {
    cdem::Particles p = cdem::triangular_lattice({60, 60, R, density, thickness});
    cdem::Bonds b;
    cdem::add_beams(p, cdem::close_pairs(p, 1e-9), {E, 1.0}, b);
    const double exx = 2e-7;
    for (std::size_t k = 0; k < p.size(); ++k)
        p.x[k] = p.x0[k] * (1.0 + exx);
    const double ka = E * b.beam.area[0] / (2.0 * R),
                 ks = 12.0 * E * b.beam.second_moment[0] / std::pow(2.0 * R, 3);
    const double lambda = std::sqrt(3.0) / 4.0 * (ka - ks), mu = std::sqrt(3.0) / 4.0 * (ka + ks);
    const double expected = (lambda + 2.0 * mu) * exx;
    const double pitch = std::sqrt(3.0) * R, h = 8.0 * pitch;
    const auto g =
        cdem::grid_stress(p, b, thickness, 0.0, R - 0.5 * pitch, 120.0 * R, 59.0 * pitch, h);
    int checked = 0;
    for (std::int32_t iy = 1; iy + 1 < g.ny; ++iy)
        for (std::int32_t ix = 1; ix + 1 < g.nx; ++ix) {
            const double v = g.xx[static_cast<std::size_t>(iy * g.nx + ix)];
            EXPECT_NEAR(v, expected, 1e-6 * expected) << ix << " " << iy;
            ++checked;
        }
    EXPECT_GT(checked, 10);
}

// The cell-size study of the issue: the spread of σ_h over cells of a uniformly loaded random
// packing falls as h grows.
TEST(Mesoscale, SpreadOfTheCellStressFallsAsCellsGrow) {
    auto s = cdem::config::defaults();
    s.specimen.kind = "packing";
    s.packing.disks = 3000;
    s.packing.growth_rate = 0.05;
    cdem::Specimen sp = cdem::build_specimen(s);
    for (std::size_t k = 0; k < sp.particles.size(); ++k)
        sp.particles.x[k] = sp.particles.x0[k] * (1.0 + 1e-6); // affine tension along x
    double previous = std::numeric_limits<double>::infinity();
    for (const double h : {1.0, 2.0, 4.0, 8.0}) {
        const auto g = cdem::grid_stress(sp.particles, sp.bonds, thickness, sp.box.xmin,
                                         sp.box.ymin, sp.box.width(), sp.box.height(), h * 2.0 * R);
        double sum = 0.0, squares = 0.0;
        int n = 0;
        for (std::int32_t iy = 1; iy + 1 < g.ny; ++iy)
            for (std::int32_t ix = 1; ix + 1 < g.nx; ++ix) {
                const auto c = static_cast<std::size_t>(iy * g.nx + ix);
                const double v = cdem::hydrostatic(g.xx[c], g.yy[c]);
                sum += v, squares += v * v, ++n;
            }
        const double mean = sum / n, cov = std::sqrt(squares / n - mean * mean) / mean;
        std::cout << "h = " << h << " mean diameters: " << n << " interior cells, CoV of sigma_h "
                  << cov << "\n";
        EXPECT_LT(cov, previous) << h;
        previous = cov;
    }
}

} // namespace
