// bond_response (core/bond_force.hpp) for a block of consecutive bonds at once, two or four bonds
// per SIMD register (core/lanes.hpp), giving the same bits.
//
// Why: beam_response is one long dependency chain per bond (a square root, a division, the
// series of the chord angle, the end rotations, the forces): about 50 floating-point operations,
// each waiting on the previous. Out-of-order execution overlaps only one or two bonds, because a
// bond's waiting operations fill the scheduler, so the scalar loop runs at the chain's latency
// (≈ 17 ns per bond on the 2-CPU AMD EPYC machines). Two bonds per instruction halve the
// instructions per bond and let twice as many bonds be in flight (≈ 11 ns), four more so (≈ 7 ns;
// what is left is mostly the gathering of the disks' positions and the scattering of forces).
//
// Why it is the same law, bit for bit: each lane performs the very operations of beam_response on
// one bond, in the same order and with the same association (IEEE add, multiply, divide and square
// root are correctly rounded whatever the instruction set, and -ffp-contract=off forbids fused
// multiply-adds). What the lanes leave out are beam_response's branches, and only in the case
// where they do nothing: a lane is exact when the chord angle takes chord_angle's series
// (dot > 0, |cross| ≤ 1/64) and when none of the four wrap_angle calls moves its argument (every
// argument in (−π, π]); any other lane (large rotations, spinning debris, NaN) is recomputed with
// bond_response itself. tests/test_beam.cpp checks the equality bit for bit, for both widths and
// both kinds of lanes.
#pragma once

#include "bond_force.hpp"
#include "bonds.hpp"
#include "lanes.hpp"
#include "particles.hpp"

#include <cstddef>
#include <cstdint>
#include <numbers>

// -Wpsabi: see core/lanes.hpp.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace cdem {

// The part of BeamResponse the loops over many bonds need, for a block of two registers of bonds
// (two chains in flight): 4 bonds with two lanes (V = lanes::f64x2), 8 with four (lanes::f64x4).
template <class V>
struct BeamBlockOf {
    static constexpr std::size_t size = 2 * lanes::width<V>;
    double fx[size], fy[size]; // force on disk i (on j: the opposite)
    double torque_i[size], torque_j[size];
    double energy[size]; // strain energy U, filled only when asked for
};
using BeamBlock = BeamBlockOf<lanes::f64x2>;

// bond_response(b, p, k) of the bonds k = first … first + size − 1 (all < b.size()): out.X[q] is
// bond_response(b, p, first + q).X, bit for bit, for every intact bond; lanes of broken bonds hold
// unspecified values (the callers skip them). With Energy = false, out.energy is not written.
// V = lanes::f64x4 belongs in functions compiled with target("avx2") (core/step.cpp).
// Always inlined: a call per block would serialise the blocks the caller's loop overlaps.
template <bool Energy, class V>
[[gnu::always_inline]] inline void beam_block(const Bonds& b, const Particles& p, std::size_t first,
                                              BeamBlockOf<V>& out) {
    using M = lanes::mask_of<V>;
    constexpr std::size_t n = BeamBlockOf<V>::size, w = lanes::width<V>;
    constexpr double pi = std::numbers::pi;
    alignas(sizeof(V)) double dx[n], dy[n], phi_i[n], phi_j[n];
    for (std::size_t q = 0; q < n; ++q) {
        const std::int32_t i = b.i[first + q], j = b.j[first + q];
        dx[q] = p.x[j] - p.x[i];
        dy[q] = p.y[j] - p.y[i];
        phi_i[q] = p.phi[i];
        phi_j[q] = p.phi[j];
    }
    alignas(sizeof(V)) M exact[2];
    for (std::size_t o = 0; o < n; o += w) {
        const std::size_t k = first + o;
        const V ddx = lanes::load<V>(dx + o), ddy = lanes::load<V>(dy + o);
        const V l0 = lanes::load<V>(&b.length0[k]);
        const V dir_x = lanes::load<V>(&b.dir0_x[k]), dir_y = lanes::load<V>(&b.dir0_y[k]);
        // beam_response, line by line
        const V length = lanes::sqrt(ddx * ddx + ddy * ddy);
        const V inv_length = 1.0 / length;
        const V tx = ddx * inv_length, ty = ddy * inv_length;
        const V nx = -ty, ny = tx;
        const V cross = dir_x * ty - dir_y * tx;
        const V dot = dir_x * tx + dir_y * ty;
        const V c2 = cross * cross; // chord_angle's series
        const V chord_rotation =
            cross * (1.0 + c2 * (1.0 / 6.0 +
                                 c2 * (3.0 / 40.0 + c2 * (5.0 / 112.0 + c2 * (35.0 / 1152.0)))));
        const V turn_i = lanes::load<V>(phi_i + o) - lanes::load<V>(&b.phi_i0[k]);
        const V turn_j = lanes::load<V>(phi_j + o) - lanes::load<V>(&b.phi_j0[k]);
        const V theta_i = turn_i - chord_rotation;
        const V theta_j = turn_j - chord_rotation;
        const V stretch = length - l0;
        const V axial_stiffness = lanes::load<V>(&b.axial_stiffness[k]);
        const V bending_stiffness = lanes::load<V>(&b.bending_stiffness[k]);
        const V axial = axial_stiffness * stretch;
        const V moment_sum = 3.0 * bending_stiffness * (theta_i + theta_j);
        const V transverse = moment_sum * inv_length;
        lanes::store(out.fx + o, axial * tx - transverse * nx);
        lanes::store(out.fy + o, axial * ty - transverse * ny);
        lanes::store(out.torque_i + o, -bending_stiffness * (2.0 * theta_i + theta_j));
        lanes::store(out.torque_j + o, -bending_stiffness * (theta_i + 2.0 * theta_j));
        if constexpr (Energy)
            lanes::store(out.energy + o,
                         0.5 * axial_stiffness * stretch * stretch +
                             bending_stiffness *
                                 (theta_i * theta_i + theta_i * theta_j + theta_j * theta_j));
        // Where beam_response's branches are no-ops: the series branch of chord_angle, and every
        // wrap_angle argument in (−π, π]. A NaN fails every comparison, so bond_response takes it.
        const M in_series = (dot > 0.0) & (lanes::abs(cross) <= 1.0 / 64.0);
        const M unwrapped = (turn_i > -pi) & (turn_i <= pi) & (turn_j > -pi) & (turn_j <= pi) &
                            (theta_i > -pi) & (theta_i <= pi) & (theta_j > -pi) & (theta_j <= pi);
        exact[o / w] = in_series & unwrapped;
    }
    if (lanes::all(exact[0] & exact[1]))
        return;
    for (std::size_t q = 0; q < n; ++q) {
        const std::size_t k = first + q;
        if (exact[q / w][q % w] || b.state[k] != BondState::intact)
            continue;
        const BeamResponse r = bond_response(b, p, k);
        out.fx[q] = r.fx;
        out.fy[q] = r.fy;
        out.torque_i[q] = r.torque_i;
        out.torque_j[q] = r.torque_j;
        if constexpr (Energy)
            out.energy[q] = r.energy;
    }
}

} // namespace cdem

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
