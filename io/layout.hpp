// The HDF5 layout of cdem's files: every group, dataset and attribute name, and the schema
// version. This header is the one place that owns them; writers and readers (stats, report,
// Python fixtures) use these names and nothing else. It depends on nothing, so `stats/` can read
// the layout without depending on `core/`.
//
// Particle data follows H5MD 1.1 (/h5md, /particles/all/<element>/{step,time,value}), so that
// H5MD tools, h5py and h5dump read it; cdem's own data sits beside it.
#pragma once

namespace cdem::layout {

inline constexpr int schema_version = 1;
inline constexpr const char* schema_attribute = "cdem_schema";
inline constexpr const char* schema_version_attribute = "cdem_schema_version";
inline constexpr const char* version_attribute = "cdem_version";

inline constexpr const char* run_schema = "cdem.run";         // a file written by `cdem run`
inline constexpr const char* packing_schema = "cdem.packing"; // a file written by `cdem pack`

// H5MD
inline constexpr const char* h5md = "/h5md";
inline constexpr const char* h5md_author = "/h5md/author";
inline constexpr const char* h5md_creator = "/h5md/creator";
inline constexpr const char* particles = "/particles/all";
inline constexpr const char* particles_box = "/particles/all/box"; // edges [width, height]

// per-particle time series (H5MD elements); a run has the initial and the final frame, a
// packing one frame
inline constexpr const char* position = "position"; // [frame, particle, 2]
inline constexpr const char* rotation = "rotation"; // [frame, particle]
inline constexpr const char* velocity = "velocity"; // [frame, particle, 2]
inline constexpr const char* force = "force";       // [frame, particle, 2]
// per-particle constants
inline constexpr const char* radius = "radius";             // [particle]
inline constexpr const char* species = "species";           // [particle]: 0 matrix, 1 fibre
inline constexpr const char* coordination = "coordination"; // [particle]: bonds (packings)
// particle stresses of a run's final frame (MODEL.md §6) [Pa]
inline constexpr const char* stress_xx = "stress_xx";
inline constexpr const char* stress_xy = "stress_xy";
inline constexpr const char* stress_yy = "stress_yy";
inline constexpr const char* stress_hydrostatic = "stress_hydrostatic";                   // σ_h
inline constexpr const char* stress_hydrostatic_positive = "stress_hydrostatic_positive"; // ⟨σ_h⟩₊

// cdem's own groups
inline constexpr const char* config = "/config"; // attribute "toml": resolved config
inline constexpr const char* config_toml = "toml";
inline constexpr const char* bonds = "/bonds";
inline constexpr const char* bond_pairs = "pairs";     // [bond, 2]: disk ids, i < j
inline constexpr const char* bond_family = "family";   // [bond]: 0 matrix, 1 fibre, 2 interface
inline constexpr const char* bond_length0 = "length0"; // [bond]: L0 [m]
inline constexpr const char* bond_state = "state";     // [bond]: 0 intact, 1 broken
inline constexpr const char* curve = "/curve";         // load-displacement curve columns (runs)
inline constexpr const char* summary = "/summary";     // scalar attributes of a run
inline constexpr const char* quality = "/quality";     // quality report of a packing (attributes)
inline constexpr const char* mesoscale_grid = "/mesoscale/grid"; // Love–Weber stress of a run:
// xx, xy, yy, hydrostatic, area [row, column]; attributes x0, y0, cell [m]
inline constexpr const char* fibres = "/fibres"; // circles, holes: [n, 3] x, y, radius

} // namespace cdem::layout
