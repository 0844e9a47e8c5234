// Analytic verification cases: what `cdem validate` prints and what the tests assert. Each case
// is a pure function returning the measured value, the reference, and the tolerance it is held to.
#pragma once

#include "settings.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace cdem {

struct VerificationResult {
    std::string name;
    std::string quantity; // what `measured` is, with its unit
    double measured;
    double reference;
    double tolerance; // on |measured − reference| / |reference|, or absolute when reference = 0
    bool pass;
};

// A straight chain of n bonded disks clamped at disk 0, tip force F ⟂ the chain, relaxed to static
// equilibrium with local damping: tip deflection against F L³/(3 E_μ I). Euler–Bernoulli beam
// elements are exact at the nodes, so the tolerance (0.5 %) only covers the relaxation.
VerificationResult verify_cantilever();

// Two bonded disks set vibrating in stretch, shear and bending with no damping, 10⁴ velocity-Verlet
// steps at the default c_Δt: relative drift of the total energy, measured as the change of its
// Hann-weighted mean between the first and the last quarter of the run (the weighted mean removes
// the bounded O(Δt²) oscillation of a symplectic scheme, which is not a drift). Reference 0,
// tolerance 1e-6.
VerificationResult verify_two_disk_energy();

// The default packing's targets (issue "Packings"; MODEL.md §1, §2) on a CI-sized seeded
// packing of 4000 disks at the default settings: compacity 0.85 ± 0.01, mean coordination
// 4.5 ± 0.2, fabric anisotropy ≤ 0.03, largest overlap ≤ 1e-9 R̄. One result per target.
// `defaults`: the settings every key's default gives (config::defaults(); core cannot see them).
std::vector<VerificationResult> verify_packing(const RunSettings& defaults);

// Σ V_i σ_i over a specimen under uniform tension against the macro stress times the loaded
// volume (MODEL.md §6 check), on the default lattice tension relaxed to static equilibrium.
// Reference 1, tolerance 1 %.
VerificationResult verify_volume_average(const RunSettings& defaults);

// After calibration (MODEL.md §5; issue "micro-macro"): E_M and ν_M of `fresh_packings` packings
// never calibrated on (seeds from index calibration.packings on), in static equilibrium under
// uniaxial tension, against the targets: E within 2 %, ν within 0.02 (absolute), with the std
// reported. calibrate_first: calibrate `s` (static solver) and verify what came out; else verify
// the [matrix] parameters as given (a shipped material file applied to its calibration config).
std::vector<VerificationResult> verify_calibration(RunSettings s, bool calibrate_first,
                                                   std::int64_t fresh_packings);
// The CI-sized calibration: 3 packings of 1500 disks, 8 sweep points.
RunSettings reduced_calibration_settings(const RunSettings& defaults);

// Plate with a central hole, a/W = 0.1, elastic (static solver), MODEL.md §8 Kirsch: the fit of
// core/hole_concentration.hpp over r ∈ [1.2a, 3a] of the grid (cells wholly outside the hole)
// and particle σ_h fields, normalised by the remote σ_h∞ = σ/2: concentration at r = a 3 ± 0.3
// (grid; particles ± 15 %), its angle 90° ± 10°, decay exponent 2 ± 0.5; the scatter about the
// fit reported. Means over
// the packings, their std reported. full: 5 packings of 10⁴ disks (a = 10 D̄), else 3 of 4000 (a ≈ 6
// D̄).
std::vector<VerificationResult> verify_kirsch(const RunSettings& defaults, bool full);

// The cell-size study (MODEL.md §6): a packing in uniform tension (static equilibrium); the
// coefficient of variation of σ_h over disks and over the interior cells of square grids of side
// h = 1, 2, 4, 8, 16 mean diameters, reported; the check is that it falls at every larger h.
// full: 10⁴ disks, else 3000.
std::vector<VerificationResult> verify_cell_size(const RunSettings& defaults, bool full);

// A case runs one check (most) or several sharing one expensive set-up (packing).
struct VerificationCase {
    std::string name;
    std::string description;
    std::function<std::vector<VerificationResult>()> run;
};

struct VerificationOptions {
    bool full = false; // the full sizes instead of CI's reduced ones
    // quasi_static_agreement: realisations per case (0: 10, or 20 with `full`), for a --full
    // run cut to what the time allows
    std::int64_t realisations = 0;
    // quasi_static_agreement: the explicit runs' loading.duration times this (≥ 1; 0: 2, or 1
    // with `full`, the cases' own rate)
    double explicit_slowdown = 0.0;
    // --full calibration: each shipped calibration config with its material file applied.
    std::vector<RunSettings> calibrated;
    // The shipped cases by name (configs/cases/NAME.toml), read by the caller: the failure
    // checks run on them. A check whose case is missing returns no result.
    std::map<std::string, RunSettings> cases;
};

// One interface bond opened monotonically to its break (MODEL.md §7): the work against G_c S
// within 2 %.
VerificationResult verify_ddzm_bond(const std::string& softening);
// A run to failure closes W_ext = U + K + D within 5 %.
std::vector<VerificationResult> verify_energy_balance(const RunSettings& single_fibre);
// Seeds plate.packing.seed + k, k < seeds: the main crack initiates at the hole edge (within
// 2 mean diameters of it) within 20° of θ = ±90° from the load axis (`initiation`), and runs
// across the load (mean angle within 20° of 90°: `path`), each claim in at least its count of
// seeds; a negative count reports the claim's count without judging it.
struct PlateHoleCounts {
    std::int64_t initiation, path;
};
std::vector<VerificationResult> verify_plate_hole_crack(const RunSettings& plate,
                                                        std::int64_t seeds, PlateHoleCounts needed);
// 3-point bending (MODEL.md §8): the main crack starts at the bottom face (its first failed
// disk within 2 mean diameters of it) within one beam height H of mid-span, and grows upward
// (it reaches half the height, at a mean angle of at least 45° to the beam axis).
std::vector<VerificationResult> verify_bending_crack(const RunSettings& bending);
// Strong interface: matrix failure first; weak: debonding first.
std::vector<VerificationResult> verify_fibre_competition(const RunSettings& single_fibre);
// The quasi-static solver against the explicit one (core/quasi_static.hpp), `realisations`
// seeds from each case's packing.seed: per case the mean first-failure load ratio (within 2 %),
// the number of realisations whose first failure is within one mean diameter (at least the
// case's count of `sites_needed`), and the mean peak-load ratio (reported only); beside them,
// reported only, the share within one diameter of the other site or of its mirror image through
// the centre line, and both sites of every realisation. The explicit runs load over
// `explicit_slowdown` times the cases' loading.duration.
struct AgreementCounts {
    std::int64_t single_fibre, plate;
};
std::vector<VerificationResult> verify_quasi_static_agreement(const RunSettings& single_fibre,
                                                              const RunSettings& plate,
                                                              std::int64_t realisations,
                                                              AgreementCounts sites_needed,
                                                              double explicit_slowdown = 1.0);

// A seeded claim measured to hold in `holds` of `seeds` seeds (bench/validate_rates.py), checked
// on n seeds: the count required of them, the largest k that n seeds reach with probability at
// least 0.95 when the claim's rate is the one-sided 95 % Clopper–Pearson lower bound of
// holds/seeds. At that count a check fails by chance on under 5 % of the sets of n seeds if the
// rate is what was measured; 0 when that bound is too low for n seeds to show anything.
struct MeasuredRate {
    std::int64_t holds, seeds;
};
std::int64_t required_count(MeasuredRate measured, std::int64_t n);
std::vector<VerificationCase> verification_cases(const RunSettings& defaults,
                                                 const VerificationOptions& options = {});

} // namespace cdem
