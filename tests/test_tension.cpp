// Quasi-static uniaxial tension (core/uniaxial_tension.cpp): linearity, proportionality to E_μ,
// the quasi-static reaction check of MODEL.md §4 on a lattice and on a random packing at the
// default loading rate, the loading schedule in elastic transit times, the smooth velocity ramp
// (core/boundary.hpp), and the effective moduli of the lattice against their closed form.
#include "config/keys.hpp"
#include "core/uniaxial_tension.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <numbers>

namespace {

// The sanitised debug build runs about ten times slower: the packing test uses a smaller packing.
#if defined(__SANITIZE_ADDRESS__) || !defined(NDEBUG)
constexpr std::int64_t packing_test_disks = 300;
#else
constexpr std::int64_t packing_test_disks = 1000;
#endif

cdem::RunSettings small_lattice() {
    auto s = cdem::config::defaults();
    s.specimen.columns = 20;
    s.specimen.rows = 12;
    return s;
}

double relative(double a, double b) {
    return std::abs(a - b) / std::abs(b);
}

// Effective plane moduli of an infinite triangular lattice of Euler–Bernoulli beams with rigid
// joints under homogeneous strain (node rotations vanish by symmetry): with k_a = E S/L0 and
// k_s = 12 E I/L0³, the virial over a cell gives λ = (√3/4)(k_a − k_s), μ = (√3/4)(k_a + k_s),
// hence E = 2√3 k_a (k_a + k_s)/(3k_a + k_s) / e and ν = (k_a − k_s)/(3k_a + k_s). With k_s = 0
// this is the central-force lattice: E = 2k_a/(√3 e), ν = 1/3.
struct LatticeModuli {
    double youngs, poisson;
};
LatticeModuli periodic_lattice_moduli(const cdem::RunSettings& s) {
    const double R = s.specimen.disk_radius, L0 = 2.0 * R;
    const double r = s.matrix.beam_radius_ratio * R, E = s.matrix.beam_modulus;
    const double area = std::numbers::pi * r * r, inertia = std::numbers::pi * r * r * r * r / 4.0;
    const double ka = E * area / L0, ks = 12.0 * E * inertia / (L0 * L0 * L0);
    return {2.0 * std::sqrt(3.0) * ka * (ka + ks) / (3.0 * ka + ks) / s.specimen.thickness,
            (ka - ks) / (3.0 * ka + ks)};
}

TEST(Tension, ReactionsOnOppositeEdgesAgreeAtTheDefaultLoadingRate) {
    const auto r = cdem::run_uniaxial_tension(cdem::config::defaults());
    std::cout << "max |R_left + R_right|/|R_right| over the second half of loading: "
              << r.reaction_mismatch << "\n";
    EXPECT_LT(r.reaction_mismatch, 0.02);
    EXPECT_LT(r.kinetic_to_strain, 1e-6); // relaxed at the end: static equilibrium
    EXPECT_GT(r.youngs_modulus, 0.0);
}

// MODEL.md §4 for random packings, whose time step is about five times the lattice's smaller
// and whose loading in steps used to be far from quasi-static (22 % at 20 000 steps, 1000 disks):
// at the default loading.duration in transit times the check holds with margin. The check is over
// the loading, so the run stops there (no relaxation).
TEST(Tension, PackingReactionsAgreeAtTheDefaultLoadingRate) {
    auto s = cdem::config::defaults();
    s.specimen.kind = "packing";
    s.packing.disks = packing_test_disks;
    s.loading.relax_duration = 0.0;
    const auto start = std::chrono::steady_clock::now();
    const auto r = cdem::run_uniaxial_tension(s);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << r.disks << "-disk packing: " << r.schedule.loading_steps << " loading steps ("
              << s.loading.duration << " transit times of " << r.schedule.transit_time
              << " s, c = " << r.schedule.wave_speed << " m/s) in " << seconds
              << " s; max |R_left + R_right|/|R_right| over the second half: "
              << r.reaction_mismatch << "\n";
    EXPECT_EQ(r.final_state.step, r.schedule.loading_steps);
    EXPECT_LT(r.reaction_mismatch, 0.01); // half the 2 % of MODEL.md §4
}

// The schedule: T = L/c from the affine estimate, the steps ceil(duration T/Δt); they grow with
// the specimen (as L at a fixed Δt); loading.steps and loading.relax_steps override them.
TEST(LoadingSchedule, IsInTransitTimesAndGrowsWithTheSpecimen) {
    auto s = small_lattice();
    const auto small =
        cdem::loading_schedule(s.loading, cdem::build_tension_model(s), s.specimen.thickness);
    const cdem::Model m = cdem::build_tension_model(s);
    EXPECT_DOUBLE_EQ(small.transit_time, small.length / small.wave_speed);
    EXPECT_EQ(small.loading_steps,
              static_cast<std::int64_t>(std::ceil(s.loading.duration * small.transit_time / m.dt)));
    EXPECT_EQ(small.relax_steps, static_cast<std::int64_t>(std::ceil(s.loading.relax_duration *
                                                                     small.transit_time / m.dt)));
    // The motion of the pulled set lasts the loading phase.
    EXPECT_DOUBLE_EQ(m.boundaries[1].motion.duration, small.loading_steps * m.dt);

    s.specimen.columns = 60;
    s.specimen.rows = 35;
    const auto large =
        cdem::loading_schedule(s.loading, cdem::build_tension_model(s), s.specimen.thickness);
    // Same disks, same Δt, same c to the edge effects: the steps grow as the length.
    EXPECT_NEAR(large.wave_speed, small.wave_speed, 0.05 * small.wave_speed);
    EXPECT_NEAR(static_cast<double>(large.loading_steps) / small.loading_steps,
                large.length / small.length, 0.05 * large.length / small.length);

    s.loading.steps = 1234;
    s.loading.relax_steps = 567;
    const auto fixed =
        cdem::loading_schedule(s.loading, cdem::build_tension_model(s), s.specimen.thickness);
    EXPECT_EQ(fixed.loading_steps, 1234);
    EXPECT_EQ(fixed.relax_steps, 567);
    EXPECT_EQ(fixed.transit_time, large.transit_time);
    s.loading.steps = s.loading.relax_steps = 0;
    s.loading.relax_duration = 0.0;
    EXPECT_EQ(cdem::loading_schedule(s.loading, cdem::build_tension_model(s), s.specimen.thickness)
                  .relax_steps,
              0);
}

// The affine estimate behind the wave speed is exact for the bulk of the triangular lattice (its
// closed form below): on a finite lattice the edges (bonds missing, rims in the box) lower it by
// O(1/size), as they lower E_M.
TEST(LoadingSchedule, AffineModulusOfTheLatticeApproachesItsClosedForm) {
    auto s = cdem::config::defaults();
    const auto exact = periodic_lattice_moduli(s);
    double previous_error = 1.0;
    for (const auto& [columns, rows] : {std::pair{60, 35}, std::pair{120, 69}}) {
        s.specimen.columns = columns;
        s.specimen.rows = rows;
        const auto schedule =
            cdem::loading_schedule(s.loading, cdem::build_tension_model(s), s.specimen.thickness);
        const double error = relative(schedule.youngs_estimate, exact.youngs);
        std::cout << columns << "x" << rows << ": E_est " << schedule.youngs_estimate
                  << " Pa (closed form " << exact.youngs << " Pa), rho_eff " << schedule.density
                  << " kg/m^3, c " << schedule.wave_speed << " m/s\n";
        EXPECT_LT(schedule.youngs_estimate, exact.youngs);
        EXPECT_LT(error, 0.6 * previous_error); // halves as the size doubles
        previous_error = error;
        // ρ_eff: the lattice's mass over its cells, ρ π R² e over 2√3 R² e per disk.
        EXPECT_LT(relative(schedule.density,
                           s.matrix.density * std::numbers::pi / (2.0 * std::sqrt(3.0))),
                  2.0 / rows);
    }
    EXPECT_LT(previous_error, 0.02);
}

// The smooth ramp (core/boundary.hpp): velocity v_c (u − sin(2πu)/2π) over the ramp, so that
// position, velocity and acceleration are continuous, the acceleration vanishing at both ends of
// each ramp; the cruise is the linear ramp's (same speed, same position).
TEST(SmoothRamp, IsMonotoneWithContinuousVelocityAndAccelerationAndCruisesLikeTheLinearOne) {
    const double T = 3.0;
    for (double ramp : {0.05, 0.2, 0.35, 0.5}) {
        SCOPED_TRACE(testing::Message() << "ramp fraction " << ramp);
        const cdem::BoundaryMotion m{1.0, 0.0, T, ramp, cdem::RampShape::smooth};
        const cdem::BoundaryMotion linear{1.0, 0.0, T, ramp, cdem::RampShape::linear};
        auto f = [&](double t) { return cdem::motion_fraction(m, t); };
        const double tr = ramp * T, peak = 1.0 / (T - tr);
        EXPECT_EQ(f(0.0), 0.0);
        EXPECT_EQ(f(T), 1.0);
        // Monotone, and never faster than the cruise speed.
        const int n = 30000;
        const double h = T / n;
        double previous = 0.0;
        for (int k = 1; k <= n; ++k) {
            const double value = f(k * h);
            ASSERT_GE(value, previous) << "t " << k * h;
            ASSERT_LE(value - previous, peak * h * (1.0 + 1e-9)) << "t " << k * h;
            previous = value;
        }
        // Velocity (central differences) and acceleration continuous at the junctions, and the
        // acceleration zero there; in the cruise the position is the linear ramp's.
        const double d = 1e-5 * T;
        auto velocity = [&](double t) { return (f(t + d) - f(t - d)) / (2.0 * d); };
        auto acceleration = [&](double t) { return (f(t + d) - 2.0 * f(t) + f(t - d)) / (d * d); };
        for (double t : {tr, T - tr}) {
            EXPECT_NEAR(velocity(t), peak, 1e-6 * peak) << "t " << t;
            EXPECT_NEAR(acceleration(t), 0.0, 1e-3 * peak / tr) << "t " << t;
        }
        if (ramp < 0.5) {
            const double t = 0.5 * T;
            EXPECT_NEAR(f(t), cdem::motion_fraction(linear, t), 1e-14);
            EXPECT_NEAR(velocity(t), peak, 1e-9 * peak);
        }
        // At rest at both ends, with no jump of acceleration: f(δ) ∝ δ⁴.
        const double delta = 1e-3 * tr;
        EXPECT_NEAR(f(delta),
                    peak * std::pow(std::numbers::pi, 2) / 6.0 * std::pow(delta, 4) /
                        std::pow(tr, 3),
                    1e-5 * f(delta));
        EXPECT_NEAR(1.0 - f(T - delta), f(delta), 4e-16);
        // Symmetric: f(t) + f(T − t) = 1.
        for (double t : {0.1, 0.4, 0.9, 1.3})
            EXPECT_NEAR(f(t) + f(T - t), 1.0, 1e-14) << "t " << t;
        // The series and the closed form meet at u = 1e-2 without a step (the closed form loses
        // digits as 1/u² below it).
        const double u = 1e-2 * tr;
        EXPECT_NEAR(f(std::nextafter(u, 0.0)), f(u), 1e-11 * f(u));
    }
}

TEST(Tension, DoublingTheBeamModulusDoublesTheMacroModulus) {
    // With a fixed specimen everything is linear in E_μ (MODEL.md §5): E_M = E_μ f(r̃_μ). The two
    // runs differ only by round-off (Δt scales by 1/√2), so they agree to the precision of the
    // static equilibrium they end in: relax to 1e-10 of the load. ν_M converges more slowly
    // than E_M (its lateral mode is the softest), hence its looser bound.
    auto s = small_lattice();
    s.loading.relax_tolerance = 1e-10;
    const auto a = cdem::run_uniaxial_tension(s);
    s.matrix.beam_modulus *= 2.0;
    const auto b = cdem::run_uniaxial_tension(s);
    std::cout << "E_M " << a.youngs_modulus << " -> " << b.youngs_modulus << " after "
              << a.final_state.step << " and " << b.final_state.step << " steps\n";
    ASSERT_TRUE(a.relaxed && b.relaxed);
    EXPECT_LT(relative(b.youngs_modulus, 2.0 * a.youngs_modulus), 1e-9);
    EXPECT_LT(relative(b.poisson_ratio, a.poisson_ratio), 1e-7);
}

TEST(Tension, ResponseIsLinearInTheImposedStrain) {
    auto s = small_lattice();
    s.loading.strain = 1e-5;
    const auto small = cdem::run_uniaxial_tension(s);
    s.loading.strain = 1e-4;
    const auto large = cdem::run_uniaxial_tension(s);
    // Geometric non-linearity of the co-rotational beams enters at the order of the strain.
    EXPECT_LT(relative(large.youngs_modulus, small.youngs_modulus), 1e-3);
    EXPECT_LT(relative(large.poisson_ratio, small.poisson_ratio), 1e-2);
    // Along the loading the curve is a line through the origin within the dynamic lag.
    double max_deviation = 0.0;
    for (const auto& c : large.curve)
        if (c.strain > 0.2 * s.loading.strain)
            max_deviation =
                std::max(max_deviation, std::abs(c.stress - large.youngs_modulus * c.strain) /
                                            (large.youngs_modulus * c.strain));
    std::cout << "largest deviation of the loading curve from E_M * strain: " << max_deviation
              << "\n";
    EXPECT_LT(max_deviation, 0.05);
}

TEST(Tension, LatticeModuliApproachTheClosedFormAsTheSpecimenGrows) {
    auto s = cdem::config::defaults();
    const auto exact = periodic_lattice_moduli(s);
    double previous_error = 1.0;
    for (const auto& [columns, rows] : {std::pair{20, 12}, std::pair{40, 23}, std::pair{60, 35}}) {
        s.specimen.columns = columns;
        s.specimen.rows = rows;
        const auto r = cdem::run_uniaxial_tension(s);
        const double error = relative(r.youngs_modulus, exact.youngs);
        std::cout << columns << "x" << rows << ": E_M " << r.youngs_modulus << " (closed form "
                  << exact.youngs << ", error " << error << "), nu_M " << r.poisson_ratio
                  << " (closed form " << exact.poisson << ")\n";
        // Free edges are softer than the bulk, so E_M approaches from below as 1/size.
        EXPECT_LT(r.youngs_modulus, exact.youngs);
        EXPECT_LT(error, previous_error);
        previous_error = error;
        if (columns == 60) {
            EXPECT_LT(error, 0.03);
            EXPECT_LT(relative(r.poisson_ratio, exact.poisson), 0.03);
        }
    }
}

} // namespace
