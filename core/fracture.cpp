#include "fracture.hpp"

#include "bonding.hpp"
#include "contact.hpp"
#include "debonding.hpp"
#include "interface.hpp"
#include "mesoscale.hpp"
#include "quasi_static.hpp"
#include "rdef.hpp"
#include "state_check.hpp"
#include "step.hpp"
#include "tools.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace cdem {

const char* event_kind_name(FailureEvent::Kind k) {
    switch (k) {
    case FailureEvent::Kind::matrix_failure:
        return "matrix_failure";
    case FailureEvent::Kind::interface_onset:
        return "interface_onset";
    case FailureEvent::Kind::interface_break:
        return "interface_break";
    }
    return "?";
}

namespace {

constexpr double not_yet = std::numeric_limits<double>::quiet_NaN();
enum SetId : std::size_t { left = 0, right = 1 };

// Kinetic energy of the free DOFs: the prescribed ones are driven by the boundary motion, whose
// inertia the measured reactions (internal forces only) do not include, so their kinetic energy
// is not paid by the external work of the balance.
double free_kinetic_energy(const Particles& p) {
    double e = 0.0;
    for (std::size_t k = 0; k < p.size(); ++k) {
        const std::uint8_t held = p.held[k];
        const double vx = (held & dof::x) ? 0.0 : p.vx[k], vy = (held & dof::y) ? 0.0 : p.vy[k],
                     w = (held & dof::rotation) ? 0.0 : p.omega[k];
        e += 0.5 * (p.mass[k] * (vx * vx + vy * vy) + p.inertia[k] * w * w);
    }
    return e;
}

double pulled_displacement(const Model& m) {
    const BoundarySet& set = m.boundaries[right];
    return set.motion.ux * motion_fraction(set.motion, m.time);
}

// Height of the centre of a disk tool of radius r at abscissa x that touches the specimen from
// below (or from above) without overlapping any disk, and the disk it touches.
struct Placement {
    double y;
    std::int32_t disk;
};
Placement touching_tool(const Particles& p, double x, double r, bool below, const char* name) {
    Placement best{0.0, -1};
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double reach = r + p.radius[k], dx = p.x[k] - x;
        if (std::abs(dx) >= reach)
            continue;
        // tangent to disk k, pushed off by a gap of 1e-9 R_k so that rounding leaves no overlap
        const double dy = std::sqrt(reach * reach - dx * dx) + 1e-9 * p.radius[k];
        const double y = below ? p.y[k] - dy : p.y[k] + dy;
        if (best.disk < 0 || (below ? y < best.y : y > best.y))
            best = {y, static_cast<std::int32_t>(k)};
    }
    if (best.disk < 0)
        throw std::invalid_argument(std::string(name) +
                                    ": no disk within reach of x = " + std::to_string(x) + " m");
    return best;
}

// MODEL.md §6: the particle stress sums over bonds and contacts. Contacts between disks whose
// bonds broke close crack faces and carry compression, which RDEF must see (a disk pressed by a
// closed crack is not in tension). Each touching pair adds sym(l ⊗ f)/(2 V) to both disks, l =
// x_j − x_i and f the force on i from j, as a bond does. Forces from the rigid tools are not
// included: they act on the few disks under the rollers or the indenter, in compression.
void add_contact_stresses(ParticleStresses& s, const Particles& p, const Contacts& c) {
    for (std::size_t k = 0; k < c.i.size(); ++k) {
        if (c.fx[k] == 0.0 && c.fy[k] == 0.0)
            continue;
        const auto i = static_cast<std::size_t>(c.i[k]), j = static_cast<std::size_t>(c.j[k]);
        const double lx = p.x[j] - p.x[i], ly = p.y[j] - p.y[i];
        const double xx = lx * c.fx[k], yy = ly * c.fy[k], xy = 0.5 * (lx * c.fy[k] + ly * c.fx[k]);
        for (const std::size_t d : {i, j}) {
            const double w = 0.5 / s.volume[d];
            s.xx[d] += w * xx;
            s.xy[d] += w * xy;
            s.yy[d] += w * yy;
        }
    }
}

} // namespace

// MODEL.md §7's interface in beam units (fracture.hpp). The law compares the beam's axial stress
// N/S with its strength and books energy per beam section S; σ_c and G_c are per unit interface
// area, and a bond stands for the area A_b = λ S (interface_area_per_section, the same under
// either interface.beam rule), so both scale by λ.
InterfaceLaw interface_law_in_beam_units(const RunSettings& s) {
    const FamilyMaterials beams = family_materials(s);
    const double lambda =
        interface_area_per_section(beams.matrix, beams.fibre, beams.interface,
                                   s.matrix.youngs_modulus, s.fibre.youngs_modulus);
    const auto softening = softening_from_name(s.interface.softening);
    if (!softening)
        throw std::invalid_argument("interface.softening = \"" + s.interface.softening +
                                    "\": accepted exponential, bilinear");
    return {s.interface.strength * lambda, s.interface.fracture_energy * lambda,
            s.interface.mode_mixity, *softening, s.interface.break_damage};
}

// The crack pattern of the run and the main crack's scalars in the report. The load axis is
// the axis of the tensile stress that opens the cracks: x in tension and in bending (the beam's
// fibre stress), y under the indenter. Initiation sites are placed on the fibres, or else on
// the holes.
void describe_cracks(FractureResult& out, const RunSettings& s, const Model& m, LoadCase kind,
                     const std::vector<Circle>& holes, const std::vector<Circle>& fibres) {
    CrackInput& in = out.failure_steps;
    in.load_axis_x = kind == LoadCase::indentation ? 0.0 : 1.0;
    in.load_axis_y = kind == LoadCase::indentation ? 1.0 : 0.0;
    in.inclusions = fibres.empty() ? holes : fibres;
    in.link_distance = s.failure.crack_link * 2.0 * mean_radius(m.particles);
    out.cracks = crack_pattern(m.particles, m.bonds, in);
    FractureReport& r = out.report;
    r.cracks = static_cast<std::int64_t>(out.cracks.cracks.size());
    r.main_crack_disks = r.main_crack_bonds = 0;
    r.main_crack_length = r.main_crack_tortuosity = r.main_crack_angle = r.main_crack_orientation =
        not_yet;
    r.initiation_x = r.initiation_y = r.initiation_load = r.initiation_angle =
        r.initiation_distance = r.initiation_polar_angle = not_yet;
    r.initiation_step = -1;
    r.initiation_on = "none";
    if (out.cracks.cracks.empty())
        return;
    const Crack& c = out.cracks.cracks.front();
    r.main_crack_disks = static_cast<std::int64_t>(c.disks.size());
    r.main_crack_bonds = static_cast<std::int64_t>(c.bonds.size());
    r.main_crack_length = c.length;
    r.main_crack_tortuosity = c.tortuosity;
    r.main_crack_angle = c.mean_angle;
    r.main_crack_orientation = c.orientation;
    r.initiation_x = c.initiation_x;
    r.initiation_y = c.initiation_y;
    r.initiation_step = c.initiation_step;
    // the macro load when it happened: the first event of that step
    for (const FailureEvent& e : out.events)
        if (e.step == c.initiation_step) {
            r.initiation_load = e.load;
            break;
        }
    if (c.initiation_inclusion >= 0) {
        r.initiation_on = fibres.empty() ? "hole" : "fibre";
        r.initiation_angle = c.initiation_angle;
        r.initiation_polar_angle = c.initiation_polar_angle;
        r.initiation_distance = c.initiation_distance;
    }
}

namespace {

// The area a load is divided by for its nominal stress (FractureReport::nominal_area).
double nominal_area(const RunSettings& s, LoadCase kind, double width, double height) {
    const double e = s.specimen.thickness;
    switch (kind) {
    case LoadCase::tension:
        return height * e;
    case LoadCase::bending:
        return 2.0 * e * height / (3.0 * s.test_case.span);
    case LoadCase::indentation:
        return width * e;
    }
    return not_yet;
}

} // namespace

void describe_competition(FractureResult& out, const RunSettings& s, const Model& m, LoadCase kind,
                          const std::vector<Circle>& fibres) {
    FractureReport& r = out.report;
    const double radius = mean_radius(m.particles);
    const Crack* main = out.cracks.cracks.empty() ? nullptr : &out.cracks.cracks.front();
    const std::vector<double> none;
    const DebondingMeasures d = debonding_measures(
        m.particles, m.bonds, fibres, main ? main->path_x : none, main ? main->path_y : none,
        {s.failure.debond_arc, s.failure.interface_band * 2.0 * radius, 0.25 * radius});
    r.debonded_fraction_at_end = d.debonded_fraction;
    r.damaged_interface_fraction = d.damaged_fraction;
    const double dissipated = r.interface_energy + r.fracture_energy;
    r.energy_partition = dissipated > 0.0 ? r.interface_energy / dissipated : not_yet;
    r.debonded_fibres = d.debonded_fibres;
    r.largest_debonded_arc = d.largest_debonded_arc;
    r.main_crack_interface_fraction = main ? d.path_interface_fraction : not_yet;
    r.main_crack_fibres = d.linked_fibres;
    r.nominal_area = nominal_area(s, kind, out.width, out.height);
    r.peak_stress = r.peak_load / r.nominal_area;
    r.first_matrix_failure_stress = r.first_matrix_failure_load / r.nominal_area;
    r.first_interface_onset_stress = r.first_interface_onset_load / r.nominal_area;
    r.initiation_stress = r.initiation_load / r.nominal_area;
}

LoadCase load_case(const std::string& kind) {
    if (kind == "tension")
        return LoadCase::tension;
    if (kind == "bending")
        return LoadCase::bending;
    if (kind == "indentation")
        return LoadCase::indentation;
    throw std::invalid_argument("case.kind = \"" + kind +
                                "\": accepted tension, bending, indentation");
}

Model build_tool_model(const RunSettings& s, Specimen specimen) {
    const LoadCase kind = load_case(s.test_case.kind);
    if (kind == LoadCase::tension)
        throw std::invalid_argument("build_tool_model: case.kind = \"tension\" has no tools");
    Model m;
    m.particles = std::move(specimen.particles);
    m.bonds = std::move(specimen.bonds);
    Particles& p = m.particles;
    m.dt = stable_time_step(p, m.bonds, s.solver.time_step_safety);
    m.damping = s.solver.damping;
    const Bounds box = specimen_bounds(p);
    const double height = box.ymax - box.ymin, xc = 0.5 * (box.xmin + box.xmax);

    const LoadingSchedule schedule = loading_schedule(s.loading, m, s.specimen.thickness);
    ToolMotion push;
    push.history = {0.0, -s.test_case.displacement * height,
                    static_cast<double>(schedule.loading_steps) * m.dt, s.loading.ramp_fraction,
                    s.loading.ramp_shape == "linear" ? RampShape::linear : RampShape::smooth};
    auto& tools = m.contact.tools;
    if (kind == LoadCase::bending) {
        const double r = s.test_case.roller_radius * height;
        const double half_span = 0.5 * s.test_case.span * height;
        if (xc - half_span < box.xmin || xc + half_span > box.xmax) {
            char text[160];
            std::snprintf(text, sizeof text,
                          "case.span = %g specimen heights does not fit in the specimen's length "
                          "of %.4g heights: lower it or raise packing.aspect_ratio",
                          s.test_case.span, (box.xmax - box.xmin) / height);
            throw std::invalid_argument(text);
        }
        const Placement top = touching_tool(p, xc, r, false, "loading_roller");
        tools.push_back(make_disk_tool("loading_roller", xc, top.y, r, push));
        for (const double sx : {-1.0, 1.0}) {
            const char* name = sx < 0.0 ? "support_left" : "support_right";
            const double x = xc + sx * half_span;
            tools.push_back(make_disk_tool(name, x, touching_tool(p, x, r, true, name).y, r));
        }
        m.boundaries = {{"anchor", {top.disk}, dof::x, {}}};
    } else {
        const double r = s.test_case.indenter_radius * height;
        tools.push_back(
            make_disk_tool("indenter", xc, touching_tool(p, xc, r, false, "indenter").y, r, push));
        const double depth = s.boundary.depth * 2.0 * mean_radius(p);
        m.boundaries = {{"base", select_near_edge(p, Edge::bottom, depth), dof::x | dof::y, {}}};
    }
    for (const auto& set : m.boundaries)
        hold(set, p);
    return m;
}

void start_record(FractureResult& out, std::size_t disks, std::size_t bonds) {
    FractureReport& r = out.report;
    r = {};
    r.status = "max_strain";
    r.first_matrix_failure_load = r.first_interface_onset_load = r.first_interface_break_load =
        not_yet;
    r.first_mechanism = "none";
    out.failed.assign(disks, 0);
    out.failure_steps.disk_failed_at.assign(disks, -1);
    out.failure_steps.bond_broken_at.assign(bonds, -1);
}

void finish_report(FractureResult& out, const Model& m, std::int64_t interface_bonds,
                   std::int64_t broken_interface_at_peak) {
    FractureReport& r = out.report;
    const FractureSample& last = out.curve.back();
    const double dissipated =
        last.damping_work + last.fracture_energy + last.interface_energy + last.contact_work;
    r.energy_balance_error =
        last.external_work > 0.0
            ? std::abs(last.external_work - (last.elastic + last.kinetic + dissipated)) /
                  last.external_work
            : 0.0;
    r.fracture_energy = last.fracture_energy;
    r.interface_energy = last.interface_energy;
    r.main_dissipation = r.interface_energy > r.fracture_energy ? "debonding" : "matrix_failure";
    for (std::size_t k = 0; k < m.bonds.size(); ++k) {
        if (m.bonds.state[k] != BondState::broken)
            continue;
        switch (m.bonds.family[k]) {
        case BondFamily::matrix:
            ++r.broken_matrix_bonds;
            break;
        case BondFamily::interface:
            ++r.broken_interface_bonds;
            break;
        case BondFamily::fibre:
            ++r.broken_fibre_bonds;
            break;
        }
    }
    r.failed_disks = std::count(out.failed.begin(), out.failed.end(), std::uint8_t{1});
    r.debonded_fraction_at_peak =
        interface_bonds > 0
            ? static_cast<double>(broken_interface_at_peak) / static_cast<double>(interface_bonds)
            : not_yet;
    r.steps = m.step;
    r.contact_builds = m.contact.list.builds;
}

bool load_dropped(FractureReport& r, const RunSettings& s, double load, bool has_failed) {
    if (!has_failed || !(r.peak_load > 0.0) || !(load < s.failure.stop_load_drop * r.peak_load))
        return false;
    char text[128];
    std::snprintf(text, sizeof text, "the load fell below failure.stop_load_drop = %g of its peak",
                  s.failure.stop_load_drop);
    r.status = "failed";
    r.message = text;
    return true;
}

bool crack_formed(FractureReport& r, const RunSettings& s, const Model& m, const CrackInput& when,
                  double height) {
    if (!(s.failure.stop_crack_length > 0.0))
        return false;
    CrackInput in;
    in.disk_failed_at = when.disk_failed_at;
    in.bond_broken_at = when.bond_broken_at;
    in.link_distance = s.failure.crack_link * 2.0 * mean_radius(m.particles);
    const CrackPattern pattern = crack_pattern(m.particles, m.bonds, in);
    const double length = pattern.cracks.empty() ? 0.0 : pattern.cracks.front().length / height;
    if (!(length >= s.failure.stop_crack_length))
        return false;
    char text[160];
    std::snprintf(text, sizeof text,
                  "the main crack reached %.3g specimen heights (failure.stop_crack_length = %g)",
                  length, s.failure.stop_crack_length);
    r.status = "failed";
    r.message = text;
    return true;
}

FractureResult run_to_failure(const RunSettings& s, Specimen specimen, const Progress& progress) {
    if (s.loading.solver == "quasi-static")
        return run_quasi_static(s, std::move(specimen), progress);
    FractureResult out;
    const LoadCase kind = load_case(s.test_case.kind);
    const std::vector<Circle> holes = specimen.holes, fibres = specimen.fibres.fibres;
    double hole_area = 0.0;
    for (const Circle& h : specimen.holes)
        hole_area += std::numbers::pi * h.radius * h.radius;
    const bool tool_case = kind != LoadCase::tension;
    Model m;
    if (tool_case)
        m = build_tool_model(s, std::move(specimen));
    else
        m = build_tension_model(s, std::move(specimen));
    Particles& p = m.particles;
    const Bounds box = specimen_bounds(p);
    out.width = box.xmax - box.xmin;
    out.height = box.ymax - box.ymin;
    out.schedule = loading_schedule(s.loading, m, s.specimen.thickness);

    // Contact after failure (MODEL.md §4): k_n from the intact beams, Δt bounded by it too.
    m.contact.enabled = true;
    m.contact.law = {s.contact.stiffness_ratio * mean_axial_stiffness(m.bonds), s.contact.friction,
                     s.contact.tangential_ratio, s.contact.damping};
    m.contact.list = make_contacts(p, s.contact.skin);
    m.dt = std::min(m.dt, stable_contact_time_step(p, m.contact.law, s.solver.time_step_safety));
    // The boundary motion was timed with build_tension_model's Δt: keep its duration in seconds.
    out.time_step = m.dt;
    const bool has_interface = std::any_of(m.bonds.family.begin(), m.bonds.family.end(),
                                           [](BondFamily f) { return f == BondFamily::interface; });
    if (has_interface) {
        m.interface.enabled = true;
        m.interface.law = interface_law_in_beam_units(s);
        validate_interface_law(m.interface.law, m.bonds);
    }
    std::int64_t interface_bonds = 0;
    for (auto f : m.bonds.family)
        interface_bonds += f == BondFamily::interface;

    const double duration = tool_case ? m.contact.tools[0].motion.history.duration
                                      : m.boundaries[right].motion.duration;
    const auto total = static_cast<std::int64_t>(std::ceil(duration / m.dt));
    start_record(out, p.size(), m.bonds.size());
    CrackInput& when = out.failure_steps;
    std::vector<std::uint8_t> eligible(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        eligible[k] = p.phase[k] == Phase::matrix && p.held[k] == 0;
    const ParticleVolume convention = particle_volume(s.stress.particle_volume);
    const Box region{box.xmin, box.ymin, box.xmax, box.ymax};
    // Ω_i of the RDEF checks. The compacity areas depend on the radii and the region only, so
    // they are computed once; the radical cells move with the disks and are redone at each check.
    const std::vector<double> fixed_areas = convention == ParticleVolume::compacity
                                                ? particle_areas(p, convention, region, hole_area)
                                                : std::vector<double>{};
    std::vector<double> moving_areas;
    auto check_areas = [&]() -> const std::vector<double>& {
        if (convention == ParticleVolume::compacity)
            return fixed_areas;
        moving_areas = particle_areas(p, convention, region, hole_area);
        return moving_areas;
    };

    FractureReport& r = out.report;
    double external_work = 0.0, fracture_energy = 0.0;
    double previous_reaction = 0.0, previous_displacement = 0.0;
    // The macro load and displacement: the pulling reaction and the pulled edge's displacement,
    // or the loading tool's upward reaction (what the disks push it back with) and its travel
    // down.
    auto load = [&] {
        return tool_case ? m.contact.tools[0].reaction_y : m.boundaries[right].reaction_x;
    };
    auto displacement = [&] {
        return tool_case ? -tool_displacement(m.contact.tools[0].motion, m.time).y
                         : pulled_displacement(m);
    };
    // What the supports carry (FractureSample::support_load).
    auto support_load = [&] {
        switch (kind) {
        case LoadCase::tension:
            return -m.boundaries[left].reaction_x;
        case LoadCase::bending:
            return -(m.contact.tools[1].reaction_y + m.contact.tools[2].reaction_y);
        case LoadCase::indentation:
            return m.boundaries[0].reaction_y;
        }
        return 0.0;
    };
    // Raw states for the snapshots; their stresses are computed once, at the end.
    struct Capture {
        const char* name;
        std::int64_t step;
        double time, load, displacement;
        Particles particles;
        std::vector<BondState> bond_state;
        std::vector<double> bond_damage;
        std::vector<std::uint8_t> failed;
        Contacts contacts; // i, j and the forces of the pairs touching then
    };
    std::vector<Capture> captures;
    auto capture = [&](const char* name) {
        Capture c{name,        m.step,        m.time,         load(),     displacement(),
                  m.particles, m.bonds.state, m.bonds.damage, out.failed, {}};
        const Contacts& list = m.contact.list;
        for (std::size_t k = 0; k < list.i.size(); ++k)
            if (list.fx[k] != 0.0 || list.fy[k] != 0.0) {
                c.contacts.i.push_back(list.i[k]);
                c.contacts.j.push_back(list.j[k]);
                c.contacts.fx.push_back(list.fx[k]);
                c.contacts.fy.push_back(list.fy[k]);
            }
        return c;
    };
    Capture before_initiation = capture("before_initiation");
    auto sample = [&] {
        double elastic = beam_strain_energy(m.bonds, p) + m.contact.list.elastic_energy;
        double contact_work = m.contact.list.friction_work + m.contact.list.damping_work;
        for (const RigidTool& t : m.contact.tools) {
            elastic += t.elastic_energy;
            contact_work += t.friction_work + t.damping_work;
        }
        out.curve.push_back({m.step, m.time, displacement(), load(), support_load(),
                             free_kinetic_energy(p), elastic, external_work, m.damping_work,
                             fracture_energy, interface_dissipated_energy(m.bonds), contact_work});
        if (out.events.empty())
            before_initiation = capture("before_initiation");
    };
    auto event = [&](FailureEvent::Kind kind, std::int32_t id, double x, double y, double value) {
        out.events.push_back({kind, m.step, m.time, id, x, y, value, load(), displacement()});
        const double f = load();
        if (kind == FailureEvent::Kind::matrix_failure && std::isnan(r.first_matrix_failure_load))
            r.first_matrix_failure_load = f;
        if (kind == FailureEvent::Kind::interface_onset && std::isnan(r.first_interface_onset_load))
            r.first_interface_onset_load = f;
        if (kind == FailureEvent::Kind::interface_break && std::isnan(r.first_interface_break_load))
            r.first_interface_break_load = f;
        if (r.first_mechanism == "none")
            r.first_mechanism =
                kind == FailureEvent::Kind::matrix_failure ? "matrix_failure" : "interface_onset";
    };

    compute_initial_forces(m);
    m.interface.events.clear();
    previous_reaction = load();
    sample();
    std::int64_t broken_interface_at_peak = 0, broken_interface = 0;
    std::size_t events_looked_at = 0;
    while (m.step < total) {
        step(m);
        const double u = displacement();
        if (tool_case) {
            // The supports and the held sets do not move: the work is the tools'.
            external_work = 0.0;
            for (const RigidTool& t : m.contact.tools)
                external_work += t.work;
        } else {
            external_work += 0.5 * (previous_reaction + load()) * (u - previous_displacement);
        }
        previous_reaction = load();
        previous_displacement = u;
        if (out.events.empty() && !m.interface.events.empty()) {
            captures.push_back(std::move(before_initiation));
            captures.push_back(capture("initiation"));
        }
        for (const auto& e : m.interface.events) {
            const auto k = static_cast<std::size_t>(e.bond);
            const auto i = static_cast<std::size_t>(m.bonds.i[k]),
                       j = static_cast<std::size_t>(m.bonds.j[k]);
            const bool broke = e.kind == InterfaceEvent::Kind::broken;
            broken_interface += broke;
            if (broke)
                when.bond_broken_at[k] = m.step;
            event(broke ? FailureEvent::Kind::interface_break : FailureEvent::Kind::interface_onset,
                  e.bond, 0.5 * (p.x[i] + p.x[j]), 0.5 * (p.y[i] + p.y[j]), e.damage);
        }
        m.interface.events.clear();
        if (m.step % s.failure.check_every == 0 && s.matrix.strength > 0.0) {
            // RDEF on one snapshot (MODEL.md §7), disks in index order.
            ParticleStresses stresses =
                particle_stresses(p, m.bonds, s.specimen.thickness, check_areas());
            add_contact_stresses(stresses, p, m.contact.list);
            const auto failures = rdef_failures(p, stresses, s.matrix.strength, eligible);
            if (!failures.empty()) {
                const bool first = out.events.empty();
                for (const auto& f : failures) {
                    const auto k = static_cast<std::size_t>(f.disk);
                    out.failed[k] = 1;
                    when.disk_failed_at[k] = m.step;
                    eligible[k] = 0;
                    event(FailureEvent::Kind::matrix_failure, f.disk, p.x[k], p.y[k], f.sigma_h);
                }
                if (first) {
                    // σ_h as RDEF saw it: before the failed disks lose their bonds
                    captures.push_back(std::move(before_initiation));
                    captures.push_back(capture("initiation"));
                }
                for (const auto& b : break_bonds_of(m.bonds, p, out.failed)) {
                    fracture_energy += b.energy;
                    when.bond_broken_at[static_cast<std::size_t>(b.bond)] = m.step;
                    broken_interface +=
                        m.bonds.family[static_cast<std::size_t>(b.bond)] == BondFamily::interface;
                }
                m.contact.list.invalidate();
            }
        }
        const double f = load();
        if (f > r.peak_load) {
            r.peak_load = f;
            r.displacement_at_peak = u;
            broken_interface_at_peak = broken_interface;
        }
        if (m.step % s.loading.record_every == 0) {
            sample();
            if (progress)
                progress(m.step, total);
            if (s.solver.check_state)
                require_consistent_state(m, out.failed);
            const double k = out.curve.back().kinetic;
            if (!std::isfinite(k) || !std::isfinite(f) ||
                (external_work > 0.0 && k > s.failure.energy_blowup * external_work)) {
                r.status = "unstable";
                r.message = std::isfinite(k) ? "kinetic energy above failure.energy_blowup times "
                                               "the external work"
                                             : "non-finite state";
                break;
            }
        }
        if (load_dropped(r, s, f, !out.events.empty()))
            break;
        // The crack's length is looked at on the record samples, when something failed since.
        if (m.step % s.loading.record_every == 0 && out.events.size() != events_looked_at) {
            events_looked_at = out.events.size();
            if (crack_formed(r, s, m, when, out.height))
                break;
        }
    }
    if (out.curve.back().step != m.step)
        sample();
    if (progress)
        progress(total, total);

    finish_report(out, m, interface_bonds, broken_interface_at_peak);
    describe_cracks(out, s, m, kind, holes, fibres);
    describe_competition(out, s, m, kind, fibres);
    captures.push_back(capture("final"));
    // The snapshots' stresses: the bonds' rest state is constant, their state and damage are
    // the snapshot's.
    Bonds bonds = m.bonds;
    const double cell = s.stress.grid_cell * 2.0 * mean_radius(p);
    for (Capture& c : captures) {
        bonds.state = c.bond_state;
        bonds.damage = c.bond_damage;
        FractureSnapshot snap{c.name,
                              c.step,
                              c.time,
                              c.load,
                              c.displacement,
                              std::move(c.particles),
                              std::move(c.bond_state),
                              std::move(c.bond_damage),
                              std::move(c.failed),
                              {},
                              {}};
        snap.stresses =
            particle_stresses(snap.particles, bonds, s.specimen.thickness,
                              particle_areas(snap.particles, convention, region, hole_area));
        add_contact_stresses(snap.stresses, snap.particles, c.contacts);
        snap.grid = grid_stress(snap.particles, bonds, s.specimen.thickness, box.xmin, box.ymin,
                                out.width, out.height, cell);
        out.snapshots.push_back(std::move(snap));
    }
    out.stresses = out.snapshots.back().stresses;
    out.final_state = std::move(m);
    return out;
}

} // namespace cdem
