#include "step.hpp"

#include "beam_lanes.hpp"
#include "bond_force.hpp"
#include "lanes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

// -Wpsabi (core/lanes.hpp): the four-lane templates below return 256-bit vectors, and are only
// inlined into the target("avx2") functions.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace cdem {

void prescribe_boundary_velocities(std::vector<BoundarySet>& sets, Particles& p, double time,
                                   double dt) {
    for (const auto& set : sets) {
        if (!set.held)
            continue;
        const double du =
            motion_fraction(set.motion, time + dt) - motion_fraction(set.motion, time);
        const double vx = set.motion.ux * du / dt, vy = set.motion.uy * du / dt;
        for (auto k : set.members) {
            if (set.held & dof::x)
                p.vx[k] = vx;
            if (set.held & dof::y)
                p.vy[k] = vy;
            if (set.held & dof::rotation)
                p.omega[k] = 0.0;
        }
    }
}

namespace {
// Half kick of disk k's free DOFs: v += ½Δt F/m, ω += ½Δt M/J.
inline void half_kick(Particles& p, std::size_t k, double half_dt) {
    const std::uint8_t held = p.held[k];
    if (!(held & dof::x))
        p.vx[k] += half_dt * p.fx[k] / p.mass[k];
    if (!(held & dof::y))
        p.vy[k] += half_dt * p.fy[k] / p.mass[k];
    if (!(held & dof::rotation))
        p.omega[k] += half_dt * p.torque[k] / p.inertia[k];
}

// The per-disk stages run two or four disks per register (core/lanes.hpp) with the scalar code's
// operations, so they give its bits; held DOFs are selected out rather than branched around.
// Three divisions per disk and half kick make these loops division-bound: lanes share them.
template <class V>
struct Kicked {
    V vx, vy, omega;
};
// half_kick of the disks k … k + width − 1.
template <class V>
inline Kicked<V> half_kick_lanes(const Particles& p, std::size_t k, double half_dt) {
    auto load = [](const double* at) { return lanes::load<V>(at); };
    const std::uint8_t* held = &p.held[k];
    const V vx = load(&p.vx[k]), vy = load(&p.vy[k]), omega = load(&p.omega[k]);
    const V mass = load(&p.mass[k]);
    return {
        lanes::select<V>(lanes::flagged<V>(held, dof::x), vx, vx + half_dt * load(&p.fx[k]) / mass),
        lanes::select<V>(lanes::flagged<V>(held, dof::y), vy, vy + half_dt * load(&p.fy[k]) / mass),
        lanes::select<V>(lanes::flagged<V>(held, dof::rotation), omega,
                         omega + half_dt * load(&p.torque[k]) / load(&p.inertia[k]))};
}

template <class V>
void kick_and_drift_lanes(Particles& p, double dt) {
    constexpr std::size_t w = lanes::width<V>;
    const double h = 0.5 * dt;
    const std::size_t n = p.size();
    std::size_t k = 0;
    for (; k + w <= n; k += w) {
        const Kicked<V> v = half_kick_lanes<V>(p, k, h);
        lanes::store(&p.vx[k], v.vx);
        lanes::store(&p.vy[k], v.vy);
        lanes::store(&p.omega[k], v.omega);
        lanes::store(&p.x[k], lanes::load<V>(&p.x[k]) + dt * v.vx);
        lanes::store(&p.y[k], lanes::load<V>(&p.y[k]) + dt * v.vy);
        lanes::store(&p.phi[k], lanes::load<V>(&p.phi[k]) + dt * v.omega);
    }
    for (; k < n; ++k) {
        half_kick(p, k, h);
        p.x[k] += dt * p.vx[k];
        p.y[k] += dt * p.vy[k];
        p.phi[k] += dt * p.omega[k];
    }
}

template <class V>
void kick_lanes(Particles& p, double dt) {
    constexpr std::size_t w = lanes::width<V>;
    const double h = 0.5 * dt;
    const std::size_t n = p.size();
    std::size_t k = 0;
    for (; k + w <= n; k += w) {
        const Kicked<V> v = half_kick_lanes<V>(p, k, h);
        lanes::store(&p.vx[k], v.vx);
        lanes::store(&p.vy[k], v.vy);
        lanes::store(&p.omega[k], v.omega);
    }
    for (; k < n; ++k)
        half_kick(p, k, h);
}

// The loop over beams: blocks of bonds evaluated by beam_block (core/beam_lanes.hpp), then added in
// bond order, so that every disk sums the same terms in the same order as a loop over
// bond_response would.
template <class V>
void beam_forces_lanes(const Bonds& b, Particles& p, bool skip_interface) {
    const std::size_t n = b.size();
    auto carries = [&](std::size_t k) {
        return b.state[k] == BondState::intact &&
               !(skip_interface && b.family[k] == BondFamily::interface);
    };
    auto add = [&](std::size_t k, double fx, double fy, double torque_i, double torque_j) {
        const std::int32_t i = b.i[k], j = b.j[k];
        p.fx[i] += fx;
        p.fy[i] += fy;
        p.fx[j] -= fx;
        p.fy[j] -= fy;
        p.torque[i] += torque_i;
        p.torque[j] += torque_j;
    };
    constexpr std::size_t w = BeamBlockOf<V>::size;
    BeamBlockOf<V> r;
    std::size_t k = 0;
    for (; k + w <= n; k += w) {
        // Every block is evaluated: testing first whether any of its bonds carries force costs
        // more (a branch per bond) than the lanes of the few broken ones.
        beam_block<false>(b, p, k, r);
        for (std::size_t q = 0; q < w; ++q)
            if (carries(k + q))
                add(k + q, r.fx[q], r.fy[q], r.torque_i[q], r.torque_j[q]);
    }
    for (; k < n; ++k) {
        if (!carries(k))
            continue;
        const BeamResponse rk = bond_response(b, p, k);
        add(k, rk.fx, rk.fy, rk.torque_i, rk.torque_j);
    }
}

// Σ (1 − D) U over intact bonds, in bond order, as a scalar loop sums it.
template <class V>
double strain_energy_lanes(const Bonds& b, const Particles& p) {
    const std::size_t n = b.size();
    constexpr std::size_t w = BeamBlockOf<V>::size;
    BeamBlockOf<V> r;
    double e = 0.0;
    std::size_t k = 0;
    for (; k + w <= n; k += w) {
        beam_block<true>(b, p, k, r);
        for (std::size_t q = 0; q < w; ++q)
            if (b.state[k + q] == BondState::intact)
                e += (1.0 - b.damage[k + q]) * r.energy[q];
    }
    for (; k < n; ++k)
        if (b.state[k] == BondState::intact)
            e += (1.0 - b.damage[k]) * bond_response(b, p, k).energy;
    return e;
}

// Cundall's local damping: a force opposed to the velocity with magnitude α |F|. It removes
// energy in proportion to the unbalanced force, so a body in steady motion is not slowed.
// Written without branches: the sign of a velocity is random from disk to disk, and a branch on it
// mispredicts about once per disk (it cost 14 % of a step).
inline double local_damping_force(double force, double velocity, double alpha) {
    const double sign = static_cast<double>((velocity > 0.0) - (velocity < 0.0));
    return -alpha * std::abs(force) * sign;
}
// 1 for a free DOF, 0 for a held one.
inline double free_dof(std::uint8_t held, std::uint8_t bit) {
    return (held & bit) ? 0.0 : 1.0;
}
// The damping force of one DOF: free · (local − c m v).
inline double damping_force(double force, double velocity, double mass, const Damping& d,
                            std::uint8_t held, std::uint8_t bit) {
    return free_dof(held, bit) *
           (local_damping_force(force, velocity, d.local) - d.viscous * mass * velocity);
}
// The same for the lanes: sign(v) ∈ {−1, 0, 1} and the 0/1 factor of free DOFs by selection, the
// rest as above.
template <class V>
inline V damping_force_lanes(V force, V velocity, V mass, const Damping& d,
                             lanes::mask_of<V> held) {
    const V one = V{} + 1.0, zero = V{};
    const V sign =
        lanes::select<V>(velocity > 0.0, one, lanes::select<V>(velocity < 0.0, -one, zero));
    const V local = -d.local * lanes::abs(force) * sign;
    return lanes::select<V>(held, zero, one) * (local - d.viscous * mass * velocity);
}

template <class V>
double damping_lanes(Particles& p, const Damping& d) {
    constexpr std::size_t w = lanes::width<V>;
    auto load = [](const double* at) { return lanes::load<V>(at); };
    const std::size_t n = p.size();
    double power = 0.0;
    std::size_t k = 0;
    for (; k + w <= n; k += w) {
        const std::uint8_t* held = &p.held[k];
        const V vx = load(&p.vx[k]), vy = load(&p.vy[k]), omega = load(&p.omega[k]);
        const V mass = load(&p.mass[k]);
        const V fx =
            damping_force_lanes<V>(load(&p.fx[k]), vx, mass, d, lanes::flagged<V>(held, dof::x));
        const V fy =
            damping_force_lanes<V>(load(&p.fy[k]), vy, mass, d, lanes::flagged<V>(held, dof::y));
        const V mz = damping_force_lanes<V>(load(&p.torque[k]), omega, load(&p.inertia[k]), d,
                                            lanes::flagged<V>(held, dof::rotation));
        lanes::store(&p.fx[k], load(&p.fx[k]) + fx);
        lanes::store(&p.fy[k], load(&p.fy[k]) + fy);
        lanes::store(&p.torque[k], load(&p.torque[k]) + mz);
        // the power in disk order, as the scalar loop sums it
        const V work = fx * vx + fy * vy + mz * omega;
        for (std::size_t q = 0; q < w; ++q)
            power -= work[q];
    }
    for (; k < n; ++k) {
        const std::uint8_t held = p.held[k];
        const double fx = damping_force(p.fx[k], p.vx[k], p.mass[k], d, held, dof::x);
        const double fy = damping_force(p.fy[k], p.vy[k], p.mass[k], d, held, dof::y);
        const double mz =
            damping_force(p.torque[k], p.omega[k], p.inertia[k], d, held, dof::rotation);
        p.fx[k] += fx;
        p.fy[k] += fy;
        p.torque[k] += mz;
        power -= fx * p.vx[k] + fy * p.vy[k] + mz * p.omega[k];
    }
    return power;
}

#if defined(CDEM_LANES_AVX2)
// The four-lane instances, compiled for AVX2 (without FMA: -ffp-contract=off and no "fma" target)
// and flattened so that the lane helpers are compiled with them; used where the CPU has AVX2.
[[gnu::target("avx2"), gnu::flatten]] void kick_and_drift_avx2(Particles& p, double dt) {
    kick_and_drift_lanes<lanes::f64x4>(p, dt);
}
[[gnu::target("avx2"), gnu::flatten]] void kick_avx2(Particles& p, double dt) {
    kick_lanes<lanes::f64x4>(p, dt);
}
[[gnu::target("avx2"), gnu::flatten]] void beam_forces_avx2(const Bonds& b, Particles& p,
                                                            bool skip_interface) {
    beam_forces_lanes<lanes::f64x4>(b, p, skip_interface);
}
[[gnu::target("avx2"), gnu::flatten]] double strain_energy_avx2(const Bonds& b,
                                                                const Particles& p) {
    return strain_energy_lanes<lanes::f64x4>(b, p);
}
[[gnu::target("avx2"), gnu::flatten]] double damping_avx2(Particles& p, const Damping& d) {
    return damping_lanes<lanes::f64x4>(p, d);
}

bool four_lanes() {
    return lanes::width_in_use() == 4;
}
#endif

} // namespace

void kick_and_drift(Particles& p, double dt) {
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return kick_and_drift_avx2(p, dt);
#endif
    kick_and_drift_lanes<lanes::f64x2>(p, dt);
}

void clear_forces(Particles& p) {
    std::fill(p.fx.begin(), p.fx.end(), 0.0);
    std::fill(p.fy.begin(), p.fy.end(), 0.0);
    std::fill(p.torque.begin(), p.torque.end(), 0.0);
}

void accumulate_beam_forces(const Bonds& b, Particles& p, bool skip_interface) {
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return beam_forces_avx2(b, p, skip_interface);
#endif
    beam_forces_lanes<lanes::f64x2>(b, p, skip_interface);
}

void apply_point_loads(const std::vector<PointLoad>& loads, Particles& p) {
    for (const auto& l : loads) {
        p.fx[l.particle] += l.fx;
        p.fy[l.particle] += l.fy;
        p.torque[l.particle] += l.torque;
    }
}

void measure_reactions(std::vector<BoundarySet>& sets, const Particles& p) {
    for (auto& set : sets) {
        double fx = 0.0, fy = 0.0, t = 0.0;
        for (auto k : set.members) {
            fx += p.fx[k];
            fy += p.fy[k];
            t += p.torque[k];
        }
        set.reaction_x = -fx;
        set.reaction_y = -fy;
        set.reaction_torque = -t;
    }
}

double apply_damping(Particles& p, const Damping& d) {
    if (d.local == 0.0 && d.viscous == 0.0)
        return 0.0;
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return damping_avx2(p, d);
#endif
    return damping_lanes<lanes::f64x2>(p, d);
}

void kick(Particles& p, double dt) {
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return kick_avx2(p, dt);
#endif
    kick_lanes<lanes::f64x2>(p, dt);
}

void compute_initial_forces(Model& m) {
    if (m.contact.enabled) {
        move_tools(m.contact.tools, m.time, 0.0);
        update_contacts(m.contact.list, m.particles, m.bonds);
    }
    clear_forces(m.particles);
    accumulate_beam_forces(m.bonds, m.particles, m.interface.enabled);
    if (m.interface.enabled)
        accumulate_interface_forces(m.bonds, m.particles, m.interface.law, interface_members(m),
                                    m.step, m.interface.events);
    // dt = 0: no tangential spring or dashpot history advances
    if (m.contact.enabled) {
        accumulate_contact_forces(m.contact.list, m.particles, m.contact.law, 0.0);
        accumulate_tool_forces(m.contact.tools, m.particles, m.contact.law, 0.0);
    }
    apply_point_loads(m.loads, m.particles);
    measure_reactions(m.boundaries, m.particles);
}

double stable_time_step(const Particles& p, const Bonds& b, double safety) {
    double bound = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] != BondState::intact)
            continue;
        const std::int32_t i = b.i[k], j = b.j[k];
        const double k_axial = b.axial_stiffness[k];            // E S/L0
        const double k_rotation = 2.0 * b.bending_stiffness[k]; // 4 E I/L0
        const double m = std::min(p.mass[i], p.mass[j]);
        const double J = std::min(p.inertia[i], p.inertia[j]);
        bound = std::min({bound, std::sqrt(m / k_axial), std::sqrt(J / k_rotation)});
    }
    return safety * bound;
}

double kinetic_energy(const Particles& p) {
    double e = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k)
        e += 0.5 * (p.mass[k] * (p.vx[k] * p.vx[k] + p.vy[k] * p.vy[k]) +
                    p.inertia[k] * p.omega[k] * p.omega[k]);
    return e;
}

double beam_strain_energy(const Bonds& b, const Particles& p) {
    // (1 − D): damaged interface bonds, MODEL.md §7
#if defined(CDEM_LANES_AVX2)
    if (four_lanes())
        return strain_energy_avx2(b, p);
#endif
    return strain_energy_lanes<lanes::f64x2>(b, p);
}

} // namespace cdem
