// The bond store: one cohesive beam per entry, as contiguous arrays (MODEL.md §3).
// Bonds are flagged broken, never erased, so that ids in event records stay valid.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

namespace cdem {

enum class BondState : std::uint8_t { intact = 0, broken = 1 };

// Which phases a bond joins: its family decides its law (beam, interface damage).
enum class BondFamily : std::uint8_t { matrix = 0, fibre = 1, interface = 2 };

struct Bonds {
    std::vector<std::int32_t> i, j; // endpoints, i < j
    // rest state at creation (MODEL.md §3)
    std::vector<double> length0;        // L0 [m]: centre distance at creation
    std::vector<double> dir0_x, dir0_y; // chord angle α0, stored as its unit vector
    std::vector<double> phi_i0, phi_j0; // disk rotations at creation [rad]
    // section and material
    std::vector<double> area;          // S = π r_μ² [m²]
    std::vector<double> second_moment; // I = π r_μ⁴/4 [m⁴]
    std::vector<double> modulus;       // E_μ [Pa]
    std::vector<BondState> state;
    std::vector<BondFamily> family;
    // interface damage (MODEL.md §7, core/interface.hpp): zero at creation, and stays zero for
    // the families other than interface
    std::vector<double> damage;     // D ∈ [0, 1], never decreases
    std::vector<double> kappa;      // κ: largest equivalent opening δ_eq reached so far [m]
    std::vector<double> dissipated; // energy dissipated by debonding so far [J], incl. the
                                    // strain energy released when the interface law breaks it

    [[nodiscard]] std::size_t size() const { return i.size(); }
};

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
