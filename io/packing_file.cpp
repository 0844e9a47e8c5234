#include "packing_file.hpp"

#include <cmath>

#include "h5.hpp"
#include "layout.hpp"
#include "particles_h5.hpp"

namespace cdem::io {

namespace {

using h5::Handle;

std::vector<double> coordination_of(const Specimen& s) {
    std::vector<double> z(s.particles.size(), 0.0);
    for (std::size_t k = 0; k < s.bonds.size(); ++k)
        z[s.bonds.i[k]] += 1.0, z[s.bonds.j[k]] += 1.0;
    return z;
}

void write_quality(hid_t file, const SpecimenQuality& q, const Specimen& s) {
    const Handle g = h5::create_group(file, layout::quality);
    h5::attribute(g.id(), "n_particles", q.disks);
    h5::attribute(g.id(), "n_bonds", q.bonds);
    h5::attribute(g.id(), "compacity", q.compacity);
    h5::attribute(g.id(), "coordination_mean", q.coordination_mean);
    h5::attribute(g.id(), "radius_mean", q.radius_mean);
    h5::attribute(g.id(), "radius_cov", q.radius_cov);
    h5::attribute(g.id(), "fabric_xx", q.fabric_xx);
    h5::attribute(g.id(), "fabric_xy", q.fabric_xy);
    h5::attribute(g.id(), "fabric_yy", q.fabric_yy);
    h5::attribute(g.id(), "fabric_anisotropy", q.fabric_anisotropy);
    h5::attribute(g.id(), "n_rattlers", q.rattlers);
    h5::attribute(g.id(), "rattler_bonds", s.bonding.rattler_bonds);
    h5::attribute(g.id(), "removed_disks", s.bonding.removed);
    h5::attribute(g.id(), "max_overlap", q.max_overlap);
    h5::attribute(g.id(), "gap_tolerance", q.gap_tolerance);
    h5::attribute(g.id(), "fibre_fraction", q.fibre_fraction_disks);
    h5::attribute(g.id(), "fibre_fraction_circles", q.fibre_fraction_circles);
    h5::attribute(g.id(), "n_fibres", q.n_fibres);
    h5::attribute(g.id(), "min_fibre_gap", q.min_fibre_gap);
    h5::attribute(g.id(), "collisions", s.packing.collisions);
    h5::attribute(g.id(), "events", s.packing.events);
    h5::attribute(g.id(), "jammed", std::int64_t{s.packing.jammed ? 1 : 0});
    h5::attribute(g.id(), "final_scale", s.packing.final_scale);
    std::vector<std::int64_t> histogram = q.coordination_histogram;
    h5::write(g.id(), "coordination_histogram", histogram, {histogram.size()});
}

void write_fibres(hid_t file, const Specimen& s) {
    const Handle g = h5::create_group(file, layout::fibres);
    std::vector<double> circles;
    for (const auto& c : s.fibres.fibres)
        circles.insert(circles.end(), {c.x, c.y, c.radius});
    h5::write(g.id(), "circles", circles, {s.fibres.fibres.size(), 3});
    std::vector<double> holes;
    for (const auto& c : s.holes)
        holes.insert(holes.end(), {c.x, c.y, c.radius});
    h5::write(g.id(), "holes", holes, {s.holes.size(), 3});
}

} // namespace

void write_packing_file(const std::filesystem::path& path, const std::string& resolved_toml,
                        const Specimen& specimen, const SpecimenQuality& quality,
                        std::int64_t packing_seed, std::int64_t fibre_seed) {
    const Particles& p = specimen.particles;
    const std::vector<Frame> frames{current_frame(p, 0, 0.0)};
    const std::vector<ParticleScalar> extra{{layout::coordination, coordination_of(specimen)}};
    write_atomically(
        path,
        [&](hid_t file) {
            write_header(file, layout::packing_schema, resolved_toml);
            h5::attribute(file, "seed", packing_seed);
            h5::attribute(file, "fibre_seed", fibre_seed);
            write_particles(file, p, frames, specimen.box.width(), specimen.box.height(), extra);
            write_bonds(file, specimen.bonds);
            write_quality(file, quality, specimen);
            write_fibres(file, specimen);
        },
        [&] { write_xdmf(xdmf_path(path), path.filename().string(), frames, p.size(), extra); });
}

namespace {

// Reads a dataset of doubles or ints into doubles, checking its element count.
std::vector<double> read_checked(const std::string& file, hid_t parent, const std::string& name,
                                 std::size_t expected) {
    std::vector<double> v;
    if (H5Lexists(parent, name.c_str(), H5P_DEFAULT) <= 0)
        throw FileError(file + ": missing dataset " + name + " (is this a cdem packing file?)");
    try {
        v = h5::read_doubles(parent, name);
    } catch (const h5::H5Error&) {
        throw FileError(file + ": dataset " + name +
                        " cannot be read: checksum or structure damaged (corrupted file?)");
    }
    if (expected && v.size() != expected)
        throw FileError(file + ": dataset " + name + " has " + std::to_string(v.size()) +
                        " values, expected " + std::to_string(expected));
    return v;
}

} // namespace

LoadedPacking read_packing_file(const std::filesystem::path& path, double density,
                                double thickness) {
    const std::string name = path.string();
    if (!std::filesystem::exists(path))
        throw FileError(name + ": no such file");
    if (H5Fis_hdf5(name.c_str()) <= 0)
        throw FileError(name + ": not an HDF5 file");
    Handle file;
    try {
        file = h5::open_file_read(name);
    } catch (const h5::H5Error& e) {
        throw FileError(name + ": cannot be opened as HDF5 (truncated or corrupted?)");
    }
    std::string schema;
    std::int64_t version = 0;
    try {
        schema = h5::read_string_attribute(file.id(), layout::schema_attribute);
        version = h5::read_int_attribute(file.id(), layout::schema_version_attribute);
    } catch (const h5::H5Error&) {
        throw FileError(name + ": no cdem schema attributes; not a file written by cdem");
    }
    if (schema != layout::packing_schema)
        throw FileError(name + ": schema '" + schema + "', expected '" + layout::packing_schema +
                        "' (a file written by `cdem pack`)");
    if (version != layout::schema_version)
        throw FileError(name + ": schema version " + std::to_string(version) +
                        ", this cdem reads " + std::to_string(layout::schema_version));

    const std::string particles = layout::particles;
    const auto radius = read_checked(name, file.id(), particles + "/" + layout::radius, 0);
    const std::size_t n = radius.size();
    const auto position =
        read_checked(name, file.id(), particles + "/" + layout::position + "/value", 2 * n);
    const auto species = read_checked(name, file.id(), particles + "/" + layout::species, n);
    const auto edges =
        read_checked(name, file.id(), std::string(layout::particles_box) + "/edges", 2);
    const std::string bonds = layout::bonds;
    const auto pairs = read_checked(name, file.id(), bonds + "/" + layout::bond_pairs, 0);
    if (pairs.size() % 2)
        throw FileError(name + ": " + bonds + "/pairs is not [bonds, 2]");

    LoadedPacking out;
    out.width = edges[0];
    out.height = edges[1];
    for (std::size_t k = 0; k < n; ++k) {
        if (!(radius[k] > 0.0) || !std::isfinite(position[2 * k]) ||
            !std::isfinite(position[2 * k + 1]))
            throw FileError(name + ": disk " + std::to_string(k) +
                            " has a non-positive radius or a "
                            "non-finite position");
        out.particles.add(position[2 * k], position[2 * k + 1], radius[k], density, thickness,
                          species[k] == 1.0 ? Phase::fibre : Phase::matrix);
    }
    for (std::size_t k = 0; k < pairs.size(); k += 2) {
        const auto i = static_cast<std::int64_t>(pairs[k]),
                   j = static_cast<std::int64_t>(pairs[k + 1]);
        if (i < 0 || j < 0 || i >= static_cast<std::int64_t>(n) ||
            j >= static_cast<std::int64_t>(n) || i >= j)
            throw FileError(name + ": bond " + std::to_string(k / 2) + " joins disks " +
                            std::to_string(i) + " and " + std::to_string(j) +
                            "; expected 0 <= i < j < " + std::to_string(n));
        out.pairs.emplace_back(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
    }
    return out;
}

} // namespace cdem::io
