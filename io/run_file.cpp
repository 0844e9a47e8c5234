#include "run_file.hpp"

#include "h5.hpp"
#include "layout.hpp"
#include "particles_h5.hpp"

namespace cdem::io {

namespace {

using h5::Handle;

void write_curve(hid_t file, const TensionResult& r) {
    const Handle curve = h5::create_group(file, layout::curve);
    const hsize_t n = r.curve.size();
    std::vector<std::int64_t> steps;
    for (const auto& c : r.curve)
        steps.push_back(c.step);
    h5::write(curve.id(), "step", steps, {n});
    auto column = [&](const char* name, double CurveSample::*field, const char* unit) {
        std::vector<double> v;
        for (const auto& c : r.curve)
            v.push_back(c.*field);
        h5::write(curve.id(), name, v, {n});
        const Handle set(H5Dopen2(curve.id(), name, H5P_DEFAULT), H5Dclose,
                         std::string("open ") + name);
        h5::attribute(set.id(), layout::unit, std::string(unit));
    };
    column("time", &CurveSample::time, "s");
    column("strain", &CurveSample::strain, "1");
    column("stress", &CurveSample::stress, "Pa");
    column("reaction_left", &CurveSample::reaction_left, "N");
    column("reaction_right", &CurveSample::reaction_right, "N");
    column("lateral_strain", &CurveSample::lateral_strain, "1");
    column("kinetic_energy", &CurveSample::kinetic_energy, "J");
    column("strain_energy", &CurveSample::strain_energy, "J");
}

void write_summary(hid_t file, const TensionResult& r) {
    const Handle s = h5::create_group(file, layout::summary);
    h5::attribute(s.id(), "youngs_modulus", r.youngs_modulus);
    h5::attribute(s.id(), "poisson_ratio", r.poisson_ratio);
    h5::attribute(s.id(), "reaction_mismatch", r.reaction_mismatch);
    h5::attribute(s.id(), "kinetic_to_strain", r.kinetic_to_strain);
    h5::attribute(s.id(), "volume_average_ratio", r.volume_average_ratio);
    h5::attribute(s.id(), "unbalanced_force_ratio", r.unbalanced_force_ratio);
    h5::attribute(s.id(), "relaxed", std::int64_t{r.relaxed ? 1 : 0});
    h5::attribute(s.id(), "steps", r.final_state.step);
    h5::attribute(s.id(), "static_iterations", r.static_iterations);
    // the loading schedule in elastic units (MODEL.md §4)
    h5::attribute(s.id(), "loading_steps", r.schedule.loading_steps);
    h5::attribute(s.id(), "transit_time", r.schedule.transit_time);
    h5::attribute(s.id(), "wave_speed", r.schedule.wave_speed);
    h5::attribute(s.id(), "youngs_estimate", r.schedule.youngs_estimate);
    h5::attribute(s.id(), "time_step", r.time_step);
    h5::attribute(s.id(), "width", r.width);
    h5::attribute(s.id(), "height", r.height);
    h5::attribute(s.id(), "disks", r.disks);
    h5::attribute(s.id(), "bonds", r.bonds);
}

// Particle stresses of the final frame (MODEL.md §6) and their volumes, as per-disk datasets
// ParaView shows.
std::vector<ParticleScalar> stress_fields(const TensionResult& r) {
    const ParticleStresses& s = r.stresses;
    std::vector<double> h(s.xx.size()), positive(s.xx.size());
    for (std::size_t k = 0; k < s.xx.size(); ++k) {
        h[k] = hydrostatic(s.xx[k], s.yy[k]);
        positive[k] = positive_part(h[k]);
    }
    return {{layout::stress_xx, s.xx},
            {layout::stress_xy, s.xy},
            {layout::stress_yy, s.yy},
            {layout::stress_hydrostatic, h},
            {layout::stress_hydrostatic_positive, positive},
            {layout::volume, s.volume}};
}

void set_unit(hid_t group, const char* dataset, const char* unit) {
    const Handle set(H5Dopen2(group, dataset, H5P_DEFAULT), H5Dclose,
                     std::string("open ") + dataset);
    h5::attribute(set.id(), layout::unit, std::string(unit));
}

void particle_units(hid_t file) {
    const Handle group(H5Gopen2(file, layout::particles, H5P_DEFAULT), H5Gclose,
                       std::string("open ") + layout::particles);
    for (const char* name : {layout::stress_xx, layout::stress_xy, layout::stress_yy,
                             layout::stress_hydrostatic, layout::stress_hydrostatic_positive})
        set_unit(group.id(), name, "Pa");
    set_unit(group.id(), layout::volume, "m^3");
}

// xx, xy, yy, σ_h, ⟨σ_h⟩₊ and area of a tessellation's cells, in `shape`, with their units.
void write_cell_fields(hid_t group, const std::vector<hsize_t>& shape,
                       const std::vector<double>& area, const std::vector<double>& xx,
                       const std::vector<double>& xy, const std::vector<double>& yy) {
    std::vector<double> h(xx.size()), positive(xx.size());
    for (std::size_t c = 0; c < h.size(); ++c) {
        h[c] = hydrostatic(xx[c], yy[c]);
        positive[c] = positive_part(h[c]);
    }
    const std::pair<const char*, const std::vector<double>*> stresses[] = {
        {layout::cell_xx, &xx},
        {layout::cell_xy, &xy},
        {layout::cell_yy, &yy},
        {layout::cell_hydrostatic, &h},
        {layout::cell_hydrostatic_positive, &positive}};
    for (const auto& [name, values] : stresses) {
        h5::write(group, name, *values, shape);
        set_unit(group, name, "Pa");
    }
    h5::write(group, layout::cell_area, area, shape);
    set_unit(group, layout::cell_area, "m^2");
}

void write_mesoscale(hid_t file, const TensionResult& r) {
    {
        const GridStress& g = r.mesoscale;
        const Handle group = h5::create_group(file, layout::mesoscale_grid);
        h5::attribute(group.id(), layout::grid_x0, g.x0);
        h5::attribute(group.id(), layout::grid_y0, g.y0);
        h5::attribute(group.id(), layout::grid_cell, g.cell);
        write_cell_fields(group.id(), {static_cast<hsize_t>(g.ny), static_cast<hsize_t>(g.nx)},
                          g.area, g.xx, g.xy, g.yy);
        const auto nx = static_cast<hsize_t>(g.nx), ny = static_cast<hsize_t>(g.ny);
        h5::write(group.id(), layout::grid_x_nodes, grid_nodes(g.x0, g.cell, g.nx, r.width),
                  {nx + 1});
        h5::write(group.id(), layout::grid_y_nodes, grid_nodes(g.y0, g.cell, g.ny, r.height),
                  {ny + 1});
        set_unit(group.id(), layout::grid_x_nodes, "m");
        set_unit(group.id(), layout::grid_y_nodes, "m");
    }
    const VoronoiStress& v = r.mesoscale_voronoi;
    const Handle group = h5::create_group(file, layout::mesoscale_voronoi);
    const auto cells = static_cast<hsize_t>(v.seeds.size());
    write_cell_fields(group.id(), {cells}, v.cells.area, v.xx, v.xy, v.yy);
    std::vector<double> seeds, vertices;
    for (const Point2& s : v.seeds)
        seeds.insert(seeds.end(), {s.x, s.y});
    for (const Point2& s : v.cells.vertices)
        vertices.insert(vertices.end(), {s.x, s.y});
    h5::write(group.id(), layout::voronoi_seeds, seeds, {cells, 2});
    set_unit(group.id(), layout::voronoi_seeds, "m");
    h5::write(group.id(), layout::voronoi_vertices, vertices,
              {static_cast<hsize_t>(v.cells.vertices.size()), 2});
    set_unit(group.id(), layout::voronoi_vertices, "m");
    h5::write(group.id(), layout::voronoi_offsets, v.cells.offsets, {cells + 1});
    const auto connectivity = xdmf_polygon_connectivity(v.cells.offsets);
    h5::write(group.id(), layout::voronoi_connectivity, connectivity,
              {static_cast<hsize_t>(connectivity.size())});
}

// The XDMF grids of both tessellations, with cell-centred σ_h and ⟨σ_h⟩₊ (and the rest).
std::vector<std::string> mesoscale_grids(const std::string& h5_name, const TensionResult& r) {
    // Named as the particle fields, so that one name colours both scales.
    auto fields = [](const std::string& group) {
        const std::pair<const char*, const char*> names[] = {
            {layout::stress_hydrostatic, layout::cell_hydrostatic},
            {layout::stress_hydrostatic_positive, layout::cell_hydrostatic_positive},
            {layout::stress_xx, layout::cell_xx},
            {layout::stress_xy, layout::cell_xy},
            {layout::stress_yy, layout::cell_yy},
            {layout::cell_area, layout::cell_area}};
        std::vector<XdmfCellField> f;
        for (const auto& [shown, dataset] : names)
            f.push_back({shown, group + '/' + dataset});
        return f;
    };
    const std::string grid = layout::mesoscale_grid, voronoi = layout::mesoscale_voronoi;
    const GridStress& g = r.mesoscale;
    const VoronoiStress& v = r.mesoscale_voronoi;
    std::size_t connectivity = 0;
    for (std::size_t c = 0; c + 1 < v.cells.offsets.size(); ++c)
        connectivity += 2 + static_cast<std::size_t>(v.cells.offsets[c + 1] - v.cells.offsets[c]);
    return {xdmf_rectilinear_grid(h5_name, "mesoscale_grid", grid + '/' + layout::grid_x_nodes,
                                  static_cast<std::size_t>(g.nx), grid + '/' + layout::grid_y_nodes,
                                  static_cast<std::size_t>(g.ny), fields(grid)),
            xdmf_polygon_grid(h5_name, "mesoscale_voronoi",
                              voronoi + '/' + layout::voronoi_vertices, v.cells.vertices.size(),
                              voronoi + '/' + layout::voronoi_connectivity, connectivity,
                              v.seeds.size(), fields(voronoi))};
}

} // namespace

void write_run_file(const std::filesystem::path& path, const std::string& resolved_toml,
                    const TensionResult& result) {
    const Particles& p = result.final_state.particles;
    const std::vector<Frame> frames{
        reference_frame(p), current_frame(p, result.final_state.step, result.final_state.time)};
    write_atomically(
        path,
        [&](hid_t file) {
            write_header(file, layout::run_schema, resolved_toml);
            write_curve(file, result);
            write_summary(file, result);
            write_particles(file, p, frames, result.width, result.height, stress_fields(result));
            particle_units(file);
            write_bonds(file, result.final_state.bonds);
            write_mesoscale(file, result);
        },
        [&] {
            const std::string h5_name = path.filename().string();
            write_xdmf(xdmf_path(path), h5_name, frames, p.size(), stress_fields(result),
                       mesoscale_grids(h5_name, result));
        });
}

} // namespace cdem::io
