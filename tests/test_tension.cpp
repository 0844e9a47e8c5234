// Quasi-static uniaxial tension of the triangular lattice (core/uniaxial_tension.cpp): linearity,
// proportionality to E_μ, the quasi-static reaction check of MODEL.md §4, and the effective moduli
// of the lattice against their closed form.
#include "config/keys.hpp"
#include "core/uniaxial_tension.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace {

cdem::RunSettings small_lattice() {
    auto s = cdem::config::defaults();
    s.specimen.columns = 20;
    s.specimen.rows = 12;
    s.loading.steps = 8000;
    return s;
}

double relative(double a, double b) {
    return std::abs(a - b) / std::abs(b);
}

// Effective plane moduli of an infinite triangular lattice of Euler–Bernoulli beams with rigid
// joints under homogeneous strain (node rotations vanish by symmetry): with k_a = E S/L0 and
// k_s = 12 E I/L0³, the virial over a cell gives λ = (√3/4)(k_a − k_s), μ = (√3/4)(k_a + k_s),
// hence E = 2√3 k_a (k_a + k_s)/(3k_a + k_s) / e and ν = (k_a − k_s)/(3k_a + k_s). With k_s = 0
// this is the central-force lattice: E = 2k_a/(√3 e), ν = 1/3.
struct LatticeModuli {
    double youngs, poisson;
};
LatticeModuli periodic_lattice_moduli(const cdem::RunSettings& s) {
    const double R = s.specimen.disk_radius, L0 = 2.0 * R;
    const double r = s.material.beam_radius_ratio * R, E = s.material.beam_modulus;
    const double area = std::numbers::pi * r * r, inertia = std::numbers::pi * r * r * r * r / 4.0;
    const double ka = E * area / L0, ks = 12.0 * E * inertia / (L0 * L0 * L0);
    return {2.0 * std::sqrt(3.0) * ka * (ka + ks) / (3.0 * ka + ks) / s.specimen.thickness,
            (ka - ks) / (3.0 * ka + ks)};
}

TEST(Tension, ReactionsOnOppositeEdgesAgreeAtTheDefaultLoadingRate) {
    const auto r = cdem::run_uniaxial_tension(cdem::config::defaults());
    std::cout << "max |R_left + R_right|/|R_right| over the second half of loading: "
              << r.reaction_mismatch << "\n";
    EXPECT_LT(r.reaction_mismatch, 0.02);
    EXPECT_LT(r.kinetic_to_strain, 1e-6); // relaxed at the end: static equilibrium
    EXPECT_GT(r.youngs_modulus, 0.0);
}

TEST(Tension, DoublingTheBeamModulusDoublesTheMacroModulus) {
    // With a fixed specimen everything is linear in E_μ (MODEL.md §5): E_M = E_μ f(r̃_μ). The two
    // runs differ only by round-off (Δt scales by 1/√2), so they agree to the precision of the
    // static equilibrium they end in: relax to 1e-10 of the load. ν_M converges more slowly
    // than E_M (its lateral mode is the softest), hence its looser bound.
    auto s = small_lattice();
    s.loading.relax_tolerance = 1e-10;
    const auto a = cdem::run_uniaxial_tension(s);
    s.material.beam_modulus *= 2.0;
    const auto b = cdem::run_uniaxial_tension(s);
    std::cout << "E_M " << a.youngs_modulus << " -> " << b.youngs_modulus << " after "
              << a.final_state.step << " and " << b.final_state.step << " steps\n";
    ASSERT_TRUE(a.relaxed && b.relaxed);
    EXPECT_LT(relative(b.youngs_modulus, 2.0 * a.youngs_modulus), 1e-9);
    EXPECT_LT(relative(b.poisson_ratio, a.poisson_ratio), 1e-7);
}

TEST(Tension, ResponseIsLinearInTheImposedStrain) {
    auto s = small_lattice();
    s.loading.strain = 1e-5;
    const auto small = cdem::run_uniaxial_tension(s);
    s.loading.strain = 1e-4;
    const auto large = cdem::run_uniaxial_tension(s);
    // Geometric non-linearity of the co-rotational beams enters at the order of the strain.
    EXPECT_LT(relative(large.youngs_modulus, small.youngs_modulus), 1e-3);
    EXPECT_LT(relative(large.poisson_ratio, small.poisson_ratio), 1e-2);
    // Along the loading the curve is a line through the origin within the dynamic lag.
    double max_deviation = 0.0;
    for (const auto& c : large.curve)
        if (c.strain > 0.2 * s.loading.strain)
            max_deviation =
                std::max(max_deviation, std::abs(c.stress - large.youngs_modulus * c.strain) /
                                            (large.youngs_modulus * c.strain));
    std::cout << "largest deviation of the loading curve from E_M * strain: " << max_deviation
              << "\n";
    EXPECT_LT(max_deviation, 0.05);
}

TEST(Tension, LatticeModuliApproachTheClosedFormAsTheSpecimenGrows) {
    auto s = cdem::config::defaults();
    const auto exact = periodic_lattice_moduli(s);
    double previous_error = 1.0;
    for (const auto& [columns, rows] : {std::pair{20, 12}, std::pair{40, 23}, std::pair{60, 35}}) {
        s.specimen.columns = columns;
        s.specimen.rows = rows;
        const auto r = cdem::run_uniaxial_tension(s);
        const double error = relative(r.youngs_modulus, exact.youngs);
        std::cout << columns << "x" << rows << ": E_M " << r.youngs_modulus << " (closed form "
                  << exact.youngs << ", error " << error << "), nu_M " << r.poisson_ratio
                  << " (closed form " << exact.poisson << ")\n";
        // Free edges are softer than the bulk, so E_M approaches from below as 1/size.
        EXPECT_LT(r.youngs_modulus, exact.youngs);
        EXPECT_LT(error, previous_error);
        previous_error = error;
        if (columns == 60) {
            EXPECT_LT(error, 0.03);
            EXPECT_LT(relative(r.poisson_ratio, exact.poisson), 0.03);
        }
    }
}

} // namespace
