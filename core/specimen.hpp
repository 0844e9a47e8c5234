// The equivalent continuous domain of a run (MODEL.md §1, §2, §8): disks (a triangular lattice or
// a Lubachevsky–Stillinger packing), a hole cut out, fibre phases assigned, beams between close
// pairs — and the quality report of what was built.
#pragma once

#include "bonding.hpp"
#include "bonds.hpp"
#include "geometry.hpp"
#include "packing.hpp"
#include "particles.hpp"
#include "settings.hpp"

#include <cstdint>
#include <vector>

namespace cdem {

struct BondingReport {
    double gap_tolerance;       // ε used [R̄]: chosen for the target coordination, or given
    std::int64_t rattlers;      // disks with fewer than 2 bonds at that ε
    std::int64_t rattler_bonds; // bonds added to them ("bond")
    std::int64_t removed;       // disks removed ("remove")
};

// Bonds chosen by gap (MODEL.md §2). With target_coordination > 0, ε is the gap of the
// (Z N/2)-th closest pair, so that the mean coordination after rattler handling is Z; otherwise ε
// is gap_tolerance. Rattlers (fewer than 2 bonds) are bonded to their nearest unbonded neighbours,
// or removed together with anything their removal leaves with fewer than 2 bonds. Pairs come back
// sorted (i < j); `p` loses the removed disks.
std::vector<Pair> choose_bonds(Particles& p, const BondingSettings& s, BondingReport& report);

struct SpecimenQuality {
    std::int64_t disks, bonds;
    double compacity;                                 // Σ π R² / (box area − hole area)
    double coordination_mean;                         // 2 bonds / disks
    std::vector<std::int64_t> coordination_histogram; // [k]: disks with k bonds
    double radius_mean, radius_cov;                   // realised
    double fabric_xx, fabric_xy, fabric_yy;           // ⟨n ⊗ n⟩ over bonds
    double fabric_anisotropy;                         // F₁ − F₂, its eigenvalue difference
    std::int64_t rattlers;
    double max_overlap;            // largest R_i + R_j − d over all pairs [R̄], ≥ 0
    double gap_tolerance;          // [R̄]
    double fibre_fraction_disks;   // fibre-phase disk area / all disk area
    double fibre_fraction_circles; // fibre circles' area / box area
    std::int64_t n_fibres;
    double min_fibre_gap; // [m], +inf with fewer than 2 fibres
};

struct Specimen {
    Particles particles;
    Bonds bonds;
    Box box;
    std::vector<Circle> holes;
    FibreLayout fibres;
    bool packed;          // a random packing (else a lattice)
    PackingStats packing; // when packed
    BondingReport bonding;
};

// Deterministic in the settings (packing.seed and fibres.seed are separate streams).
// specimen.kind "file" is the caller's to load (core does no I/O): use specimen_from_disks.
Specimen build_specimen(const RunSettings& s);

// A specimen from disks and bonds read elsewhere (a packing file): the beams get the run's
// material; phases and pairs are kept as given.
Specimen specimen_from_disks(Particles disks, const Box& box, const std::vector<Pair>& pairs,
                             const RunSettings& s);

SpecimenQuality specimen_quality(const Specimen& specimen);

// The beam material of each family from [matrix] and [fibre], the interface's by the rule
// interface.beam (interface_material; throws std::invalid_argument for an unknown name).
FamilyMaterials family_materials(const RunSettings& s);
// m = ρ π R² e and J = ½ m R² with each disk's phase density (MODEL.md §1).
void set_phase_densities(Particles& p, const RunSettings& s);

} // namespace cdem
