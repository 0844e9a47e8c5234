// The beam of one bond of the stores, at the current positions: the one place that maps store
// fields onto beam_response (core/beam.hpp), shared by the force loop, the energies and the
// stresses.
#pragma once

#include "beam.hpp"
#include "bonds.hpp"
#include "particles.hpp"

#include <cstddef>

namespace cdem {

inline BeamResponse bond_response(const Bonds& b, const Particles& p, std::size_t k) {
    const std::int32_t i = b.i[k], j = b.j[k];
    const BeamRest rest{b.length0[k], b.dir0_x[k], b.dir0_y[k], b.phi_i0[k], b.phi_j0[k]};
    const BeamStiffness stiffness{b.axial_stiffness[k], b.bending_stiffness[k]};
    return beam_response(p.x[j] - p.x[i], p.y[j] - p.y[i], p.phi[i], p.phi[j], rest, stiffness);
}

} // namespace cdem
