// Contact between disks that are not joined by an intact bond (MODEL.md §4): crack faces and
// debris after failure. A compression-only linear normal spring, optional Coulomb friction through
// an incremental tangential spring, optional normal viscous damping; the pairs come from a Verlet
// list with a skin, built with a hashed uniform cell list (O(N)).
//
// Conventions, shared with the rigid tools (core/tools.hpp):
// - n̂ = (x_j − x_i)/d points from i to j, t̂ = ẑ × n̂ = (−n_y, n_x); overlap δ = R_i + R_j − d.
// - The contact point c is the centre of the overlap: c = x_i + a_i n̂ = x_j − a_j n̂ with lever
//   arms a_i = R_i − δ/2, a_j = R_j − δ/2, so a_i + a_j = d exactly. Both disks feel their force
//   at that one point, so the tangential force's torques (a_i F_t on i, a_j F_t on j) balance the
//   couple of the pair force: M_i + M_j + (x_j − x_i) × F_j = 0, and Σ F = 0 (Newton III). Taking
//   the radii R_i, R_j as lever arms instead would leave an unbalanced moment δ·F_t per contact.
// - The relative tangential velocity at c (j relative to i, along t̂) is
//   v_t = (v_j − v_i)·t̂ − ω_i a_i − ω_j a_j; it is zero for any rigid motion of the pair.
// - Force on i: F_i = −F_n n̂ + F_t t̂, on j: −F_i; F_n ≥ 0 is the compressive normal force and
//   F_t = k_t s with s the elastic tangential displacement. In 2D the tangent plane is the line
//   along t̂, which turns with n̂, so storing s as the scalar component along t̂ "rotates it with
//   the contact normal" exactly, with no projection step.
#pragma once

#include "bonds.hpp"
#include "particles.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace cdem {

// The contact law, shared by disk–disk and disk–tool contacts.
struct ContactLaw {
    double normal_stiffness; // k_n [N/m]; default: mean_axial_stiffness of the intact bonds
    double friction;         // Coulomb coefficient μ_c [-]; 0: frictionless, no tangential spring
    double tangential_ratio; // k_t / k_n [-]; must be > 0 when friction > 0
    double damping; // ζ: fraction of critical damping of the normal spring [-], c_n = 2ζ√(k_n m*)
                    // with m* = m_i m_j/(m_i + m_j) (m_i against a tool); 0: undamped
};

// Mean axial beam stiffness E S / L0 over the intact bonds [N/m]: MODEL.md §4's default k_n.
// Zero when there is no intact bond (the caller must then choose k_n itself).
double mean_axial_stiffness(const Bonds& b);

// Δt bound of the contact springs: safety · min over disks of √(m/k_n) and, with friction,
// √(m/(3 k_t)): the tangential spring acts at the lever arm R, so the contact point of a disk is
// 1/m + R²/J = 3/m compliant, three times its centre (the same convention as the beams' bound,
// √(m_min/k), which leaves the pair's factor 2 to the safety factor). The caller takes
// the smaller of this and stable_time_step() (MODEL.md §4: "also bound by the contact stiffness").
double stable_contact_time_step(const Particles& p, const ContactLaw& law, double safety);

// What one contact contributes, from the pure law below.
struct ContactResponse {
    double normal;        // F_n ≥ 0, compressive [N]
    double tangential;    // F_t = k_t s: force on i along t̂ [N]
    double energy;        // ½ k_n δ² + ½ k_t s² after the step [J]
    double friction_work; // dissipated by slip during the step [J]
    double damping_work;  // dissipated by the normal dashpot during the step [J]
};

// The history a contact carries from step to step (both in place).
struct ContactHistory {
    double& spring;        // s: elastic tangential displacement along t̂ [m]
    double& dashpot_force; // F_d: the normal force the dashpot applied last time [N]
};

// The contact law as one pure function (both loops call it). overlap δ > 0; normal_velocity
// v_n = (v_j − v_i)·n̂ (> 0 separating); tangential_velocity v_t as above; dashpot: c_n [N s/m].
// Velocities are the mid-step velocities of the step's drift, so v Δt is exactly the step's
// displacement.
//
// F_n = max(0, k_n δ − c_n v_n): the dashpot never pulls; F_d = F_n − k_n δ is what it applied.
// s is advanced by v_t Δt (the trial) and capped at μ F_n / k_t (slip).
//
// Dissipation is booked as velocity Verlet integrates it: the kinetic energy of the scheme changes
// by the trapezoidal work ½(F(t) + F(t+Δt))·Δx of each force. Hence slip dissipates
// ½ k_t (s_old + s_new)(s_trial − s_new) (the mean tangential force over the step times the slip:
// μ F_n |Δs_slip| in steady sliding), and the dashpot −½(F_d,old + F_d,new) v_n Δt. Booking
// F_cap·slip and −F_d v_n Δt instead leaves an O(Δt) error in the energy balance (1e-4 of the
// energy of a collision resolved by 1000 steps); this way a collision closes it to O(Δt²)
// (4e-7 there). What remains O(Δt) is the turning of the contact frame within a step, which the
// slip, booked along the frame at the step's end, does not see: 3e-6 of the work on an indentation
// where disks slide round the indenter (c_Δt = 0.1; tests/test_contact.cpp). The slip term is
// negative only when one step's tangential displacement reverses the spring through its whole
// elastic range (Δt far too coarse for the contact).
inline ContactResponse contact_response(double overlap, double normal_velocity,
                                        double tangential_velocity, ContactHistory h,
                                        double dashpot, const ContactLaw& law, double dt) {
    ContactResponse r{};
    const double elastic = law.normal_stiffness * overlap;
    r.normal = elastic;
    if (dashpot > 0.0) {
        r.normal = std::max(0.0, elastic - dashpot * normal_velocity);
        const double applied = r.normal - elastic;
        r.damping_work = -0.5 * (h.dashpot_force + applied) * normal_velocity * dt;
        h.dashpot_force = applied;
    }
    r.energy = 0.5 * elastic * overlap;
    const double kt = law.tangential_ratio * law.normal_stiffness;
    if (law.friction > 0.0 && kt > 0.0) {
        double s = h.spring + tangential_velocity * dt;
        const double cap = law.friction * r.normal; // |F_t| ≤ μ F_n
        if (std::abs(kt * s) > cap) {
            const double capped = std::copysign(cap / kt, s);
            r.friction_work = 0.5 * kt * (h.spring + capped) * (s - capped);
            s = capped;
        }
        h.spring = s;
        r.tangential = kt * s;
        r.energy += 0.5 * r.tangential * s;
    }
    return r;
}

// Critical-damping coefficient c_n = 2ζ√(k_n m*) of a contact of reduced mass m*.
inline double contact_dashpot(const ContactLaw& law, double reduced_mass) {
    return 2.0 * law.damping * std::sqrt(law.normal_stiffness * reduced_mass);
}

// Disk–disk contact candidates and their state, as structs of arrays sorted by (i, j), i < j.
// The list holds every pair not joined by an intact bond whose gap was below the skin at the last
// build; it stays complete (every touching pair is in it) while no disk has moved more than half
// the skin since that build.
struct Contacts {
    // the Verlet list, sorted by (i, j)
    std::vector<std::int32_t> i, j;
    std::vector<double> tangential;    // elastic tangential displacement s along t̂ [m]
    std::vector<double> dashpot_force; // normal force of the dashpot at the last evaluation [N]
    std::vector<double> fx, fy;        // force on i from j at the last evaluation [N] (0: apart)

    double skin = 0.0; // [m]

    // From the last accumulate_contact_forces: elastic energy [J] and touching pairs.
    double elastic_energy = 0.0;
    std::size_t touching = 0;
    // Cumulative dissipation [J] since construction: for the energy balance.
    double friction_work = 0.0;
    double damping_work = 0.0;

    // Neighbour-search state: positions at the last build, the bonds seen then, rebuild count.
    std::vector<double> ref_x, ref_y;
    std::size_t bonds_seen = 0, intact_seen = 0;
    bool valid = false;
    std::int64_t builds = 0;

    // Forces the next update_contacts to rebuild the list (call it when bonds break; a change in
    // the number of intact bonds is also detected).
    void invalidate() { valid = false; }

    [[nodiscard]] std::size_t size() const { return i.size(); }

    // Scratch of the builds, kept to reuse its memory.
    struct Scratch {
        std::vector<std::int32_t> start, fill, sorted, bonded_start, bonded, bucket;
        std::vector<std::int32_t> new_i, new_j;
        std::vector<double> new_tangential, new_dashpot_force;
    } scratch;
};

// An empty list whose skin is skin_in_mean_radii × the mean radius of p; the first
// update_contacts builds it.
Contacts make_contacts(const Particles& p, double skin_in_mean_radii);

// Rebuilds the list when it is invalid, when the number of bonds or of intact bonds changed, when
// the number of disks changed, or when a disk moved more than half the skin since the last build;
// returns whether it rebuilt. The history (tangential spring, dashpot force) of pairs in both
// lists is kept, matched by (i, j): after disks are renumbered (Particles::subset), start a fresh
// Contacts. O(N + B) for the check (a displacement scan and a count of intact bonds), O(N + B)
// for a build.
bool update_contacts(Contacts& c, const Particles& p, const Bonds& b);
// The build itself, unconditionally.
void build_contacts(Contacts& c, const Particles& p, const Bonds& b);

// The one loop over contact candidates: adds the contact forces and torques of touching pairs to
// the particle store, records fx, fy per pair, the elastic energy and the cumulative frictional and
// damping work. dt is the time since the previous evaluation (the step's Δt: tangential springs
// and dashpots use the mid-step velocities); dt = 0 evaluates the current state without advancing
// any history (initial forces). A pair that stops touching loses its spring (its energy, at most
// (μF_n)²/2k_t of the previous step, is counted as frictional work).
void accumulate_contact_forces(Contacts& c, Particles& p, const ContactLaw& law, double dt);

// Brute-force reference: the pairs (i < j) not joined by an intact bond with gap below max_gap,
// sorted (tests).
std::vector<std::pair<std::int32_t, std::int32_t>>
contact_candidates_brute_force(const Particles& p, const Bonds& b, double max_gap);

} // namespace cdem
