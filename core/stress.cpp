#include "stress.hpp"

#include "bond_force.hpp"

#include <numbers>

namespace cdem {

ParticleStresses particle_stresses(const Particles& p, const Bonds& b, double thickness,
                                   double compacity) {
    const std::size_t n = p.size();
    ParticleStresses s{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
                       std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
    for (std::size_t k = 0; k < n; ++k)
        s.volume[k] = std::numbers::pi * p.radius[k] * p.radius[k] / compacity * thickness;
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
    return {lx * r.fx, 0.5 * (lx * r.fy + ly * r.fx), ly * r.fy};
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
