#include "calibration_file.hpp"

#include "h5.hpp"
#include "layout.hpp"
#include "particles_h5.hpp"

namespace cdem::io {

namespace {

void write_curves(hid_t file, const char* group_name, const CalibrationCurves& c,
                  std::size_t packings) {
    const h5::Handle group = h5::create_group(file, group_name);
    const auto points = static_cast<hsize_t>(c.radius_ratio.size());
    const std::vector<hsize_t> shape{points, static_cast<hsize_t>(packings)};
    h5::write(group.id(), layout::curve_radius_ratio, c.radius_ratio, {points});
    h5::write(group.id(), layout::curve_modulus_ratio, c.modulus_ratio, shape);
    h5::write(group.id(), layout::curve_poisson_ratio, c.poisson_ratio, shape);
    h5::write(group.id(), layout::curve_modulus_ratio_affine, c.modulus_ratio_affine, shape);
    h5::write(group.id(), layout::curve_poisson_ratio_affine, c.poisson_ratio_affine, shape);
    h5::write(group.id(), layout::curve_unbalanced, c.unbalanced_force_ratio, shape);
}

void write_packings(hid_t file, const std::vector<CalibratedPacking>& packings) {
    const h5::Handle group = h5::create_group(file, layout::calibration_packings);
    const hsize_t n = packings.size();
    std::vector<std::int64_t> seed, disks, bonds;
    auto column = [&](const char* name, auto field) {
        std::vector<double> v;
        for (const auto& p : packings)
            v.push_back(field(p.quality));
        h5::write(group.id(), name, v, {n});
    };
    for (const auto& p : packings) {
        seed.push_back(p.seed);
        disks.push_back(p.quality.disks);
        bonds.push_back(p.quality.bonds);
    }
    h5::write(group.id(), "seed", seed, {n});
    h5::write(group.id(), "disks", disks, {n});
    h5::write(group.id(), "bonds", bonds, {n});
    column("compacity", [](const SpecimenQuality& q) { return q.compacity; });
    column("coordination", [](const SpecimenQuality& q) { return q.coordination_mean; });
    column("radius_mean", [](const SpecimenQuality& q) { return q.radius_mean; });
    column("radius_cov", [](const SpecimenQuality& q) { return q.radius_cov; });
    column("fabric_anisotropy", [](const SpecimenQuality& q) { return q.fabric_anisotropy; });
    column("gap_tolerance", [](const SpecimenQuality& q) { return q.gap_tolerance; });
}

void write_result(hid_t file, const CalibrationResult& r) {
    const h5::Handle group = h5::create_group(file, layout::calibration_result);
    const hid_t g = group.id();
    h5::attribute(g, "ok", std::int64_t{r.ok ? 1 : 0});
    h5::attribute(g, "failure", r.failure);
    h5::attribute(g, "beam_radius_ratio", r.radius_ratio);
    h5::attribute(g, "beam_modulus", r.beam_modulus);
    h5::attribute(g, "strength", r.strength);
    auto stat = [&](const std::string& name, const Statistic& s) {
        h5::attribute(g, name + "_mean", s.mean);
        h5::attribute(g, name + "_std", s.std);
    };
    stat("youngs_modulus", r.youngs_modulus);
    stat("poisson_ratio", r.poisson_ratio);
    stat("youngs_modulus_affine", r.youngs_modulus_affine);
    stat("poisson_ratio_affine", r.poisson_ratio_affine);
    stat("tensile_strength", r.tensile_strength);
    h5::write(g, "strength_factor", r.strength_factor, {r.strength_factor.size()});
}

} // namespace

void write_calibration_file(const std::filesystem::path& path, const std::string& resolved_toml,
                            const CalibrationResult& result) {
    write_atomically(
        path,
        [&](hid_t file) {
            write_header(file, layout::calibration_schema, resolved_toml);
            const std::size_t K = result.packings.size();
            write_curves(file, layout::calibration_sweep, result.sweep, K);
            write_curves(file, layout::calibration_refinement, result.refinement, K);
            write_packings(file, result.packings);
            write_result(file, result);
        },
        [] {});
}

} // namespace cdem::io
