// The fibre–matrix interface beam (core/bonding.hpp, interface.beam): the series beam's axial and
// bending compliances against the two half-beams' in series, what it leaves out in bending (the
// coupling of the two modes, measured on a chain of the two half-beams), the harmonic rule bit for
// bit with its formula and with a macro modulus measured before the rule became a key, and the
// interface area σ_c and G_c act on, the same under both rules, checked by opening one bond to
// its break.
#include "config/load.hpp"
#include "core/bonding.hpp"
#include "core/fracture.hpp"
#include "core/interface.hpp"
#include "core/step.hpp"
#include "core/uniaxial_tension.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using cdem::BeamMaterial;

std::string source(const std::string& file) {
    return std::string(CDEM_SOURCE_DIR) + "/" + file;
}

// The shipped single fibre: alumina matrix, aluminium fibres, their macro moduli.
cdem::RunSettings single_fibre(const std::string& rule) {
    return cdem::config::load_file(source("configs/cases/single_fibre.toml"),
                                   {"interface.beam=" + rule});
}

BeamMaterial matrix_of(const cdem::RunSettings& s) {
    return {s.matrix.beam_modulus, s.matrix.beam_radius_ratio};
}
BeamMaterial fibre_of(const cdem::RunSettings& s) {
    return {s.fibre.beam_modulus, s.fibre.beam_radius_ratio};
}

// A matrix disk of radius r_m at the origin and a fibre disk of radius r_f touching it along +x,
// one interface bond of the given interface material.
struct InterfacePair {
    cdem::Particles p;
    cdem::Bonds b;
    InterfacePair(double r_m, double r_f, const cdem::FamilyMaterials& materials) {
        p.add(0.0, 0.0, r_m, 3950.0, 1.0, cdem::Phase::matrix);
        p.add(r_m + r_f, 0.0, r_f, 2700.0, 1.0, cdem::Phase::fibre);
        cdem::add_beams(p, {{0, 1}}, materials, b);
    }
};

double relative(double a, double b) {
    return std::abs(a - b) / std::abs(b);
}

// The shipped pair and two others far from it (a stiff fibre, a thick fibre section).
std::vector<std::array<BeamMaterial, 2>> material_pairs() {
    const auto s = single_fibre("series");
    return {{matrix_of(s), fibre_of(s)},
            {BeamMaterial{3.0e14, 0.6}, BeamMaterial{9.0e14, 0.35}},
            {BeamMaterial{5.0e14, 0.4}, BeamMaterial{1.0e14, 1.2}}};
}

const std::array<std::array<double, 2>, 3> radius_pairs{
    {{5e-6, 5e-6}, {3e-6, 8e-6}, {8e-6, 2.5e-6}}};

TEST(SeriesInterface, AxialAndBendingCompliancesAreTheTwoHalvesInSeries) {
    for (const auto& [matrix, fibre] : material_pairs())
        for (const auto& [r_m, r_f] : radius_pairs) {
            const InterfacePair pair(r_m, r_f,
                                     {matrix, fibre, cdem::series_interface(matrix, fibre)});
            const double l0 = pair.b.length0[0];
            // Each half: length L0/2, its phase's E_μ and r̃ on the pair's mean radius.
            const auto sm = cdem::circular_section(matrix.radius_ratio, r_m, r_f);
            const auto sf = cdem::circular_section(fibre.radius_ratio, r_m, r_f);
            const double axial =
                0.5 * l0 / (matrix.modulus * sm.area) + 0.5 * l0 / (fibre.modulus * sf.area);
            const double bending = 0.5 * l0 / (matrix.modulus * sm.second_moment) +
                                   0.5 * l0 / (fibre.modulus * sf.second_moment);
            // The bond's L0/(E S) = 1/axial_stiffness; L0/(E I) = 2/bending_stiffness.
            EXPECT_LT(relative(1.0 / pair.b.axial_stiffness[0], axial), 1e-14)
                << "E " << matrix.modulus << "/" << fibre.modulus << ", radii " << r_m << "/"
                << r_f;
            EXPECT_LT(relative(2.0 / pair.b.bending_stiffness[0], bending), 1e-14)
                << "E " << matrix.modulus << "/" << fibre.modulus << ", radii " << r_m << "/"
                << r_f;
        }
}

TEST(SeriesInterface, OneHalfPhaseOnBothSidesIsThatPhasesBeam) {
    const BeamMaterial m{4.7e14, 0.719};
    const BeamMaterial same = cdem::series_interface(m, m);
    EXPECT_LT(relative(same.modulus, m.modulus), 1e-15);
    EXPECT_LT(relative(same.radius_ratio, m.radius_ratio), 1e-15);
}

// The 2 × 2 stiffness of the end rotations (φ_i, φ_j) of two beams in series, i–middle–j on the
// x axis, ends held on the axis, the middle node's deflection v and rotation φ free (condensed
// out). Each half is MODEL.md §3's beam of length h = L0/2, U = k (θ_a² + θ_aθ_b + θ_b²),
// θ = φ − Δα, Δα = (v_b − v_a)/h to first order.
std::array<double, 4> chain_rotation_stiffness(double k_matrix, double k_fibre, double h) {
    // DOFs q = (φ_i, φ_j, v, φ_mid); end rotations of each half as rows over q.
    using Row = std::array<double, 4>;
    double hessian[4][4] = {};
    auto add = [&](double k, const Row& a, const Row& b) {
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                hessian[r][c] +=
                    k * (2.0 * a[r] * a[c] + a[r] * b[c] + b[r] * a[c] + 2.0 * b[r] * b[c]);
    };
    add(k_matrix, {1.0, 0.0, -1.0 / h, 0.0}, {0.0, 0.0, -1.0 / h, 1.0}); // i → middle
    add(k_fibre, {0.0, 0.0, 1.0 / h, 1.0}, {0.0, 1.0, 1.0 / h, 0.0});    // middle → j
    // K = H_ee − H_ei H_ii⁻¹ H_ie over the interior block (v, φ_mid).
    const double a = hessian[2][2], b = hessian[2][3], d = hessian[3][3];
    const double det = a * d - b * b;
    const double inv[2][2] = {{d / det, -b / det}, {-b / det, a / det}};
    std::array<double, 4> k{};
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) {
            double s = hessian[r][c];
            for (int m = 0; m < 2; ++m)
                for (int n = 0; n < 2; ++n)
                    s -= hessian[r][2 + m] * inv[m][n] * hessian[2 + n][c];
            k[static_cast<std::size_t>(2 * r + c)] = s;
        }
    return k;
}

// Quadratic form xᵀ A y of a 2 × 2 matrix stored by rows.
double form(const std::array<double, 4>& a, double x0, double x1, double y0, double y1) {
    return x0 * (a[0] * y0 + a[1] * y1) + x1 * (a[2] * y0 + a[3] * y1);
}

std::array<double, 4> inverse(const std::array<double, 4>& a) {
    const double det = a[0] * a[3] - a[1] * a[2];
    return {a[3] / det, -a[1] / det, -a[2] / det, a[0] / det};
}

TEST(SeriesInterface, BendingIsExactUnderAPureMomentOrShearAndMissesTheirCoupling) {
    for (const auto& [matrix, fibre] : material_pairs()) {
        const double r = 5e-6, l0 = 2.0 * r;
        const InterfacePair pair(r, r, {matrix, fibre, cdem::series_interface(matrix, fibre)});
        auto half = [&](const BeamMaterial& m) {
            const auto sec = cdem::circular_section(m.radius_ratio, r, r);
            return cdem::beam_stiffness({m.modulus, sec.area, sec.second_moment}, 0.5 * l0).bending;
        };
        const auto chain = inverse(chain_rotation_stiffness(half(matrix), half(fibre), 0.5 * l0));
        const double k = pair.b.bending_stiffness[0];
        const std::array<double, 4> uniform = inverse({2.0 * k, k, k, 2.0 * k});
        // Compliances under the pure moment (1, −1) and the pure end shear (1, 1).
        const double moment = form(chain, 1, -1, 1, -1), shear = form(chain, 1, 1, 1, 1);
        EXPECT_LT(relative(form(uniform, 1, -1, 1, -1), moment), 1e-12);
        EXPECT_LT(relative(form(uniform, 1, 1, 1, 1), shear), 1e-12);
        EXPECT_LT(std::abs(form(uniform, 1, -1, 1, 1)), 1e-12 * moment);
        // The chain couples them: ρ² = c_as²/(c_aa c_ss) = ¾ q², q = (g_f − g_m)/(g_f + g_m).
        const double coupling = form(chain, 1, -1, 1, 1);
        const double rho2 = coupling * coupling / (moment * shear);
        const double gm = 1.0 / (matrix.modulus * std::pow(matrix.radius_ratio, 4));
        const double gf = 1.0 / (fibre.modulus * std::pow(fibre.radius_ratio, 4));
        const double q = (gf - gm) / (gf + gm);
        EXPECT_LT(relative(rho2, 0.75 * q * q), 1e-9);
        // Under imposed rotations the chain is stiffer in either pure mode by 1/(1 − ρ²).
        const auto stiff = chain_rotation_stiffness(half(matrix), half(fibre), 0.5 * l0);
        const std::array<double, 4> uniform_stiff{2.0 * k, k, k, 2.0 * k};
        const double ratio = form(stiff, 1, -1, 1, -1) / form(uniform_stiff, 1, -1, 1, -1);
        EXPECT_LT(relative(ratio, 1.0 / (1.0 - rho2)), 1e-9);
        EXPECT_LT(relative(form(stiff, 1, 1, 1, 1) / form(uniform_stiff, 1, 1, 1, 1), ratio), 1e-9);
        std::printf("E %.3g/%.3g, r %.3g/%.3g: q = %.4f, rho^2 = %.4f, chain/series in either "
                    "pure mode %.4f\n",
                    matrix.modulus, fibre.modulus, matrix.radius_ratio, fibre.radius_ratio, q, rho2,
                    ratio);
    }
}

TEST(HarmonicInterface, IsTheHarmonicMeanOnTheMatrixSectionBitForBit) {
    for (const auto& [matrix, fibre] : material_pairs()) {
        const BeamMaterial h = cdem::harmonic_interface(matrix, fibre);
        EXPECT_EQ(h.modulus,
                  2.0 * matrix.modulus * fibre.modulus / (matrix.modulus + fibre.modulus));
        EXPECT_EQ(h.radius_ratio, matrix.radius_ratio);
    }
    const auto s = single_fibre("harmonic");
    const cdem::FamilyMaterials f = cdem::family_materials(s);
    EXPECT_EQ(f.interface.modulus, cdem::harmonic_interface(f.matrix, f.fibre).modulus);
    EXPECT_EQ(f.interface.radius_ratio, f.matrix.radius_ratio);
}

// The static macro modulus of a small dilute array (2000 disks, fibres of 6 mean radii, packing
// and layout seeds 1) with interface.beam = "harmonic", as cdem computed it before the rule was
// a key: `cdem run configs/cases/dilute_array.toml --set loading.protocol=elastic
// --set loading.solver=static --set packing.disks=2000 --set fibres.radius=6 --json`.
TEST(HarmonicInterface, ReproducesTheMacroModulusOfTheHarmonicBeamBitForBit) {
    auto s =
        cdem::config::load_file(source("configs/cases/dilute_array.toml"),
                                {"interface.beam=harmonic", "loading.protocol=elastic",
                                 "loading.solver=static", "packing.disks=2000", "fibres.radius=6"});
    const auto r = cdem::run_uniaxial_tension(s, cdem::build_specimen(s));
    EXPECT_EQ(r.youngs_modulus, 316501751664.831);
    EXPECT_EQ(r.poisson_ratio, 0.22323603537769418);
}

TEST(InterfaceBeamRule, AnUnknownNameIsRefusedWithTheAcceptedOnes) {
    auto s = single_fibre("series");
    s.interface.beam = "parallel";
    try {
        (void)cdem::family_materials(s);
        FAIL() << "interface.beam = parallel was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(
            std::string(e.what()).find("interface.beam = \"parallel\": accepted series, harmonic"),
            std::string::npos)
            << e.what();
    }
    EXPECT_EQ(cdem::interface_beam_from_name("series"), cdem::InterfaceBeam::series);
    EXPECT_EQ(cdem::interface_beam_from_name("harmonic"), cdem::InterfaceBeam::harmonic);
    EXPECT_STREQ(cdem::interface_beam_name(cdem::InterfaceBeam::series), "series");
    EXPECT_STREQ(cdem::interface_beam_name(cdem::InterfaceBeam::harmonic), "harmonic");
}

// A bond stands for the interface area A_b = H(E_μm S_m, E_μf S_f)/H(E_m, E_f), whatever the
// rule: between the matrix's and the fibre's bond areas E_μ S/E.
TEST(InterfaceArea, IsTheSameUnderBothRulesAndBetweenThePhasesBondAreas) {
    for (const auto& [r_m, r_f] : radius_pairs) {
        double area[2];
        int n = 0;
        for (const std::string rule : {"series", "harmonic"}) {
            const auto s = single_fibre(rule);
            const auto materials = cdem::family_materials(s);
            const InterfacePair pair(r_m, r_f, materials);
            const double lambda =
                cdem::interface_law_in_beam_units(s).strength / s.interface.strength;
            area[n++] = lambda * pair.b.beam.area[0];
            const auto sm = cdem::circular_section(materials.matrix.radius_ratio, r_m, r_f);
            const auto sf = cdem::circular_section(materials.fibre.radius_ratio, r_m, r_f);
            const double em = s.matrix.youngs_modulus, ef = s.fibre.youngs_modulus;
            const double expected = cdem::harmonic_mean(materials.matrix.modulus * sm.area,
                                                        materials.fibre.modulus * sf.area) /
                                    cdem::harmonic_mean(em, ef);
            EXPECT_LT(relative(area[n - 1], expected), 1e-14) << rule;
            const double a_m = materials.matrix.modulus * sm.area / em;
            const double a_f = materials.fibre.modulus * sf.area / ef;
            EXPECT_GT(area[n - 1], std::min(a_m, a_f)) << rule;
            EXPECT_LT(area[n - 1], std::max(a_m, a_f)) << rule;
        }
        EXPECT_LT(relative(area[1], area[0]), 1e-14);
    }
}

// One interface bond of the shipped materials pulled apart along its axis in small steps until
// it breaks, under each rule: the largest force is σ_c A_b and the work done G_c A_b.
TEST(InterfaceArea, ABondOpenedToItsBreakCarriesSigmaCAndTakesUpGcOverItsArea) {
    for (const std::string rule : {"series", "harmonic"})
        for (const std::string softening : {"exponential", "bilinear"}) {
            auto s = single_fibre(rule);
            s.interface.softening = softening;
            s.interface.strength = 150e6;
            InterfacePair pair(5e-6, 5e-6, cdem::family_materials(s));
            const cdem::InterfaceLaw law = cdem::interface_law_in_beam_units(s);
            cdem::validate_interface_law(law, pair.b);
            const double area = law.strength / s.interface.strength * pair.b.beam.area[0];
            const double l0 = pair.b.length0[0];
            const double onset = law.strength * l0 / pair.b.beam.modulus[0];
            const double step = onset / 2000.0;
            std::vector<cdem::InterfaceEvent> events;
            double work = 0.0, previous = 0.0, peak = 0.0;
            for (std::int64_t k = 1; k < 100'000'000 && pair.b.state[0] == cdem::BondState::intact;
                 ++k) {
                pair.p.x[1] = l0 + static_cast<double>(k) * step;
                cdem::clear_forces(pair.p);
                cdem::accumulate_interface_forces(pair.b, pair.p, law, k, events);
                const double force = pair.p.fx[0]; // the pull the bond puts on the matrix disk
                work += 0.5 * (previous + force) * step;
                previous = force;
                peak = std::max(peak, force);
            }
            ASSERT_EQ(pair.b.state[0], cdem::BondState::broken) << rule << " " << softening;
            const double strength = s.interface.strength, energy = s.interface.fracture_energy;
            std::printf("%s, %s: A_b %.6g m^2, peak force / (sigma_c A_b) %.6f, work / (G_c A_b) "
                        "%.6f, dissipated / (G_c A_b) %.6f\n",
                        rule.c_str(), softening.c_str(), area, peak / (strength * area),
                        work / (energy * area), pair.b.dissipated[0] / (energy * area));
            EXPECT_LT(relative(peak, strength * area), 1e-3) << rule << " " << softening;
            EXPECT_LT(relative(work, energy * area), 1e-4) << rule << " " << softening;
            EXPECT_LT(relative(pair.b.dissipated[0], energy * area), 1e-4)
                << rule << " " << softening;
        }
}

} // namespace
