#include "uniaxial_tension.hpp"

#include "bonding.hpp"
#include "specimen.hpp"
#include "state_check.hpp"
#include "static_solve.hpp"
#include "step.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cdem {

namespace {
constexpr std::int64_t max_static_iterations = 20; // modified Newton gains ~ε_xx per iteration
enum SetId : std::size_t { left = 0, right = 1, bottom = 2, top = 3 };

double set_strain(const Particles& p, const BoundarySet& a, const BoundarySet& b, bool along_x) {
    const Vec2 ua = mean_displacement(p, a.members), ub = mean_displacement(p, b.members);
    const Vec2 ca = mean_reference_position(p, a.members),
               cb = mean_reference_position(p, b.members);
    return along_x ? (ub.x - ua.x) / (cb.x - ca.x) : (ub.y - ua.y) / (cb.y - ca.y);
}
} // namespace

AffineEstimate affine_estimate(const Particles& p, const Bonds& b, double area, double thickness) {
    // Voigt components (xx, yy, xy with the engineering shear γ = 2ε_xy), summed over bonds.
    double c[3][3] = {};
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.state[k] != BondState::intact)
            continue;
        const double L = b.length0[k], cs = b.dir0_x[k], sn = b.dir0_y[k];
        const double k_axial = b.axial_stiffness[k];                   // E S/L
        const double k_shear = 6.0 * b.bending_stiffness[k] / (L * L); // 12 E I/L³
        // With n = (cos, sin) and t = (−sin, cos), the bond's axial strain n·ε·n and chord
        // rotation t·ε·n are a·(ε_xx, ε_yy, γ) and rot·(ε_xx, ε_yy, γ); the beam's energy is
        // ½ L² (k_axial (a·ε)² + k_shear (rot·ε)²) with both disks unrotated.
        const double a[3] = {cs * cs, sn * sn, cs * sn};
        const double rot[3] = {-cs * sn, cs * sn, 0.5 * (cs * cs - sn * sn)};
        for (int r = 0; r < 3; ++r)
            for (int q = 0; q < 3; ++q)
                c[r][q] += L * L * (k_axial * a[r] * a[q] + k_shear * rot[r] * rot[q]);
    }
    const double volume = area * thickness;
    for (auto& row : c)
        for (double& v : row)
            v /= volume;
    // E along x under uniaxial stress: 1/(C⁻¹)_xx = det C / (C_yy C_γγ − C_yγ²).
    const double det = c[0][0] * (c[1][1] * c[2][2] - c[1][2] * c[2][1]) -
                       c[0][1] * (c[1][0] * c[2][2] - c[1][2] * c[2][0]) +
                       c[0][2] * (c[1][0] * c[2][1] - c[1][1] * c[2][0]);
    const double minor = c[1][1] * c[2][2] - c[1][2] * c[2][1];
    double mass = 0.0;
    for (double m : p.mass)
        mass += m;
    return {minor > 0.0 ? det / minor : 0.0, mass / volume};
}

LoadingSchedule loading_schedule(const LoadingSettings& loading, const Model& m, double thickness) {
    const Bounds box = specimen_bounds(m.particles);
    LoadingSchedule out;
    out.length = box.xmax - box.xmin;
    const AffineEstimate est =
        affine_estimate(m.particles, m.bonds, out.length * (box.ymax - box.ymin), thickness);
    out.youngs_estimate = est.youngs_modulus;
    out.density = est.density;
    out.wave_speed = std::sqrt(est.youngs_modulus / est.density);
    out.transit_time = out.length / out.wave_speed;
    auto steps_of = [&](double transit_times, const char* key) -> std::int64_t {
        const double steps = std::ceil(transit_times * out.transit_time / m.dt);
        if (!(steps >= 0.0 && steps < 1e15))
            throw std::invalid_argument(std::string(key) + ": no finite step count (transit time " +
                                        std::to_string(out.transit_time) + " s, time step " +
                                        std::to_string(m.dt) +
                                        " s): the specimen needs intact bonds");
        return static_cast<std::int64_t>(steps);
    };
    out.loading_steps =
        loading.steps > 0
            ? loading.steps
            : std::max<std::int64_t>(1, steps_of(loading.duration, "loading.duration"));
    out.relax_steps = loading.relax_steps > 0
                          ? loading.relax_steps
                          : steps_of(loading.relax_duration, "loading.relax_duration");
    return out;
}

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

    const LoadingSchedule schedule = loading_schedule(s.loading, m, s.specimen.thickness);
    const BoundaryMotion pull{
        s.loading.strain * length, 0.0, static_cast<double>(schedule.loading_steps) * m.dt,
        s.loading.ramp_fraction,
        s.loading.ramp_shape == "linear" ? RampShape::linear : RampShape::smooth};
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
    // φ of Ω_i = π R²/φ is that of the material: holes are not part of it.
    double hole_area = 0.0;
    for (const Circle& h : specimen.holes)
        hole_area += std::numbers::pi * h.radius * h.radius;
    Model m = build_tension_model(s, std::move(specimen));
    const Bounds box = specimen_bounds(m.particles);
    out.width = box.xmax - box.xmin;
    out.height = box.ymax - box.ymin;
    out.time_step = m.dt;
    out.schedule = loading_schedule(s.loading, m, s.specimen.thickness);
    const std::int64_t loading_steps = out.schedule.loading_steps;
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

    const std::int64_t total = loading_steps + out.schedule.relax_steps;
    compute_initial_forces(m);
    sample();
    out.reaction_mismatch = 0.0;
    out.relaxed = false;
    out.static_iterations = 0;
    if (s.loading.solver == "static") {
        // The equilibrium the relaxation tends to, solved for directly; the quasi-static check
        // becomes the reaction balance of that equilibrium.
        const StaticReport report =
            solve_static(m, m.boundaries[right], s.loading.relax_tolerance, max_static_iterations);
        if (!report.failure.empty())
            throw std::runtime_error("static solve: " + report.failure);
        out.relaxed = report.converged;
        out.static_iterations = report.iterations;
        const auto& sets = m.boundaries;
        out.reaction_mismatch = std::abs(sets[left].reaction_x + sets[right].reaction_x) /
                                std::abs(sets[right].reaction_x);
        sample();
        if (progress)
            progress(total, total);
    }
    while (s.loading.solver == "dynamic" && m.step < total && !out.relaxed) {
        step(m);
        const bool loading_second_half = m.step > loading_steps / 2 && m.step <= loading_steps;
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
            if (s.solver.check_state)
                require_consistent_state(m);
            out.relaxed =
                m.step >= loading_steps &&
                unbalanced_force_ratio(m, m.boundaries[right]) < s.loading.relax_tolerance;
        }
    }
    if (out.relaxed && progress)
        progress(total, total);
    if (out.curve.back().step != m.step)
        sample();
    out.unbalanced_force_ratio = unbalanced_force_ratio(m, m.boundaries[right]);
    // The compacity is that of the bounding box of the specimen as built; the radical cells tile
    // the bounding box of the final frame, which holds every centre.
    const ParticleVolume convention = particle_volume(s.stress.particle_volume);
    const Bounds now = convention == ParticleVolume::voronoi ? specimen_bounds(m.particles) : box;
    out.stresses =
        particle_stresses(m.particles, m.bonds, s.specimen.thickness,
                          particle_areas(m.particles, convention,
                                         Box{now.xmin, now.ymin, now.xmax, now.ymax}, hole_area));
    const double span = mean_reference_position(m.particles, m.boundaries[right].members).x -
                        mean_reference_position(m.particles, m.boundaries[left].members).x;
    out.volume_average_ratio = volume_weighted_sum(out.stresses).xx /
                               (out.curve.back().stress * span * out.height * s.specimen.thickness);
    const double diameter = 2.0 * mean_radius(m.particles);
    out.mesoscale = grid_stress(m.particles, m.bonds, s.specimen.thickness, box.xmin, box.ymin,
                                out.width, out.height, s.stress.grid_cell * diameter);
    const Box region{box.xmin, box.ymin, box.xmax, box.ymax};
    out.mesoscale_voronoi = voronoi_stress(m.particles, m.bonds, s.specimen.thickness, region,
                                           lattice_seeds(region, s.stress.voronoi_cell * diameter));
    const CurveSample& last = out.curve.back();
    out.youngs_modulus = last.stress / last.strain;
    out.poisson_ratio = -last.lateral_strain / last.strain;
    out.kinetic_to_strain =
        last.strain_energy > 0.0 ? last.kinetic_energy / last.strain_energy : 0.0;
    out.final_state = std::move(m);
    return out;
}

} // namespace cdem
