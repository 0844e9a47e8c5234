// Bonding (MODEL.md §2): every pair of disks whose gap is at most ε R̄ is joined by a beam whose
// rest state is the geometry at creation.
#pragma once

#include "bonds.hpp"
#include "particles.hpp"

#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

namespace cdem {

using Pair = std::pair<std::int32_t, std::int32_t>;

// Pairs (i < j) with |x_j − x_i| − (R_i + R_j) ≤ max_gap, sorted by (i, j). A uniform cell list
// with cells no smaller than the largest interaction distance: O(N) for packings.
std::vector<Pair> close_pairs(const Particles& p, double max_gap);
// The same by brute force, O(N²): the reference the cell list is tested against.
std::vector<Pair> close_pairs_brute_force(const Particles& p, double max_gap);

// The disks' centre bounding box and largest radius: what a uniform cell list is sized by.
struct DiskExtent {
    double xmin, xmax, ymin, ymax, rmax;
};
DiskExtent disk_extent(const Particles& p); // p non-empty

struct BeamMaterial {
    double modulus;      // E_μ
    double radius_ratio; // r̃_μ
};

inline BondFamily family_of(Phase a, Phase b) {
    if (a != b)
        return BondFamily::interface;
    return a == Phase::fibre ? BondFamily::fibre : BondFamily::matrix;
}

// The beam material of each bond family.
struct FamilyMaterials {
    FamilyMaterials(BeamMaterial m, BeamMaterial f, BeamMaterial i)
        : matrix(m), fibre(f), interface(i) {}
    BeamMaterial matrix, fibre, interface;
    [[nodiscard]] const BeamMaterial& of(BondFamily f) const {
        return f == BondFamily::matrix ? matrix : f == BondFamily::fibre ? fibre : interface;
    }
};

// How the beam of an interface bond is made of its two disks' phases (interface.beam).
enum class InterfaceBeam : std::uint8_t { series = 0, harmonic = 1 };

// "series" or "harmonic" (config values); nullopt for anything else.
std::optional<InterfaceBeam> interface_beam_from_name(std::string_view name);
const char* interface_beam_name(InterfaceBeam rule);

// H(x, y) = 2xy/(x + y): what two springs of stiffness x/L and y/L in series make over 2L.
inline double harmonic_mean(double x, double y) {
    return 2.0 * x * y / (x + y);
}

// "series": the uniform beam equivalent to a matrix half-beam and a fibre half-beam in series.
// Each half has length L0/2, its phase's E_μ and the section of its phase's r̃ on the pair's mean
// radius R̄ = (R_i + R_j)/2 (circular_section): S_k = π r̃_k² R̄², I_k = π r̃_k⁴ R̄⁴/4. Matching the
// axial compliance L0/(E S) = (L0/2)/(E_m S_m) + (L0/2)/(E_f S_f) and the bending compliance
// L0/(E I), the same with I, gives E r̃² = H(E_m r̃_m², E_f r̃_f²) and E r̃⁴ = H(E_m r̃_m⁴, E_f r̃_f⁴):
//   r̃² = H(E_m r̃_m⁴, E_f r̃_f⁴)/H(E_m r̃_m², E_f r̃_f²),  E = H(E_m r̃_m², E_f r̃_f²)/r̃².
// R̄ cancels: one material for every interface bond, whatever its disks' radii.
// Exact axially. In bending, an Euler–Bernoulli beam under end loads carries the moment
// M(x) = m_a + m_s (1 − 2x/L0) (m_a a pure moment, m_s the end shear's part, V = 2m_s/L0), and
// its complementary energy ½∫M²/EI holds ∫1/EI, ∫(1 − 2x/L0)²/EI and the coupling
// ∫(1 − 2x/L0)/EI = (L0/4)(1/(E_m I_m) − 1/(E_f I_f)). The uniform beam matches the first two
// (each weighs both halves alike): its compliance under a pure moment and under a pure end shear
// is the two halves' exactly. It has no coupling: under imposed end rotations the two-segment
// beam is stiffer in either pure mode by 1/(1 − ρ²), ρ² = ¾ q², q = (g_f − g_m)/(g_f + g_m),
// g_k = 1/(E_k r̃_k⁴), and mixes the two modes (alumina/aluminium: q = 0.80, 1.93×).
BeamMaterial series_interface(const BeamMaterial& matrix, const BeamMaterial& fibre);
// "harmonic": E_int = H(E_m, E_f) of the two beam moduli on the matrix's r̃ (MODEL.md §7's
// default). It is not the two halves in series: with alumina (r̃ 0.719) and aluminium (r̃ 0.5)
// it is 1.7× stiffer axially and 3.2× in bending than series_interface.
inline BeamMaterial harmonic_interface(const BeamMaterial& matrix, const BeamMaterial& fibre) {
    return {harmonic_mean(matrix.modulus, fibre.modulus), matrix.radius_ratio};
}
BeamMaterial interface_material(InterfaceBeam rule, const BeamMaterial& matrix,
                                const BeamMaterial& fibre);

// λ = A_b/S: the interface area A_b one interface bond stands for over its beam's section S,
// what converts σ_c (traction per unit interface area) and G_c (energy per unit area) to the
// beam units of the interface law (traction N/S, energy per S). In each phase the calibration
// makes a bond's E_μ S that of the continuum over an area A = E_μ S/E (E the macro modulus). An
// interface bond is a matrix half and a fibre half in series, so its area is
//   A_b = H(E_μm S_m, E_μf S_f)/H(E_m, E_f),
// the series beam's E_μ S over the modulus H(E_m, E_f) of the two macro halves in series; it lies
// between the matrix's and the fibre's bond areas. It depends on the phases only, not on the
// rule: the bond breaks under the force σ_c A_b and takes up G_c A_b under either. Series gives
// λ = E_μ/H(E_m, E_f) of its beam, onset at the opening σ_c L0/H(E_m, E_f); the stiffer harmonic
// beam reaches the same force at a smaller opening.
double interface_area_per_section(const BeamMaterial& matrix, const BeamMaterial& fibre,
                                  const BeamMaterial& interface, double matrix_youngs_modulus,
                                  double fibre_youngs_modulus);

// Appends one intact beam per pair (family from the phases of its disks): L0 the current centre
// distance, α0 the current chord direction, φ0 the current rotations, section per MODEL.md §3.
void add_beams(const Particles& p, const std::vector<Pair>& pairs, const FamilyMaterials& materials,
               Bonds& bonds);
// Every family of one material (homogeneous specimens, tests).
inline void add_beams(const Particles& p, const std::vector<Pair>& pairs,
                      const BeamMaterial& material, Bonds& bonds) {
    add_beams(p, pairs, FamilyMaterials{material, material, material}, bonds);
}

double mean_radius(const Particles& p);

} // namespace cdem
