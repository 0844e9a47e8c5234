// Bonding (MODEL.md §2): every pair of disks whose gap is at most ε R̄ is joined by a beam whose
// rest state is the geometry at creation.
#pragma once

#include "bonds.hpp"
#include "particles.hpp"

#include <cstdint>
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

// MODEL.md §7 default interface beam: E_int = 2 E_m E_f / (E_m + E_f) (the harmonic mean, two
// half-beams in series), with the matrix's r̃.
inline BeamMaterial default_interface(const BeamMaterial& matrix, const BeamMaterial& fibre) {
    return {2.0 * matrix.modulus * fibre.modulus / (matrix.modulus + fibre.modulus),
            matrix.radius_ratio};
}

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
