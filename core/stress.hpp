// Particle stresses (MODEL.md §6, Zhou 2003): the force part of the virial per disk,
// σ_i = 1/(2 V_i) Σ_{bonds of i} sym((x_j − x_i) ⊗ f_ij), f_ij the force on i from j, tension
// positive, with V_i = Ω_i e. Ω_i follows stress.particle_volume: π R_i²/φ (the MODEL.md default,
// φ the compacity of the region) or the radical Voronoi cell of disk i clipped to the region
// (core/voronoi.hpp). Over a specimen in equilibrium
// Σ V_i σ_i = Σ_bonds (x_j − x_i) ⊗ f_ij = Σ_k x_k ⊗ F_ext,k whatever the convention: the discrete
// virial theorem, which the volume-average check tests.
#pragma once

#include "bonds.hpp"
#include "geometry.hpp"
#include "particles.hpp"

#include <string_view>
#include <vector>

namespace cdem {

struct Tensor2 {
    double xx, xy, yy;
};

struct ParticleStresses {
    std::vector<double> xx, xy, yy; // [Pa]
    std::vector<double> volume;     // V_i = Ω_i e [m³]
};

// The convention of Ω_i (key stress.particle_volume).
enum class ParticleVolume {
    compacity, // Ω_i = π R_i²/φ, φ = Σ π R² / (|region| − voids)
    voronoi,   // Ω_i = the radical Voronoi cell of disk i within the region
};
// "compacity" or "voronoi"; anything else throws std::invalid_argument.
ParticleVolume particle_volume(std::string_view name);

// Ω_i [m²] of every disk under a convention, at the disks' current positions. `void_area`: the
// area of holes in the region, not part of the material (compacity convention). The compacity
// areas sum to |region| − void_area, the radical cells to |region| (to round-off): cells of disks
// on a hole's rim reach into it.
std::vector<double> particle_areas(const Particles& p, ParticleVolume convention, const Box& region,
                                   double void_area = 0.0);
// Ω_i = π R_i²/φ with a given φ.
std::vector<double> compacity_areas(const Particles& p, double compacity);

// Beams only (contacts come with the fracture module); `areas` are the Ω_i [m²], every one
// positive.
ParticleStresses particle_stresses(const Particles& p, const Bonds& b, double thickness,
                                   const std::vector<double>& areas);
// The same with Ω_i = π R_i²/φ and a given φ.
inline ParticleStresses particle_stresses(const Particles& p, const Bonds& b, double thickness,
                                          double compacity) {
    return particle_stresses(p, b, thickness, compacity_areas(p, compacity));
}

// σ_h = (σ_xx + σ_yy)/2 (MODEL.md §6) and its positive part ⟨σ_h⟩₊, what the paper maps.
inline double hydrostatic(double xx, double yy) {
    return 0.5 * (xx + yy);
}
inline double positive_part(double v) {
    return v > 0.0 ? v : 0.0;
}

// sym(l ⊗ f) of bond k [N m]: l = x_j − x_i, f the beam's force on i (disk j sees (−l) ⊗ (−f),
// the same tensor). The bond's whole contribution to Σ V σ, at either scale.
Tensor2 bond_virial(const Bonds& b, const Particles& p, std::size_t k);

// Love–Weber stress of a tessellation (MODEL.md §6): each intact bond's sym(l ⊗ f) is shared
// among cells by `share(i, j)`, a list of (cell, fraction of the branch) pairs summing to 1, and
// each cell's sum divided by its volume area[c]·e. The grid and the Voronoi cells differ only in
// `share` and `area`.
template <class Share>
void love_weber_stress(const Particles& p, const Bonds& b, double thickness,
                       const std::vector<double>& area, Share share, std::vector<double>& xx,
                       std::vector<double>& xy, std::vector<double>& yy) {
    xx.assign(area.size(), 0.0);
    xy.assign(area.size(), 0.0);
    yy.assign(area.size(), 0.0);
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] != BondState::intact)
            continue;
        const Tensor2 v = bond_virial(b, p, k);
        for (const auto& [c, w] : share(b.i[k], b.j[k])) {
            const auto u = static_cast<std::size_t>(c);
            xx[u] += w * v.xx;
            xy[u] += w * v.xy;
            yy[u] += w * v.yy;
        }
    }
    for (std::size_t c = 0; c < area.size(); ++c) {
        const double volume = area[c] * thickness;
        xx[c] /= volume;
        xy[c] /= volume;
        yy[c] /= volume;
    }
}

// Σ_i V_i σ_i [N m]: equals Σ_bonds sym(l ⊗ f) whatever the volume convention.
Tensor2 volume_weighted_sum(const ParticleStresses& s);

} // namespace cdem
