#include "step.hpp"

#include "bond_force.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

} // namespace

void kick_and_drift(Particles& p, double dt) {
    const double h = 0.5 * dt;
    const std::size_t n = p.size();
    for (std::size_t k = 0; k < n; ++k) {
        half_kick(p, k, h);
        p.x[k] += dt * p.vx[k];
        p.y[k] += dt * p.vy[k];
        p.phi[k] += dt * p.omega[k];
    }
}

void clear_forces(Particles& p) {
    std::fill(p.fx.begin(), p.fx.end(), 0.0);
    std::fill(p.fy.begin(), p.fy.end(), 0.0);
    std::fill(p.torque.begin(), p.torque.end(), 0.0);
}

void accumulate_beam_forces(const Bonds& b, Particles& p, bool skip_interface) {
    const std::size_t n = b.size();
    for (std::size_t k = 0; k < n; ++k) {
        if (b.state[k] != BondState::intact ||
            (skip_interface && b.family[k] == BondFamily::interface))
            continue;
        const std::int32_t i = b.i[k], j = b.j[k];
        const BeamResponse r = bond_response(b, p, k);
        p.fx[i] += r.fx;
        p.fy[i] += r.fy;
        p.fx[j] -= r.fx;
        p.fy[j] -= r.fy;
        p.torque[i] += r.torque_i;
        p.torque[j] += r.torque_j;
    }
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

namespace {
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
} // namespace

double apply_damping(Particles& p, const Damping& d) {
    if (d.local == 0.0 && d.viscous == 0.0)
        return 0.0;
    const std::size_t n = p.size();
    double power = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const std::uint8_t held = p.held[k];
        const double fx = free_dof(held, dof::x) * (local_damping_force(p.fx[k], p.vx[k], d.local) -
                                                    d.viscous * p.mass[k] * p.vx[k]);
        const double fy = free_dof(held, dof::y) * (local_damping_force(p.fy[k], p.vy[k], d.local) -
                                                    d.viscous * p.mass[k] * p.vy[k]);
        const double mz =
            free_dof(held, dof::rotation) * (local_damping_force(p.torque[k], p.omega[k], d.local) -
                                             d.viscous * p.inertia[k] * p.omega[k]);
        p.fx[k] += fx;
        p.fy[k] += fy;
        p.torque[k] += mz;
        power -= fx * p.vx[k] + fy * p.vy[k] + mz * p.omega[k];
    }
    return power;
}

void kick(Particles& p, double dt) {
    const double h = 0.5 * dt;
    const std::size_t n = p.size();
    for (std::size_t k = 0; k < n; ++k)
        half_kick(p, k, h);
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
        const double k_axial = b.modulus[k] * b.area[k] / b.length0[k];
        const double k_rotation = 4.0 * b.modulus[k] * b.second_moment[k] / b.length0[k];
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
    double e = 0.0;
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] == BondState::intact) // (1 − D): damaged interface bonds, MODEL.md §7
            e += (1.0 - b.damage[k]) * bond_response(b, p, k).energy;
    }
    return e;
}

} // namespace cdem
