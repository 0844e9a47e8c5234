#include "stress.hpp"

#include "beam.hpp"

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
        const std::int32_t i = b.i[k], j = b.j[k];
        const double lx = p.x[j] - p.x[i], ly = p.y[j] - p.y[i];
        const BeamRest rest{b.length0[k], b.dir0_x[k], b.dir0_y[k], b.phi_i0[k], b.phi_j0[k]};
        const BeamSection section{b.modulus[k], b.area[k], b.second_moment[k]};
        const BeamResponse r = beam_response(lx, ly, p.phi[i], p.phi[j], rest, section);
        // sym(l ⊗ f_i); disk j sees (−l) ⊗ (−f_i), the same tensor.
        const double xx = lx * r.fx, yy = ly * r.fy, xy = 0.5 * (lx * r.fy + ly * r.fx);
        for (const std::int32_t d : {i, j}) {
            const double w = 0.5 / s.volume[d];
            s.xx[d] += w * xx;
            s.xy[d] += w * xy;
            s.yy[d] += w * yy;
        }
    }
    return s;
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
