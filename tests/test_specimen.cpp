// Specimens (core/specimen.cpp): bonds chosen for a target coordination, rattlers bonded or
// removed, holes and fibre phases, and the quality report against hand-computable cases.
#include "config/keys.hpp"
#include "core/specimen.hpp"
#include "test_seed.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

cdem::RunSettings small_packing(std::int64_t disks = 600) {
    auto s = cdem::config::defaults();
    s.specimen.kind = "packing";
    s.packing.disks = disks;
    s.packing.growth_rate = 0.03;
    return s;
}

std::vector<std::int64_t> degrees(const cdem::Specimen& sp) {
    std::vector<std::int64_t> d(sp.particles.size(), 0);
    for (std::size_t k = 0; k < sp.bonds.size(); ++k)
        ++d[sp.bonds.i[k]], ++d[sp.bonds.j[k]];
    return d;
}

TEST(Specimen, PackingReachesTheTargetCoordinationWithNoDiskBelowTwoBonds) {
    for (const double z : {3.5, 4.5, 5.5}) {
        auto s = small_packing();
        s.bonding.target_coordination = z;
        const auto sp = cdem::build_specimen(s);
        const auto q = cdem::specimen_quality(sp);
        std::cout << "target " << z << ": coordination " << q.coordination_mean << ", epsilon "
                  << q.gap_tolerance << " mean radii, rattlers " << q.rattlers << "\n";
        // Within a few bonds of Z N/2: rattler bonds are taken off the count before the last pass.
        EXPECT_NEAR(q.coordination_mean, z, 10.0 / static_cast<double>(q.disks)) << z;
        for (auto d : degrees(sp))
            ASSERT_GE(d, 2);
        // Every bond's gap is at most ε, except rattler bonds, which reach further.
        std::int64_t beyond = 0;
        for (std::size_t k = 0; k < sp.bonds.size(); ++k) {
            const auto i = sp.bonds.i[k], j = sp.bonds.j[k];
            const double gap =
                (sp.bonds.length0[k] - sp.particles.radius[i] - sp.particles.radius[j]) /
                q.radius_mean;
            beyond += gap > q.gap_tolerance * (1.0 + 1e-12);
        }
        EXPECT_LE(beyond, sp.bonding.rattler_bonds);
    }
}

TEST(Specimen, RemovingRattlersLeavesEveryDiskWithTwoBonds) {
    auto s = small_packing();
    s.bonding.target_coordination = 3.0; // sparse: many disks below two bonds
    s.bonding.rattlers = "remove";
    const auto sp = cdem::build_specimen(s);
    EXPECT_GT(sp.bonding.removed, 0);
    EXPECT_EQ(static_cast<std::int64_t>(sp.particles.size()) + sp.bonding.removed, 600);
    for (auto d : degrees(sp))
        ASSERT_GE(d, 2);
    for (std::size_t k = 0; k < sp.bonds.size(); ++k) {
        ASSERT_LT(sp.bonds.i[k], sp.bonds.j[k]);
        ASSERT_LT(static_cast<std::size_t>(sp.bonds.j[k]), sp.particles.size());
        const double d = std::hypot(sp.particles.x[sp.bonds.j[k]] - sp.particles.x[sp.bonds.i[k]],
                                    sp.particles.y[sp.bonds.j[k]] - sp.particles.y[sp.bonds.i[k]]);
        ASSERT_DOUBLE_EQ(sp.bonds.length0[k], d); // ids were renumbered consistently
    }
}

TEST(Specimen, LatticeQualityIsTheHandComputedOne) {
    auto s = cdem::config::defaults(); // 40 x 23 triangular lattice
    const auto sp = cdem::build_specimen(s);
    const auto q = cdem::specimen_quality(sp);
    EXPECT_EQ(q.rattlers, 0);
    EXPECT_NEAR(q.radius_cov, 0.0, 1e-12);
    EXPECT_NEAR(q.max_overlap, 0.0, 1e-12);
    // Bond directions at 0°, 60°, 120°: the fabric of a full lattice is isotropic; the free edges
    // lose some inclined bonds, so it is slightly horizontal.
    EXPECT_NEAR(q.fabric_xx + q.fabric_yy, 1.0, 1e-12);
    EXPECT_LT(q.fabric_anisotropy, 0.03);
    EXPECT_GT(q.fabric_xx, q.fabric_yy);
    // Compacity of a triangular lattice of touching disks: π/(2√3) = 0.9069 in the bulk.
    EXPECT_NEAR(q.compacity, std::numbers::pi / (2.0 * std::sqrt(3.0)), 0.03);
    EXPECT_EQ(q.coordination_histogram.size(), 7u); // interior disks have 6 bonds
}

TEST(Specimen, HoleRemovesTheDisksWhoseCentresFallInIt) {
    auto s = small_packing(1500);
    s.hole.radius_ratio = 0.1;
    const auto sp = cdem::build_specimen(s);
    ASSERT_EQ(sp.holes.size(), 1u);
    const auto& h = sp.holes[0];
    EXPECT_NEAR(h.radius, 0.1 * sp.box.width(), 1e-15);
    for (std::size_t k = 0; k < sp.particles.size(); ++k)
        ASSERT_GT(std::hypot(sp.particles.x[k] - h.x, sp.particles.y[k] - h.y), h.radius);
    const auto q = cdem::specimen_quality(sp);
    EXPECT_LT(q.disks, 1500);
    EXPECT_GT(q.compacity, 0.8); // measured on the solid area, hole excluded
}

TEST(Specimen, FibresMakeFibrePhaseDisksAndInterfaceBonds) {
    auto s = small_packing(2000);
    s.fibres.arrangement = "single";
    s.fibres.radius = 8.0;
    const auto sp = cdem::build_specimen(s);
    ASSERT_EQ(sp.fibres.fibres.size(), 1u);
    std::int64_t interface = 0, fibre = 0, matrix = 0;
    for (std::size_t k = 0; k < sp.bonds.size(); ++k) {
        const auto a = sp.particles.phase[sp.bonds.i[k]], b = sp.particles.phase[sp.bonds.j[k]];
        ASSERT_EQ(sp.bonds.family[k], cdem::family_of(a, b));
        interface += sp.bonds.family[k] == cdem::BondFamily::interface;
        fibre += sp.bonds.family[k] == cdem::BondFamily::fibre;
        matrix += sp.bonds.family[k] == cdem::BondFamily::matrix;
    }
    EXPECT_GT(interface, 0);
    EXPECT_GT(fibre, 0);
    EXPECT_GT(matrix, fibre);
    const auto q = cdem::specimen_quality(sp);
    const double circle = std::numbers::pi * 64.0 * 1e-6 / (sp.box.width() * sp.box.height());
    EXPECT_NEAR(q.fibre_fraction_circles, circle, 1e-12);
    EXPECT_NEAR(q.fibre_fraction_disks, circle, 0.3 * circle); // disks resolve the circle
}

TEST(Specimen, TheFibreLayoutDoesNotMoveTheDisks) {
    auto s = small_packing(1500);
    s.fibres.arrangement = "random";
    s.fibres.radius = 4.0;
    s.fibres.volume_fraction = 0.2;
    const auto a = cdem::build_specimen(s);
    s.fibres.seed = 7;
    const auto b = cdem::build_specimen(s);
    EXPECT_EQ(a.particles.x, b.particles.x);
    EXPECT_EQ(a.particles.radius, b.particles.radius);
    EXPECT_NE(a.particles.phase, b.particles.phase);
}

} // namespace
