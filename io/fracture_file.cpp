#include "fracture_file.hpp"

#include "h5.hpp"
#include "layout.hpp"
#include "particles_h5.hpp"

namespace cdem::io {

namespace {

using h5::Handle;

template <class Row, class Field>
std::vector<double> column(const std::vector<Row>& rows, Field field) {
    std::vector<double> v;
    v.reserve(rows.size());
    for (const auto& r : rows)
        v.push_back(static_cast<double>(r.*field));
    return v;
}

void write_curve(hid_t file, const FractureResult& r) {
    const Handle g = h5::create_group(file, layout::curve);
    const hsize_t n = r.curve.size();
    std::vector<std::int64_t> steps;
    for (const auto& c : r.curve)
        steps.push_back(c.step);
    h5::write(g.id(), "step", steps, {n});
    h5::write(g.id(), "time", column(r.curve, &FractureSample::time), {n});
    h5::write(g.id(), "displacement", column(r.curve, &FractureSample::displacement), {n});
    h5::write(g.id(), "load", column(r.curve, &FractureSample::load), {n});
    h5::write(g.id(), "kinetic_energy", column(r.curve, &FractureSample::kinetic), {n});
    h5::write(g.id(), "elastic_energy", column(r.curve, &FractureSample::elastic), {n});
    h5::write(g.id(), "external_work", column(r.curve, &FractureSample::external_work), {n});
    h5::write(g.id(), "damping_work", column(r.curve, &FractureSample::damping_work), {n});
    h5::write(g.id(), "fracture_energy", column(r.curve, &FractureSample::fracture_energy), {n});
    h5::write(g.id(), "interface_energy", column(r.curve, &FractureSample::interface_energy), {n});
    h5::write(g.id(), "contact_work", column(r.curve, &FractureSample::contact_work), {n});
}

void write_events(hid_t file, const FractureResult& r) {
    const Handle g = h5::create_group(file, layout::events);
    const hsize_t n = r.events.size();
    std::vector<std::int32_t> kind, id;
    std::vector<std::int64_t> step;
    for (const auto& e : r.events) {
        kind.push_back(static_cast<std::int32_t>(e.kind));
        id.push_back(e.id);
        step.push_back(e.step);
    }
    h5::write(g.id(), "kind", kind, {n});
    h5::attribute(g.id(), "kind_names",
                  std::vector<std::string>{"matrix_failure", "interface_onset", "interface_break"});
    h5::write(g.id(), "id", id, {n});
    h5::write(g.id(), "step", step, {n});
    h5::write(g.id(), "time", column(r.events, &FailureEvent::time), {n});
    h5::write(g.id(), "x", column(r.events, &FailureEvent::x), {n});
    h5::write(g.id(), "y", column(r.events, &FailureEvent::y), {n});
    h5::write(g.id(), "value", column(r.events, &FailureEvent::value), {n});
    h5::write(g.id(), "load", column(r.events, &FailureEvent::load), {n});
    h5::write(g.id(), "displacement", column(r.events, &FailureEvent::displacement), {n});
}

void write_report(hid_t file, const FractureResult& r) {
    const Handle g = h5::create_group(file, layout::summary);
    const FractureReport& q = r.report;
    h5::attribute(g.id(), "status", q.status);
    h5::attribute(g.id(), "message", q.message);
    h5::attribute(g.id(), "peak_load", q.peak_load);
    h5::attribute(g.id(), "displacement_at_peak", q.displacement_at_peak);
    h5::attribute(g.id(), "first_matrix_failure_load", q.first_matrix_failure_load);
    h5::attribute(g.id(), "first_interface_onset_load", q.first_interface_onset_load);
    h5::attribute(g.id(), "first_interface_break_load", q.first_interface_break_load);
    h5::attribute(g.id(), "first_mechanism", q.first_mechanism);
    h5::attribute(g.id(), "main_dissipation", q.main_dissipation);
    h5::attribute(g.id(), "failed_disks", q.failed_disks);
    h5::attribute(g.id(), "broken_matrix_bonds", q.broken_matrix_bonds);
    h5::attribute(g.id(), "broken_interface_bonds", q.broken_interface_bonds);
    h5::attribute(g.id(), "broken_fibre_bonds", q.broken_fibre_bonds);
    h5::attribute(g.id(), "fracture_energy", q.fracture_energy);
    h5::attribute(g.id(), "interface_energy", q.interface_energy);
    h5::attribute(g.id(), "debonded_fraction_at_peak", q.debonded_fraction_at_peak);
    h5::attribute(g.id(), "energy_balance_error", q.energy_balance_error);
    h5::attribute(g.id(), "steps", q.steps);
    h5::attribute(g.id(), "time_step", r.time_step);
}

} // namespace

void write_fracture_file(const std::filesystem::path& path, const std::string& resolved_toml,
                         const FractureResult& result) {
    const Particles& p = result.final_state.particles;
    const std::vector<Frame> frames{
        reference_frame(p), current_frame(p, result.final_state.step, result.final_state.time)};
    const ParticleStresses& s = result.stresses;
    std::vector<double> h(s.xx.size()), positive(s.xx.size()), failed(p.size());
    for (std::size_t k = 0; k < s.xx.size(); ++k) {
        h[k] = hydrostatic(s.xx[k], s.yy[k]);
        positive[k] = positive_part(h[k]);
        failed[k] = result.failed[k];
    }
    const std::vector<ParticleScalar> fields{{layout::stress_hydrostatic, h},
                                             {layout::stress_hydrostatic_positive, positive},
                                             {layout::failed, failed}};
    write_atomically(
        path,
        [&](hid_t file) {
            write_header(file, layout::run_schema, resolved_toml);
            write_curve(file, result);
            write_events(file, result);
            write_report(file, result);
            write_particles(file, p, frames, result.width, result.height, fields);
            write_bonds(file, result.final_state.bonds);
            const Handle bonds(H5Gopen2(file, layout::bonds, H5P_DEFAULT), H5Gclose, "open bonds");
            h5::write(bonds.id(), layout::bond_damage, result.final_state.bonds.damage,
                      {result.final_state.bonds.size()});
        },
        [&] { write_xdmf(xdmf_path(path), path.filename().string(), frames, p.size(), fields); });
}

} // namespace cdem::io
