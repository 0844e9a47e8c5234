#include "stress.hpp"

#include "bond_force.hpp"
#include "voronoi.hpp"

#include <numbers>
#include <stdexcept>
#include <string>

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

ParticleStresses particle_stresses(const Particles& p, const Bonds& b, double thickness,
                                   const std::vector<double>& areas) {
    const std::size_t n = p.size();
    if (areas.size() != n)
        throw std::invalid_argument("particle_stresses: one area per disk expected");
    ParticleStresses s{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
                       std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
    for (std::size_t k = 0; k < n; ++k)
        s.volume[k] = areas[k] * thickness;
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] != BondState::intact)
            continue;
        const Tensor2 v = bond_virial(b, p, k);
        for (const std::int32_t d : {b.i[k], b.j[k]}) {
            const double w = 0.5 / s.volume[d];
            s.xx[d] += w * v.xx;
            s.xy[d] += w * v.xy;
            s.yy[d] += w * v.yy;
        }
    }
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
