// Static equilibrium of a bonded model under its boundary sets' final displacements: the
// quasi-static limit of MODEL.md §5 step 1, without inertia or damping. Calibration sweeps solve
// hundreds of elastic problems, and an explicit relaxation of a 10⁴-disk packing to 1e-8 takes
// tens of thousands of steps; a sparse direct solve takes a fraction of a second and is the exact
// answer the relaxation converges to (tests/test_static_solve.cpp checks one against the other).
#pragma once

#include "model.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace cdem {

// Tangent stiffness of beam k at its rest state in the global (x, y, rotation) coordinates of
// disks i then j: the Euler–Bernoulli frame element, the linearisation of MODEL.md §3's energy.
Eigen::Matrix<double, 6, 6> beam_tangent_stiffness(const Bonds& b, std::size_t k);

// Three DOFs per disk, in this order: x, y, rotation.
inline constexpr std::size_t dofs_per_disk = 3;
inline constexpr std::array<std::uint8_t, 3> dof_bit{dof::x, dof::y, dof::rotation};

// Free-DOF index of every (disk, component) in disk order, −1 where held; `count` = free DOFs.
std::vector<std::int64_t> number_free_dofs(const Particles& p, std::int64_t& count);
// The free-DOF indices of the six DOFs of beam k (disk i's x, y, rotation, then disk j's), −1
// where held: where beam_tangent_stiffness's rows and columns go.
std::array<std::int64_t, 6> element_dofs(const Bonds& b, std::size_t k,
                                         const std::vector<std::int64_t>& index);

struct StaticReport {
    std::int64_t dofs;       // free degrees of freedom solved for
    std::int64_t iterations; // modified-Newton corrections applied
    // ‖unbalanced force on free translational DOFs‖ / |reaction of the reference set| at the end,
    // the measure of run_uniaxial_tension's relaxation (unbalanced_force_ratio).
    double unbalanced_force_ratio;
    bool converged;      // the ratio fell below the tolerance
    std::string failure; // non-empty when the stiffness could not be factorised (a mechanism)
};

// Held DOFs of every set go to their final prescribed values (x0 + motion.u, rotation φ0); the
// free DOFs are solved by modified Newton on the tangent stiffness of the reference configuration
// (one Euler–Bernoulli frame element per intact beam, MODEL.md §3, factorised once with a sparse
// LDLᵀ): the residual is the exact co-rotational force of accumulate_beam_forces, so the answer
// is the nonlinear equilibrium, reached at a rate of about the strain per iteration. Forces and
// reactions of `m` are those of the final state; velocities are zero.
StaticReport solve_static(Model& m, const BoundarySet& reference_set, double tolerance,
                          std::int64_t max_iterations);

} // namespace cdem
