// Particle stresses (core/stress.cpp, MODEL.md §6) on configurations whose answer is known: a
// stretched pair, rigid motions, a lattice under uniform strain (the closed-form lattice moduli,
// with either volume convention), the sum rule Σ V_i σ_i whatever the convention, and the
// discrete virial theorem on a relaxed tension test. The loop runs blocks of bonds in SIMD lanes
// (core/beam_lanes.hpp): its sums are those of the plain loop over bond_virial, bit for bit.
#include "config/keys.hpp"
#include "core/bonding.hpp"
#include "core/lanes.hpp"
#include "core/lattice.hpp"
#include "core/stress.hpp"
#include "core/uniaxial_tension.hpp"
#include "core/voronoi.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

namespace {

constexpr double R = 1e-3, E = 370e9, density = 3950.0, thickness = 1.0;

cdem::Particles pair_at(double dx, double dy) {
    cdem::Particles p;
    p.add(0.0, 0.0, R, density, thickness);
    p.add(dx, dy, R, density, thickness);
    return p;
}

TEST(ParticleStress, StretchedPairGivesTensionAlongTheBond) {
    cdem::Particles p = pair_at(2.0 * R, 0.0);
    cdem::Bonds b;
    cdem::add_beams(p, {{0, 1}}, {E, 1.0}, b);
    const double stretch = 1e-9;
    p.x[1] += stretch;
    const double phi = 0.5;
    const auto s = cdem::particle_stresses(p, b, thickness, phi);
    const double volume = std::numbers::pi * R * R / phi * thickness;
    const double N = E * b.beam.area[0] * stretch / (2.0 * R);
    for (int d : {0, 1}) {
        EXPECT_NEAR(s.xx[d], (2.0 * R + stretch) * N / (2.0 * volume), 1e-9 * s.xx[d]) << d;
        EXPECT_GT(s.xx[d], 0.0); // tension positive
        EXPECT_NEAR(s.yy[d], 0.0, 1e-12 * s.xx[d]);
        EXPECT_NEAR(s.xy[d], 0.0, 1e-12 * s.xx[d]);
        EXPECT_DOUBLE_EQ(s.volume[d], volume);
    }
    p.x[1] -= 2.0 * stretch; // compression
    EXPECT_LT(cdem::particle_stresses(p, b, thickness, phi).xx[0], 0.0);
}

TEST(ParticleStress, RigidMotionsGiveNoStress) {
    cdem::Particles p = pair_at(1.2 * R, 1.6 * R);
    cdem::Bonds b;
    cdem::add_beams(p, {{0, 1}}, {E, 1.0}, b);
    const double a = 2.0; // rotate the pair and its disks by 2 rad about the origin, then shift
    for (std::size_t k = 0; k < 2; ++k) {
        const double x = p.x[k], y = p.y[k];
        p.x[k] = std::cos(a) * x - std::sin(a) * y + 5e-3;
        p.y[k] = std::sin(a) * x + std::cos(a) * y - 2e-3;
        p.phi[k] += a;
    }
    const auto s = cdem::particle_stresses(p, b, thickness, 0.9);
    for (int d : {0, 1}) {
        EXPECT_NEAR(s.xx[d], 0.0, 1e-3);
        EXPECT_NEAR(s.xy[d], 0.0, 1e-3);
        EXPECT_NEAR(s.yy[d], 0.0, 1e-3);
    }
}

// Under an affine strain with no node rotation (the equilibrium of a triangular lattice under
// uniform strain), an interior disk's stress is the continuum one: with Ω_i = π R²/φ and the
// lattice's φ = π/(2√3), V_i is exactly the area of a lattice cell, so
// σ = λ tr ε I + 2μ ε with λ = (√3/4)(k_a − k_s)/e, μ = (√3/4)(k_a + k_s)/e
// (k_a = E S/L0, k_s = 12 E I/L0³; derivation in tests/test_tension.cpp).
TEST(ParticleStress, InteriorOfAUniformlyStrainedLatticeHasTheContinuumStress) {
    cdem::Particles p = cdem::triangular_lattice({21, 21, R, density, thickness});
    cdem::Bonds b;
    cdem::add_beams(p, cdem::close_pairs(p, 1e-9), {E, 1.0}, b);
    const double exx = 2e-7, eyy = -0.7e-7, exy = 1.3e-7;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double x = p.x0[k], y = p.y0[k];
        p.x[k] = x + exx * x + exy * y;
        p.y[k] = y + exy * x + eyy * y;
    }
    const double phi = std::numbers::pi / (2.0 * std::sqrt(3.0));
    const auto s = cdem::particle_stresses(p, b, thickness, phi);
    const double ka = E * b.beam.area[0] / (2.0 * R);
    const double ks = 12.0 * E * b.beam.second_moment[0] / std::pow(2.0 * R, 3);
    const double lambda = std::sqrt(3.0) / 4.0 * (ka - ks) / thickness;
    const double mu = std::sqrt(3.0) / 4.0 * (ka + ks) / thickness;
    const std::size_t centre = p.size() / 2; // middle of the middle row: interior
    const double scale = 2.0 * mu * exx;
    EXPECT_NEAR(s.xx[centre], lambda * (exx + eyy) + 2.0 * mu * exx, 1e-6 * scale);
    EXPECT_NEAR(s.yy[centre], lambda * (exx + eyy) + 2.0 * mu * eyy, 1e-6 * scale);
    EXPECT_NEAR(s.xy[centre], 2.0 * mu * exy, 1e-6 * scale);
    // The radical cell of an interior disk is the lattice's hexagon, of area 2√3 R² = π R²/φ
    // (to the strain), so the Voronoi convention gives the same continuum stress.
    const cdem::Bounds rim = cdem::specimen_bounds(p);
    const auto areas = cdem::particle_areas(p, cdem::ParticleVolume::voronoi,
                                            {rim.xmin, rim.ymin, rim.xmax, rim.ymax});
    EXPECT_NEAR(areas[centre], 2.0 * std::sqrt(3.0) * R * R, 1e-6 * R * R);
    const auto v = cdem::particle_stresses(p, b, thickness, areas);
    EXPECT_NEAR(v.xx[centre], lambda * (exx + eyy) + 2.0 * mu * exx, 1e-6 * scale);
    EXPECT_NEAR(v.yy[centre], lambda * (exx + eyy) + 2.0 * mu * eyy, 1e-6 * scale);
    EXPECT_NEAR(v.xy[centre], 2.0 * mu * exy, 1e-6 * scale);
}

// Σ_i V_i σ_i = Σ_bonds sym(l ⊗ f): each bond gives half its virial to each disk, divided and
// multiplied by the same V_i, so the sum is the same under both conventions (to round-off), and
// Σ V_i is the box's volume under both.
TEST(ParticleStress, TheVolumeWeightedSumIsIndependentOfTheVolumeConvention) {
    const cdem::Specimen sp = cdem::test::loaded_packing(800, 31);
    cdem::Tensor2 direct{0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < sp.bonds.size(); ++k) {
        const auto v = cdem::bond_virial(sp.bonds, sp.particles, k);
        direct.xx += v.xx, direct.xy += v.xy, direct.yy += v.yy;
    }
    const double scale = std::abs(direct.xx) + std::abs(direct.xy) + std::abs(direct.yy);
    ASSERT_GT(scale, 0.0);
    const double box = sp.box.width() * sp.box.height() * thickness;
    std::vector<double> hydrostatic[2];
    for (const auto convention : {cdem::ParticleVolume::compacity, cdem::ParticleVolume::voronoi}) {
        const auto s =
            cdem::particle_stresses(sp.particles, sp.bonds, thickness,
                                    cdem::particle_areas(sp.particles, convention, sp.box));
        const auto total = cdem::volume_weighted_sum(s);
        EXPECT_NEAR(total.xx, direct.xx, 1e-12 * scale);
        EXPECT_NEAR(total.xy, direct.xy, 1e-12 * scale);
        EXPECT_NEAR(total.yy, direct.yy, 1e-12 * scale);
        double volume = 0.0;
        for (const double v : s.volume)
            volume += v;
        EXPECT_NEAR(volume, box, 1e-12 * box);
        for (std::size_t k = 0; k < s.xx.size(); ++k)
            hydrostatic[static_cast<int>(convention)].push_back(
                cdem::hydrostatic(s.xx[k], s.yy[k]));
    }
    // ... while the particle stresses themselves differ (V_i moves from disk to disk).
    EXPECT_NE(hydrostatic[0], hydrostatic[1]);
}

TEST(ParticleStress, TheVolumeConventionIsNamed) {
    EXPECT_EQ(cdem::particle_volume("compacity"), cdem::ParticleVolume::compacity);
    EXPECT_EQ(cdem::particle_volume("voronoi"), cdem::ParticleVolume::voronoi);
    EXPECT_THROW(cdem::particle_volume("laguerre"), std::invalid_argument);
}

// A run with stress.particle_volume = "voronoi": the same motion, so the same Σ V_i σ_i and the
// same volume-average check, with V_i the radical cells of the final frame, which tile its
// bounding box.
TEST(ParticleStress, AVoronoiRunHasTheSameVolumeAverage) {
    auto s = cdem::config::defaults();
    s.specimen.columns = 12;
    s.specimen.rows = 7;
    s.loading.steps = 2000;
    s.loading.relax_steps = 20000;
    const auto compacity = cdem::run_uniaxial_tension(s);
    s.stress.particle_volume = "voronoi";
    const auto voronoi = cdem::run_uniaxial_tension(s);
    EXPECT_NEAR(voronoi.volume_average_ratio, compacity.volume_average_ratio, 1e-12);
    const auto a = cdem::volume_weighted_sum(compacity.stresses);
    const auto b = cdem::volume_weighted_sum(voronoi.stresses);
    EXPECT_NEAR(b.xx, a.xx, 1e-12 * std::abs(a.xx));
    const cdem::Bounds now = cdem::specimen_bounds(voronoi.final_state.particles);
    double volume = 0.0;
    for (const double v : voronoi.stresses.volume)
        volume += v;
    const double box = (now.xmax - now.xmin) * (now.ymax - now.ymin) * s.specimen.thickness;
    EXPECT_NEAR(volume, box, 1e-12 * box);
}

// Σ V_i σ_i = Σ_k x_k ⊗ F_ext,k in static equilibrium, whatever the volumes: on the relaxed
// default tension the ratio to σ_xx times the loaded volume is 1 to the relaxation's precision.
TEST(ParticleStress, VolumeAverageEqualsTheMacroStressTimesTheVolume) {
    const auto r = cdem::run_uniaxial_tension(cdem::config::defaults());
    std::cout << "sum V sigma_xx / (sigma_xx V) = " << r.volume_average_ratio << "\n";
    EXPECT_NEAR(r.volume_average_ratio, 1.0, 1e-3);
    // The lateral stress sums to zero: the top and bottom edges are free.
    const auto total = cdem::volume_weighted_sum(r.stresses);
    EXPECT_NEAR(total.yy / total.xx, 0.0, 1e-3);
    EXPECT_NEAR(total.xy / total.xx, 0.0, 1e-3);
}

// A loaded packing with every kind of bond the loops meet: damaged interface bonds, broken bonds,
// disks turned by several turns (bond_response's wrapped branch).
cdem::Specimen varied_packing() {
    cdem::Specimen sp = cdem::test::loaded_packing(800, 32);
    auto& b = sp.bonds;
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (k % 17 == 0)
            b.state[k] = cdem::BondState::broken;
        if (k % 7 == 2) {
            b.family[k] = cdem::BondFamily::interface;
            b.damage[k] = 0.01 * static_cast<double>(k % 50);
        }
    }
    for (std::size_t k = 0; k < sp.particles.size(); k += 29)
        sp.particles.phi[k] += 4.0 * std::numbers::pi;
    return sp;
}

bool same_bits(double a, double b) {
    return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

std::vector<int> lane_widths() {
    std::vector<int> out{2};
    if (cdem::lanes::avx2_available())
        out.push_back(4);
    return out;
}

TEST(ParticleStressLanes, AreTheLoopOverBondVirialsBitForBitAtEveryLaneWidth) {
    const cdem::Specimen sp = varied_packing();
    const auto& p = sp.particles;
    const auto& b = sp.bonds;
    const auto areas = cdem::particle_areas(p, cdem::ParticleVolume::compacity, sp.box);
    // the plain loop of the first particle_stresses
    std::vector<double> xx(p.size(), 0.0), xy(p.size(), 0.0), yy(p.size(), 0.0);
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] != cdem::BondState::intact)
            continue;
        const cdem::Tensor2 v = cdem::bond_virial(b, p, k);
        for (const std::int32_t d : {b.i[k], b.j[k]}) {
            const double w = 0.5 / (areas[d] * thickness);
            xx[d] += w * v.xx;
            xy[d] += w * v.xy;
            yy[d] += w * v.yy;
        }
    }
    for (const int width : lane_widths()) {
        cdem::lanes::set_width(width);
        const auto s = cdem::particle_stresses(p, b, thickness, areas);
        cdem::lanes::set_width(0);
        for (std::size_t k = 0; k < p.size(); ++k) {
            ASSERT_TRUE(same_bits(s.xx[k], xx[k])) << width << " lanes, disk " << k;
            ASSERT_TRUE(same_bits(s.xy[k], xy[k])) << width << " lanes, disk " << k;
            ASSERT_TRUE(same_bits(s.yy[k], yy[k])) << width << " lanes, disk " << k;
        }
    }
}

} // namespace
