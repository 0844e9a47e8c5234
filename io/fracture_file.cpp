#include "fracture_file.hpp"

#include "h5.hpp"
#include "layout.hpp"
#include "particles_h5.hpp"

#include "core/report_fields.hpp"

#include <sstream>
#include <string>
#include <utility>
#include <variant>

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
    h5::write(g.id(), "support_load", column(r.curve, &FractureSample::support_load), {n});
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
    for (const ReportField& f : report_fields())
        std::visit([&](auto member) { h5::attribute(g.id(), f.name, r.report.*member); }, f.member);
    h5::attribute(g.id(), "time_step", r.time_step);
}

// /cracks: one row per crack (largest first), the main crack's polyline, per-disk and per-bond
// crack ids and failure steps.
void write_cracks(hid_t file, const FractureResult& r) {
    const Handle g = h5::create_group(file, layout::cracks);
    const auto& cracks = r.cracks.cracks;
    const hsize_t n = cracks.size();
    std::vector<std::int64_t> disks, bonds, steps;
    std::vector<std::int32_t> inclusion;
    for (const Crack& c : cracks) {
        disks.push_back(static_cast<std::int64_t>(c.disks.size()));
        bonds.push_back(static_cast<std::int64_t>(c.bonds.size()));
        steps.push_back(c.initiation_step);
        inclusion.push_back(c.initiation_inclusion);
    }
    h5::write(g.id(), layout::crack_disks, disks, {n});
    h5::write(g.id(), layout::crack_bonds, bonds, {n});
    h5::write(g.id(), layout::crack_length, column(cracks, &Crack::length), {n});
    h5::write(g.id(), layout::crack_end_to_end, column(cracks, &Crack::end_to_end), {n});
    h5::write(g.id(), layout::crack_tortuosity, column(cracks, &Crack::tortuosity), {n});
    h5::write(g.id(), layout::crack_mean_angle, column(cracks, &Crack::mean_angle), {n});
    h5::write(g.id(), layout::crack_orientation, column(cracks, &Crack::orientation), {n});
    h5::write(g.id(), layout::crack_initiation_step, steps, {n});
    h5::write(g.id(), layout::crack_initiation_x, column(cracks, &Crack::initiation_x), {n});
    h5::write(g.id(), layout::crack_initiation_y, column(cracks, &Crack::initiation_y), {n});
    h5::write(g.id(), layout::crack_initiation_inclusion, inclusion, {n});
    h5::write(g.id(), layout::crack_initiation_angle, column(cracks, &Crack::initiation_angle),
              {n});
    h5::write(g.id(), layout::crack_initiation_distance,
              column(cracks, &Crack::initiation_distance), {n});
    h5::write(g.id(), layout::crack_initiation_polar_angle,
              column(cracks, &Crack::initiation_polar_angle), {n});
    std::vector<double> path;
    if (!cracks.empty())
        for (std::size_t k = 0; k < cracks.front().path_x.size(); ++k)
            path.insert(path.end(), {cracks.front().path_x[k], cracks.front().path_y[k]});
    h5::write(g.id(), layout::crack_main_path, path, {path.size() / 2, 2});
    h5::write(g.id(), layout::crack_disk_group, r.cracks.disk_group, {r.cracks.disk_group.size()});
    h5::write(g.id(), layout::crack_bond_group, r.cracks.bond_group, {r.cracks.bond_group.size()});
    h5::write(g.id(), layout::crack_disk_failed_at, r.failure_steps.disk_failed_at,
              {r.failure_steps.disk_failed_at.size()});
    h5::write(g.id(), layout::crack_bond_broken_at, r.failure_steps.bond_broken_at,
              {r.failure_steps.bond_broken_at.size()});
    std::vector<double> inclusions;
    for (const Circle& c : r.failure_steps.inclusions)
        inclusions.insert(inclusions.end(), {c.x, c.y, c.radius});
    h5::write(g.id(), layout::crack_inclusions, inclusions, {inclusions.size() / 3, 3});
    h5::write(g.id(), layout::crack_load_axis,
              std::vector<double>{r.failure_steps.load_axis_x, r.failure_steps.load_axis_y}, {2});
}

// /frames: the frames' names, steps, times, loads, and the bonds' state and damage per frame.
void write_frames(hid_t file, const FractureResult& r, const std::vector<Frame>& frames) {
    const Handle g = h5::create_group(file, layout::frames);
    std::vector<std::string> names{"reference"};
    std::vector<std::int64_t> steps{0};
    std::vector<double> times{0.0}, loads{0.0}, displacements{0.0};
    const std::size_t bonds = r.final_state.bonds.size();
    std::vector<std::int32_t> state(bonds, 0);
    std::vector<double> damage(bonds, 0.0);
    for (const FractureSnapshot& snap : r.snapshots) {
        names.push_back(snap.name);
        steps.push_back(snap.step);
        times.push_back(snap.time);
        loads.push_back(snap.load);
        displacements.push_back(snap.displacement);
        for (const BondState b : snap.bond_state)
            state.push_back(static_cast<std::int32_t>(b));
        damage.insert(damage.end(), snap.bond_damage.begin(), snap.bond_damage.end());
    }
    const hsize_t count = frames.size();
    h5::attribute(g.id(), layout::frame_names, names);
    h5::write(g.id(), layout::frame_step, steps, {count});
    h5::write(g.id(), layout::frame_time, times, {count});
    h5::write(g.id(), layout::frame_load, loads, {count});
    h5::write(g.id(), layout::frame_displacement, displacements, {count});
    h5::write(g.id(), layout::frame_bond_state, state, {count, bonds});
    h5::write(g.id(), layout::frame_bond_damage, damage, {count, bonds});
}

// /mesoscale/grid: the nodes, and σ_h, ⟨σ_h⟩₊ per frame (zero in the reference).
void write_grid_frames(hid_t file, const FractureResult& r) {
    const GridStress& g = r.snapshots.back().grid;
    const auto nx = static_cast<hsize_t>(g.nx), ny = static_cast<hsize_t>(g.ny);
    const Handle group = h5::create_group(file, layout::mesoscale_grid);
    h5::attribute(group.id(), layout::grid_x0, g.x0);
    h5::attribute(group.id(), layout::grid_y0, g.y0);
    h5::attribute(group.id(), layout::grid_cell, g.cell);
    h5::write(group.id(), layout::grid_x_nodes, grid_nodes(g.x0, g.cell, g.nx, r.width), {nx + 1});
    h5::write(group.id(), layout::grid_y_nodes, grid_nodes(g.y0, g.cell, g.ny, r.height), {ny + 1});
    h5::write(group.id(), layout::cell_area, g.area, {ny, nx});
    std::vector<double> h(nx * ny, 0.0), positive(nx * ny, 0.0);
    for (const FractureSnapshot& snap : r.snapshots)
        for (std::size_t c = 0; c < nx * ny; ++c) {
            const double v = hydrostatic(snap.grid.xx[c], snap.grid.yy[c]);
            h.push_back(v);
            positive.push_back(positive_part(v));
        }
    const hsize_t count = r.snapshots.size() + 1;
    h5::write(group.id(), layout::cell_hydrostatic, h, {count, ny, nx});
    h5::write(group.id(), layout::cell_hydrostatic_positive, positive, {count, ny, nx});
    for (const char* name : {layout::cell_hydrostatic, layout::cell_hydrostatic_positive}) {
        const Handle d(H5Dopen2(group.id(), name, H5P_DEFAULT), H5Dclose, "open cell field");
        h5::attribute(d.id(), layout::unit, std::string("Pa"));
    }
}

// XDMF: the bonds as two-node polylines on each frame's particle positions, with their state.
std::string bond_collection(const std::string& h5_name, const std::vector<Frame>& frames,
                            std::size_t particles, std::size_t bonds) {
    std::ostringstream s;
    s << "<Grid Name=\"bonds\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    const std::string pairs = std::string(layout::bonds) + '/' + layout::bond_pairs;
    const std::string state = std::string(layout::frames) + '/' + layout::frame_bond_state;
    const std::string damage = std::string(layout::frames) + '/' + layout::frame_bond_damage;
    const std::string position = std::string(layout::particles) + '/' + layout::position + "/value";
    for (std::size_t f = 0; f < frames.size(); ++f) {
        s << "<Grid Name=\"bonds" << f << "\" GridType=\"Uniform\">\n<Time Value=\""
          << frames[f].time << "\"/>\n<Topology TopologyType=\"Polyline\" NodesPerElement=\"2\" "
          << "NumberOfElements=\"" << bonds << "\">\n<DataItem Format=\"HDF\" NumberType=\"Int\" "
          << "Precision=\"4\" Dimensions=\"" << bonds << " 2\">" << h5_name << ':' << pairs
          << "</DataItem>\n</Topology>\n<Geometry GeometryType=\"XY\">\n"
          << xdmf_hyperslab(h5_name, position, f, frames.size(), {particles, 2})
          << "</Geometry>\n<Attribute Name=\"state\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
          << xdmf_hyperslab(h5_name, state, f, frames.size(), {bonds}, "Int", 4)
          << "</Attribute>\n<Attribute Name=\"damage\" AttributeType=\"Scalar\" "
          << "Center=\"Cell\">\n"
          << xdmf_hyperslab(h5_name, damage, f, frames.size(), {bonds})
          << "</Attribute>\n</Grid>\n";
    }
    s << "</Grid>\n";
    return s.str();
}

// XDMF: the Love–Weber grid per frame, cell-centred σ_h and ⟨σ_h⟩₊ named as the particle fields.
std::string grid_collection(const std::string& h5_name, const std::vector<Frame>& frames,
                            std::size_t nx, std::size_t ny) {
    std::ostringstream s;
    s << "<Grid Name=\"mesoscale_grid\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    const std::string grid = layout::mesoscale_grid;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        s << "<Grid Name=\"grid" << f << "\" GridType=\"Uniform\">\n<Time Value=\""
          << frames[f].time << "\"/>\n<Topology TopologyType=\"2DRectMesh\" Dimensions=\"" << ny + 1
          << ' ' << nx + 1 << "\"/>\n<Geometry GeometryType=\"VXVY\">\n"
          << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << nx + 1
          << "\">" << h5_name << ':' << grid << '/' << layout::grid_x_nodes
          << "</DataItem>\n<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" "
          << "Dimensions=\"" << ny + 1 << "\">" << h5_name << ':' << grid << '/'
          << layout::grid_y_nodes << "</DataItem>\n</Geometry>\n";
        for (const auto& [shown, dataset] :
             {std::pair{layout::stress_hydrostatic, layout::cell_hydrostatic},
              std::pair{layout::stress_hydrostatic_positive, layout::cell_hydrostatic_positive}})
            s << "<Attribute Name=\"" << shown << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
              << xdmf_hyperslab(h5_name, grid + '/' + dataset, f, frames.size(), {ny, nx})
              << "</Attribute>\n";
        s << "</Grid>\n";
    }
    s << "</Grid>\n";
    return s.str();
}

} // namespace

void write_fracture_file(const std::filesystem::path& path, const std::string& resolved_toml,
                         const FractureResult& result, const std::function<void(hid_t)>& stamp) {
    const Particles& p = result.final_state.particles;
    const std::size_t n = p.size(), bonds = result.final_state.bonds.size();
    // Frame 0, the reference, then one frame per snapshot.
    std::vector<Frame> frames{reference_frame(p)};
    const auto zeros = std::vector<double>(n, 0.0);
    frames.front().scalars = {{layout::stress_hydrostatic, zeros},
                              {layout::stress_hydrostatic_positive, zeros},
                              {layout::failed, zeros}};
    for (const FractureSnapshot& snap : result.snapshots) {
        Frame f = current_frame(snap.particles, snap.step, snap.time);
        std::vector<double> h(n), positive(n), failed(n);
        for (std::size_t k = 0; k < n; ++k) {
            h[k] = hydrostatic(snap.stresses.xx[k], snap.stresses.yy[k]);
            positive[k] = positive_part(h[k]);
            failed[k] = snap.failed[k];
        }
        f.scalars = {{layout::stress_hydrostatic, std::move(h)},
                     {layout::stress_hydrostatic_positive, std::move(positive)},
                     {layout::failed, std::move(failed)}};
        frames.push_back(std::move(f));
    }
    const GridStress& grid = result.snapshots.back().grid;
    const auto nx = static_cast<std::size_t>(grid.nx), ny = static_cast<std::size_t>(grid.ny);
    const std::string h5_name = path.filename().string();
    write_atomically(
        path,
        [&](hid_t file) {
            write_header(file, layout::run_schema, resolved_toml);
            write_curve(file, result);
            write_events(file, result);
            write_report(file, result);
            write_particles(file, p, frames, result.width, result.height, {});
            write_bonds(file, result.final_state.bonds);
            const Handle bond_group(H5Gopen2(file, layout::bonds, H5P_DEFAULT), H5Gclose,
                                    "open bonds");
            h5::write(bond_group.id(), layout::bond_damage, result.final_state.bonds.damage,
                      {bonds});
            write_frames(file, result, frames);
            write_cracks(file, result);
            write_grid_frames(file, result);
            if (stamp)
                stamp(file);
        },
        [&] {
            write_xdmf(xdmf_path(path), h5_name, frames, n, {},
                       {bond_collection(h5_name, frames, n, bonds),
                        grid_collection(h5_name, frames, nx, ny)});
        });
}

} // namespace cdem::io
