#include "state_check.hpp"

#include "interface.hpp"
#include "step.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace cdem {

namespace {

class Findings {
  public:
    explicit Findings(std::size_t limit) : limit_(limit) {}
    [[nodiscard]] bool full() const { return list_.size() >= limit_; }
    template <typename... T>
    void add(const T&... parts) {
        if (full())
            return;
        std::ostringstream o;
        o.precision(17);
        (o << ... << parts);
        list_.push_back(o.str());
    }
    std::vector<std::string> take() { return std::move(list_); }

  private:
    std::size_t limit_;
    std::vector<std::string> list_;
};

bool finite_positive(double v) {
    return std::isfinite(v) && v > 0.0;
}

void check_particles(const Particles& p, Findings& f) {
    const std::size_t n = p.size();
    const std::pair<const char*, std::size_t> sizes[] = {
        {"y", p.y.size()},       {"phi", p.phi.size()},         {"vx", p.vx.size()},
        {"vy", p.vy.size()},     {"omega", p.omega.size()},     {"fx", p.fx.size()},
        {"fy", p.fy.size()},     {"torque", p.torque.size()},   {"x0", p.x0.size()},
        {"y0", p.y0.size()},     {"phi0", p.phi0.size()},       {"radius", p.radius.size()},
        {"mass", p.mass.size()}, {"inertia", p.inertia.size()}, {"phase", p.phase.size()},
        {"held", p.held.size()}};
    for (const auto& [name, size] : sizes)
        if (size != n) {
            f.add("particle array ", name, " has ", size, " entries, the store ", n);
            return; // indexing below would be out of range
        }
    const std::pair<const char*, const std::vector<double>*> state[] = {
        {"x", &p.x},         {"y", &p.y},   {"phi", &p.phi}, {"vx", &p.vx},        {"vy", &p.vy},
        {"omega", &p.omega}, {"fx", &p.fx}, {"fy", &p.fy},   {"torque", &p.torque}};
    for (const auto& [name, v] : state)
        for (std::size_t k = 0; k < n && !f.full(); ++k)
            if (!std::isfinite((*v)[k]))
                f.add("disk ", k, ": ", name, " = ", (*v)[k], " (not finite)");
    for (std::size_t k = 0; k < n && !f.full(); ++k) {
        if (!finite_positive(p.radius[k]) || !finite_positive(p.mass[k]) ||
            !finite_positive(p.inertia[k]))
            f.add("disk ", k, ": radius ", p.radius[k], ", mass ", p.mass[k], ", inertia ",
                  p.inertia[k], " (each must be finite and positive)");
        if (p.phase[k] != Phase::matrix && p.phase[k] != Phase::fibre)
            f.add("disk ", k, ": phase ", static_cast<int>(p.phase[k]), " is not 0 or 1");
    }
}

void check_bonds(const Bonds& b, std::size_t disks, Findings& f) {
    const std::size_t n = b.size();
    const std::pair<const char*, std::size_t> sizes[] = {
        {"j", b.j.size()},
        {"length0", b.length0.size()},
        {"dir0_x", b.dir0_x.size()},
        {"dir0_y", b.dir0_y.size()},
        {"phi_i0", b.phi_i0.size()},
        {"phi_j0", b.phi_j0.size()},
        {"axial_stiffness", b.axial_stiffness.size()},
        {"bending_stiffness", b.bending_stiffness.size()},
        {"beam.modulus", b.beam.modulus.size()},
        {"beam.area", b.beam.area.size()},
        {"beam.second_moment", b.beam.second_moment.size()},
        {"state", b.state.size()},
        {"family", b.family.size()},
        {"damage", b.damage.size()},
        {"kappa", b.kappa.size()},
        {"dissipated", b.dissipated.size()}};
    for (const auto& [name, size] : sizes)
        if (size != n) {
            f.add("bond array ", name, " has ", size, " entries, the store ", n);
            return;
        }
    for (std::size_t k = 0; k < n && !f.full(); ++k) {
        const std::int32_t i = b.i[k], j = b.j[k];
        if (i < 0 || j < 0 || static_cast<std::size_t>(j) >= disks || i >= j)
            f.add("bond ", k, ": endpoints ", i, ", ", j, " (need 0 <= i < j < ", disks, ")");
        const BeamSection beam{b.beam.modulus[k], b.beam.area[k], b.beam.second_moment[k]};
        if (!finite_positive(b.length0[k]) || !finite_positive(beam.area) ||
            !finite_positive(beam.second_moment) || !finite_positive(beam.modulus))
            f.add("bond ", k, ": L0 ", b.length0[k], ", S ", beam.area, ", I ", beam.second_moment,
                  ", E ", beam.modulus, " (each must be finite and positive)");
        // The loop reads the stiffnesses, the interface law E and S: the same beam only if the
        // stiffnesses are exactly those set_beam makes (core/bonds.hpp).
        const BeamStiffness made = beam_stiffness(beam, b.length0[k]);
        if (!(b.axial_stiffness[k] == made.axial) || !(b.bending_stiffness[k] == made.bending))
            f.add("bond ", k, ": stiffnesses ", b.axial_stiffness[k], " N/m, ",
                  b.bending_stiffness[k], " N m are not E S/L0 = ", made.axial,
                  ", 2 E I/L0 = ", made.bending, " of its E, S, I and L0");
        if (b.state[k] != BondState::intact && b.state[k] != BondState::broken)
            f.add("bond ", k, ": state ", static_cast<int>(b.state[k]), " is not 0 or 1");
        if (b.family[k] != BondFamily::matrix && b.family[k] != BondFamily::fibre &&
            b.family[k] != BondFamily::interface)
            f.add("bond ", k, ": family ", static_cast<int>(b.family[k]), " is not 0, 1 or 2");
        const double d = b.damage[k];
        if (!(d >= 0.0 && d <= 1.0) || (b.family[k] != BondFamily::interface && d != 0.0))
            f.add("bond ", k, ": damage ", d,
                  " (in [0, 1] for an interface bond, 0 for the others)");
        if (!(b.kappa[k] >= 0.0) || !std::isfinite(b.kappa[k]) || !(b.dissipated[k] >= 0.0) ||
            !std::isfinite(b.dissipated[k]))
            f.add("bond ", k, ": kappa ", b.kappa[k], ", dissipated ", b.dissipated[k],
                  " (finite and non-negative)");
    }
}

// The bonds of `b` that are intact, in order (a store without broken bonds).
Bonds intact_only(const Bonds& b) {
    Bonds out;
    auto keep = [&](auto& to, const auto& from) {
        for (std::size_t k = 0; k < b.size(); ++k)
            if (b.state[k] == BondState::intact)
                to.push_back(from[k]);
    };
    keep(out.i, b.i), keep(out.j, b.j), keep(out.length0, b.length0);
    keep(out.dir0_x, b.dir0_x), keep(out.dir0_y, b.dir0_y);
    keep(out.phi_i0, b.phi_i0), keep(out.phi_j0, b.phi_j0);
    keep(out.axial_stiffness, b.axial_stiffness), keep(out.bending_stiffness, b.bending_stiffness);
    keep(out.beam.modulus, b.beam.modulus), keep(out.beam.area, b.beam.area);
    keep(out.beam.second_moment, b.beam.second_moment);
    keep(out.state, b.state), keep(out.family, b.family);
    keep(out.damage, b.damage), keep(out.kappa, b.kappa), keep(out.dissipated, b.dissipated);
    return out;
}

// The bond forces (beams, and the interface law when enabled) on copies of the disks at their
// current positions.
Particles bond_forces(const Model& m, Bonds bonds) {
    Particles p = m.particles;
    clear_forces(p);
    accumulate_beam_forces(bonds, p, m.interface.enabled);
    if (m.interface.enabled) {
        std::vector<InterfaceEvent> events;
        accumulate_interface_forces(bonds, p, m.interface.law, interface_bonds(bonds), m.step,
                                    events);
    }
    return p;
}

void check_broken_bonds_carry_nothing(const Model& m, Findings& f) {
    const Bonds& b = m.bonds;
    if (std::none_of(b.state.begin(), b.state.end(),
                     [](BondState s) { return s == BondState::broken; }))
        return;
    const Particles all = bond_forces(m, b);
    const Particles intact = bond_forces(m, intact_only(b));
    double scale = 0.0;
    for (std::size_t k = 0; k < all.size(); ++k)
        scale = std::max({scale, std::abs(intact.fx[k]), std::abs(intact.fy[k])});
    // the kernels sum in bond order, in lanes of four: dropping bonds regroups the lanes, so the
    // two sums differ by rounding only
    const double tolerance = 1e-9 * scale + 1e-300;
    for (std::size_t k = 0; k < all.size() && !f.full(); ++k) {
        const double dx = all.fx[k] - intact.fx[k], dy = all.fy[k] - intact.fy[k];
        if (std::abs(dx) > tolerance || std::abs(dy) > tolerance)
            f.add("disk ", k, ": bond force (", all.fx[k], ", ", all.fy[k],
                  ") with the broken bonds in the store, (", intact.fx[k], ", ", intact.fy[k],
                  ") without them: a broken bond carries force");
    }
}

} // namespace

std::vector<std::string> check_state(const Model& m, const std::vector<std::uint8_t>& failed,
                                     std::size_t limit) {
    Findings f(limit);
    check_particles(m.particles, f);
    check_bonds(m.bonds, m.particles.size(), f);
    if (!f.full() && !failed.empty()) {
        if (failed.size() != m.particles.size())
            f.add("failed flags: ", failed.size(), " entries, ", m.particles.size(), " disks");
        else
            for (std::size_t k = 0; k < m.bonds.size() && !f.full(); ++k)
                if (m.bonds.state[k] == BondState::intact &&
                    (failed[static_cast<std::size_t>(m.bonds.i[k])] ||
                     failed[static_cast<std::size_t>(m.bonds.j[k])]))
                    f.add("bond ", k, " between disks ", m.bonds.i[k], " and ", m.bonds.j[k],
                          " is intact though one of them failed");
    }
    std::vector<std::string> list = f.take();
    if (list.empty()) {
        Findings forces(limit);
        check_broken_bonds_carry_nothing(m, forces);
        list = forces.take();
    }
    return list;
}

void require_consistent_state(const Model& m, const std::vector<std::uint8_t>& failed) {
    const std::vector<std::string> list = check_state(m, failed);
    if (list.empty())
        return;
    std::ostringstream o;
    o << "state check failed at step " << m.step << " (t = " << m.time << " s): " << list.front();
    for (std::size_t k = 1; k < list.size(); ++k)
        o << "; " << list[k];
    throw StateError(o.str());
}

} // namespace cdem
