#include "particles_h5.hpp"

#include "layout.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <thread>

#ifndef CDEM_VERSION
#define CDEM_VERSION "unknown"
#endif

namespace cdem::io {

namespace {

using h5::Handle;

// One H5MD time-dependent element: step, time and value with a leading frame dimension.
void write_element(hid_t group, const std::string& name, const std::vector<Frame>& frames,
                   std::vector<double> Frame::*field, hsize_t particles, hsize_t components) {
    const Handle element = h5::create_group(group, name);
    std::vector<std::int64_t> steps;
    std::vector<double> times, values;
    for (const auto& f : frames) {
        steps.push_back(f.step);
        times.push_back(f.time);
        values.insert(values.end(), (f.*field).begin(), (f.*field).end());
    }
    const hsize_t n = frames.size();
    h5::write(element.id(), "step", steps, {n});
    h5::write(element.id(), "time", times, {n});
    if (components == 1)
        h5::write(element.id(), "value", values, {n, particles});
    else
        h5::write(element.id(), "value", values, {n, particles, components});
}

// One frame of an H5MD element as an XDMF hyperslab of its [frame, particle(, xy)] value.
std::string xdmf_frame(const std::string& h5_name, const std::string& element, std::size_t frame,
                       std::size_t frames, std::size_t particles, std::size_t components) {
    std::vector<std::size_t> rest{particles};
    if (components > 1)
        rest.push_back(components);
    return xdmf_hyperslab(h5_name, std::string(layout::particles) + '/' + element + "/value", frame,
                          frames, rest);
}

std::string xdmf_constant(const std::string& h5_name, const std::string& name,
                          std::size_t particles, const char* type, int precision) {
    std::ostringstream s;
    s << "<Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      << "<DataItem Format=\"HDF\" NumberType=\"" << type << "\" Precision=\"" << precision
      << "\" Dimensions=\"" << particles << "\">" << h5_name << ':' << layout::particles << '/'
      << name << "</DataItem>\n</Attribute>\n";
    return s.str();
}

// A whole HDF5 dataset as an XDMF DataItem.
std::string xdmf_item(const std::string& h5_name, const std::string& dataset,
                      const std::string& dimensions, const char* type, int precision) {
    std::ostringstream s;
    s << "<DataItem Format=\"HDF\" NumberType=\"" << type << "\" Precision=\"" << precision
      << "\" Dimensions=\"" << dimensions << "\">" << h5_name << ':' << dataset << "</DataItem>\n";
    return s.str();
}

} // namespace

std::string xdmf_hyperslab(const std::string& h5_name, const std::string& dataset,
                           std::size_t frame, std::size_t frames,
                           const std::vector<std::size_t>& rest, const char* type, int precision) {
    std::ostringstream s, dims, full, start, count, stride;
    full << frames;
    start << frame;
    count << 1;
    stride << 1;
    for (std::size_t k = 0; k < rest.size(); ++k) {
        dims << (k ? " " : "") << rest[k];
        full << ' ' << rest[k];
        start << " 0";
        count << ' ' << rest[k];
        stride << " 1";
    }
    s << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << dims.str() << "\">\n"
      << "<DataItem Dimensions=\"3 " << rest.size() + 1 << "\">" << start.str() << ' '
      << stride.str() << ' ' << count.str() << "</DataItem>\n"
      << "<DataItem Format=\"HDF\" NumberType=\"" << type << "\" Precision=\"" << precision
      << "\" Dimensions=\"" << full.str() << "\">" << h5_name << ':' << dataset
      << "</DataItem>\n</DataItem>\n";
    return s.str();
}

Frame reference_frame(const Particles& p) {
    Frame f{0,
            0.0,
            {},
            p.phi0,
            std::vector<double>(2 * p.size(), 0.0),
            std::vector<double>(2 * p.size(), 0.0),
            {}};
    for (std::size_t k = 0; k < p.size(); ++k)
        f.position.insert(f.position.end(), {p.x0[k], p.y0[k]});
    return f;
}

Frame current_frame(const Particles& p, std::int64_t step, double time) {
    Frame f{step, time, {}, p.phi, {}, {}, {}};
    for (std::size_t k = 0; k < p.size(); ++k) {
        f.position.insert(f.position.end(), {p.x[k], p.y[k]});
        f.velocity.insert(f.velocity.end(), {p.vx[k], p.vy[k]});
        f.force.insert(f.force.end(), {p.fx[k], p.fy[k]});
    }
    return f;
}

void write_header(hid_t file, const char* schema, const std::string& resolved_toml) {
    h5::attribute(file, layout::schema_attribute, std::string(schema));
    h5::attribute(file, layout::schema_version_attribute, std::int64_t{layout::schema_version});
    h5::attribute(file, layout::version_attribute, std::string(CDEM_VERSION));
    const Handle config = h5::create_group(file, layout::config);
    h5::attribute(config.id(), layout::config_toml, resolved_toml);
}

void write_particles(hid_t file, const Particles& p, const std::vector<Frame>& frames,
                     double box_width, double box_height,
                     const std::vector<ParticleScalar>& extra) {
    const hsize_t n = p.size();
    {
        const Handle h5md = h5::create_group(file, layout::h5md);
        h5::attribute(h5md.id(), "version", std::vector<std::int32_t>{1, 1});
        const Handle author = h5::create_group(file, layout::h5md_author);
        h5::attribute(author.id(), "name", std::string("cdem"));
        const Handle creator = h5::create_group(file, layout::h5md_creator);
        h5::attribute(creator.id(), "name", std::string("cdem"));
        h5::attribute(creator.id(), "version", std::string(CDEM_VERSION));
    }
    const Handle group = h5::create_group(file, layout::particles);
    {
        const Handle box = h5::create_group(file, layout::particles_box);
        h5::attribute(box.id(), "dimension", std::vector<std::int32_t>{2});
        h5::attribute(box.id(), "boundary", std::vector<std::string>{"none", "none"});
        h5::write(box.id(), "edges", std::vector<double>{box_width, box_height}, {2});
    }
    write_element(group.id(), layout::position, frames, &Frame::position, n, 2);
    write_element(group.id(), layout::rotation, frames, &Frame::rotation, n, 1);
    write_element(group.id(), layout::velocity, frames, &Frame::velocity, n, 2);
    write_element(group.id(), layout::force, frames, &Frame::force, n, 2);
    if (!frames.empty())
        for (std::size_t q = 0; q < frames.front().scalars.size(); ++q) {
            const Handle element = h5::create_group(group.id(), frames.front().scalars[q].first);
            std::vector<std::int64_t> steps;
            std::vector<double> times, values;
            for (const auto& f : frames) {
                steps.push_back(f.step);
                times.push_back(f.time);
                values.insert(values.end(), f.scalars[q].second.begin(), f.scalars[q].second.end());
            }
            const hsize_t count = frames.size();
            h5::write(element.id(), "step", steps, {count});
            h5::write(element.id(), "time", times, {count});
            h5::write(element.id(), "value", values, {count, n});
        }
    h5::write(group.id(), layout::radius, p.radius, {n});
    std::vector<std::int32_t> species(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        species[k] = static_cast<std::int32_t>(p.phase[k]);
    h5::write(group.id(), layout::species, species, {n});
    for (const auto& [name, values] : extra)
        h5::write(group.id(), name, values, {n});
}

void write_bonds(hid_t file, const Bonds& b) {
    std::vector<std::int32_t> pairs, family, state;
    for (std::size_t k = 0; k < b.size(); ++k) {
        pairs.insert(pairs.end(), {b.i[k], b.j[k]});
        family.push_back(static_cast<std::int32_t>(b.family[k]));
        state.push_back(static_cast<std::int32_t>(b.state[k]));
    }
    const hsize_t m = b.size();
    const Handle bonds = h5::create_group(file, layout::bonds);
    h5::write(bonds.id(), layout::bond_pairs, pairs, {m, 2});
    h5::write(bonds.id(), layout::bond_family, family, {m});
    h5::write(bonds.id(), layout::bond_length0, b.length0, {m});
    h5::write(bonds.id(), layout::bond_state, state, {m});
}

void write_xdmf(const std::filesystem::path& xdmf, const std::string& h5_name,
                const std::vector<Frame>& frames, std::size_t n,
                const std::vector<ParticleScalar>& extra, const std::vector<std::string>& grids) {
    std::ofstream out(xdmf);
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
        << "<Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t frame = 0; frame < frames.size(); ++frame) {
        out << "<Grid Name=\"frame" << frame << "\" GridType=\"Uniform\">\n<Time Value=\""
            << frames[frame].time
            << "\"/>\n<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n
            << "\"/>\n<Geometry GeometryType=\"XY\">\n"
            << xdmf_frame(h5_name, layout::position, frame, frames.size(), n, 2) << "</Geometry>\n"
            << xdmf_constant(h5_name, layout::radius, n, "Float", 8)
            << xdmf_constant(h5_name, layout::species, n, "Int", 4);
        for (const auto& [name, values] : extra)
            out << xdmf_constant(h5_name, name, n, "Float", 8);
        const std::pair<const char*, std::size_t> fields[] = {
            {layout::rotation, 1}, {layout::velocity, 2}, {layout::force, 2}};
        for (const auto& scalar : frames[frame].scalars)
            out << "<Attribute Name=\"" << scalar.first
                << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
                << xdmf_frame(h5_name, scalar.first, frame, frames.size(), n, 1)
                << "</Attribute>\n";
        for (const auto& [element, components] : fields)
            out << "<Attribute Name=\"" << element << "\" AttributeType=\""
                << (components == 1 ? "Scalar" : "Vector") << "\" Center=\"Node\">\n"
                << xdmf_frame(h5_name, element, frame, frames.size(), n, components)
                << "</Attribute>\n";
        out << "</Grid>\n";
    }
    out << "</Grid>\n";
    for (const std::string& grid : grids)
        out << grid;
    out << "</Domain>\n</Xdmf>\n";
    if (!out)
        throw h5::H5Error("cannot write " + xdmf.string());
}

std::string xdmf_rectilinear_grid(const std::string& h5_name, const std::string& name,
                                  const std::string& x_nodes, std::size_t nx,
                                  const std::string& y_nodes, std::size_t ny,
                                  const std::vector<XdmfCellField>& fields) {
    std::ostringstream s;
    s << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
      << "<Topology TopologyType=\"2DRectMesh\" Dimensions=\"" << ny + 1 << ' ' << nx + 1
      << "\"/>\n<Geometry GeometryType=\"VXVY\">\n"
      << xdmf_item(h5_name, x_nodes, std::to_string(nx + 1), "Float", 8)
      << xdmf_item(h5_name, y_nodes, std::to_string(ny + 1), "Float", 8) << "</Geometry>\n";
    const std::string cells = std::to_string(ny) + ' ' + std::to_string(nx);
    for (const auto& [field, dataset] : fields)
        s << "<Attribute Name=\"" << field << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
          << xdmf_item(h5_name, dataset, cells, "Float", 8) << "</Attribute>\n";
    s << "</Grid>\n";
    return s.str();
}

std::string xdmf_polygon_grid(const std::string& h5_name, const std::string& name,
                              const std::string& vertices, std::size_t vertex_count,
                              const std::string& connectivity, std::size_t connectivity_length,
                              std::size_t cells, const std::vector<XdmfCellField>& fields) {
    std::ostringstream s;
    s << "<Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
      << "<Topology TopologyType=\"Mixed\" NumberOfElements=\"" << cells << "\">\n"
      << xdmf_item(h5_name, connectivity, std::to_string(connectivity_length), "Int", 8)
      << "</Topology>\n<Geometry GeometryType=\"XY\">\n"
      << xdmf_item(h5_name, vertices, std::to_string(vertex_count) + " 2", "Float", 8)
      << "</Geometry>\n";
    for (const auto& [field, dataset] : fields)
        s << "<Attribute Name=\"" << field << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
          << xdmf_item(h5_name, dataset, std::to_string(cells), "Float", 8) << "</Attribute>\n";
    s << "</Grid>\n";
    return s.str();
}

std::vector<std::int64_t> xdmf_polygon_connectivity(const std::vector<std::int64_t>& offsets) {
    constexpr std::int64_t xdmf_polygon = 3;
    std::vector<std::int64_t> out;
    for (std::size_t c = 0; c + 1 < offsets.size(); ++c) {
        out.push_back(xdmf_polygon);
        out.push_back(offsets[c + 1] - offsets[c]);
        for (std::int64_t v = offsets[c]; v < offsets[c + 1]; ++v)
            out.push_back(v);
    }
    return out;
}

std::vector<double> grid_nodes(double origin, double cell, std::int32_t cells, double extent) {
    std::vector<double> nodes(static_cast<std::size_t>(cells) + 1);
    for (std::int32_t k = 0; k < cells; ++k)
        nodes[static_cast<std::size_t>(k)] = origin + k * cell;
    nodes.back() = origin + extent;
    return nodes;
}

std::filesystem::path xdmf_path(const std::filesystem::path& h5_path) {
    auto p = h5_path;
    return p.replace_extension(".xdmf");
}

// fsync of a file or a folder (a folder: the rename in it). Failing to sync is an error: the
// caller would otherwise report a file safe that may not be.
void sync_file(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0)
        throw h5::H5Error("cannot open " + path.string() + " to sync it: " + std::strerror(errno));
    const int status = ::fsync(fd);
    const int error = errno;
    ::close(fd);
    if (status != 0)
        throw h5::H5Error("cannot sync " + path.string() + ": " + std::strerror(error));
}

namespace {

// Fault injection for the kill tests (tests/check_study.py, part kills): with
// CDEM_FAULT_WRITE_PAUSE set to a number of seconds, every atomic write waits that long with its
// temporary half written (before the flush), so that a test can kill the process in the middle
// of a write, not only between writes. Unset (always, outside the tests): no pause.
void fault_pause() {
    static const double seconds = [] {
        const char* v = std::getenv("CDEM_FAULT_WRITE_PAUSE");
        return v ? std::atof(v) : 0.0;
    }();
    if (seconds > 0.0)
        std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

} // namespace

void write_atomically(const std::filesystem::path& path, const std::function<void(hid_t)>& body,
                      const std::function<void()>& companion) {
    const std::filesystem::path partial = path.string() + ".partial";
    try {
        {
            const Handle file = h5::create_file(partial.string());
            body(file.id());
            fault_pause();
            if (H5Fflush(file.id(), H5F_SCOPE_GLOBAL) < 0)
                throw h5::H5Error("HDF5: cannot flush " + partial.string());
        }
        companion();
        // On disk before it gets its name: after a crash (or a kill of the machine) a file
        // under its final name is whole (studies/: a record under its name is complete).
        sync_file(partial);
        std::filesystem::rename(partial, path);
        sync_file(path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path());
    } catch (const h5::H5Error& e) {
        std::error_code ignored;
        std::filesystem::remove(partial, ignored);
        std::filesystem::remove(xdmf_path(path), ignored);
        // the usual causes first: the library's message names the temporary only
        throw h5::H5Error("cannot write " + path.string() + " (" + e.what() +
                          "): is the disk full, a file-size limit reached or the folder not "
                          "writable? Nothing was written under that name");
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(partial, ignored);
        std::filesystem::remove(xdmf_path(path), ignored);
        throw;
    }
}

} // namespace cdem::io
