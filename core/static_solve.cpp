#include "static_solve.hpp"

#include "step.hpp"
#include "uniaxial_tension.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <array>
#include <cmath>
#include <vector>

namespace cdem {

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

} // namespace

// U = ½ (ES/L0) ΔL² + (2EI/L0)(θ_i² + θ_iθ_j + θ_j²) with Δα ≈ (v_j − v_i)/L0 in the chord frame,
// rotated to global coordinates. In the store's stiffnesses a = ES/L0 and k_b = 2EI/L0:
// 12EI/L0³ = 6k_b/L0², 6EI/L0² = 3k_b/L0, 4EI/L0 = 2k_b, 2EI/L0 = k_b.
Eigen::Matrix<double, 6, 6> beam_tangent_stiffness(const Bonds& b, std::size_t k) {
    const double L = b.length0[k], a = b.axial_stiffness[k], kb = b.bending_stiffness[k];
    const double b12 = 6.0 * kb / (L * L), b6 = 3.0 * kb / L, b4 = 2.0 * kb, b2 = kb;
    Eigen::Matrix<double, 6, 6> local;
    // (u_i, v_i, θ_i, u_j, v_j, θ_j): axial, transverse, rotation
    local << a, 0, 0, -a, 0, 0,    //
        0, b12, b6, 0, -b12, b6,   //
        0, b6, b4, 0, -b6, b2,     //
        -a, 0, 0, a, 0, 0,         //
        0, -b12, -b6, 0, b12, -b6, //
        0, b6, b2, 0, -b6, b4;
    const double c = b.dir0_x[k], s = b.dir0_y[k];
    Eigen::Matrix<double, 6, 6> rotate = Eigen::Matrix<double, 6, 6>::Zero();
    for (int n = 0; n < 2; ++n) {
        const int o = 3 * n;
        rotate(o, o) = c, rotate(o, o + 1) = s;
        rotate(o + 1, o) = -s, rotate(o + 1, o + 1) = c;
        rotate(o + 2, o + 2) = 1.0;
    }
    return rotate.transpose() * local * rotate;
}

std::vector<std::int64_t> number_free_dofs(const Particles& p, std::int64_t& count) {
    std::vector<std::int64_t> index(p.size() * dofs_per_disk, -1);
    count = 0;
    for (std::size_t d = 0; d < p.size(); ++d)
        for (std::size_t c = 0; c < dofs_per_disk; ++c)
            if (!(p.held[d] & dof_bit[c]))
                index[d * dofs_per_disk + c] = count++;
    return index;
}

std::array<std::int64_t, 6> element_dofs(const Bonds& b, std::size_t k,
                                         const std::vector<std::int64_t>& index) {
    std::array<std::int64_t, 6> out{};
    const std::array<std::size_t, 2> disk{static_cast<std::size_t>(b.i[k]),
                                          static_cast<std::size_t>(b.j[k])};
    for (std::size_t r = 0; r < 6; ++r)
        out[r] = index[disk[r / 3] * dofs_per_disk + r % 3];
    return out;
}

namespace {

double residual_component(const Particles& p, std::size_t disk, std::size_t c) {
    return c == 0 ? p.fx[disk] : c == 1 ? p.fy[disk] : p.torque[disk];
}

} // namespace

StaticReport solve_static(Model& m, const BoundarySet& reference_set, double tolerance,
                          std::int64_t max_iterations) {
    Particles& p = m.particles;
    StaticReport report{0, 0, 0.0, false, {}};
    for (auto* v : {&p.vx, &p.vy, &p.omega})
        std::fill(v->begin(), v->end(), 0.0);
    for (const auto& set : m.boundaries)
        for (auto d : set.members) {
            const auto k = static_cast<std::size_t>(d);
            if (set.held & dof::x)
                p.x[k] = p.x0[k] + set.motion.ux;
            if (set.held & dof::y)
                p.y[k] = p.y0[k] + set.motion.uy;
            if (set.held & dof::rotation)
                p.phi[k] = p.phi0[k];
        }
    std::int64_t n = 0;
    const auto index = number_free_dofs(p, n);
    report.dofs = n;

    Triplets entries;
    entries.reserve(m.bonds.size() * 36);
    for (std::size_t k = 0; k < m.bonds.size(); ++k) {
        if (m.bonds.state[k] != BondState::intact)
            continue;
        const auto K = beam_tangent_stiffness(m.bonds, k);
        const auto dofs = element_dofs(m.bonds, k, index);
        for (int r = 0; r < 6; ++r) {
            if (dofs[r] < 0)
                continue;
            for (int c = 0; c < 6; ++c)
                if (dofs[c] >= 0 && K(r, c) != 0.0)
                    entries.emplace_back(dofs[r], dofs[c], K(r, c));
        }
    }
    Eigen::SparseMatrix<double> K(n, n);
    K.setFromTriplets(entries.begin(), entries.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(K);
    compute_initial_forces(m);
    report.unbalanced_force_ratio = unbalanced_force_ratio(m, reference_set);
    if (solver.info() != Eigen::Success) {
        report.failure = "the stiffness matrix of the free DOFs is singular: some disks or "
                         "clusters are not tied to the held sets (a mechanism)";
        return report;
    }
    // The stagnation test weighs torques by 1/R̄ so that both kinds of residual count in newtons.
    double radius_sum = 0.0;
    for (double r : p.radius)
        radius_sum += r;
    const double torque_weight = static_cast<double>(p.size()) / radius_sum;
    Eigen::VectorXd weight = Eigen::VectorXd::Ones(n);
    for (std::size_t d = 0; d < p.size(); ++d)
        if (const auto f = index[d * dofs_per_disk + 2]; f >= 0)
            weight[f] = torque_weight;
    Eigen::VectorXd residual(n);
    auto gather_residual = [&] {
        for (std::size_t d = 0; d < p.size(); ++d)
            for (std::size_t c = 0; c < dofs_per_disk; ++c)
                if (const auto f = index[d * dofs_per_disk + c]; f >= 0)
                    residual[f] = residual_component(p, d, c);
        return residual.cwiseProduct(weight).norm();
    };
    double residual_size = gather_residual();
    while (report.iterations < max_iterations && report.unbalanced_force_ratio >= tolerance) {
        // The internal force is −K u to first order: F(u + du) = 0 gives K du = F(u).
        const Eigen::VectorXd du = solver.solve(residual);
        if (!du.allFinite()) {
            report.failure = "the static solve produced non-finite displacements (a mechanism)";
            return report;
        }
        for (std::size_t d = 0; d < p.size(); ++d) {
            const auto base = d * dofs_per_disk;
            if (index[base] >= 0)
                p.x[d] += du[index[base]];
            if (index[base + 1] >= 0)
                p.y[d] += du[index[base + 1]];
            if (index[base + 2] >= 0)
                p.phi[d] += du[index[base + 2]];
        }
        compute_initial_forces(m);
        ++report.iterations;
        report.unbalanced_force_ratio = unbalanced_force_ratio(m, reference_set);
        // Round-off floor reached (or NaN): a further correction cannot reduce the residual.
        const double previous = residual_size;
        residual_size = gather_residual();
        if (!(residual_size < previous))
            break;
    }
    report.converged = report.unbalanced_force_ratio < tolerance;
    return report;
}

} // namespace cdem
