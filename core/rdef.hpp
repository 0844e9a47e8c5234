// RDEF brittle matrix failure (MODEL.md §7, André et al. 2013): on one snapshot, every matrix
// disk whose particle hydrostatic stress σ_h exceeds the matrix strength σ_f^μ fails and loses
// all its bonds (matrix and interface); the disk stays and interacts by contact. Fibres never
// fail. All disks of a snapshot are judged on the same stresses, in disk-index order, so the
// outcome does not depend on the order of evaluation.
#pragma once

#include "bonds.hpp"
#include "particles.hpp"
#include "stress.hpp"

#include <cstdint>
#include <vector>

namespace cdem {

struct MatrixFailure {
    std::int32_t disk;
    double sigma_h; // [Pa] at the check
};

// The matrix disks of the snapshot with σ_h > strength, skipping those with eligible[k] == 0
// (already failed, or grip disks whose virial misses the support's force), in index order.
// strength ≤ 0: the matrix never fails.
std::vector<MatrixFailure> rdef_failures(const Particles& p, const ParticleStresses& s,
                                         double strength,
                                         const std::vector<std::uint8_t>& eligible);

struct BrokenBond {
    std::int32_t bond;
    double energy; // strain energy the bond held when it broke [J]: dissipated by fracture
};

// Breaks every intact bond with an endpoint among `failed` (flags per disk), in bond order, and
// returns them with the strain energy each held.
std::vector<BrokenBond> break_bonds_of(Bonds& b, const Particles& p,
                                       const std::vector<std::uint8_t>& failed);

} // namespace cdem
