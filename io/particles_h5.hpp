// Particle data in H5MD 1.1 and its XDMF companion, shared by every file cdem writes (run,
// packing): /h5md metadata, /particles/all/{box, position, rotation, velocity, force}/{step,time,
// value}, per-particle constants, /bonds, and the atomic write through a temporary file.
#pragma once

#include "core/bonds.hpp"
#include "core/particles.hpp"
#include "h5.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace cdem::io {

// A per-particle field: its name and one value per particle.
using ParticleScalar = std::pair<std::string, std::vector<double>>;

struct Frame {
    std::int64_t step;
    double time;
    std::vector<double> position, rotation, velocity, force; // [particle(, xy)]
    // Per-frame scalars (H5MD elements [frame, particle]): every frame of a file has the same
    // names in the same order.
    std::vector<ParticleScalar> scalars;
};
// The reference configuration (x0, y0, φ0) at rest, step 0.
Frame reference_frame(const Particles& p);
// The current state of the store.
Frame current_frame(const Particles& p, std::int64_t step, double time);

// Root attributes: schema name and version, cdem version; /config with the resolved TOML.
void write_header(hid_t file, const char* schema, const std::string& resolved_toml);
// /h5md and /particles/all (H5MD 1.1); box edges [width, height] of the non-periodic box.
void write_particles(hid_t file, const Particles& p, const std::vector<Frame>& frames,
                     double box_width, double box_height, const std::vector<ParticleScalar>& extra);
// /bonds/{pairs [M, 2], family, length0, state}.
void write_bonds(hid_t file, const Bonds& b);
// The XDMF file ParaView opens: one grid per frame, particles as poly-vertices with rotation,
// velocity, force (per frame), radius, species and the extra scalars (constant); then the
// `grids` (XDMF <Grid> elements, e.g. of xdmf_rectilinear_grid and xdmf_polygon_grid) beside the
// particles' temporal collection.
void write_xdmf(const std::filesystem::path& xdmf, const std::string& h5_name,
                const std::vector<Frame>& frames, std::size_t particles,
                const std::vector<ParticleScalar>& extra,
                const std::vector<std::string>& grids = {});

// Frame `frame` of a float64 dataset [frames, rest...] as an XDMF hyperslab of dimensions
// `rest` (e.g. {particles, 2}).
std::string xdmf_hyperslab(const std::string& h5_name, const std::string& dataset,
                           std::size_t frame, std::size_t frames,
                           const std::vector<std::size_t>& rest, const char* type = "Float",
                           int precision = 8);

// A cell-centred scalar of an XDMF mesh: its name in ParaView and its float64 HDF5 dataset.
struct XdmfCellField {
    std::string name;
    std::string dataset; // absolute path in the HDF5 file
};
// A rectilinear mesh (2DRectMesh, VXVY geometry) of nx × ny cells: node coordinates in the
// datasets x_nodes [nx + 1] and y_nodes [ny + 1], cell fields [ny, nx] (x fastest).
std::string xdmf_rectilinear_grid(const std::string& h5_name, const std::string& name,
                                  const std::string& x_nodes, std::size_t nx,
                                  const std::string& y_nodes, std::size_t ny,
                                  const std::vector<XdmfCellField>& fields);
// Polygons (Mixed topology) with vertices [vertices, 2] and the connectivity of
// xdmf_polygon_connectivity [length], cell fields [cells].
std::string xdmf_polygon_grid(const std::string& h5_name, const std::string& name,
                              const std::string& vertices, std::size_t vertex_count,
                              const std::string& connectivity, std::size_t connectivity_length,
                              std::size_t cells, const std::vector<XdmfCellField>& fields);
// XDMF Mixed connectivity of polygons stored one after another, polygon c being vertices
// [offsets[c], offsets[c + 1]): per polygon 3 (XDMF's polygon), its vertex count, its vertex ids.
std::vector<std::int64_t> xdmf_polygon_connectivity(const std::vector<std::int64_t>& offsets);

// Node coordinates of a square grid of `cells` cells of side `cell` from `origin`: multiples of
// the side, the last one clipped to origin + extent.
std::vector<double> grid_nodes(double origin, double cell, std::int32_t cells, double extent);

// `path` with extension .xdmf.
std::filesystem::path xdmf_path(const std::filesystem::path& h5_path);

// Runs `body` on a new HDF5 file PATH.partial, flushes and closes it, writes the XDMF companion
// with `companion`, fsyncs the file, renames PATH.partial to PATH and fsyncs the folder: an
// error, a kill or a crash of the machine leaves nothing under the final name but a whole file. On
// error the temporary and the companion are removed and the error rethrown.
void write_atomically(const std::filesystem::path& path, const std::function<void(hid_t)>& body,
                      const std::function<void()>& companion);

} // namespace cdem::io
