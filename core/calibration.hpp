// Calibration of the cohesive beams to macro targets (MODEL.md §5). For a fixed packing the
// response is linear in E_μ, so E_M = E_μ f(r̃_μ) and ν_M = g(r̃_μ): the curves f and g are swept
// over K packings of the chosen statistics, ḡ(r̃) = ν is solved for r̃ (bracketed from the sweep,
// refined by regula falsi on fresh solves, not by interpolation), then E_μ = E / f̄(r̃). Before the
// first failure the response is linear too, so the macro stress at the first RDEF failure is
// σ_f^μ · s_k with s_k = σ_xx / max σ_h over the matrix disks of packing k (MODEL.md §7):
// σ_f^μ = σ_t / mean(s_k). Everything is reported with its packing-to-packing scatter.
#pragma once

#include "settings.hpp"
#include "specimen.hpp"
#include "uniaxial_tension.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace cdem {

struct Statistic {
    double mean, std; // std: sample standard deviation (K − 1), 0 for one packing
};
Statistic statistic(const std::vector<double>& values);

struct CalibratedPacking {
    std::int64_t seed; // packing.seed it was generated with
    SpecimenQuality quality;
};

// One tension test per (r̃, packing): point p, packing k at index p · K + k.
struct CalibrationCurves {
    std::vector<double> radius_ratio;                               // r̃_μ of each point [P]
    std::vector<double> modulus_ratio, poisson_ratio;               // f = E_M/E_μ, g = ν_M
    std::vector<double> modulus_ratio_affine, poisson_ratio_affine; // from the affine fit
    std::vector<double> unbalanced_force_ratio;                     // of each solve
    bool refinement = false; // false for the sweep, true for the regula-falsi points
};

struct CalibrationResult {
    bool ok = false;
    std::string failure; // why not, e.g. a target outside the swept range of g
    // the micro parameters
    double radius_ratio = 0.0; // r̃_μ
    double beam_modulus = 0.0; // E_μ [Pa]
    double strength = 0.0;     // σ_f^μ [Pa]: RDEF threshold on σ_h (0 when no strength target)
    // achieved over the K calibration packings with those parameters
    Statistic youngs_modulus{}, poisson_ratio{};               // boundary sets
    Statistic youngs_modulus_affine{}, poisson_ratio_affine{}; // affine fit
    Statistic tensile_strength{};                              // σ_f^μ s_k
    std::vector<double> strength_factor;                       // s_k per packing
    std::vector<CalibratedPacking> packings;
    CalibrationCurves sweep, refinement;
};

// Least-squares affine fit of the displacements u = A (X − X̄) + c over all disks: the
// displacement gradient A, whose diagonal gives the macro strains without boundary sets.
struct AffineFit {
    double xx, xy, yx, yy;
};
AffineFit affine_displacement_fit(const Particles& p);

// Replaces every beam's section by the circular one of radius ratio r̃ and sets E_μ (MODEL.md
// §3); the rest state is kept.
void set_beams(Bonds& b, const Particles& p, double modulus, double radius_ratio);

// Seed of calibration packing k (index ≥ calibration.packings for fresh verification packings).
std::int64_t calibration_packing_seed(const CalibrationSettings& c, std::int64_t k);

// The tension test of one specimen as calibration reads it: E_M, ν_M by both strain measures and
// the strength factor s = σ_xx / max σ_h over free matrix disks (held grip disks excluded: their
// bond virial misses the support's force).
struct ElasticResponse {
    double youngs_modulus, poisson_ratio;
    double youngs_modulus_affine, poisson_ratio_affine;
    double strength_factor;
    double unbalanced_force_ratio;
    double reaction_mismatch;
};
ElasticResponse elastic_response(const TensionResult& r);

using CalibrationProgress = std::function<void(std::int64_t done, std::int64_t total)>;

// Pure in the settings: same settings, same bytes, whatever the thread count (packings are
// independent and each writes its own slots).
CalibrationResult calibrate(const RunSettings& s, const CalibrationProgress& progress = {});

} // namespace cdem
