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

struct Frame {
    std::int64_t step;
    double time;
    std::vector<double> position, rotation, velocity, force; // [particle(, xy)]
};
// The reference configuration (x0, y0, φ0) at rest, step 0.
Frame reference_frame(const Particles& p);
// The current state of the store.
Frame current_frame(const Particles& p, std::int64_t step, double time);

// A per-particle constant written beside radius and species (e.g. coordination).
using ParticleScalar = std::pair<std::string, std::vector<double>>;

// Root attributes: schema name and version, cdem version; /config with the resolved TOML.
void write_header(hid_t file, const char* schema, const std::string& resolved_toml);
// /h5md and /particles/all (H5MD 1.1); box edges [width, height] of the non-periodic box.
void write_particles(hid_t file, const Particles& p, const std::vector<Frame>& frames,
                     double box_width, double box_height, const std::vector<ParticleScalar>& extra);
// /bonds/{pairs [M, 2], family, length0, state}.
void write_bonds(hid_t file, const Bonds& b);
// The XDMF file ParaView opens: one grid per frame, particles as poly-vertices with rotation,
// velocity, force (per frame), radius, species and the extra scalars (constant).
void write_xdmf(const std::filesystem::path& xdmf, const std::string& h5_name,
                const std::vector<Frame>& frames, std::size_t particles,
                const std::vector<ParticleScalar>& extra);

// `path` with extension .xdmf.
std::filesystem::path xdmf_path(const std::filesystem::path& h5_path);

// Runs `body` on a new HDF5 file PATH.partial, flushes it, writes the XDMF companion with
// `companion`, then renames PATH.partial to PATH: an error or a kill leaves nothing under the
// final name. On error the temporary and the companion are removed and the error rethrown.
void write_atomically(const std::filesystem::path& path, const std::function<void(hid_t)>& body,
                      const std::function<void()>& companion);

} // namespace cdem::io
