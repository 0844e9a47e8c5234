// Analytic verification cases: what `cdem validate` prints and what the tests assert. Each case
// is a pure function returning the measured value, the reference, and the tolerance it is held to.
#pragma once

#include "settings.hpp"

#include <cstdint>
#include <functional>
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

// A case runs one check (most) or several sharing one expensive set-up (packing).
struct VerificationCase {
    std::string name;
    std::string description;
    std::function<std::vector<VerificationResult>()> run;
};
std::vector<VerificationCase> verification_cases(const RunSettings& defaults);

} // namespace cdem
