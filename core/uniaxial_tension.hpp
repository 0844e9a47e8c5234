// Quasi-static uniaxial tension of a specimen (MODEL.md §4, §5): the left edge is held in x (one
// disk also in y, against rigid motion), the right edge is pulled in x with a ramped velocity,
// the top and bottom edges are observed. E_M and ν_M come from the boundary sets at the end of the
// relaxation; the quasi-static check compares the two reactions along the loading.
#pragma once

#include "mesoscale.hpp"
#include "model.hpp"
#include "settings.hpp"
#include "specimen.hpp"
#include "stress.hpp"
#include "voronoi.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace cdem {

struct CurveSample {
    std::int64_t step;
    double time;
    double strain;         // ε_xx from the mean displacements of the left and right sets
    double stress;         // σ_xx = right reaction / (H e)
    double reaction_left;  // x reaction on the left set [N]
    double reaction_right; // x reaction on the right set [N]
    double lateral_strain; // ε_yy from the top and bottom sets
    double kinetic_energy; // [J]
    double strain_energy;  // [J]
};

// The loading rate in elastic units (MODEL.md §4). The wave speed comes from the bonds before the
// run: the affine (Voigt) plane stiffness C = Σ_bonds L0² (k_ax a aᵀ + k_sh b bᵀ) / (A e), with
// k_ax = E S/L0, k_sh = 12 E I/L0³ and a, b the axial strain and chord rotation of a bond of
// direction (cos θ, sin θ) under a homogeneous strain with the disks not rotating;
// E_est = 1/(C⁻¹)_xx is the uniaxial-stress modulus along the load, ρ_eff = Σ m / (A e) over the
// bounding box area A and c = √(E_est/ρ_eff). E_est is exact for the bulk of the triangular
// lattice (the box and the edges take 1–2 % off it, as they do off E_M: E_est/E_M = 0.98–0.99
// from 900 to 8000 disks) and an upper bound for a packing, whose non-affine relaxation softens
// it (E_est/E_M = 1.04, 1.10, 1.12, 1.14 at 300, 1000, 3000, 10⁴ disks). Local damping slows the
// actual wave fronts (to about half of c at α = 0.7); loading.duration is measured in this T.
struct LoadingSchedule {
    double youngs_estimate;     // E_est [Pa]
    double density;             // ρ_eff [kg/m³]
    double wave_speed;          // c [m/s]
    double length;              // L: bounding box length along the load [m]
    double transit_time;        // T = L/c [s]
    std::int64_t loading_steps; // ceil(loading.duration T/Δt), or loading.steps if > 0
    std::int64_t relax_steps;   // ceil(loading.relax_duration T/Δt), or loading.relax_steps
};

// E_est and ρ_eff of the intact bonds of (p, b) over a box of area `area` and thickness e.
struct AffineEstimate {
    double youngs_modulus, density;
};
AffineEstimate affine_estimate(const Particles& p, const Bonds& b, double area, double thickness);

struct TensionResult {
    std::vector<CurveSample> curve;
    double youngs_modulus; // E_M = σ_xx/ε_xx at the end of the relaxation [Pa]
    double poisson_ratio;  // ν_M = −ε_yy/ε_xx
    // Quasi-static checks (MODEL.md §4): largest |R_left + R_right| / |R_right| over the second
    // half of the loading, and kinetic over strain energy at the end. The first half is left out:
    // there the load is small and the inertia of the accelerating specimen is physical. Past
    // about 20 transit times the mismatch is no longer vibration but the inertia of the
    // decelerating specimen, M ü_R/2 over the load (≈ 2.5/D² of it at the default smooth bump of
    // D transit times, α = 0.7): the same for lattices and packings of any size.
    double reaction_mismatch;
    double kinetic_to_strain;
    // Static equilibrium at the end: ‖unbalanced force on free DOFs‖ / |R_right|, and whether it
    // fell below loading.relax_tolerance within loading.relax_steps.
    double unbalanced_force_ratio;
    bool relaxed;
    std::int64_t static_iterations; // loading.solver = "static": modified-Newton corrections
    // Particle stresses at the end (MODEL.md §6), V_i by stress.particle_volume: Ω_i = π R_i²/φ
    // with φ over the bounding box, or the radical Voronoi cells within the bounding box of the
    // final frame; and the volume-average check: Σ V_i σ_xx,i over σ_xx · V, σ_xx = R_right/(H e)
    // and V the loaded span (between the mean reference positions of the left and right sets)
    // × H × e. It is 1 in static equilibrium by the discrete virial theorem, whatever V_i.
    ParticleStresses stresses;
    double volume_average_ratio;
    // Mesoscale Love–Weber stresses of the final frame on the bounding box: square cells of
    // stress.grid_cell, and the Voronoi cells of a lattice of seeds of stress.voronoi_cell.
    GridStress mesoscale;
    VoronoiStress mesoscale_voronoi;
    double time_step;
    LoadingSchedule schedule;
    double width, height; // of the specimen's bounding box [m]
    std::int64_t disks, bonds;
    Model final_state;
};

// ‖F‖ over the free translational DOFs divided by |reaction| of `set`. The stored forces include
// damping, which scales each by a factor in [1 − α, 1 + α]: a bounded, conservative measure.
double unbalanced_force_ratio(const Model& m, const BoundarySet& set);

using Progress = std::function<void(std::int64_t done, std::int64_t total)>;

// The schedule of a model built by build_tension_model (its stores and Δt) under `loading`.
LoadingSchedule loading_schedule(const LoadingSettings& loading, const Model& m, double thickness);

// Builds the specimen of `s` (build_specimen), or takes a given one, and runs the protocol.
// Pure: same settings (and specimen), same bytes.
Model build_tension_model(const RunSettings& s);
Model build_tension_model(const RunSettings& s, Specimen specimen);
TensionResult run_uniaxial_tension(const RunSettings& s, const Progress& progress = {});
TensionResult run_uniaxial_tension(const RunSettings& s, Specimen specimen,
                                   const Progress& progress = {});

} // namespace cdem
