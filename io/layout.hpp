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
inline constexpr const char* calibration_schema = "cdem.calibration"; // by `cdem calibrate`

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
// V_i = Ω_i e of those stresses [m³], by stress.particle_volume
inline constexpr const char* volume = "volume";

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
// Mesoscale Love–Weber stresses of a run's final frame (MODEL.md §6), one value per cell, each
// dataset with a `unit` attribute.
// The square grid: cell datasets [row, column], node coordinates [column + 1], [row + 1] (the
// last column and row clipped to the bounding box); attributes x0, y0, cell [m].
inline constexpr const char* mesoscale_grid = "/mesoscale/grid";
inline constexpr const char* grid_x0 = "x0";
inline constexpr const char* grid_y0 = "y0";
inline constexpr const char* grid_cell = "cell";
inline constexpr const char* grid_x_nodes = "x_nodes"; // [m]
inline constexpr const char* grid_y_nodes = "y_nodes"; // [m]
// The Voronoi cells of coarse seeds (stress.voronoi_cell): cell datasets [cell]; the polygons
// one after another, cell c being vertices[offsets[c], offsets[c + 1]), counter-clockwise.
inline constexpr const char* mesoscale_voronoi = "/mesoscale/voronoi";
inline constexpr const char* voronoi_seeds = "seeds";       // [cell, 2] [m]
inline constexpr const char* voronoi_vertices = "vertices"; // [vertex, 2] [m]
inline constexpr const char* voronoi_offsets = "offsets";   // [cell + 1]
// The same polygons as XDMF Mixed connectivity (3 = polygon, vertex count, vertex ids, per cell),
// what the .xdmf points ParaView to.
inline constexpr const char* voronoi_connectivity = "xdmf_connectivity";
// cell datasets of both tessellations
inline constexpr const char* cell_area = "area";                                 // |Ω_c| [m²]
inline constexpr const char* cell_xx = "xx";                                     // [Pa]
inline constexpr const char* cell_xy = "xy";                                     // [Pa]
inline constexpr const char* cell_yy = "yy";                                     // [Pa]
inline constexpr const char* cell_hydrostatic = "hydrostatic";                   // σ_h [Pa]
inline constexpr const char* cell_hydrostatic_positive = "hydrostatic_positive"; // ⟨σ_h⟩₊ [Pa]
inline constexpr const char* unit = "unit";      // attribute of a dataset: its unit
inline constexpr const char* fibres = "/fibres"; // circles, holes: [n, 3] x, y, radius

// A calibration file (MODEL.md §5): the curves f and g per packing, the packings' quality, the
// result. Curve datasets are [point, packing]; radius_ratio is [point].
inline constexpr const char* calibration_sweep = "/curves/sweep";
inline constexpr const char* calibration_refinement = "/curves/refinement";
inline constexpr const char* curve_radius_ratio = "radius_ratio";
inline constexpr const char* curve_modulus_ratio = "modulus_ratio"; // f = E_M / E_mu
inline constexpr const char* curve_poisson_ratio = "poisson_ratio"; // g = nu_M
inline constexpr const char* curve_modulus_ratio_affine = "modulus_ratio_affine";
inline constexpr const char* curve_poisson_ratio_affine = "poisson_ratio_affine";
inline constexpr const char* curve_unbalanced = "unbalanced_force_ratio";
inline constexpr const char* calibration_packings = "/packings"; // [packing] columns
inline constexpr const char* calibration_result = "/result";     // attributes

// A failure run (core/fracture.hpp): the event log, a column per field, in event order; per-disk
// failed flags; per-bond interface damage.
inline constexpr const char* events = "/events";
inline constexpr const char* failed = "failed";      // [particle]: 1 if RDEF failed the disk
inline constexpr const char* bond_damage = "damage"; // [bond]: D of the DDZM law
// The frames of a failure run (core/fracture.hpp FractureSnapshot): frame 0 is the reference
// configuration, then "before_initiation" and "initiation" when something failed, and "final".
// The particle frames are H5MD elements (position ... and the per-frame stress_hydrostatic,
// stress_hydrostatic_positive, failed [frame, particle]); this group names them and holds what
// changes per frame for bonds and cells.
inline constexpr const char* frames = "/frames";
inline constexpr const char* frame_names = "names";               // attribute: [frame] strings
inline constexpr const char* frame_step = "step";                 // [frame]
inline constexpr const char* frame_time = "time";                 // [frame] [s]
inline constexpr const char* frame_load = "load";                 // [frame] [N]
inline constexpr const char* frame_displacement = "displacement"; // [frame] [m]
inline constexpr const char* frame_bond_state = "bond_state";     // [frame, bond]: 0 intact
inline constexpr const char* frame_bond_damage = "bond_damage";   // [frame, bond]
// The cracks of a failure run (core/crack.hpp): a row per crack, largest first (row 0 is the
// main crack), the main crack's polyline, and per disk and bond the crack id (−1: none) and
// the step it failed or broke at (−1: never); the inclusions (fibres, or holes) initiation
// sites were placed on [n, 3] (x, y, radius) and the load axis [2] the angles refer to.
inline constexpr const char* cracks = "/cracks";
inline constexpr const char* crack_disks = "disks";             // [crack]: failed disks
inline constexpr const char* crack_bonds = "bonds";             // [crack]: broken bonds
inline constexpr const char* crack_length = "length";           // [crack] [m]: polyline length
inline constexpr const char* crack_end_to_end = "end_to_end";   // [crack] [m]
inline constexpr const char* crack_tortuosity = "tortuosity";   // [crack]: length / end_to_end
inline constexpr const char* crack_mean_angle = "mean_angle";   // [crack] [°] to the load axis
inline constexpr const char* crack_orientation = "orientation"; // [crack] [°] signed, (−90, 90]
inline constexpr const char* crack_initiation_step = "initiation_step";           // [crack]
inline constexpr const char* crack_initiation_x = "initiation_x";                 // [crack] [m]
inline constexpr const char* crack_initiation_y = "initiation_y";                 // [crack] [m]
inline constexpr const char* crack_initiation_inclusion = "initiation_inclusion"; // [crack]
inline constexpr const char* crack_initiation_angle = "initiation_angle";         // [crack] [°]
inline constexpr const char* crack_initiation_distance = "initiation_distance";   // [crack] [m]
inline constexpr const char* crack_initiation_polar_angle = "initiation_polar_angle"; // [°] signed
inline constexpr const char* crack_main_path = "main_path";           // [point, 2] [m]
inline constexpr const char* crack_disk_group = "disk_crack";         // [particle]
inline constexpr const char* crack_bond_group = "bond_crack";         // [bond]
inline constexpr const char* crack_disk_failed_at = "disk_failed_at"; // [particle]: step
inline constexpr const char* crack_bond_broken_at = "bond_broken_at"; // [bond]: step
inline constexpr const char* crack_inclusions = "inclusions";         // [n, 3] [m]
inline constexpr const char* crack_load_axis = "load_axis";           // [2]
// The Love–Weber grid of a failure run: /mesoscale/grid's nodes, and per frame σ_h and ⟨σ_h⟩₊
// [frame, row, column] under the cell dataset names.

// A study (studies/, `cdem study`): one record file per realisation, a failure-run file (above)
// with a /study_record group, merged by `cdem collect` into STUDY_DIR/study.h5.
inline constexpr const char* record_schema = "cdem.record"; // a realisation that did not run
inline constexpr const char* study_schema = "cdem.study";   // STUDY_DIR/study.h5
// The record's stamp (attributes): which study, cell and realisation it is, its seeds, status and
// message; `complete` is written last, so a record without it is not one.
inline constexpr const char* study_record = "/study_record";
inline constexpr const char* record_complete = "complete";
// Its run time and host (attributes): the only part of a record that differs between two runs
// of the same study.
inline constexpr const char* study_record_timing = "/study_record/timing";
// study.h5: /provenance (attributes: versions, compiler, flags, the study definition and its
// hash, seed, times); /cells/<case>/<variant> with attributes case, variant, config (resolved
// TOML), realisations, and
inline constexpr const char* study_provenance = "/provenance";
inline constexpr const char* study_cells = "/cells";
// attributes of a cell: the specimen's extent [m] (from its first run record; absent when no
// realisation ran)
inline constexpr const char* study_box_width = "box_width";
inline constexpr const char* study_box_height = "box_height";
// attributes of a cell: its realisation count (the table's rows: a precision study's cells
// differ in it) and, for a cross-check's companion cell, its parent's variant (whose seeds it ran)
// and the cross-check's name
inline constexpr const char* study_cell_realisations = "realisations";
inline constexpr const char* study_cross_check_of = "cross_check_of";
inline constexpr const char* study_cross_check_name = "cross_check_name";
// attributes of a cell a precision target sized (studies/precision.hpp): why it stopped
// ("targets_reached", "max_realisations", "none_ran"; "running" while its rounds go on), the
// rounds it ran, and per quantity of the target [quantity]: its name, the values used, the mean
// or proportion, the interval's half-width, the half-width aimed at, and whether it got there
// (1) or not (0)
inline constexpr const char* study_precision_stopped = "precision_stopped";
inline constexpr const char* study_precision_rounds = "precision_rounds";
inline constexpr const char* study_precision_quantities = "precision_quantities";
inline constexpr const char* study_precision_n = "precision_n";
inline constexpr const char* study_precision_estimate = "precision_estimate";
inline constexpr const char* study_precision_half_width = "precision_half_width";
inline constexpr const char* study_precision_target = "precision_target";
inline constexpr const char* study_precision_reached = "precision_reached";
// the table: one dataset per column, a row per realisation (realisation, packing_seed,
// fibre_seed, status, message, record, run_time, host, then every /summary attribute of the
// records, by name; NaN, −1 or "" where a realisation has none);
inline constexpr const char* study_table = "realisations";
inline constexpr const char* study_columns = "columns"; // attribute of the table: column order
// and the ragged arrays of all realisations one after another, realisation r being rows
// [offsets[r], offsets[r + 1]) of each dataset of the group: the load–displacement curves
// (/curve's columns), the event logs (/events'), the main crack's polyline [point, 2] and the
// final positions of the failed disks [disk, 2].
inline constexpr const char* study_curves = "curves";
inline constexpr const char* study_events = "events";
inline constexpr const char* study_main_crack = "main_crack_path";
inline constexpr const char* study_failed_disks = "failed_disks";
inline constexpr const char* study_points = "xy";
inline constexpr const char* study_offsets = "offsets";
// Columns and datasets that are timing or host provenance: all a comparison of two runs of a
// study leaves out.
// The statistics of a study (`cdem stats`, studies/analysis.hpp): attribute `json` (stats.json's
// text), and per cell /stats/cells/<case>/<variant>/{damage_map, envelope, convergence/<name>}.
inline constexpr const char* study_stats = "/stats";
inline constexpr const char* stats_json = "json";
inline constexpr const char* stats_damage_map = "damage_map";   // probability [row, column],
inline constexpr const char* stats_probability = "probability"; // x_nodes, y_nodes; x0, y0, cell
inline constexpr const char* stats_envelope = "envelope"; // displacement, median, low, high, count
inline constexpr const char* stats_convergence = "convergence"; // <name>/{n, mean, low, high}
inline constexpr const char* study_run_time = "run_time";       // [s]
inline constexpr const char* study_host = "host";

} // namespace cdem::layout
