#include "stress.hpp"

#include "beam_lanes.hpp"
#include "bond_force.hpp"
#include "lanes.hpp"
#include "voronoi.hpp"

#include <numbers>
#include <stdexcept>
#include <string>

// -Wpsabi (core/lanes.hpp): the four-lane templates are only inlined into target("avx2") code.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace cdem {

ParticleVolume particle_volume(std::string_view name) {
    if (name == "compacity")
        return ParticleVolume::compacity;
    if (name == "voronoi")
        return ParticleVolume::voronoi;
    throw std::invalid_argument("unknown particle volume convention \"" + std::string(name) +
                                "\" (compacity or voronoi)");
}

std::vector<double> compacity_areas(const Particles& p, double compacity) {
    std::vector<double> area(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        area[k] = std::numbers::pi * p.radius[k] * p.radius[k] / compacity;
    return area;
}

std::vector<double> particle_areas(const Particles& p, ParticleVolume convention, const Box& region,
                                   double void_area) {
    if (convention == ParticleVolume::voronoi)
        return radical_voronoi_areas(p, region);
    double disk_area = 0.0;
    for (const double r : p.radius)
        disk_area += std::numbers::pi * r * r;
    return compacity_areas(p, disk_area / (region.width() * region.height() - void_area));
}

namespace {

// 0.5/V_i with V_i = Ω_i e: the weight of a bond's sym(l ⊗ f) in the stress of each end.
std::vector<double> half_inverse_volumes(const std::vector<double>& areas, double thickness) {
    std::vector<double> w(areas.size());
    for (std::size_t k = 0; k < areas.size(); ++k)
        w[k] = 0.5 / (areas[k] * thickness);
    return w;
}

// Σ_bonds sym(l ⊗ f)/(2 V_d) into both ends d of every intact bond, in bond order: bond_virial's
// arithmetic on the forces of beam_block (core/beam_lanes.hpp), so every sum is the one a loop
// over bond_virial gives, bit for bit. V: the lanes (core/lanes.hpp).
template <class V>
void accumulate_virials(const Particles& p, const Bonds& b, const std::vector<double>& weight,
                        ParticleStresses& s) {
    auto add = [&](std::size_t k, double fx, double fy) {
        const std::int32_t i = b.i[k], j = b.j[k];
        const double lx = p.x[j] - p.x[i], ly = p.y[j] - p.y[i];
        // a damaged interface bond carries (1 − D) of the beam force (MODEL.md §7); D = 0 elsewhere
        const double intact = 1.0 - b.damage[k];
        const Tensor2 v{intact * lx * fx, intact * 0.5 * (lx * fy + ly * fx), intact * ly * fy};
        for (const std::int32_t d : {i, j}) {
            const double w = weight[d];
            s.xx[d] += w * v.xx;
            s.xy[d] += w * v.xy;
            s.yy[d] += w * v.yy;
        }
    };
    const std::size_t n = b.size();
    constexpr std::size_t block = BeamBlockOf<V>::size;
    BeamBlockOf<V> r;
    std::size_t k = 0;
    for (; k + block <= n; k += block) {
        beam_block<false>(b, p, k, r);
        for (std::size_t q = 0; q < block; ++q)
            if (b.state[k + q] == BondState::intact)
                add(k + q, r.fx[q], r.fy[q]);
    }
    for (; k < n; ++k)
        if (b.state[k] == BondState::intact) {
            const BeamResponse rk = bond_response(b, p, k);
            add(k, rk.fx, rk.fy);
        }
}

#if defined(CDEM_LANES_AVX2)
// Four lanes, compiled for AVX2 without FMA and chosen where the CPU has it (core/lanes.hpp).
[[gnu::target("avx2"), gnu::flatten]] void virials_avx2(const Particles& p, const Bonds& b,
                                                        const std::vector<double>& weight,
                                                        ParticleStresses& s) {
    accumulate_virials<lanes::f64x4>(p, b, weight, s);
}
#endif

} // namespace

ParticleStresses particle_stresses(const Particles& p, const Bonds& b, double thickness,
                                   const std::vector<double>& areas) {
    const std::size_t n = p.size();
    if (areas.size() != n)
        throw std::invalid_argument("particle_stresses: one area per disk expected");
    ParticleStresses s{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
                       std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
    for (std::size_t k = 0; k < n; ++k)
        s.volume[k] = areas[k] * thickness;
    const std::vector<double> weight = half_inverse_volumes(areas, thickness);
#if defined(CDEM_LANES_AVX2)
    if (lanes::width_in_use() == 4) {
        virials_avx2(p, b, weight, s);
        return s;
    }
#endif
    accumulate_virials<lanes::f64x2>(p, b, weight, s);
    return s;
}

Tensor2 bond_virial(const Bonds& b, const Particles& p, std::size_t k) {
    const double lx = p.x[b.j[k]] - p.x[b.i[k]], ly = p.y[b.j[k]] - p.y[b.i[k]];
    const BeamResponse r = bond_response(b, p, k);
    // a damaged interface bond carries (1 − D) of the beam force (MODEL.md §7); D = 0 elsewhere
    const double intact = 1.0 - b.damage[k];
    return {intact * lx * r.fx, intact * 0.5 * (lx * r.fy + ly * r.fx), intact * ly * r.fy};
}

Tensor2 volume_weighted_sum(const ParticleStresses& s) {
    Tensor2 t{0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < s.volume.size(); ++k) {
        t.xx += s.volume[k] * s.xx[k];
        t.xy += s.volume[k] * s.xy[k];
        t.yy += s.volume[k] * s.yy[k];
    }
    return t;
}

} // namespace cdem
