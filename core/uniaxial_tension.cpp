#include "uniaxial_tension.hpp"

#include "bonding.hpp"
#include "specimen.hpp"
#include "step.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace cdem {

namespace {
enum SetId : std::size_t { left = 0, right = 1, bottom = 2, top = 3 };

double set_strain(const Particles& p, const BoundarySet& a, const BoundarySet& b, bool along_x) {
    const Vec2 ua = mean_displacement(p, a.members), ub = mean_displacement(p, b.members);
    const Vec2 ca = mean_reference_position(p, a.members),
               cb = mean_reference_position(p, b.members);
    return along_x ? (ub.x - ua.x) / (cb.x - ca.x) : (ub.y - ua.y) / (cb.y - ca.y);
}
} // namespace

double unbalanced_force_ratio(const Model& m, const BoundarySet& set) {
    const Particles& p = m.particles;
    double sum = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (!(p.held[k] & dof::x))
            sum += p.fx[k] * p.fx[k];
        if (!(p.held[k] & dof::y))
            sum += p.fy[k] * p.fy[k];
    }
    const double load = std::hypot(set.reaction_x, set.reaction_y);
    return load > 0.0 ? std::sqrt(sum) / load : std::sqrt(sum);
}

Model build_tension_model(const RunSettings& s) {
    return build_tension_model(s, build_specimen(s));
}

Model build_tension_model(const RunSettings& s, Specimen specimen) {
    Model m;
    m.particles = std::move(specimen.particles);
    m.bonds = std::move(specimen.bonds);
    const double r_mean = mean_radius(m.particles);

    const double depth = s.boundary.depth * 2.0 * r_mean;
    const Bounds box = specimen_bounds(m.particles);
    const double length = box.xmax - box.xmin;
    m.dt = stable_time_step(m.particles, m.bonds, s.solver.time_step_safety);
    m.damping = s.solver.damping;

    const BoundaryMotion pull{s.loading.strain * length, 0.0,
                              static_cast<double>(s.loading.steps) * m.dt, s.loading.ramp_fraction};
    m.boundaries = {
        {"left", select_near_edge(m.particles, Edge::left, depth), dof::x, {}},
        {"right", select_near_edge(m.particles, Edge::right, depth), dof::x, pull},
        {"bottom", select_near_edge(m.particles, Edge::bottom, depth), 0, {}},
        {"top", select_near_edge(m.particles, Edge::top, depth), 0, {}},
    };
    for (const auto& set : m.boundaries)
        hold(set, m.particles);
    // The lowest disk of the left set is also held in y: it removes the rigid vertical motion
    // without constraining the lateral contraction that ν_M is read from.
    const auto& left_set = m.boundaries[left].members;
    const auto anchor = *std::min_element(left_set.begin(), left_set.end(), [&](auto a, auto b) {
        return m.particles.y[a] < m.particles.y[b];
    });
    m.particles.held[anchor] |= dof::y;
    return m;
}

TensionResult run_uniaxial_tension(const RunSettings& s, const Progress& progress) {
    return run_uniaxial_tension(s, build_specimen(s), progress);
}

TensionResult run_uniaxial_tension(const RunSettings& s, Specimen specimen,
                                   const Progress& progress) {
    TensionResult out;
    Model m = build_tension_model(s, std::move(specimen));
    const Bounds box = specimen_bounds(m.particles);
    out.width = box.xmax - box.xmin;
    out.height = box.ymax - box.ymin;
    out.time_step = m.dt;
    out.disks = static_cast<std::int64_t>(m.particles.size());
    out.bonds = static_cast<std::int64_t>(m.bonds.size());
    const double section = out.height * s.specimen.thickness;

    auto sample = [&]() {
        const auto& sets = m.boundaries;
        CurveSample c;
        c.step = m.step;
        c.time = m.time;
        c.strain = set_strain(m.particles, sets[left], sets[right], true);
        c.lateral_strain = set_strain(m.particles, sets[bottom], sets[top], false);
        c.reaction_left = sets[left].reaction_x;
        c.reaction_right = sets[right].reaction_x;
        c.stress = c.reaction_right / section;
        c.kinetic_energy = kinetic_energy(m.particles);
        c.strain_energy = beam_strain_energy(m.bonds, m.particles);
        out.curve.push_back(c);
    };

    const std::int64_t total = s.loading.steps + s.loading.relax_steps;
    compute_initial_forces(m);
    sample();
    out.reaction_mismatch = 0.0;
    out.relaxed = false;
    while (m.step < total && !out.relaxed) {
        step(m);
        const bool loading_second_half = m.step > s.loading.steps / 2 && m.step <= s.loading.steps;
        if (loading_second_half) {
            const auto& sets = m.boundaries;
            const double r = std::abs(sets[right].reaction_x);
            if (r > 0.0)
                out.reaction_mismatch =
                    std::max(out.reaction_mismatch,
                             std::abs(sets[left].reaction_x + sets[right].reaction_x) / r);
        }
        if (m.step % s.loading.record_every == 0 || m.step == total) {
            sample();
            if (progress)
                progress(m.step, total);
            out.relaxed =
                m.step >= s.loading.steps &&
                unbalanced_force_ratio(m, m.boundaries[right]) < s.loading.relax_tolerance;
        }
    }
    if (out.relaxed && progress)
        progress(total, total);
    if (out.curve.back().step != m.step)
        sample();
    out.unbalanced_force_ratio = unbalanced_force_ratio(m, m.boundaries[right]);
    double disk_area = 0.0;
    for (double r : m.particles.radius)
        disk_area += std::numbers::pi * r * r;
    out.stresses = particle_stresses(m.particles, m.bonds, s.specimen.thickness,
                                     disk_area / (out.width * out.height));
    const double span = mean_reference_position(m.particles, m.boundaries[right].members).x -
                        mean_reference_position(m.particles, m.boundaries[left].members).x;
    out.volume_average_ratio = volume_weighted_sum(out.stresses).xx /
                               (out.curve.back().stress * span * out.height * s.specimen.thickness);
    out.mesoscale =
        grid_stress(m.particles, m.bonds, s.specimen.thickness, box.xmin, box.ymin, out.width,
                    out.height, s.stress.grid_cell * 2.0 * mean_radius(m.particles));
    const CurveSample& last = out.curve.back();
    out.youngs_modulus = last.stress / last.strain;
    out.poisson_ratio = -last.lateral_strain / last.strain;
    out.kinetic_to_strain =
        last.strain_energy > 0.0 ? last.kinetic_energy / last.strain_energy : 0.0;
    out.final_state = std::move(m);
    return out;
}

} // namespace cdem
