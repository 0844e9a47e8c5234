// The quasi-static event-driven solver of failure runs (loading.solver = "quasi-static"): a
// sequentially linear analysis of the bonded network. Before a failure the beam network is linear
// elastic at small strain (MODEL.md §3 linearised, core/static_solve.hpp), so the response to the
// imposed boundary displacement is λ times the unit solution u₁ of one linear solve, and every
// quantity a failure criterion reads is linear (or positively homogeneous) in λ:
//   - matrix disks (RDEF, MODEL.md §7): σ_h,d(λ) = λ σ_h,d(u₁), so disk d reaches σ_f^μ at
//     λ_d = σ_f^μ / σ_h,d(u₁) when σ_h,d(u₁) > 0;
//   - interface bonds (DDZM, MODEL.md §7): δ_eq(λ) = λ δ_eq(u₁), so a bond reaches the opening c
//     of its current tooth at λ = c / δ_eq(u₁).
// The run is a sequence of rounds. In each, the next event is the smallest λ over those
// candidates; the imposed displacement is raised to it (never lowered: displacement control),
// and on that one solution every matrix disk with λ_d ≤ λ fails (all its bonds break) and every
// interface bond with its threshold ≤ λ takes its next tooth — all judged on the same solution,
// as RDEF judges all disks on one snapshot (MODEL.md §7). The stiffness is updated and the
// network re-solved at the same displacement; disks overloaded on the new solution fail in the
// next round at that same λ (an avalanche), until none is: then the load rises again.
//
// Interface damage as a saw-tooth (after Rots, Invernizzi, Belletti & Hendriks 2008): the DDZM
// envelope t(κ) of core/interface.hpp is replaced by `teeth` secant stiffnesses (1 − D_k) k_0.
// Tooth k peaks on the envelope at κ_k, where the envelope has fallen by k equal traction steps
// from σ_c towards t(κ_b) (κ_0 = δ_0: the first tooth peaks at σ_c exactly, so the onset load is
// the envelope's), and there its damage jumps to D_{k+1} = D(κ_{k+1}); the jump after the last
// tooth breaks the bond. A jump at fixed opening releases ½ k_0 κ_k² (D_{k+1} − D_k), a left
// Riemann sum of the envelope's ∫ ½ k_0 κ² dD, short of G_c; as Rots et al. do, the envelope is
// stretched (its G_c raised) until the teeth dissipate exactly G_c, so a bond opened in mode I
// dissipates G_c S at any tooth count (tests/test_quasi_static.cpp); more teeth bring the
// stretched envelope closer to the original. The onset δ_0 is also recorded as an event.
//
// Energies: W_ext = ∫ F du over the load rises (exact: F is linear in u between events; a drop
// at fixed displacement does no work), U = ½ uᵀK u, kinetic and damping terms 0. What a round's
// stiffness changes release is the drop of U at fixed displacement, booked as fracture energy
// (matrix) and debonding (interface) in proportion to what the failed bonds and damaged bonds
// held on the solution before the change; so W_ext = U + D_fracture + D_interface to round-off.
//
// What the quasi-static model leaves out, against the explicit solver (loading.solver =
// "dynamic"): inertia (no dynamic overshoot, stress waves or kinetic energy: a crack that runs
// dynamically may run further, or branch, in the explicit run); contact (broken bonds leave
// crack faces that never touch, and tools are replaced by imposed displacements of the disks
// they touch: bending's rollers become the loading disk pushed down, held in x as the explicit
// run's anchor, and the two support disks held in y); geometric nonlinearity (stresses from the
// reference configuration). The particle volumes V_i are those of the reference configuration.
// Indentation, whose moving contact changes the set of loaded disks as it goes, is refused
// (feasibility, before any work).
//
// Floating parts: a failed disk loses all its bonds, and a crack can cut a cluster loose. Disks
// of a cluster (union–find over the intact bonds) with no held DOF carry no load; each of their
// DOFs gets a spring to the reference as stiff as that DOF's diagonal in the intact network, so
// the matrix stays positive definite and their unit displacement is zero, exactly (nothing loads
// them); their positions in the output stay where they were when they came loose. A part held
// in only some directions (the pulled half of a broken tension specimen is held in x only) keeps
// a mechanism; a spring of 1e-12 of each DOF's intact diagonal on every free DOF removes it,
// changing displacements and stresses by about 1e-12 relative. A factorisation or solve that
// still fails throws std::runtime_error saying what happened, which a study records as a failed
// realisation.
#pragma once

#include "fracture.hpp"
#include "interface.hpp"

#include <Eigen/Core>
#include <Eigen/Sparse>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace cdem {

// The saw-tooth of one interface bond: tooth k (0 ≤ k < n) has damage damage[k] (damage[0] = 0)
// and holds until δ_eq reaches jump_opening[k] (jump_opening[0] = δ_0); the jump after the last
// tooth breaks the bond.
struct SawTooth {
    std::vector<double> damage;       // D_k [-]
    std::vector<double> jump_opening; // c_k [m], non-decreasing
    double onset;                     // δ_0 [m]: onset event (no stiffness change)
};
// The teeth of `law` for a bond of k_0 = E_int/L0 (see the top): `teeth` ≥ 2; throws
// std::invalid_argument if so few teeth cannot dissipate G_c.
SawTooth saw_tooth(const InterfaceLaw& law, double k0, int teeth);
// Energy per unit area the saw-tooth dissipates when opened monotonically in mode I to its
// break: Σ ½ k_0 c_k² (D_{k+1} − D_k), with D_n = 1 (what the break releases).
double saw_tooth_dissipation(const SawTooth& t, double k0);

// How the linear systems of the rounds are solved (bench/quasi_static_speed.sh compares them at
// 10⁴ disks; bench/README.md has the figures):
// - ldlt: Eigen's SimplicialLDLT of the matrix as NetworkStiffness numbers it (in `ordering`),
//   the pattern analysed once, refactorised every round;
// - llt: the same with SimplicialLLT (square roots on the diagonal instead of D);
// - ldlt_update (the default, the fastest): the LDLᵀ factor of an earlier round's matrix K₀
//   and the exact correction of what changed since (Sherman–Morrison–Woodbury): the rows and
//   columns T where K differs from K₀ (found by their diagonals) form K = K₀ + E Δ Eᵀ, E the
//   columns of the identity on T, so K⁻¹b = K₀⁻¹(b − E z) with (I + Δ G) z = Δ Eᵀ K₀⁻¹ b and
//   G = Eᵀ K₀⁻¹ E. A round breaks or softens a few bonds (the DOFs of a failed disk and its
//   neighbours), so T grows by tens of DOFs a round; G's new columns come from forward solves
//   L⁻¹ e_t, which touch only the path from t to the root of the elimination tree, and a solve
//   is then one forward and one backward substitution plus |T|-sized dense work. The factor is
//   renewed when the correction's estimated cost per round exceeds the average cost per round
//   since the last factorisation (a deterministic count of operations, never a clock, so the
//   same inputs give the same bytes), when the capacitance matrix I + Δ G is ill-conditioned,
//   or when the corrected solution's residual is above `relative_residual` ‖b‖, b in the loads'
//   units (then the round is solved afresh);
// - cg: conjugate gradients with an incomplete Cholesky preconditioner recomputed every round,
//   warm-started from the previous round's solution (solveWithGuess); did not converge at 10⁴;
// - stale_ldlt: conjugate gradients preconditioned by the LDLᵀ factor of an earlier round's
//   matrix, warm-started; the factor is renewed when a solve needs more than `refactor_after`
//   iterations.
enum class LinearSolver : std::uint8_t { ldlt, cg, stale_ldlt, llt, ldlt_update };
const char* linear_solver_name(LinearSolver s);

// The fill-reducing ordering of the free DOFs, computed once from the intact network on the
// graph of the disks (bonds as edges; the three DOFs of a disk kept together, as the 3 × 3 blocks
// of the stiffness are), and built into NetworkStiffness's numbering, so that no matrix is
// permuted in the rounds (fill_reducing_disk_order):
// - amd (the default: the least fill at 10⁴ disks, bench/README.md): Eigen's approximate
//   minimum degree on the disk graph;
// - nested_dissection: geometric nested dissection of the disks (recursive median bisection
//   along the longer side of each part's bounding box of reference positions; the part's disks
//   bonded across the cut form its separator, numbered after both halves).
enum class FillOrdering : std::uint8_t { amd, nested_dissection };
const char* fill_ordering_name(FillOrdering o);

// Numerical choices of the solver. They are not config keys: they change how closely the result
// approximates the envelope or how fast it comes, not the model, and a new key would change the
// resolved config (hence the hash) of every existing study.
struct QuasiStaticOptions {
    LinearSolver solver = LinearSolver::ldlt_update; // the fastest at 10⁴ disks (bench/README.md)
    FillOrdering ordering = FillOrdering::amd;
    int interface_teeth = 20;         // teeth per interface bond
    double relative_residual = 1e-11; // iterative solvers and ldlt_update: ‖K u − b‖ ≤ this ‖b‖
    int refactor_after = 40;          // stale_ldlt: iterations before a fresh factorisation
    int max_iterations = 2000;           // iterative solvers: a solve that needs more throws
    std::int64_t stop_after_events = -1; // ≥ 0: stop after the round of this many events
};

// Counts of the linear algebra, for the benchmarks.
struct QuasiStaticStats {
    std::int64_t rounds = 0, solves = 0, factorisations = 0, iterations = 0;
    std::int64_t free_dofs = 0;
    std::int64_t factor_nonzeros = 0;    // nonzeros of L (direct strategies), below the diagonal
    double factor_flops = 0.0;           // Σ_j c_j² over L's columns: the factorisation's work
    std::int64_t largest_correction = 0; // ldlt_update: the most DOFs in T at once
    double seconds_to_initiation = 0.0;  // wall time from the start to the first event
    // the process's CPU time over the same span (std::clock): on a shared machine, the part of
    // the wall time that was this run's
    double cpu_seconds_to_initiation = 0.0;
};

// The stiffness of the bonded network over the free DOFs (3 per disk), on a pattern fixed at
// construction (every bond intact), assembled in bond order with a scale per bond: 1 intact,
// 1 − D damaged, 0 broken. `grounded[d]` = 0 marks disks of a floating cluster (see the top).
class NetworkStiffness {
  public:
    // The spring on every free DOF, in its intact diagonal, that removes partial mechanisms.
    static constexpr double mechanism_guard = 1e-12;
    // `disk_order`: the disks in the order their free DOFs are numbered (empty: index order).
    explicit NetworkStiffness(const Model& m, const std::vector<std::int32_t>& disk_order = {});
    // The values for bond stiffness factors `scale` (0: broken) and the disks' `grounded`
    // flags. After the first call only the entries of the bonds and disks whose factor or flag
    // changed are summed again, each from all its terms in the order of the whole assembly (bond
    // order, then the DOF's spring): the same bits as assembling everything.
    void assemble(const std::vector<double>& scale, const std::vector<std::uint8_t>& grounded);
    const Eigen::SparseMatrix<double>& matrix() const { return k_; }
    // Free-DOF index of every (disk, component), −1 where held, numbered in `disk_order`.
    const std::vector<std::int64_t>& index() const { return index_; }
    const Eigen::Matrix<double, 6, 6>& element(std::size_t bond) const { return element_[bond]; }
    std::int64_t free_dofs() const { return free_; }

  private:
    std::vector<std::int64_t> index_;
    std::int64_t free_ = 0;
    std::vector<Eigen::Matrix<double, 6, 6>> element_;
    std::vector<std::int32_t> slot_;      // per bond, 36 positions in k_'s values (−1: held)
    std::vector<std::int32_t> diagonal_;  // per free DOF, its diagonal's position
    std::vector<double> intact_diagonal_; // per free DOF, its diagonal with every bond intact
    Eigen::SparseMatrix<double> k_;
    // Per value position, the element entries summed into it (bond · 36 + column-major entry),
    // in bond order: rows of a CSR.
    std::vector<std::int32_t> term_start_;
    std::vector<std::uint32_t> term_;
    std::vector<std::int32_t> position_dof_; // per value position, its DOF if diagonal, else −1
    std::vector<std::int32_t> dof_disk_;     // per free DOF, its disk
    // The factors and flags the values hold (empty before the first assembly), and scratch.
    std::vector<double> assembled_scale_;
    std::vector<std::uint8_t> assembled_grounded_, stale_;
    std::vector<std::int32_t> stale_positions_;
    void assemble_all(const std::vector<double>& scale, const std::vector<std::uint8_t>& grounded);
    void mark(std::int32_t position);
};

// The disks of `m` in the fill-reducing order `o`, a permutation of 0 … disks − 1 (a pure
// function of the reference positions, the bonds and the indices).
std::vector<std::int32_t> fill_reducing_disk_order(const Model& m, FillOrdering o);

// One of the LinearSolver strategies over a matrix of fixed pattern, factorised as numbered
// (NetworkStiffness numbers the DOFs in the fill-reducing order).
class NetworkSolver {
  public:
    NetworkSolver(LinearSolver kind, const QuasiStaticOptions& options);
    ~NetworkSolver();
    // The matrix changed (same pattern): what the strategy does with it (factorise or not).
    void update(const Eigen::SparseMatrix<double>& k);
    // K u = b, from `guess` for the iterative strategies.
    Eigen::VectorXd solve(const Eigen::VectorXd& b, const Eigen::VectorXd& guess);
    const QuasiStaticStats& stats() const { return stats_; }

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    QuasiStaticStats stats_;
};

// The linear response to a displacement field u (3 per disk: x, y, rotation; prescribed values
// included) of bonds scaled by `scale`: particle stresses (MODEL.md §6, l from the reference
// configuration, tension positive, V_i = areas × thickness) and the force every DOF needs from
// outside, K u.
struct LinearResponse {
    ParticleStresses stresses;
    std::vector<double> external; // 3 per disk [N, N, N m]
};
LinearResponse linear_response(const NetworkStiffness& net, const Bonds& b,
                               const std::vector<double>& scale, const Eigen::VectorXd& u,
                               const std::vector<double>& areas, double thickness);

// δ_eq = √(δ_n² + β²δ_t²) of bond k under u (MODEL.md §7's openings, linearised): δ_n = ⟨ΔL⟩₊,
// ΔL = (u_j − u_i)·t̂0, δ_t = (L0/2)|θ_i + θ_j|, θ = φ − (u_j − u_i)·n̂0/L0.
double linear_opening(const Bonds& b, std::size_t k, const Eigen::VectorXd& u, double beta);

// The run to failure of case.kind tension or bending with the quasi-static solver: the same
// FractureResult as the explicit run_to_failure (curve, events, report, snapshots, crack
// pattern, final state), with `step` the round and `time` the pseudo-time λ × loading duration.
// Throws std::invalid_argument where quasi_static_refusal (core/feasibility.hpp) says why.
FractureResult run_quasi_static(const RunSettings& s, Specimen specimen,
                                const Progress& progress = {},
                                const QuasiStaticOptions& options = {},
                                QuasiStaticStats* stats = nullptr);

} // namespace cdem
