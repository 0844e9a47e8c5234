// One explicit time step (MODEL.md §4) as a visible list of named stages. Each stage is a free
// function over the stores, so a test can call any of them alone.
//
// Threads (core/parallel.hpp): the per-disk stages (2, 3, 7, 8) split the disks into ranges, the
// beam loop (4) computes bond responses on blocks of bonds and lets each disk gather its own
// (core/force_gather.hpp); the other stages are short and stay on one thread. Every disk's values
// are computed by the same operations in the same order as on one thread, so a run's bytes do not
// depend on the thread count (tests/test_step.cpp).
//
// Velocity Verlet, for translation and rotation alike:
//   v(t+½) = v(t) + ½ Δt a(t);  x(t+1) = x(t) + Δt v(t+½);  forces at x(t+1);  v(t+1) = v(t+½) + ½
//   Δt a(t+1)
// Damping acts on the force at x(t+1) with the mid-step velocity v(t+½), the only velocity known
// then; without damping the scheme is the symplectic velocity Verlet.
#pragma once

#include "model.hpp"

namespace cdem {

// Stage 1: held DOFs of each set get the velocity that takes them from u(t) to u(t+Δt) exactly.
void prescribe_boundary_velocities(std::vector<BoundarySet>& sets, Particles& p, double time,
                                   double dt);
// Stage 2: half kick of the free DOFs with the previous step's force, then drift of all DOFs.
void kick_and_drift(Particles& p, double dt);
// Stage 3.
void clear_forces(Particles& p);
// Stage 4: the one loop over beams (MODEL.md §3). Broken bonds carry no force; with
// skip_interface the interface family is left to its own loop (accumulate_interface_forces).
// Bonds are evaluated in SIMD lanes (beam_block, core/beam_lanes.hpp) and added in bond order: the
// bits of a loop over bond_response. The per-disk stages (2, 7, 8) and beam_strain_energy run in
// lanes too, with the same bits as their scalar loops, at the width core/lanes.hpp chooses.
void accumulate_beam_forces(const Bonds& b, Particles& p, bool skip_interface = false);
// The same on parallel::threads() threads (core/parallel.hpp), in two passes over `gather`'s
// arrays (core/force_gather.hpp): bitwise the forces of the one-thread loop above, which it is
// when one thread is asked for or the store is too small to share.
void accumulate_beam_forces(const Bonds& b, Particles& p, bool skip_interface,
                            BeamForceGather& gather);
// Stage 5.
void apply_point_loads(const std::vector<PointLoad>& loads, Particles& p);
// Stage 6: reaction of each set = −(sum of internal and external forces on its members), read
// before damping so that it is the force the support applies to the specimen.
void measure_reactions(std::vector<BoundarySet>& sets, const Particles& p);
// Stage 7: Cundall local damping F −= α |F| sign(v) per free DOF, then global viscous F −= c m v.
// Returns the power the damping forces take out, −Σ f_d · v ≥ 0 [W], for the energy balance,
// summed over fixed chunks of disks and then over the chunks, in an order no thread count
// changes.
double apply_damping(Particles& p, const Damping& d);
// Stage 8: second half kick of the free DOFs.
void kick(Particles& p, double dt);
// Stages 2 and 3, and 7 and 8, each pair in one pass over the disks (the per-disk values are those
// of the stages one after the other): a step streams the disk arrays twice instead of four times,
// and threads meet twice instead of four times.
void kick_drift_and_clear(Particles& p, double dt);
double damp_and_kick(Particles& p, const Damping& d, double dt);

// The interface bonds of m.bonds (m.interface.members), rebuilt if the store grew since.
inline const std::vector<std::int32_t>& interface_members(Model& m) {
    if (m.interface.members_of != m.bonds.size()) {
        m.interface.members = interface_bonds(m.bonds);
        m.interface.members_of = m.bonds.size();
    }
    return m.interface.members;
}

inline void step(Model& m) {
    prescribe_boundary_velocities(m.boundaries, m.particles, m.time, m.dt);
    kick_drift_and_clear(m.particles, m.dt); // contacts read positions only
    if (m.contact.enabled) {
        move_tools(m.contact.tools, m.time, m.dt);
        update_contacts(m.contact.list, m.particles, m.bonds);
    }
    accumulate_beam_forces(m.bonds, m.particles, m.interface.enabled, m.beam_gather);
    if (m.interface.enabled)
        accumulate_interface_forces(m.bonds, m.particles, m.interface.law, interface_members(m),
                                    m.step + 1, m.interface.events);
    if (m.contact.enabled) {
        accumulate_contact_forces(m.contact.list, m.particles, m.contact.law, m.dt);
        accumulate_tool_forces(m.contact.tools, m.particles, m.contact.law, m.dt);
    }
    apply_point_loads(m.loads, m.particles);
    measure_reactions(m.boundaries, m.particles);
    m.damping_work += m.dt * damp_and_kick(m.particles, m.damping, m.dt);
    m.time += m.dt;
    ++m.step;
}

// Forces at the current positions without moving anything: the first step's kick needs a(0).
void compute_initial_forces(Model& m);

// Δt = c_Δt · min over intact bonds of √(m_min/k_ax) and √(J_min/k_rot), k_ax = E S/L0 and
// k_rot = 4 E I/L0 (MODEL.md §4; the rotational bound is the tighter one for r̃_μ ≳ 0.7).
double stable_time_step(const Particles& p, const Bonds& b, double safety);

double kinetic_energy(const Particles& p);
// Σ (1 − D) U over intact bonds [J] (D = 0 but for damaged interface bonds).
double beam_strain_energy(const Bonds& b, const Particles& p);

} // namespace cdem
