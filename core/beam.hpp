// The 2D co-rotational Euler–Bernoulli cohesive beam (MODEL.md §3) as one pure function:
// geometry and parameters in, forces, torques, energy and section forces out. It reads and writes
// no store, so tests call it directly and every loop over bonds calls the same code.
#pragma once

#include <cmath>
#include <numbers>

namespace cdem {

// Maps an angle into (−π, π], for any magnitude: disk rotations are stored unwrapped, so a
// fragment spinning for several turns has |φ − φ0| ≫ π. The common case (|a| ≤ 3π: every chord
// rotation, and rotation increments of loaded bonds) is one add; the rare case falls back to
// std::remainder, which is exact.
inline double wrap_angle(double a) {
    constexpr double pi = std::numbers::pi, two_pi = 2.0 * std::numbers::pi;
    if (a > pi) {
        a -= two_pi;
        if (a > pi)
            a = std::remainder(a, two_pi);
    } else if (a <= -pi) {
        a += two_pi;
        if (a <= -pi)
            a = std::remainder(a, two_pi);
    }
    return a <= -pi ? a + two_pi : a; // remainder may return −π exactly
}

// The angle from the unit vector (dot, cross)·scale, i.e. atan2(cross, dot), for the chord
// rotation of a beam. Loaded beams rotate little: for dot > 0 and |cross| ≤ 1/64 it is the odd
// series of asin(cross) up to cross⁹ (truncation below 1e-20 relative, no division), elsewhere
// std::atan2. Both chords are unit vectors to round-off, so asin(cross) and atan2 agree to a few
// ulp; the fast path is a third of atan2's cost, and being plain arithmetic it gives the same bits
// with any libm.
inline double chord_angle(double cross, double dot) {
    if (dot > 0.0 && std::abs(cross) <= 1.0 / 64.0) {
        const double c2 = cross * cross;
        // asin(c) = c (1 + c²/6 + 3c⁴/40 + 5c⁶/112 + 35c⁸/1152 + …)
        return cross * (1.0 + c2 * (1.0 / 6.0 +
                                    c2 * (3.0 / 40.0 + c2 * (5.0 / 112.0 + c2 * (35.0 / 1152.0)))));
    }
    return std::atan2(cross, dot);
}

struct BeamRest {
    double length;       // L0
    double dir_x, dir_y; // unit vector of the chord at creation (α0)
    double phi_i, phi_j; // φ_i0, φ_j0
};

struct BeamSection {
    double modulus;       // E_μ
    double area;          // S
    double second_moment; // I
};

// The two stiffnesses MODEL.md §3's law is written in: U = ½ axial ΔL² + bending (θ_i² + θ_iθ_j
// + θ_j²). They are what the bond store keeps for the beam loop (core/bonds.hpp), made once at
// creation instead of E·S/L0 and 2E·I/L0 every step.
struct BeamStiffness {
    double axial;   // E_μ S/L0 [N/m]: N = axial ΔL
    double bending; // 2 E_μ I/L0 [N m]: M_i = −bending (2θ_i + θ_j)
};
inline BeamStiffness beam_stiffness(const BeamSection& s, double length0) {
    return {s.modulus * s.area / length0, 2.0 * s.modulus * s.second_moment / length0};
}

struct BeamResponse {
    double fx, fy;             // force on disk i; the force on j is its opposite
    double torque_i, torque_j; // torques on the disks
    double energy;             // strain energy U
    double axial;              // N, tension positive
    double shear;              // V = 6 E I (θ_i + θ_j) / L0² = 3 bending (θ_i + θ_j) / L0
    double theta_i, theta_j;   // end rotations relative to the chord
};

// dx, dy: x_j − x_i; phi_i, phi_j: current disk rotations; k: beam_stiffness of the beam.
//
// Rotations: the chord rotation Δα is the angle of the cross and dot products of the rest and
// current chords (chord_angle), so it is exact for any angle in (−π, π]; the end rotations
// θ = wrap(φ − φ0 − Δα) keep a rigid rotation of the pair at zero strain for any rotation.
//
// Transverse force: MODEL.md §3 writes F_i = N t̂ − V n̂. Here the transverse part is V L0/L, the
// exact −∂U/∂x_i (Δα changes by δx·n̂/L). It differs from V by the axial strain only, but makes the
// law conservative (energy tests) and balances angular momentum exactly:
// M_i + M_j + (x_j − x_i) × F_j = −(6EI/L0)(θ_i+θ_j) + L·V L0/L = 0. It is computed as
// 3 bending (θ_i+θ_j)/L, with no 1/L0: the force needs one division per bond, 1/L.
inline BeamResponse beam_response(double dx, double dy, double phi_i, double phi_j,
                                  const BeamRest& rest, const BeamStiffness& k) {
    const double length = std::sqrt(dx * dx + dy * dy);
    const double inv_length = 1.0 / length;
    const double tx = dx * inv_length, ty = dy * inv_length; // t̂
    const double nx = -ty, ny = tx;                          // n̂ = t̂ rotated by +90°

    const double cross = rest.dir_x * ty - rest.dir_y * tx;
    const double dot = rest.dir_x * tx + rest.dir_y * ty;
    const double chord_rotation = chord_angle(cross, dot); // Δα ∈ (−π, π]

    const double theta_i = wrap_angle(wrap_angle(phi_i - rest.phi_i) - chord_rotation);
    const double theta_j = wrap_angle(wrap_angle(phi_j - rest.phi_j) - chord_rotation);

    const double stretch = length - rest.length; // ΔL

    BeamResponse r;
    r.axial = k.axial * stretch;
    const double moment_sum = 3.0 * k.bending * (theta_i + theta_j); // 6 E I (θi+θj)/L0
    r.shear = moment_sum / rest.length;                              // reported, not applied
    r.theta_i = theta_i;
    r.theta_j = theta_j;
    const double transverse = moment_sum * inv_length; // V L0 / L
    r.fx = r.axial * tx - transverse * nx;
    r.fy = r.axial * ty - transverse * ny;
    r.torque_i = -k.bending * (2.0 * theta_i + theta_j);
    r.torque_j = -k.bending * (theta_i + 2.0 * theta_j);
    r.energy = 0.5 * k.axial * stretch * stretch +
               k.bending * (theta_i * theta_i + theta_i * theta_j + theta_j * theta_j);
    return r;
}

} // namespace cdem
