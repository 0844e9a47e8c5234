// The HDF5 layout of cdem's files: every group, dataset and attribute name, and the schema
// version. This header is the one place that owns them; writers and readers (stats, report,
// Python fixtures) use these names and nothing else. It depends on nothing, so `stats/` can read
// the layout without depending on `core/`.
//
// Particle data follows H5MD 1.1 (/h5md, /particles/<group>/<element>/{step,time,value}), so that
// H5MD tools, h5py and h5dump read it; cdem's own data sits beside it.
#pragma once

namespace cdem::layout {

inline constexpr int schema_version = 1;
inline constexpr const char* schema_attribute = "cdem_schema";
inline constexpr const char* schema_version_attribute = "cdem_schema_version";
inline constexpr const char* version_attribute = "cdem_version";

inline constexpr const char* run_schema = "cdem.run"; // a file written by `cdem run`

// H5MD
inline constexpr const char* h5md = "/h5md";
inline constexpr const char* h5md_author = "/h5md/author";
inline constexpr const char* h5md_creator = "/h5md/creator";
inline constexpr const char* particles = "/particles/specimen";
inline constexpr const char* particles_box = "/particles/specimen/box";
inline constexpr const char* connectivity_bonds = "/connectivity/bonds";

// per-particle time series (H5MD elements), frames: the initial and the final state
inline constexpr const char* position = "position"; // [frame, particle, 2]
inline constexpr const char* rotation = "rotation"; // [frame, particle]
inline constexpr const char* velocity = "velocity"; // [frame, particle, 2]
inline constexpr const char* force = "force";       // [frame, particle, 2]
// per-particle constants
inline constexpr const char* radius = "radius";   // [particle]
inline constexpr const char* species = "species"; // [particle]: 0 matrix, 1 fibre

// cdem's own groups
inline constexpr const char* config = "/config"; // attribute "toml": resolved config
inline constexpr const char* config_toml = "toml";
inline constexpr const char* bonds = "/bonds";     // i, j, length0, state
inline constexpr const char* curve = "/curve";     // load-displacement curve columns
inline constexpr const char* summary = "/summary"; // scalar attributes of the run

} // namespace cdem::layout
