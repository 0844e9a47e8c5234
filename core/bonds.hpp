// The bond store: one cohesive beam per entry, as contiguous arrays (MODEL.md §3).
// Bonds are flagged broken, never erased, so that ids in event records stay valid.
#pragma once

#include "beam.hpp"

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

namespace cdem {

enum class BondState : std::uint8_t { intact = 0, broken = 1 };

// Which phases a bond joins: its family decides its law (beam, interface damage).
enum class BondFamily : std::uint8_t { matrix = 0, fibre = 1, interface = 2 };

// What each beam is made of: read by the laws and checks that need the material or the section
// itself (the interface law's k_0 = E_int/L0, its error messages, the state check), never by the
// beam loop, which streams the stiffnesses made of them (Bonds::axial_stiffness,
// bending_stiffness).
struct BeamConstants {
    std::vector<double> modulus;       // E_μ [Pa]
    std::vector<double> area;          // S = π r_μ² [m²]
    std::vector<double> second_moment; // I = π r_μ⁴/4 [m⁴]
};

struct Bonds {
    // Streamed by the beam loop every step (core/beam_lanes.hpp): what MODEL.md §3's law reads,
    // nothing more, 66 B per bond.
    std::vector<std::int32_t> i, j; // endpoints, i < j
    // rest state at creation (MODEL.md §3)
    std::vector<double> length0;        // L0 [m]: centre distance at creation
    std::vector<double> dir0_x, dir0_y; // chord angle α0, stored as its unit vector
    std::vector<double> phi_i0, phi_j0; // disk rotations at creation [rad]
    // beam_stiffness(E, S, I; L0) (core/beam.hpp), kept equal to it by set_beam: the law's two
    // coefficients, without the product and the division per step that E, S, I would cost
    std::vector<double> axial_stiffness;   // E_μ S/L0 [N/m]
    std::vector<double> bending_stiffness; // 2 E_μ I/L0 [N m]
    std::vector<BondState> state;
    std::vector<BondFamily> family;
    // Not streamed by the beam loop.
    BeamConstants beam; // E_μ, S, I the stiffnesses are made of
    // interface damage (MODEL.md §7, core/interface.hpp): zero at creation, and stays zero for
    // the families other than interface
    std::vector<double> damage;     // D ∈ [0, 1], never decreases
    std::vector<double> kappa;      // κ: largest equivalent opening δ_eq reached so far [m]
    std::vector<double> dissipated; // energy dissipated by debonding so far [J], incl. the
                                    // strain energy released when the interface law breaks it

    [[nodiscard]] std::size_t size() const { return i.size(); }
};

// Sets bond k's E_μ, S, I and the stiffnesses made of them with its L0 (set before). With
// add_beams, which appends, the only writers of either, both through beam_stiffness, so that the
// two cannot disagree (core/state_check.cpp checks it).
inline void set_beam(Bonds& b, std::size_t k, const BeamSection& s) {
    b.beam.modulus[k] = s.modulus;
    b.beam.area[k] = s.area;
    b.beam.second_moment[k] = s.second_moment;
    const BeamStiffness stiffness = beam_stiffness(s, b.length0[k]);
    b.axial_stiffness[k] = stiffness.axial;
    b.bending_stiffness[k] = stiffness.bending;
}

// Circular beam section of radius r_μ = r̃_μ (R_i + R_j)/2 (MODEL.md §3, André's convention).
struct BeamSectionGeometry {
    double area;
    double second_moment;
};
inline BeamSectionGeometry circular_section(double radius_ratio, double r_i, double r_j) {
    const double r = radius_ratio * 0.5 * (r_i + r_j);
    return {std::numbers::pi * r * r, 0.25 * std::numbers::pi * r * r * r * r};
}

} // namespace cdem
