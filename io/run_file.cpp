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
        h5::attribute(set.id(), "unit", std::string(unit));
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
    h5::attribute(s.id(), "time_step", r.time_step);
    h5::attribute(s.id(), "width", r.width);
    h5::attribute(s.id(), "height", r.height);
    h5::attribute(s.id(), "disks", r.disks);
    h5::attribute(s.id(), "bonds", r.bonds);
}

// Particle stresses of the final frame (MODEL.md §6), as per-disk datasets ParaView shows.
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
            {layout::stress_hydrostatic_positive, positive}};
}

void write_mesoscale(hid_t file, const GridStress& g) {
    const Handle group = h5::create_group(file, layout::mesoscale_grid);
    h5::attribute(group.id(), "x0", g.x0);
    h5::attribute(group.id(), "y0", g.y0);
    h5::attribute(group.id(), "cell", g.cell);
    const std::vector<hsize_t> shape{static_cast<hsize_t>(g.ny), static_cast<hsize_t>(g.nx)};
    std::vector<double> h(g.xx.size());
    for (std::size_t c = 0; c < h.size(); ++c)
        h[c] = hydrostatic(g.xx[c], g.yy[c]);
    h5::write(group.id(), "xx", g.xx, shape);
    h5::write(group.id(), "xy", g.xy, shape);
    h5::write(group.id(), "yy", g.yy, shape);
    h5::write(group.id(), "hydrostatic", h, shape);
    h5::write(group.id(), "area", g.area, shape);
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
            write_bonds(file, result.final_state.bonds);
            write_mesoscale(file, result.mesoscale);
        },
        [&] {
            write_xdmf(xdmf_path(path), path.filename().string(), frames, p.size(),
                       stress_fields(result));
        });
}

} // namespace cdem::io
