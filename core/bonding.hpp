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

struct BeamMaterial {
    double modulus;      // E_μ
    double radius_ratio; // r̃_μ
};

inline BondFamily family_of(Phase a, Phase b) {
    if (a != b)
        return BondFamily::interface;
    return a == Phase::fibre ? BondFamily::fibre : BondFamily::matrix;
}

// Appends one intact beam per pair (family from the phases of its disks): L0 the current centre
// distance, α0 the current chord direction, φ0 the current rotations, section per MODEL.md §3.
void add_beams(const Particles& p, const std::vector<Pair>& pairs, const BeamMaterial& material,
               Bonds& bonds);

double mean_radius(const Particles& p);

} // namespace cdem
