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

struct TensionResult {
    std::vector<CurveSample> curve;
    double youngs_modulus; // E_M = σ_xx/ε_xx at the end of the relaxation [Pa]
    double poisson_ratio;  // ν_M = −ε_yy/ε_xx
    // Quasi-static checks (MODEL.md §4): largest |R_left + R_right| / |R_right| over the second
    // half of the loading, and kinetic over strain energy at the end.
    double reaction_mismatch;
    double kinetic_to_strain;
    // Static equilibrium at the end: ‖unbalanced force on free DOFs‖ / |R_right|, and whether it
    // fell below loading.relax_tolerance within loading.relax_steps.
    double unbalanced_force_ratio;
    bool relaxed;
    // Particle stresses at the end (MODEL.md §6, Ω_i = π R_i²/φ with φ over the bounding box),
    // and the volume-average check: Σ V_i σ_xx,i over σ_xx · V, σ_xx = R_right/(H e) and V the
    // loaded span (between the mean reference positions of the left and right sets) × H × e.
    // It is 1 in static equilibrium by the discrete virial theorem.
    ParticleStresses stresses;
    double volume_average_ratio;
    // Mesoscale Love–Weber stress of the final frame on the bounding box, cells of
    // stress.grid_cell.
    GridStress mesoscale;
    double time_step;
    double width, height; // of the specimen's bounding box [m]
    std::int64_t disks, bonds;
    Model final_state;
};

// ‖F‖ over the free translational DOFs divided by |reaction| of `set`. The stored forces include
// damping, which scales each by a factor in [1 − α, 1 + α]: a bounded, conservative measure.
double unbalanced_force_ratio(const Model& m, const BoundarySet& set);

using Progress = std::function<void(std::int64_t done, std::int64_t total)>;

// Builds the specimen of `s` (build_specimen), or takes a given one, and runs the protocol.
// Pure: same settings (and specimen), same bytes.
Model build_tension_model(const RunSettings& s);
Model build_tension_model(const RunSettings& s, Specimen specimen);
TensionResult run_uniaxial_tension(const RunSettings& s, const Progress& progress = {});
TensionResult run_uniaxial_tension(const RunSettings& s, Specimen specimen,
                                   const Progress& progress = {});

} // namespace cdem
