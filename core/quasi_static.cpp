// Eigen's dense products would split over OpenMP's threads (omp_get_max_threads, not
// parallel::threads()): the capacitance work of ldlt_update stays on the run's one thread, and its
// sums in one order whatever the machine. This file is the only one with dynamic dense matrices.
#define EIGEN_DONT_PARALLELIZE
#include "quasi_static.hpp"

#include "feasibility.hpp"

#include "boundary.hpp"
#include "mesoscale.hpp"
#include "rdef.hpp"
#include "static_solve.hpp"
#include "tools.hpp"
#include "uniaxial_tension.hpp"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>

namespace cdem {

// ---------------------------------------------------------------------------------------------
// The saw-tooth law.

namespace {

// The teeth whose peaks lie on the envelope c: tooth k meets it at κ_k, where it has fallen by k
// equal traction steps from σ_c towards t(κ_b), and jumps there to D_{k+1} = D(κ_{k+1}).
SawTooth teeth_on(const InterfaceCurve& c, double break_damage, std::size_t n) {
    const double kappa_break = interface_break_opening(c, break_damage);
    const double traction_break = interface_traction(c, kappa_break);
    auto opening_at_traction = [&](double t) {
        if (c.softening == Softening::exponential)
            return c.onset - (c.failure - c.onset) * std::log(t / c.strength);
        return c.failure - (t / c.strength) * (c.failure - c.onset);
    };
    SawTooth out{std::vector<double>(n, 0.0), std::vector<double>(n, c.onset), c.onset};
    for (std::size_t k = 1; k < n; ++k) {
        const double t = c.strength - static_cast<double>(k) / static_cast<double>(n) *
                                          (c.strength - traction_break);
        out.jump_opening[k] = opening_at_traction(t);
        out.damage[k] = interface_damage(c, out.jump_opening[k]);
    }
    return out;
}

} // namespace

SawTooth saw_tooth(const InterfaceLaw& law, double k0, int teeth) {
    if (teeth < 2)
        throw std::invalid_argument("saw_tooth: teeth = " + std::to_string(teeth) +
                                    "; accepted: at least 2 (one tooth peaks at σ_c and "
                                    "dissipates only ½ σ_c δ_0)");
    const auto n = static_cast<std::size_t>(teeth);
    // Peaks on the envelope dissipate a left Riemann sum of ∫ ½ k_0 κ² dD, less than G_c: the
    // envelope is stretched (its G_c raised, Rots et al. 2008) until the teeth dissipate G_c.
    // The dissipation grows with the stretch; bisection to the last bits.
    auto dissipation_with = [&](double energy) {
        InterfaceLaw stretched = law;
        stretched.fracture_energy = energy;
        return saw_tooth_dissipation(teeth_on(interface_curve(stretched, k0), law.break_damage, n),
                                     k0);
    };
    const double onset = law.strength / k0;
    // the largest G_c the cut envelope can take up (interface_law_error's bound)
    double lo = law.fracture_energy,
           hi = law.strength * onset * (1.0 / (1.0 - law.break_damage) - 0.5) * (1.0 - 1e-9);
    if (!(dissipation_with(hi) >= law.fracture_energy))
        throw std::invalid_argument(
            "saw_tooth: " + std::to_string(teeth) +
            " teeth cannot dissipate G_c = " + std::to_string(law.fracture_energy) +
            " J/m^2 with their peaks on the envelope: use more teeth");
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (dissipation_with(mid) < law.fracture_energy ? lo : hi) = mid;
    }
    InterfaceLaw stretched = law;
    stretched.fracture_energy = hi;
    return teeth_on(interface_curve(stretched, k0), law.break_damage, n);
}

double saw_tooth_dissipation(const SawTooth& t, double k0) {
    double e = 0.0;
    for (std::size_t k = 0; k < t.damage.size(); ++k) {
        const double next = k + 1 < t.damage.size() ? t.damage[k + 1] : 1.0;
        e += 0.5 * k0 * t.jump_opening[k] * t.jump_opening[k] * (next - t.damage[k]);
    }
    return e;
}

const char* linear_solver_name(LinearSolver s) {
    switch (s) {
    case LinearSolver::ldlt:
        return "ldlt";
    case LinearSolver::cg:
        return "cg";
    case LinearSolver::stale_ldlt:
        return "stale_ldlt";
    case LinearSolver::llt:
        return "llt";
    case LinearSolver::ldlt_update:
        return "ldlt_update";
    }
    return "?";
}

const char* fill_ordering_name(FillOrdering o) {
    return o == FillOrdering::amd ? "amd" : "nested_dissection";
}

// ---------------------------------------------------------------------------------------------
// The network's stiffness on a fixed pattern.

NetworkStiffness::NetworkStiffness(const Model& m, const std::vector<std::int32_t>& disk_order) {
    const Bonds& b = m.bonds;
    const Particles& p = m.particles;
    if (disk_order.empty())
        index_ = number_free_dofs(p, free_);
    else {
        if (disk_order.size() != p.size())
            throw std::invalid_argument("NetworkStiffness: an order of " +
                                        std::to_string(disk_order.size()) + " disks for " +
                                        std::to_string(p.size()));
        index_.assign(p.size() * dofs_per_disk, -1);
        free_ = 0;
        for (const std::int32_t d : disk_order)
            for (std::size_t c = 0; c < dofs_per_disk; ++c)
                if (!(p.held[static_cast<std::size_t>(d)] & dof_bit[c]))
                    index_[static_cast<std::size_t>(d) * dofs_per_disk + c] = free_++;
    }
    element_.resize(b.size());
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(b.size() * 36 + static_cast<std::size_t>(free_));
    for (std::int64_t f = 0; f < free_; ++f)
        entries.emplace_back(f, f, 0.0);
    for (std::size_t k = 0; k < b.size(); ++k) {
        element_[k] = beam_tangent_stiffness(b, k);
        const auto dofs = element_dofs(b, k, index_);
        for (int r = 0; r < 6; ++r)
            for (int c = 0; c < 6; ++c)
                if (dofs[r] >= 0 && dofs[c] >= 0)
                    entries.emplace_back(dofs[r], dofs[c], 0.0);
    }
    k_.resize(free_, free_);
    k_.setFromTriplets(entries.begin(), entries.end());
    k_.makeCompressed();
    // Where each element entry lands in the value array: assembly is then a loop of additions
    // in bond order, the same sums every round.
    auto position = [&](std::int64_t row, std::int64_t col) {
        const int* begin = k_.innerIndexPtr() + k_.outerIndexPtr()[col];
        const int* end = k_.innerIndexPtr() + k_.outerIndexPtr()[col + 1];
        const int* at = std::lower_bound(begin, end, static_cast<int>(row));
        return static_cast<std::int32_t>(at - k_.innerIndexPtr());
    };
    slot_.assign(b.size() * 36, -1);
    for (std::size_t k = 0; k < b.size(); ++k) {
        const auto dofs = element_dofs(b, k, index_);
        for (int r = 0; r < 6; ++r)
            for (int c = 0; c < 6; ++c)
                if (dofs[r] >= 0 && dofs[c] >= 0)
                    slot_[k * 36 + static_cast<std::size_t>(6 * r + c)] =
                        position(dofs[r], dofs[c]);
    }
    diagonal_.resize(static_cast<std::size_t>(free_));
    for (std::int64_t f = 0; f < free_; ++f)
        diagonal_[static_cast<std::size_t>(f)] = position(f, f);
    // The terms of each value position, bond by bond: counted, then filled in bond order. A
    // term is coded bond · 36 + entry in 32 bits.
    if (b.size() > std::numeric_limits<std::uint32_t>::max() / 36)
        throw std::invalid_argument("NetworkStiffness: " + std::to_string(b.size()) +
                                    " bonds; the quasi-static solver takes at most " +
                                    std::to_string(std::numeric_limits<std::uint32_t>::max() / 36));
    const auto positions = static_cast<std::size_t>(k_.nonZeros());
    term_start_.assign(positions + 1, 0);
    for (const std::int32_t at : slot_)
        if (at >= 0)
            ++term_start_[static_cast<std::size_t>(at) + 1];
    for (std::size_t v = 0; v < positions; ++v)
        term_start_[v + 1] += term_start_[v];
    term_.resize(static_cast<std::size_t>(term_start_.back()));
    {
        std::vector<std::int32_t> fill(term_start_.begin(), term_start_.end() - 1);
        for (std::size_t k = 0; k < b.size(); ++k)
            for (int r = 0; r < 6; ++r)
                for (int c = 0; c < 6; ++c)
                    if (const std::int32_t at = slot_[k * 36 + static_cast<std::size_t>(6 * r + c)];
                        at >= 0)
                        term_[static_cast<std::size_t>(fill[static_cast<std::size_t>(at)]++)] =
                            static_cast<std::uint32_t>(k * 36 +
                                                       static_cast<std::size_t>(6 * c + r));
    }
    position_dof_.assign(positions, -1);
    for (std::size_t f = 0; f < diagonal_.size(); ++f)
        position_dof_[static_cast<std::size_t>(diagonal_[f])] = static_cast<std::int32_t>(f);
    dof_disk_.assign(static_cast<std::size_t>(free_), -1);
    for (std::size_t x = 0; x < index_.size(); ++x)
        if (index_[x] >= 0)
            dof_disk_[static_cast<std::size_t>(index_[x])] =
                static_cast<std::int32_t>(x / dofs_per_disk);
    stale_.assign(positions, 0);
    // Each DOF's own diagonal of the intact network (translations and rotations differ by R²):
    // the scale of its spring below.
    intact_diagonal_.assign(static_cast<std::size_t>(free_), 0.0);
    assemble(std::vector<double>(b.size(), 1.0), std::vector<std::uint8_t>(m.particles.size(), 1));
    for (std::size_t f = 0; f < diagonal_.size(); ++f) {
        const double d = k_.valuePtr()[diagonal_[f]];
        if (!(d > 0.0))
            throw std::runtime_error("quasi-static solver: free DOF " + std::to_string(f) +
                                     " has no stiffness in the intact network (a disk without "
                                     "bonds): nothing ties it to the specimen");
        intact_diagonal_[f] = d;
    }
    // The values above hold no springs (the intact diagonals were zero): the next assembly is
    // a whole one.
    assembled_scale_.clear();
    assembled_grounded_.clear();
}

void NetworkStiffness::assemble(const std::vector<double>& scale,
                                const std::vector<std::uint8_t>& grounded) {
    if (assembled_scale_.size() != scale.size() || assembled_grounded_.size() != grounded.size())
        return assemble_all(scale, grounded);
    // The positions whose terms changed: a bond's 36 (fewer where held), a disk's diagonals.
    for (std::size_t k = 0; k < scale.size(); ++k)
        if (scale[k] != assembled_scale_[k])
            for (std::size_t e = 0; e < 36; ++e)
                if (const std::int32_t at = slot_[k * 36 + e]; at >= 0)
                    mark(at);
    for (std::size_t d = 0; d < grounded.size(); ++d)
        if (grounded[d] != assembled_grounded_[d])
            for (std::size_t c = 0; c < dofs_per_disk; ++c)
                if (const auto f = index_[d * dofs_per_disk + c]; f >= 0)
                    mark(diagonal_[static_cast<std::size_t>(f)]);
    // Each summed again as assemble_all sums it: from zero, bond by bond, then the spring.
    double* value = k_.valuePtr();
    for (const std::int32_t at : stale_positions_) {
        const auto v = static_cast<std::size_t>(at);
        double sum = 0.0;
        for (auto t = term_start_[v]; t < term_start_[v + 1]; ++t) {
            const std::uint32_t term = term_[static_cast<std::size_t>(t)];
            const std::size_t k = term / 36;
            if (scale[k] != 0.0)
                sum += scale[k] * element_[k].data()[term % 36];
        }
        if (const std::int32_t f = position_dof_[v]; f >= 0) {
            const auto dof = static_cast<std::size_t>(f);
            sum += (grounded[static_cast<std::size_t>(dof_disk_[dof])] ? mechanism_guard : 1.0) *
                   intact_diagonal_[dof];
        }
        value[v] = sum;
        stale_[v] = 0;
    }
    stale_positions_.clear();
    assembled_scale_ = scale;
    assembled_grounded_ = grounded;
}

void NetworkStiffness::mark(std::int32_t position) {
    if (!stale_[static_cast<std::size_t>(position)]) {
        stale_[static_cast<std::size_t>(position)] = 1;
        stale_positions_.push_back(position);
    }
}

void NetworkStiffness::assemble_all(const std::vector<double>& scale,
                                    const std::vector<std::uint8_t>& grounded) {
    double* value = k_.valuePtr();
    std::fill(value, value + k_.nonZeros(), 0.0);
    for (std::size_t k = 0; k < element_.size(); ++k) {
        if (scale[k] == 0.0)
            continue;
        const double* e = element_[k].data(); // column-major: e[6c + r] = K(r, c)
        for (int r = 0; r < 6; ++r)
            for (int c = 0; c < 6; ++c)
                if (const std::int32_t at = slot_[k * 36 + static_cast<std::size_t>(6 * r + c)];
                    at >= 0)
                    value[at] += scale[k] * e[6 * c + r];
    }
    // The floating clusters' springs and the mechanism guard (quasi_static.hpp, top), each a
    // fraction of the DOF's own intact diagonal.
    for (std::size_t d = 0; d < grounded.size(); ++d)
        for (std::size_t c = 0; c < dofs_per_disk; ++c)
            if (const auto f = index_[d * dofs_per_disk + c]; f >= 0) {
                const auto at = static_cast<std::size_t>(f);
                value[diagonal_[at]] +=
                    (grounded[d] ? mechanism_guard : 1.0) * intact_diagonal_[at];
            }
    assembled_scale_ = scale;
    assembled_grounded_ = grounded;
}

// ---------------------------------------------------------------------------------------------
// The fill-reducing order.

std::vector<std::int32_t> fill_reducing_disk_order(const Model& m, FillOrdering o) {
    // On the disk graph (a disk's three DOFs share their neighbours): AMD, or geometric nested
    // dissection (George 1973, on the disks' reference positions: a part's disks bonded across
    // its median cut are its separator and come after both halves, so the fill of a 2D network
    // grows as n log n and the factorisation as n^1.5). Either is a pure function of the
    // positions, the bonds and the indices (ties broken by index).
    const Particles& p = m.particles;
    const Bonds& b = m.bonds;
    const std::size_t n = p.size();
    std::vector<std::int32_t> start(n + 1, 0), next;
    for (std::size_t k = 0; k < b.size(); ++k) {
        ++start[static_cast<std::size_t>(b.i[k]) + 1];
        ++start[static_cast<std::size_t>(b.j[k]) + 1];
    }
    for (std::size_t d = 0; d < n; ++d)
        start[d + 1] += start[d];
    next.resize(static_cast<std::size_t>(start[n]));
    {
        std::vector<std::int32_t> fill(start.begin(), start.end() - 1);
        for (std::size_t k = 0; k < b.size(); ++k) {
            next[static_cast<std::size_t>(fill[static_cast<std::size_t>(b.i[k])]++)] = b.j[k];
            next[static_cast<std::size_t>(fill[static_cast<std::size_t>(b.j[k])]++)] = b.i[k];
        }
    }
    constexpr std::size_t leaf = 8; // parts this small are numbered as they are
    std::vector<std::int32_t> disks(n), sequence;
    std::iota(disks.begin(), disks.end(), 0);
    sequence.reserve(n);
    std::vector<std::uint8_t> side(n, 0); // 1 lower half, 2 upper half of the part being cut
    auto dissect = [&](auto&& self, std::vector<std::int32_t> part) -> void {
        if (part.size() <= leaf) {
            sequence.insert(sequence.end(), part.begin(), part.end());
            return;
        }
        double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
        for (const std::int32_t d : part) {
            const auto k = static_cast<std::size_t>(d);
            x0 = std::min(x0, p.x0[k]), x1 = std::max(x1, p.x0[k]);
            y0 = std::min(y0, p.y0[k]), y1 = std::max(y1, p.y0[k]);
        }
        const std::vector<double>& along = x1 - x0 >= y1 - y0 ? p.x0 : p.y0;
        std::sort(part.begin(), part.end(), [&](std::int32_t a, std::int32_t c) {
            const double u = along[static_cast<std::size_t>(a)],
                         w = along[static_cast<std::size_t>(c)];
            return u < w || (u == w && a < c);
        });
        const std::size_t half = part.size() / 2;
        for (std::size_t at = 0; at < part.size(); ++at)
            side[static_cast<std::size_t>(part[at])] = at < half ? 1 : 2;
        std::vector<std::int32_t> lower,
            upper(part.begin() + static_cast<std::ptrdiff_t>(half), part.end()), separator;
        for (std::size_t at = 0; at < half; ++at) {
            const auto d = static_cast<std::size_t>(part[at]);
            bool cut = false;
            for (std::int32_t q = start[d]; q < start[d + 1] && !cut; ++q)
                cut = side[static_cast<std::size_t>(next[static_cast<std::size_t>(q)])] == 2;
            (cut ? separator : lower).push_back(part[at]);
        }
        for (const std::int32_t d : part)
            side[static_cast<std::size_t>(d)] = 0;
        part.clear();
        part.shrink_to_fit();
        self(self, std::move(lower));
        self(self, std::move(upper));
        std::sort(separator.begin(), separator.end());
        sequence.insert(sequence.end(), separator.begin(), separator.end());
    };
    if (o == FillOrdering::amd) {
        // Eigen's AMD on the disk graph gives P⁻¹: position → disk
        std::vector<Eigen::Triplet<double>> entries;
        entries.reserve(next.size() + n);
        for (std::size_t d = 0; d < n; ++d) {
            entries.emplace_back(static_cast<int>(d), static_cast<int>(d), 1.0);
            for (std::int32_t q = start[d]; q < start[d + 1]; ++q)
                entries.emplace_back(next[static_cast<std::size_t>(q)], static_cast<int>(d), 1.0);
        }
        Eigen::SparseMatrix<double> graph(static_cast<Eigen::Index>(n),
                                          static_cast<Eigen::Index>(n));
        graph.setFromTriplets(entries.begin(), entries.end());
        Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
        Eigen::AMDOrdering<int>()(graph, inverse);
        return {inverse.indices().data(), inverse.indices().data() + n};
    }
    dissect(dissect, std::move(disks));
    return sequence;
}

// ---------------------------------------------------------------------------------------------
// The linear solvers.

namespace {

using Factor =
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>>;
using CholeskyFactor =
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Upper, Eigen::NaturalOrdering<int>>;

// Work per solve of the dense capacitance system against the sparse work of the factorisation,
// per counted operation: Eigen's blocked dense LU runs about ten times the flop rate of the
// simplicial (scalar, scattered) factorisation.
constexpr double dense_weight = 0.1;
// Below this reciprocal condition number of I + Δ G the correction is dropped for a factorisation.
constexpr double capacitance_rcond = 1e-8;

[[noreturn]] void not_converged(const char* what, std::int64_t iterations, double residual) {
    throw std::runtime_error(std::string("quasi-static solver: ") + what + " did not converge in " +
                             std::to_string(iterations) + " iterations (relative residual " +
                             std::to_string(residual) + ")");
}

} // namespace

struct NetworkSolver::Impl {
    LinearSolver kind;
    QuasiStaticOptions options;
    Factor ldlt;
    CholeskyFactor llt;
    bool analysed = false, factor_current = false;
    Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>>
        cg;
    const Eigen::SparseMatrix<double>* matrix = nullptr;
    std::vector<std::int32_t> diagonal_at; // per DOF, its diagonal's value position

    // ldlt_update: the values at the factorisation, the DOFs T in the order they first
    // differed, L⁻¹ e_t per t ∈ T (sparse: row, value, rows ascending), G = Eᵀ K₀⁻¹ E, Δ on T
    // and the factorised capacitance I + Δ G.
    std::vector<double> base;
    std::vector<std::int32_t> touched, slot; // slot[dof] = its place in `touched`, −1 if none
    std::vector<std::vector<std::pair<std::int32_t, double>>> column;
    Eigen::MatrixXd g;
    Eigen::SparseMatrix<double> delta;
    Eigen::VectorXd scaling; // √ of K₀'s diagonal on T
    Eigen::PartialPivLU<Eigen::MatrixXd> capacitance;
    bool corrected = false;              // the solves apply the correction
    double factor_cost = 0.0;            // Σ c_j² of the current factor
    double cycle_cost = 0.0;             // factor_cost + the corrections' costs since
    std::int64_t cycle_rounds = 0;       // rounds since the factorisation, that one included
    double column_nonzeros = 0.0;        // Σ nnz(L⁻¹ e_t) over T
    double path_cost = 0.0, paths = 0.0; // Σ of a forward column's work, and their count
    Eigen::VectorXd work;                // dense scratch, zero between uses

    void first_matrix(const Eigen::SparseMatrix<double>& k);
    void factorise(QuasiStaticStats& stats);
    Eigen::VectorXd direct_solve(const Eigen::VectorXd& b) const {
        return kind == LinearSolver::llt ? Eigen::VectorXd(llt.solve(b))
                                         : Eigen::VectorXd(ldlt.solve(b));
    }
    // ldlt_update: the correction for the current values, or false if a fresh factorisation is
    // the cheaper (or the safer) way.
    bool correct(QuasiStaticStats& stats);
    Eigen::VectorXd corrected_solve(const Eigen::VectorXd& b) const;
};

void NetworkSolver::Impl::first_matrix(const Eigen::SparseMatrix<double>& k) {
    const auto n = static_cast<std::size_t>(k.rows());
    slot.assign(n, -1);
    work = Eigen::VectorXd::Zero(k.rows());
    diagonal_at.resize(n);
    for (std::size_t c = 0; c < n; ++c) {
        const int* begin = k.innerIndexPtr() + k.outerIndexPtr()[c];
        const int* end = k.innerIndexPtr() + k.outerIndexPtr()[c + 1];
        diagonal_at[c] = static_cast<std::int32_t>(
            std::lower_bound(begin, end, static_cast<int>(c)) - k.innerIndexPtr());
    }
}

void NetworkSolver::Impl::factorise(QuasiStaticStats& stats) {
    const bool cholesky = kind == LinearSolver::llt;
    if (!analysed) {
        if (cholesky)
            llt.analyzePattern((*matrix));
        else
            ldlt.analyzePattern((*matrix));
        analysed = true;
    }
    if (cholesky)
        llt.factorize((*matrix));
    else
        ldlt.factorize((*matrix));
    ++stats.factorisations;
    if ((cholesky ? llt.info() : ldlt.info()) != Eigen::Success)
        throw std::runtime_error(std::string("quasi-static solver: the ") +
                                 (cholesky ? "LL^T" : "LDL^T") +
                                 " factorisation of the network stiffness failed (" +
                                 std::to_string((*matrix).rows()) + " free DOFs)");
    if (stats.factor_nonzeros == 0) {
        // the factor's size and work: the same pattern every time
        const auto& l =
            cholesky ? llt.matrixL().nestedExpression() : ldlt.matrixL().nestedExpression();
        double flops = 0.0;
        for (Eigen::Index c = 0; c < l.outerSize(); ++c) {
            const double below = static_cast<double>(l.outerIndexPtr()[c + 1] -
                                                     l.outerIndexPtr()[c] - (cholesky ? 1 : 0));
            flops += below * below;
        }
        stats.factor_nonzeros = l.nonZeros() - (cholesky ? l.rows() : 0);
        stats.factor_flops = flops;
    }
    factor_cost = stats.factor_flops;
    // a fresh factor: no correction
    base.assign((*matrix).valuePtr(), (*matrix).valuePtr() + (*matrix).nonZeros());
    for (const std::int32_t t : touched)
        slot[static_cast<std::size_t>(t)] = -1;
    touched.clear();
    column.clear();
    g.resize(0, 0);
    delta.resize(0, 0);
    corrected = false;
    cycle_cost = factor_cost;
    cycle_rounds = 1;
    column_nonzeros = 0.0;
}

bool NetworkSolver::Impl::correct(QuasiStaticStats& stats) {
    const auto& p = *matrix;
    const double* v = p.valuePtr();
    // T grows by the DOFs whose diagonal now differs from K₀'s: a bond's stiffness change moves
    // the diagonal of each of its DOFs (every diagonal entry of a frame element is positive), a
    // spring only the diagonal. Should rounding hide one, Δ misses it and the residual check of
    // the solve catches it.
    std::vector<std::int32_t> fresh;
    for (std::size_t c = 0; c < diagonal_at.size(); ++c)
        if (slot[c] < 0 && v[diagonal_at[c]] != base[static_cast<std::size_t>(diagonal_at[c])])
            fresh.push_back(static_cast<std::int32_t>(c));
    if (touched.empty() && fresh.empty()) {
        corrected = false; // K = K₀: the factor is exact
        return true;
    }
    // The estimated cost of this round's correction, against the average since the factorisation
    // (refactorise when the marginal cost passes the average: the least mean cost per round).
    const double r = static_cast<double>(touched.size() + fresh.size());
    const double per_column =
        touched.empty() ? 0.0 : column_nonzeros / static_cast<double>(touched.size());
    const double path = paths > 0.0 ? path_cost / paths : 0.0;
    const double cost = dense_weight * (2.0 / 3.0) * r * r * r +
                        static_cast<double>(fresh.size()) * (path + r * per_column) +
                        4.0 * r * per_column;
    if (cost > cycle_cost / static_cast<double>(cycle_rounds))
        return false;
    // L⁻¹ e_t of each new DOF: the path from t to the root of the elimination tree (the parent
    // of column j is its first row below the diagonal), in ascending rows
    const auto& l = ldlt.matrixL().nestedExpression();
    const int* lp = l.outerIndexPtr();
    const int* li = l.innerIndexPtr();
    const double* lx = l.valuePtr();
    const auto& d = ldlt.vectorD();
    for (const std::int32_t t : fresh) {
        std::vector<std::pair<std::int32_t, double>> col;
        work[t] = 1.0;
        double done = 0.0;
        for (int j = t; j >= 0; j = lp[j] < lp[j + 1] ? li[lp[j]] : -1) {
            const double y = work[j];
            work[j] = 0.0;
            col.emplace_back(j, y);
            for (int q = lp[j]; q < lp[j + 1]; ++q)
                work[li[q]] -= lx[q] * y;
            done += lp[j + 1] - lp[j];
        }
        path_cost += done;
        paths += 1.0;
        slot[static_cast<std::size_t>(t)] = static_cast<std::int32_t>(touched.size());
        touched.push_back(t);
        column_nonzeros += static_cast<double>(col.size());
        column.push_back(std::move(col));
    }
    // G's new rows and columns: G_ab = Σ_j y_a[j] y_b[j] / D_j, scattered a against each b
    const auto n = static_cast<Eigen::Index>(touched.size());
    const Eigen::Index old = g.rows();
    Eigen::MatrixXd grown(n, n);
    grown.topLeftCorner(old, old) = g;
    for (Eigen::Index a = old; a < n; ++a) {
        for (const auto& [j, y] : column[static_cast<std::size_t>(a)])
            work[j] = y / d[j];
        for (Eigen::Index b = 0; b <= a; ++b) {
            double sum = 0.0;
            for (const auto& [j, y] : column[static_cast<std::size_t>(b)])
                sum += y * work[j];
            grown(a, b) = grown(b, a) = sum;
        }
        for (const auto& [j, y] : column[static_cast<std::size_t>(a)])
            work[j] = 0.0;
    }
    g = std::move(grown);
    // Δ = K − K₀ on T, sparse (the entries of the bonds that changed)
    std::vector<Eigen::Triplet<double>> entries;
    for (Eigen::Index b = 0; b < n; ++b) {
        const int c = touched[static_cast<std::size_t>(b)];
        for (Eigen::Index q = p.outerIndexPtr()[c]; q < p.outerIndexPtr()[c + 1]; ++q)
            if (const std::int32_t a = slot[static_cast<std::size_t>(p.innerIndexPtr()[q])];
                a >= 0 && v[q] != base[static_cast<std::size_t>(q)])
                entries.emplace_back(a, static_cast<int>(b),
                                     v[q] - base[static_cast<std::size_t>(q)]);
    }
    delta.resize(n, n);
    delta.setFromTriplets(entries.begin(), entries.end());
    // The capacitance in DOFs scaled by √(K₀ diagonal), S⁻¹(I + Δ G)S: translations and
    // rotations differ by R² in stiffness, which would make an unscaled condition number
    // meaningless.
    scaling.resize(n);
    for (Eigen::Index a = 0; a < n; ++a)
        scaling[a] = std::sqrt(
            base[static_cast<std::size_t>(diagonal_at[static_cast<std::size_t>(touched[a])])]);
    Eigen::MatrixXd m = delta * g;
    for (Eigen::Index c = 0; c < n; ++c)
        for (Eigen::Index a = 0; a < n; ++a)
            m(a, c) = (a == c ? 1.0 : 0.0) + m(a, c) * scaling[c] / scaling[a];
    capacitance.compute(m);
    if (!(capacitance.rcond() >= capacitance_rcond))
        return false;
    corrected = true;
    cycle_cost += cost;
    ++cycle_rounds;
    stats.largest_correction = std::max<std::int64_t>(stats.largest_correction, n);
    return true;
}

Eigen::VectorXd NetworkSolver::Impl::corrected_solve(const Eigen::VectorXd& b) const {
    // K⁻¹b = Pᵀ L⁻ᵀ D⁻¹ (f − Σ_t z_t L⁻¹e_t), f = L⁻¹ P b, (I + Δ G) z = Δ s, s_t = (L⁻¹e_t)ᵀ D⁻¹ f
    Eigen::VectorXd f = b;
    ldlt.matrixL().solveInPlace(f);
    const auto& d = ldlt.vectorD();
    const auto n = static_cast<Eigen::Index>(touched.size());
    Eigen::VectorXd s(n);
    for (Eigen::Index a = 0; a < n; ++a) {
        double sum = 0.0;
        for (const auto& [j, y] : column[static_cast<std::size_t>(a)])
            sum += y * f[j] / d[j];
        s[a] = sum;
    }
    const Eigen::VectorXd z =
        scaling.asDiagonal() * capacitance.solve(scaling.cwiseInverse().asDiagonal() * (delta * s));
    for (Eigen::Index a = 0; a < n; ++a)
        for (const auto& [j, y] : column[static_cast<std::size_t>(a)])
            f[j] -= z[a] * y;
    f = f.cwiseQuotient(d);
    ldlt.matrixU().solveInPlace(f);
    return f;
}

NetworkSolver::NetworkSolver(LinearSolver kind, const QuasiStaticOptions& options)
    : impl_(std::make_unique<Impl>()) {
    impl_->kind = kind;
    impl_->options = options;
    impl_->cg.setTolerance(options.relative_residual);
    impl_->cg.setMaxIterations(options.max_iterations);
}

NetworkSolver::~NetworkSolver() = default;

void NetworkSolver::update(const Eigen::SparseMatrix<double>& k) {
    Impl& s = *impl_;
    s.matrix = &k;
    if (s.kind == LinearSolver::cg) {
        s.cg.compute(k);
        ++stats_.factorisations;
        if (s.cg.info() != Eigen::Success)
            throw std::runtime_error("quasi-static solver: the incomplete Cholesky "
                                     "factorisation of the network stiffness failed");
        return;
    }
    if (s.diagonal_at.empty())
        s.first_matrix(k);
    switch (s.kind) {
    case LinearSolver::ldlt:
    case LinearSolver::llt:
        s.factorise(stats_);
        break;
    case LinearSolver::ldlt_update:
        if (!s.analysed || !s.correct(stats_))
            s.factorise(stats_);
        break;
    case LinearSolver::stale_ldlt:
        if (!s.analysed)
            s.factorise(stats_);
        s.factor_current = stats_.solves == 0;
        break;
    case LinearSolver::cg:
        break;
    }
}

Eigen::VectorXd NetworkSolver::solve(const Eigen::VectorXd& b, const Eigen::VectorXd& guess) {
    Impl& s = *impl_;
    const Eigen::SparseMatrix<double>& k = *s.matrix;
    ++stats_.solves;
    Eigen::VectorXd u;
    switch (s.kind) {
    case LinearSolver::ldlt:
    case LinearSolver::llt:
        u = s.direct_solve(b);
        break;
    case LinearSolver::ldlt_update:
        if (!s.corrected) {
            u = s.direct_solve(b);
            break;
        }
        u = s.corrected_solve(b);
        // The correction is exact in exact arithmetic; its rounding is checked, and a round it
        // fails is solved with a fresh factor.
        if (!((b - k * u).norm() <= s.options.relative_residual * b.norm())) {
            s.factorise(stats_);
            u = s.direct_solve(b);
        }
        break;
    case LinearSolver::cg:
        u = s.cg.solveWithGuess(b, guess);
        stats_.iterations += s.cg.iterations();
        if (s.cg.info() != Eigen::Success)
            not_converged("conjugate gradients", s.cg.iterations(), s.cg.error());
        break;
    case LinearSolver::stale_ldlt: {
        if (s.factor_current) {
            u = s.direct_solve(b);
            break;
        }
        // Preconditioned conjugate gradients, M⁻¹ = the stale factor's solve.
        const double target = s.options.relative_residual * b.norm();
        u = guess;
        Eigen::VectorXd r = b - k * u;
        bool converged = r.norm() <= target;
        Eigen::VectorXd z = s.direct_solve(r), d = z;
        double rz = r.dot(z);
        int it = 0;
        for (; !converged && it < s.options.refactor_after; ++it) {
            const Eigen::VectorXd kd = k * d;
            const double alpha = rz / d.dot(kd);
            u += alpha * d;
            r -= alpha * kd;
            if (r.norm() <= target) {
                converged = true;
                ++it;
                break;
            }
            z = s.direct_solve(r);
            const double rz_next = r.dot(z);
            d = z + (rz_next / rz) * d;
            rz = rz_next;
        }
        stats_.iterations += it;
        if (!converged) {
            // The factor has gone stale: a fresh one, and the exact solve it gives.
            s.factorise(stats_);
            s.factor_current = true;
            u = s.direct_solve(b);
        }
        break;
    }
    }
    if (!u.allFinite())
        throw std::runtime_error("quasi-static solver: non-finite displacements (" +
                                 std::string(linear_solver_name(s.kind)) + ")");
    return u;
}

// ---------------------------------------------------------------------------------------------
// The linear response.

LinearResponse linear_response(const NetworkStiffness& net, const Bonds& b,
                               const std::vector<double>& scale, const Eigen::VectorXd& u,
                               const std::vector<double>& areas, double thickness) {
    const std::size_t n = areas.size();
    LinearResponse out;
    ParticleStresses& s = out.stresses;
    s.xx.assign(n, 0.0);
    s.xy.assign(n, 0.0);
    s.yy.assign(n, 0.0);
    s.volume.resize(n);
    for (std::size_t d = 0; d < n; ++d)
        s.volume[d] = areas[d] * thickness;
    out.external.assign(n * dofs_per_disk, 0.0);
    Eigen::Matrix<double, 6, 1> ue;
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (scale[k] == 0.0)
            continue;
        const auto i = static_cast<std::size_t>(b.i[k]), j = static_cast<std::size_t>(b.j[k]);
        for (std::size_t c = 0; c < dofs_per_disk; ++c) {
            ue[static_cast<Eigen::Index>(c)] = u[static_cast<Eigen::Index>(i * dofs_per_disk + c)];
            ue[static_cast<Eigen::Index>(3 + c)] =
                u[static_cast<Eigen::Index>(j * dofs_per_disk + c)];
        }
        const Eigen::Matrix<double, 6, 1> f = scale[k] * (net.element(k) * ue);
        for (std::size_t c = 0; c < dofs_per_disk; ++c) {
            out.external[i * dofs_per_disk + c] += f[static_cast<Eigen::Index>(c)];
            out.external[j * dofs_per_disk + c] += f[static_cast<Eigen::Index>(3 + c)];
        }
        // MODEL.md §6: sym(l ⊗ f)/(2V) on both ends, l = x_j − x_i of the reference and f the
        // bond's force on i, −(K_e u_e) at i.
        const double lx = b.length0[k] * b.dir0_x[k], ly = b.length0[k] * b.dir0_y[k];
        const double fx = -f[0], fy = -f[1];
        const double xx = lx * fx, xy = 0.5 * (lx * fy + ly * fx), yy = ly * fy;
        for (const std::size_t d : {i, j}) {
            const double w = 0.5 / s.volume[d];
            s.xx[d] += w * xx;
            s.xy[d] += w * xy;
            s.yy[d] += w * yy;
        }
    }
    return out;
}

double linear_opening(const Bonds& b, std::size_t k, const Eigen::VectorXd& u, double beta) {
    const auto i = static_cast<Eigen::Index>(b.i[k]) * 3, j = static_cast<Eigen::Index>(b.j[k]) * 3;
    const double dx = u[j] - u[i], dy = u[j + 1] - u[i + 1];
    const double tx = b.dir0_x[k], ty = b.dir0_y[k];
    const double stretch = dx * tx + dy * ty;                 // ΔL
    const double chord = (-dx * ty + dy * tx) / b.length0[k]; // Δα, n̂ = t̂ rotated by +90°
    const double normal = std::max(stretch, 0.0);
    const double tangential = 0.5 * b.length0[k] * std::abs(u[i + 2] + u[j + 2] - 2.0 * chord);
    return std::sqrt(normal * normal + beta * beta * tangential * tangential);
}

// ---------------------------------------------------------------------------------------------
// The run.

namespace {

constexpr double not_yet = std::numeric_limits<double>::quiet_NaN();

// Disks joined to a held DOF through intact bonds (union–find over the bonds, roots the smallest
// index, so the result depends on the bond set only).
std::vector<std::uint8_t> grounded_disks(const Particles& p, const Bonds& b,
                                         const std::vector<double>& scale) {
    std::vector<std::int32_t> parent(p.size());
    std::iota(parent.begin(), parent.end(), 0);
    auto root = [&](std::int32_t d) {
        while (parent[static_cast<std::size_t>(d)] != d) {
            auto& up = parent[static_cast<std::size_t>(d)];
            up = parent[static_cast<std::size_t>(up)];
            d = up;
        }
        return d;
    };
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (scale[k] == 0.0)
            continue;
        const std::int32_t a = root(b.i[k]), c = root(b.j[k]);
        if (a != c)
            parent[static_cast<std::size_t>(std::max(a, c))] = std::min(a, c);
    }
    std::vector<std::uint8_t> held_root(p.size(), 0), out(p.size(), 0);
    for (std::size_t d = 0; d < p.size(); ++d)
        if (p.held[d])
            held_root[static_cast<std::size_t>(root(static_cast<std::int32_t>(d)))] = 1;
    for (std::size_t d = 0; d < p.size(); ++d)
        out[d] = held_root[static_cast<std::size_t>(root(static_cast<std::int32_t>(d)))];
    return out;
}

// The disk a tool touches in its reference position: the least rim-to-rim gap.
std::int32_t touched_disk(const Particles& p, const RigidTool& t) {
    std::int32_t best = -1;
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < p.size(); ++k) {
        const double g = std::hypot(p.x[k] - t.x0, p.y[k] - t.y0) - t.radius - p.radius[k];
        if (g < gap) {
            gap = g;
            best = static_cast<std::int32_t>(k);
        }
    }
    return best;
}

// The imposed displacements of a case at the end of its loading (λ = 1), per DOF, and which DOFs
// carry the load and the supports' reaction.
struct Loading {
    std::vector<double> end;                       // 3 per disk [m, m, rad]
    std::vector<std::uint8_t> loading, supporting; // per DOF
    double sign;             // load = sign Σ_loading K u; support load = −sign Σ_supporting K u
    double end_displacement; // δ at λ = 1 [m]
    BoundaryMotion motion;   // its history in time, for the pseudo-time
};

// Tension: build_tension_model's sets (left held in x, one disk also in y, right pulled).
// Bending: the rollers of build_tool_model become imposed displacements of the disks they touch
// (quasi_static.hpp, top).
Loading case_loading(Model& m, LoadCase kind) {
    Particles& p = m.particles;
    Loading out;
    out.end.assign(p.size() * dofs_per_disk, 0.0);
    out.loading.assign(out.end.size(), 0);
    out.supporting.assign(out.end.size(), 0);
    if (kind == LoadCase::bending) {
        const auto& tools = m.contact.tools;
        const std::int32_t loaded = touched_disk(p, tools[0]);
        const BoundaryMotion push = tools[0].motion.history;
        m.boundaries = {
            {"loading", {loaded}, dof::x | dof::y, push},
            {"supports", {touched_disk(p, tools[1]), touched_disk(p, tools[2])}, dof::y, {}}};
        std::fill(p.held.begin(), p.held.end(), std::uint8_t{0});
        for (const auto& set : m.boundaries)
            hold(set, p);
        out.end[static_cast<std::size_t>(loaded) * dofs_per_disk + 1] = push.uy;
        out.loading[static_cast<std::size_t>(loaded) * dofs_per_disk + 1] = 1;
        for (const std::int32_t d : m.boundaries[1].members)
            out.supporting[static_cast<std::size_t>(d) * dofs_per_disk + 1] = 1;
        out.sign = -1.0;
        out.end_displacement = -push.uy;
        out.motion = push;
        return out;
    }
    const BoundarySet& left = m.boundaries[0];
    const BoundarySet& right = m.boundaries[1];
    for (const std::int32_t d : right.members) {
        out.end[static_cast<std::size_t>(d) * dofs_per_disk] = right.motion.ux;
        out.loading[static_cast<std::size_t>(d) * dofs_per_disk] = 1;
    }
    for (const std::int32_t d : left.members)
        out.supporting[static_cast<std::size_t>(d) * dofs_per_disk] = 1;
    out.sign = 1.0;
    out.end_displacement = right.motion.ux;
    out.motion = right.motion;
    return out;
}

// The time at which the explicit run's boundary motion reaches the fraction λ of its end
// displacement (bisection of motion_fraction, monotonic): the curve's time axis is then that of
// the explicit run at the same displacement.
double time_at_fraction(const BoundaryMotion& motion, double lambda) {
    if (lambda >= 1.0)
        return motion.duration;
    double lo = 0.0, hi = motion.duration;
    for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi);
        (motion_fraction(motion, mid) < lambda ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

// The state of one linear solution: the unit response and what the criteria read from it.
struct UnitSolution {
    Eigen::VectorXd u;           // all DOFs, prescribed ones at their λ = 1 values
    LinearResponse response;     // at λ = 1
    std::vector<double> opening; // δ_eq per bond at λ = 1 (interface bonds, else 0)
    double load = 0.0, support = 0.0, energy = 0.0; // at λ = 1
};

} // namespace

FractureResult run_quasi_static(const RunSettings& s, Specimen specimen, const Progress& progress,
                                const QuasiStaticOptions& options, QuasiStaticStats* stats_out) {
    const auto started = std::chrono::steady_clock::now();
    const std::clock_t cpu_started = std::clock();
    FractureResult out;
    const LoadCase kind = load_case(s.test_case.kind);
    if (std::string why = quasi_static_refusal(s); !why.empty())
        throw std::invalid_argument(why);
    const std::vector<Circle> holes = specimen.holes, fibres = specimen.fibres.fibres;
    double hole_area = 0.0;
    for (const Circle& h : specimen.holes)
        hole_area += std::numbers::pi * h.radius * h.radius;
    Model m;
    if (kind == LoadCase::tension)
        m = build_tension_model(s, std::move(specimen));
    else
        m = build_tool_model(s, std::move(specimen));
    Particles& p = m.particles;
    Bonds& b = m.bonds;
    const Bounds box = specimen_bounds(p);
    out.width = box.xmax - box.xmin;
    out.height = box.ymax - box.ymin;
    out.schedule = loading_schedule(s.loading, m, s.specimen.thickness);
    out.time_step = m.dt;
    const Loading loading = case_loading(m, kind);
    for (auto* v : {&p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.torque})
        std::fill(v->begin(), v->end(), 0.0);

    // Interface teeth, per bond (one curve per distinct k_0, as the explicit loop reuses it).
    const std::vector<std::int32_t> interface = interface_bonds(b);
    InterfaceLaw law{};
    std::vector<SawTooth> teeth(b.size());
    if (!interface.empty()) {
        law = interface_law_in_beam_units(s);
        validate_interface_law(law, b);
        double curve_k0 = not_yet;
        SawTooth last{{}, {}, 0.0};
        for (const std::int32_t k : interface) {
            const double k0 = interface_stiffness(b, static_cast<std::size_t>(k));
            if (k0 != curve_k0) {
                last = saw_tooth(law, k0, options.interface_teeth);
                curve_k0 = k0;
            }
            teeth[static_cast<std::size_t>(k)] = last;
        }
    }
    std::vector<int> tooth(b.size(), 0);
    std::vector<std::uint8_t> onset_seen(b.size(), 0);
    std::vector<double> scale(b.size(), 0.0);
    for (std::size_t k = 0; k < b.size(); ++k)
        scale[k] = b.state[k] == BondState::intact ? 1.0 - b.damage[k] : 0.0;

    std::vector<std::uint8_t> eligible(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
        eligible[k] = p.phase[k] == Phase::matrix && p.held[k] == 0;
    const ParticleVolume convention = particle_volume(s.stress.particle_volume);
    const Box region{box.xmin, box.ymin, box.xmax, box.ymax};
    const std::vector<double> areas = particle_areas(p, convention, region, hole_area);

    NetworkStiffness net(m, options.solver == LinearSolver::cg
                                ? std::vector<std::int32_t>{}
                                : fill_reducing_disk_order(m, options.ordering));
    NetworkSolver solver(options.solver, options);
    const auto& index = net.index();
    std::vector<std::uint8_t> grounded = grounded_disks(p, b, scale);
    Eigen::VectorXd free_guess = Eigen::VectorXd::Zero(net.free_dofs());

    // u₁ for the current stiffness: K_ff u_f = −K_fp u_p, the prescribed u_p at λ = 1.
    Eigen::VectorXd end(static_cast<Eigen::Index>(loading.end.size()));
    for (std::size_t d = 0; d < loading.end.size(); ++d)
        end[static_cast<Eigen::Index>(d)] = loading.end[d];
    std::vector<std::size_t> pushed_bonds;
    for (std::size_t k = 0; k < b.size(); ++k)
        for (const std::int32_t d : {b.i[k], b.j[k]})
            for (std::size_t c = 0; c < dofs_per_disk; ++c)
                if (loading.end[static_cast<std::size_t>(d) * dofs_per_disk + c] != 0.0 &&
                    (pushed_bonds.empty() || pushed_bonds.back() != k))
                    pushed_bonds.push_back(k);
    auto solve_unit = [&] {
        UnitSolution sol;
        // −K_fp u_p from the bonds with a prescribed end (the others add exact zeros)
        Eigen::VectorXd rhs = Eigen::VectorXd::Zero(net.free_dofs());
        for (const std::size_t k : pushed_bonds) {
            if (scale[k] == 0.0)
                continue;
            const auto dofs = element_dofs(b, k, index);
            Eigen::Matrix<double, 6, 1> ue;
            for (std::size_t c = 0; c < dofs_per_disk; ++c) {
                ue[static_cast<Eigen::Index>(c)] =
                    end[static_cast<Eigen::Index>(static_cast<std::size_t>(b.i[k]) * 3 + c)];
                ue[static_cast<Eigen::Index>(3 + c)] =
                    end[static_cast<Eigen::Index>(static_cast<std::size_t>(b.j[k]) * 3 + c)];
            }
            const Eigen::Matrix<double, 6, 1> f = scale[k] * (net.element(k) * ue);
            for (int r = 0; r < 6; ++r)
                if (dofs[static_cast<std::size_t>(r)] >= 0)
                    rhs[dofs[static_cast<std::size_t>(r)]] -= f[r];
        }
        const Eigen::VectorXd free = solver.solve(rhs, free_guess);
        free_guess = free;
        sol.u = end;
        for (std::size_t d = 0; d < index.size(); ++d)
            if (index[d] >= 0)
                sol.u[static_cast<Eigen::Index>(d)] = free[index[d]];
        sol.response = linear_response(net, b, scale, sol.u, areas, s.specimen.thickness);
        for (std::size_t d = 0; d < index.size(); ++d) {
            const double f = sol.response.external[d];
            if (loading.loading[d])
                sol.load += loading.sign * f;
            if (loading.supporting[d])
                sol.support -= loading.sign * f;
            sol.energy += 0.5 * f * sol.u[static_cast<Eigen::Index>(d)];
        }
        sol.opening.assign(b.size(), 0.0);
        for (const std::int32_t k : interface)
            if (scale[static_cast<std::size_t>(k)] > 0.0)
                sol.opening[static_cast<std::size_t>(k)] =
                    linear_opening(b, static_cast<std::size_t>(k), sol.u, law.mode_mixity);
        return sol;
    };
    net.assemble(scale, grounded);
    solver.update(net.matrix());
    UnitSolution unit = solve_unit();

    start_record(out, p.size(), b.size());
    FractureReport& r = out.report;
    CrackInput& when = out.failure_steps;

    double lambda = 0.0, external_work = 0.0, fracture_energy = 0.0, interface_energy = 0.0;
    std::int64_t broken_interface = 0, broken_interface_at_peak = 0;
    const double cell = s.stress.grid_cell * 2.0 * mean_radius(p);
    // Positions and rotations of the state at λ (floating disks stay where they came loose).
    auto place = [&] {
        for (std::size_t d = 0; d < p.size(); ++d) {
            if (!grounded[d])
                continue;
            const auto at = static_cast<Eigen::Index>(d * dofs_per_disk);
            p.x[d] = p.x0[d] + lambda * unit.u[at];
            p.y[d] = p.y0[d] + lambda * unit.u[at + 1];
            p.phi[d] = p.phi0[d] + lambda * unit.u[at + 2];
            p.fx[d] = -lambda * unit.response.external[d * dofs_per_disk];
            p.fy[d] = -lambda * unit.response.external[d * dofs_per_disk + 1];
            p.torque[d] = -lambda * unit.response.external[d * dofs_per_disk + 2];
        }
        m.time = time_at_fraction(loading.motion, lambda);
        move_tools(m.contact.tools, m.time, 0.0);
    };
    auto sample = [&] {
        place();
        out.curve.push_back({m.step, m.time, lambda * loading.end_displacement, lambda * unit.load,
                             lambda * unit.support, 0.0, lambda * lambda * unit.energy,
                             external_work, 0.0, fracture_energy, interface_energy, 0.0});
        const double f = lambda * unit.load;
        if (f > r.peak_load) {
            r.peak_load = f;
            r.displacement_at_peak = lambda * loading.end_displacement;
            broken_interface_at_peak = broken_interface;
        }
    };
    auto snapshot = [&](const char* name) {
        place();
        FractureSnapshot snap{
            name, m.step,  m.time,   lambda * unit.load, lambda * loading.end_displacement,
            p,    b.state, b.damage, out.failed,         unit.response.stresses,
            {}};
        for (auto* v : {&snap.stresses.xx, &snap.stresses.xy, &snap.stresses.yy})
            for (double& x : *v)
                x *= lambda;
        snap.grid = grid_stress(snap.particles, b, s.specimen.thickness, box.xmin, box.ymin,
                                out.width, out.height, cell);
        out.snapshots.push_back(std::move(snap));
    };
    auto event = [&](FailureEvent::Kind k, std::int32_t id, double x, double y, double value) {
        const double f = lambda * unit.load;
        out.events.push_back(
            {k, m.step, m.time, id, x, y, value, f, lambda * loading.end_displacement});
        double& first = k == FailureEvent::Kind::matrix_failure    ? r.first_matrix_failure_load
                        : k == FailureEvent::Kind::interface_onset ? r.first_interface_onset_load
                                                                   : r.first_interface_break_load;
        if (std::isnan(first))
            first = f;
        if (r.first_mechanism == "none")
            r.first_mechanism =
                k == FailureEvent::Kind::matrix_failure ? "matrix_failure" : "interface_onset";
    };
    // The λ at which each candidate reaches its threshold on the unit solution (∞: never).
    auto disk_lambda = [&](std::size_t d) {
        const double h = hydrostatic(unit.response.stresses.xx[d], unit.response.stresses.yy[d]);
        return eligible[d] && h > 0.0 ? s.matrix.strength / h
                                      : std::numeric_limits<double>::infinity();
    };
    auto bond_threshold = [&](std::size_t k) {
        return onset_seen[k] ? teeth[k].jump_opening[static_cast<std::size_t>(tooth[k])]
                             : teeth[k].onset;
    };
    auto bond_lambda = [&](std::size_t k) {
        return scale[k] > 0.0 && unit.opening[k] > 0.0 ? bond_threshold(k) / unit.opening[k]
                                                       : std::numeric_limits<double>::infinity();
    };
    const bool matrix_fails = s.matrix.strength > 0.0;

    sample();
    bool captured = false;
    while (true) {
        // The next event: the least λ over the candidates, never below the current one.
        double next = std::numeric_limits<double>::infinity();
        if (matrix_fails)
            for (std::size_t d = 0; d < p.size(); ++d)
                next = std::min(next, disk_lambda(d));
        for (const std::int32_t k : interface)
            next = std::min(next, bond_lambda(static_cast<std::size_t>(k)));
        if (next > 1.0) {
            // Nothing more happens before the end of the loading.
            external_work +=
                0.5 * (1.0 + lambda) * unit.load * (1.0 - lambda) * loading.end_displacement;
            lambda = 1.0;
            sample();
            break;
        }
        if (next > lambda) {
            // W = ∫F du over the rise: F = λ F₁ is linear in the displacement λ δ_end.
            external_work +=
                0.5 * (next + lambda) * unit.load * (next - lambda) * loading.end_displacement;
            lambda = next;
            sample();
        }
        ++m.step;
        // Everything at or past its threshold on this one solution.
        std::vector<std::uint8_t> failing(p.size(), 0);
        std::vector<std::int32_t> failing_disks, reached_bonds;
        if (matrix_fails)
            for (std::size_t d = 0; d < p.size(); ++d)
                if (disk_lambda(d) <= lambda) {
                    failing[d] = 1;
                    failing_disks.push_back(static_cast<std::int32_t>(d));
                }
        for (const std::int32_t k : interface)
            if (bond_lambda(static_cast<std::size_t>(k)) <= lambda)
                reached_bonds.push_back(k);
        place();
        if (!captured)
            snapshot("before_initiation");
        // Matrix failures first, in disk order, then the interface bonds in bond order.
        for (const std::int32_t d : failing_disks) {
            const auto k = static_cast<std::size_t>(d);
            out.failed[k] = 1;
            when.disk_failed_at[k] = m.step;
            eligible[k] = 0;
            event(FailureEvent::Kind::matrix_failure, d, p.x[k], p.y[k],
                  lambda * hydrostatic(unit.response.stresses.xx[k], unit.response.stresses.yy[k]));
        }
        std::vector<std::int32_t> jumping_bonds;
        for (const std::int32_t kb : reached_bonds) {
            const auto k = static_cast<std::size_t>(kb);
            if (!onset_seen[k]) {
                const auto i = static_cast<std::size_t>(b.i[k]),
                           j = static_cast<std::size_t>(b.j[k]);
                onset_seen[k] = 1;
                b.kappa[k] = lambda * unit.opening[k];
                event(FailureEvent::Kind::interface_onset, kb, 0.5 * (p.x[i] + p.x[j]),
                      0.5 * (p.y[i] + p.y[j]), 0.0);
                if (bond_lambda(k) > lambda)
                    continue; // the onset changes no stiffness
            }
            jumping_bonds.push_back(kb);
        }
        if (!captured) {
            snapshot("initiation"); // σ_h as the criterion saw it, before anything breaks
            captured = true;
            if (stats_out) {
                stats_out->seconds_to_initiation =
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - started)
                        .count();
                stats_out->cpu_seconds_to_initiation =
                    static_cast<double>(std::clock() - cpu_started) / CLOCKS_PER_SEC;
            }
        }
        if (failing_disks.empty() && jumping_bonds.empty())
            continue; // onsets only: the same solution, the next candidate
        // The local energies on the solution before the change, which share the drop of U.
        auto bond_energy = [&](std::size_t k) { // undamaged ½ u_eᵀ K_e u_e at λ
            Eigen::Matrix<double, 6, 1> ue;
            const auto i = static_cast<Eigen::Index>(b.i[k]) * 3,
                       j = static_cast<Eigen::Index>(b.j[k]) * 3;
            for (int c = 0; c < 3; ++c)
                ue[c] = lambda * unit.u[i + c], ue[3 + c] = lambda * unit.u[j + c];
            return 0.5 * ue.dot(net.element(k) * ue);
        };
        double local_matrix = 0.0, local_interface = 0.0;
        for (const std::int32_t kb : jumping_bonds) {
            const auto k = static_cast<std::size_t>(kb);
            if (failing[static_cast<std::size_t>(b.i[k])] ||
                failing[static_cast<std::size_t>(b.j[k])])
                continue; // broken by the matrix failure below
            const auto t = static_cast<std::size_t>(tooth[k]);
            const bool breaks = t + 1 == teeth[k].damage.size();
            const double next_damage = breaks ? 1.0 : teeth[k].damage[t + 1];
            const double released = (next_damage - b.damage[k]) * bond_energy(k);
            local_interface += released;
            b.dissipated[k] += released;
            b.kappa[k] = std::max(b.kappa[k], lambda * unit.opening[k]);
            if (breaks) {
                const auto i = static_cast<std::size_t>(b.i[k]),
                           j = static_cast<std::size_t>(b.j[k]);
                b.state[k] = BondState::broken;
                b.damage[k] = law.break_damage;
                scale[k] = 0.0;
                when.bond_broken_at[k] = m.step;
                ++broken_interface;
                event(FailureEvent::Kind::interface_break, kb, 0.5 * (p.x[i] + p.x[j]),
                      0.5 * (p.y[i] + p.y[j]), b.damage[k]);
            } else {
                b.damage[k] = next_damage;
                scale[k] = 1.0 - next_damage;
                ++tooth[k];
            }
        }
        if (!failing_disks.empty())
            for (std::size_t k = 0; k < b.size(); ++k) {
                if (scale[k] == 0.0 || (!failing[static_cast<std::size_t>(b.i[k])] &&
                                        !failing[static_cast<std::size_t>(b.j[k])]))
                    continue;
                local_matrix += scale[k] * bond_energy(k);
                b.state[k] = BondState::broken;
                scale[k] = 0.0;
                when.bond_broken_at[k] = m.step;
                broken_interface += b.family[k] == BondFamily::interface;
            }
        // Re-solve at the same displacement; the drop of U is what the changes released.
        const double before = lambda * lambda * unit.energy;
        grounded = grounded_disks(p, b, scale);
        net.assemble(scale, grounded);
        solver.update(net.matrix());
        unit = solve_unit();
        const double released = before - lambda * lambda * unit.energy;
        const double local = local_matrix + local_interface;
        if (local > 0.0) {
            fracture_energy += released * local_matrix / local;
            interface_energy += released * local_interface / local;
        }
        sample();
        if (progress)
            progress(static_cast<std::int64_t>(lambda * 1000.0), 1000);
        if (options.stop_after_events >= 0 &&
            static_cast<std::int64_t>(out.events.size()) >= options.stop_after_events)
            break;
        if (load_dropped(r, s, lambda * unit.load, true) || crack_formed(r, s, m, when, out.height))
            break;
    }
    if (progress)
        progress(1000, 1000);
    finish_report(out, m, static_cast<std::int64_t>(interface.size()), broken_interface_at_peak);
    describe_cracks(out, s, m, kind, holes, fibres);
    describe_competition(out, s, m, kind, fibres);
    snapshot("final");
    out.stresses = out.snapshots.back().stresses;
    QuasiStaticStats stats = solver.stats();
    stats.rounds = m.step;
    stats.free_dofs = net.free_dofs();
    if (stats_out) {
        stats.seconds_to_initiation = stats_out->seconds_to_initiation;
        stats.cpu_seconds_to_initiation = stats_out->cpu_seconds_to_initiation;
        *stats_out = stats;
    }
    out.final_state = std::move(m);
    return out;
}

} // namespace cdem
