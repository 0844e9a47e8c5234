#include "run_file.hpp"

#include "h5.hpp"
#include "layout.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#ifndef CDEM_VERSION
#define CDEM_VERSION "unknown"
#endif

namespace cdem::io {

namespace {

using h5::Handle;

struct Frame {
    std::int64_t step;
    double time;
    std::vector<double> position, rotation, velocity, force;
};

Frame initial_frame(const Particles& p) {
    Frame f{0, 0.0, {}, p.phi0, std::vector<double>(2 * p.size(), 0.0), {}};
    for (std::size_t k = 0; k < p.size(); ++k)
        f.position.insert(f.position.end(), {p.x0[k], p.y0[k]});
    f.force.assign(2 * p.size(), 0.0);
    return f;
}

Frame current_frame(const Model& m) {
    const Particles& p = m.particles;
    Frame f{m.step, m.time, {}, p.phi, {}, {}};
    for (std::size_t k = 0; k < p.size(); ++k) {
        f.position.insert(f.position.end(), {p.x[k], p.y[k]});
        f.velocity.insert(f.velocity.end(), {p.vx[k], p.vy[k]});
        f.force.insert(f.force.end(), {p.fx[k], p.fy[k]});
    }
    return f;
}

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

void write_h5md(hid_t file, const TensionResult& r) {
    const Particles& p = r.final_state.particles;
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
    }
    const std::vector<Frame> frames{initial_frame(p), current_frame(r.final_state)};
    write_element(group.id(), layout::position, frames, &Frame::position, n, 2);
    write_element(group.id(), layout::rotation, frames, &Frame::rotation, n, 1);
    write_element(group.id(), layout::velocity, frames, &Frame::velocity, n, 2);
    write_element(group.id(), layout::force, frames, &Frame::force, n, 2);
    h5::write(group.id(), layout::radius, p.radius, {n});
    std::vector<std::int32_t> species(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        species[k] = static_cast<std::int32_t>(p.phase[k]);
    h5::write(group.id(), layout::species, species, {n});

    const Bonds& b = r.final_state.bonds;
    std::vector<std::int32_t> pairs, state;
    for (std::size_t k = 0; k < b.size(); ++k) {
        pairs.insert(pairs.end(), {b.i[k], b.j[k]});
        state.push_back(static_cast<std::int32_t>(b.state[k]));
    }
    const hsize_t m = b.size();
    {
        const Handle connectivity = h5::create_group(file, "/connectivity");
        h5::write(connectivity.id(), "bonds", pairs, {m, 2});
    }
    const Handle bonds = h5::create_group(file, layout::bonds);
    h5::write(bonds.id(), "length0", b.length0, {m});
    h5::write(bonds.id(), "state", state, {m});
}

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
    h5::attribute(s.id(), "unbalanced_force_ratio", r.unbalanced_force_ratio);
    h5::attribute(s.id(), "relaxed", std::int64_t{r.relaxed ? 1 : 0});
    h5::attribute(s.id(), "steps", r.final_state.step);
    h5::attribute(s.id(), "time_step", r.time_step);
    h5::attribute(s.id(), "width", r.width);
    h5::attribute(s.id(), "height", r.height);
    h5::attribute(s.id(), "disks", r.disks);
    h5::attribute(s.id(), "bonds", r.bonds);
}

// One frame of an H5MD element as an XDMF hyperslab of its [frame, particle(, component)] value.
std::string xdmf_frame(const std::string& h5_name, const char* element, std::size_t frame,
                       std::size_t particles, std::size_t components) {
    std::ostringstream s, dims, full, start, count;
    dims << particles;
    full << 2 << ' ' << particles;
    start << frame << " 0";
    count << "1 " << particles;
    std::string stride = "1 1";
    if (components > 1) {
        dims << ' ' << components;
        full << ' ' << components;
        start << " 0";
        count << ' ' << components;
        stride = "1 1 1";
    }
    const std::size_t rank = components > 1 ? 3 : 2;
    s << "<DataItem ItemType=\"HyperSlab\" Dimensions=\"" << dims.str() << "\">\n"
      << "<DataItem Dimensions=\"3 " << rank << "\">" << start.str() << ' ' << stride << ' '
      << count.str() << "</DataItem>\n"
      << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << full.str()
      << "\">" << h5_name << ':' << layout::particles << '/' << element
      << "/value</DataItem>\n</DataItem>\n";
    return s.str();
}

void write_xdmf(const std::filesystem::path& xdmf, const std::string& h5_name,
                const TensionResult& r) {
    const std::size_t n = r.final_state.particles.size();
    std::ofstream out(xdmf);
    out << "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n<Domain>\n"
        << "<Grid Name=\"specimen\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (std::size_t frame = 0; frame < 2; ++frame) {
        const double t = frame == 0 ? 0.0 : r.final_state.time;
        out << "<Grid Name=\"frame" << frame << "\" GridType=\"Uniform\">\n<Time Value=\"" << t
            << "\"/>\n<Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
            << "<Geometry GeometryType=\"XY\">\n"
            << xdmf_frame(h5_name, layout::position, frame, n, 2) << "</Geometry>\n"
            << "<Attribute Name=\"radius\" AttributeType=\"Scalar\" Center=\"Node\">\n"
            << "<DataItem Format=\"HDF\" NumberType=\"Float\" Precision=\"8\" Dimensions=\"" << n
            << "\">" << h5_name << ':' << layout::particles << '/' << layout::radius
            << "</DataItem>\n</Attribute>\n";
        const std::pair<const char*, std::size_t> fields[] = {
            {layout::rotation, 1}, {layout::velocity, 2}, {layout::force, 2}};
        for (const auto& [element, components] : fields)
            out << "<Attribute Name=\"" << element << "\" AttributeType=\""
                << (components == 1 ? "Scalar" : "Vector") << "\" Center=\"Node\">\n"
                << xdmf_frame(h5_name, element, frame, n, components) << "</Attribute>\n";
        out << "</Grid>\n";
    }
    out << "</Grid>\n</Domain>\n</Xdmf>\n";
    if (!out)
        throw h5::H5Error("cannot write " + xdmf.string());
}

} // namespace

std::filesystem::path xdmf_path(const std::filesystem::path& h5_path) {
    auto p = h5_path;
    return p.replace_extension(".xdmf");
}

void write_run_file(const std::filesystem::path& path, const std::string& resolved_toml,
                    const TensionResult& result) {
    const std::filesystem::path partial = path.string() + ".partial";
    try {
        {
            const Handle file = h5::create_file(partial.string());
            h5::attribute(file.id(), layout::schema_attribute, std::string(layout::run_schema));
            h5::attribute(file.id(), layout::schema_version_attribute,
                          std::int64_t{layout::schema_version});
            h5::attribute(file.id(), layout::version_attribute, std::string(CDEM_VERSION));
            {
                const Handle config = h5::create_group(file.id(), layout::config);
                h5::attribute(config.id(), layout::config_toml, resolved_toml);
            }
            write_curve(file.id(), result);
            write_summary(file.id(), result);
            write_h5md(file.id(), result);
            if (H5Fflush(file.id(), H5F_SCOPE_GLOBAL) < 0)
                throw h5::H5Error("HDF5: cannot flush " + partial.string());
        }
        write_xdmf(xdmf_path(path), path.filename().string(), result);
        std::filesystem::rename(partial, path);
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(partial, ignored);
        std::filesystem::remove(xdmf_path(path), ignored);
        throw;
    }
}

} // namespace cdem::io
