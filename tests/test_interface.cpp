// The DDZM interface damage law (MODEL.md §7, core/interface.hpp) and its loop over the interface
// family: the energy a bond takes up before it breaks against G_c × S for both softening laws,
// unloading on the damaged secant, the openings of each mode, the onset exactly at δ_0, other
// families left alone, the dissipation bookkeeping against the work done, δ_f solved so that the
// curve cut at the break takes up G_c, and laws that snap back or cannot reach G_c rejected.
#include "core/beam.hpp"
#include "core/bond_force.hpp"
#include "core/bonding.hpp"
#include "core/interface.hpp"
#include "core/model.hpp"
#include "core/step.hpp"
#include "tests/test_seed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

namespace {

using cdem::Bonds;
using cdem::InterfaceCurve;
using cdem::InterfaceEvent;
using cdem::InterfaceLaw;
using cdem::Particles;
using cdem::Softening;

// Alumina matrix, aluminium fibre (MODEL.md §5 defaults), 10 µm bonds, the "weak" interface of
// §7 (σ_c = 0.5 σ_t,m = 150 MPa) with G_c = 10 J/m²: δ_0 = 12.7 nm, ½σ_c δ_0 = 0.96 J/m².
constexpr double e_matrix = 370e9, e_fibre = 70e9;
constexpr double e_interface = 2.0 * e_matrix * e_fibre / (e_matrix + e_fibre);
constexpr double radius = 5e-6, radius_ratio = 0.5;
constexpr double strength = 150e6, fracture_energy = 10.0;

InterfaceLaw weak_law(Softening s, double beta = 1.0, double break_damage = 0.99) {
    return {strength, fracture_energy, beta, s, break_damage};
}

const char* name(Softening s) {
    return cdem::softening_name(s);
}

cdem::FamilyMaterials materials() {
    return {{e_matrix, radius_ratio}, {e_fibre, radius_ratio}, {e_interface, radius_ratio}};
}

// Disk 0 (matrix) at the origin, disk 1 (fibre) touching it along +x: one interface bond.
struct Pair {
    Particles p;
    Bonds b;
    Pair() {
        p.add(0.0, 0.0, radius, 3950.0, 1.0, cdem::Phase::matrix);
        p.add(2.0 * radius, 0.0, radius, 2700.0, 1.0, cdem::Phase::fibre);
        cdem::add_beams(p, {{0, 1}}, materials(), b);
    }
    [[nodiscard]] double l0() const { return b.length0[0]; }
    [[nodiscard]] double k0() const { return cdem::interface_stiffness(b, 0); }
    [[nodiscard]] double axial_stiffness() const { return b.axial_stiffness[0]; }
    [[nodiscard]] InterfaceCurve curve(const InterfaceLaw& law) const {
        return cdem::interface_curve(law, k0());
    }
    // Disk 1 at opening δ along the bond axis, disks rotated by φ0, φ1; forces of the interface
    // loop alone.
    std::size_t set(double opening, const InterfaceLaw& law, std::vector<InterfaceEvent>& events,
                    double phi0 = 0.0, double phi1 = 0.0, std::int64_t step = 0) {
        p.x[1] = l0() + opening;
        p.phi[0] = phi0;
        p.phi[1] = phi1;
        cdem::clear_forces(p);
        return cdem::accumulate_interface_forces(b, p, law, step, events);
    }
    // The force that holds disk 1 at its opening (minus the bond's force on it).
    [[nodiscard]] double holding_force() const { return -p.fx[1]; }
};

// ---------------------------------------------------------------------------------------------
// (1) Monotonic opening to break: the work done equals the envelope's area up to the break, and
// G_c × S to 2 % (to ~1e-4 in fact: δ_f makes A(κ_b) = G_c, and what is left is the overshoot of
// the last increment past κ_b and the trapezoid rule).

struct Opening {
    double work;     // trapezoid ∫ F dδ from 0 to the break [J]
    double kappa;    // κ at the break [m]
    double damage;   // D at the break
    double released; // strain energy released at the break [J]
    double dissipated;
    std::int64_t onset_step = -1, break_step = -1;
};

Opening open_to_break(const InterfaceLaw& law, double increment) {
    Pair pair;
    std::vector<InterfaceEvent> events;
    Opening o{};
    double previous_force = 0.0;
    for (std::int64_t n = 1; n < 10'000'000; ++n) {
        pair.set(static_cast<double>(n) * increment, law, events, 0.0, 0.0, n);
        const double force = pair.holding_force();
        o.work += 0.5 * (previous_force + force) * increment;
        previous_force = force;
        for (const auto& e : events) {
            if (e.kind == InterfaceEvent::Kind::onset && o.onset_step < 0)
                o.onset_step = e.step;
            if (e.kind == InterfaceEvent::Kind::broken) {
                o.break_step = e.step;
                o.kappa = e.opening;
                o.damage = e.damage;
                o.released = e.released_energy;
            }
        }
        events.clear();
        if (o.break_step >= 0) {
            EXPECT_EQ(force, 0.0) << "a bond carries no force the step it breaks";
            EXPECT_EQ(pair.b.state[0], cdem::BondState::broken);
            o.dissipated = pair.b.dissipated[0];
            return o;
        }
    }
    ADD_FAILURE() << "the bond never broke";
    return o;
}

TEST(InterfaceEnergy, MonotonicOpeningDissipatesFractureEnergyTimesSection) {
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        for (const double break_damage : {0.99, 0.999}) {
            const InterfaceLaw law = weak_law(s, 1.0, break_damage);
            const Pair pair;
            cdem::validate_interface_law(law, pair.b);
            const InterfaceCurve c = pair.curve(law);
            const double section = pair.b.beam.area[0];
            const Opening o = open_to_break(law, c.onset / 200.0);

            // The break comes at the first increment past κ_b (D(κ_b) = break_damage).
            const double kappa_b = cdem::interface_break_opening(c, break_damage);
            EXPECT_GE(o.kappa, kappa_b);
            EXPECT_LT(o.kappa, kappa_b + c.onset / 200.0 * (1.0 + 1e-9));
            EXPECT_GE(o.damage, break_damage);
            EXPECT_NEAR(o.damage, cdem::interface_damage(c, o.kappa), 1e-15);
            // Onset at the first increment past δ_0 (δ_0 is 200 increments).
            EXPECT_GE(o.onset_step, 200) << name(s);
            EXPECT_LE(o.onset_step, 201) << name(s);

            // The work is the envelope's area up to the break; the bookkeeping counts all of it
            // (damage + the strain energy released at the break).
            const double envelope = section * cdem::interface_envelope_work(c, o.kappa);
            EXPECT_NEAR(o.work / envelope, 1.0, 2e-4) << name(s);
            EXPECT_NEAR(o.dissipated / o.work, 1.0, 2e-4) << name(s);
            EXPECT_NEAR(o.released / section, 0.5 * cdem::interface_traction(c, o.kappa) * o.kappa,
                        1e-6 * fracture_energy);

            const double target = fracture_energy * section;
            const double error = o.work / target - 1.0;
            const double cut = cdem::interface_envelope_work(c, kappa_b) / fracture_energy - 1.0;
            std::printf(
                "[ energy   ] %-11s break D = %.3f: W = %.6e J, G_c S = %.6e J, error %+.2e "
                "(δ_f = %.3f δ_0, κ_b = %.3f δ_0, A(κ_b)/G_c − 1 = %+.1e; traction at "
                "break %.3f σ_c; uncut envelope %.3f G_c)\n",
                name(s), break_damage, o.work, target, error, c.failure / c.onset,
                kappa_b / c.onset, cut, cdem::interface_traction(c, kappa_b) / strength,
                cdem::interface_envelope_area(c) / fracture_energy);
            // δ_f makes the curve cut at κ_b take up G_c exactly ...
            EXPECT_NEAR(cut, 0.0, 1e-12) << name(s);
            // ... so what the loop misses is the overshoot of the last increment and quadrature.
            EXPECT_LT(std::abs(error), 0.02) << name(s) << " " << break_damage; // the 2 %
            EXPECT_LT(std::abs(error), 5e-4) << name(s) << " " << break_damage;
            EXPECT_NEAR(o.dissipated / target, 1.0, 5e-4) << name(s) << " " << break_damage;
        }
    }
}

// The closed forms A(κ) and G(κ) against quadrature of the envelope t(κ) and of ½k_0κ² dD/dκ.
TEST(InterfaceEnergy, ClosedFormsMatchQuadrature) {
    const Pair pair;
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        const InterfaceCurve c = pair.curve(weak_law(s));
        for (const double ratio : {0.5, 1.0, 1.5, 3.0, 8.0, 20.0}) {
            const double kappa = ratio * c.onset;
            // Midpoint sums, split at δ_0 and δ_f where the integrands have kinks.
            auto integrate = [&](auto f, double a, double b) {
                const int n = 200'000;
                const double h = (b - a) / n;
                double sum = 0.0;
                for (int m = 0; m < n; ++m)
                    sum += f(a + (m + 0.5) * h);
                return sum * h;
            };
            auto split = [&](auto f) {
                double total = 0.0, a = 0.0;
                for (const double knot : {c.onset, c.failure, kappa})
                    if (knot > a && knot <= kappa) {
                        total += integrate(f, a, knot);
                        a = knot;
                    }
                return total;
            };
            const double area = split([&](double k) { return cdem::interface_traction(c, k); });
            const double h = 1e-6 * c.onset;
            const double dissipated = split([&](double k) {
                const double slope =
                    (cdem::interface_damage(c, k + h) - cdem::interface_damage(c, k - h)) / (2 * h);
                return 0.5 * c.stiffness * k * k * (k > c.onset + h ? slope : 0.0);
            });
            EXPECT_NEAR(cdem::interface_envelope_work(c, kappa), area, 1e-7 * fracture_energy)
                << name(s) << " κ/δ_0 = " << ratio;
            EXPECT_NEAR(cdem::interface_dissipation(c, kappa), dissipated, 1e-5 * fracture_energy)
                << name(s) << " κ/δ_0 = " << ratio;
            EXPECT_NEAR(cdem::interface_dissipation(c, kappa),
                        cdem::interface_envelope_work(c, kappa) -
                            0.5 * cdem::interface_traction(c, kappa) * kappa,
                        1e-12 * fracture_energy);
        }
        // Everything is dissipated once the bond is fully open: the area of the uncut envelope,
        // more than G_c (the bond breaks before, at A(κ_b) = G_c).
        const double whole = s == Softening::exponential
                                 ? 0.5 * strength * c.onset + strength * (c.failure - c.onset)
                                 : 0.5 * strength * c.failure;
        EXPECT_NEAR(cdem::interface_envelope_area(c), whole, 1e-12 * fracture_energy);
        EXPECT_GT(whole, fracture_energy);
        EXPECT_NEAR(cdem::interface_envelope_work(c, 1e3 * c.failure), whole,
                    1e-12 * fracture_energy);
        EXPECT_NEAR(cdem::interface_dissipation(c, 1e3 * c.failure), whole,
                    1e-12 * fracture_energy);
        EXPECT_EQ(cdem::interface_dissipation(c, c.onset), 0.0);
        EXPECT_DOUBLE_EQ(cdem::interface_traction(c, c.onset), strength);
    }
    EXPECT_DOUBLE_EQ(pair.curve(weak_law(Softening::exponential)).onset,
                     strength * pair.l0() / e_interface);
}

// κ_b computed here from 1 − D(κ_b) = 1 − break_damage without forming D (whose rounding, 1e-16
// absolute, would blur κ_b by 1e-7 at break_damage = 1 − 1e-9): bisection of
// (δ_0/κ) e^{−x} for the exponential law, the closed form κ_b = δ_0 φ/(rφ + D_b), φ = δ_f/δ_0, for
// the bilinear one.
double break_opening_of(const InterfaceCurve& c, double break_damage) {
    const double r = 1.0 - break_damage, soft = c.failure - c.onset;
    if (c.softening == Softening::bilinear) {
        const double ratio = c.failure / c.onset;
        return c.onset * ratio / (r * ratio + break_damage);
    }
    auto remaining = [&](double k) { return c.onset / k * std::exp(-(k - c.onset) / soft); };
    double lo = c.onset, hi = c.onset / r; // 1 − D ≤ δ_0/κ
    for (int n = 0; n < 2000 && lo < hi; ++n) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
            break;
        (remaining(mid) > r ? lo : hi) = mid;
    }
    return hi;
}

// δ_f: the curve cut at the break opening κ_b (D(κ_b) = break_damage) takes up G_c, A(κ_b) = G_c,
// to 1e-12 for both laws over the whole usable range of G_c/(σ_c δ_0) and break damages; at
// break_damage = 1 the whole-curve values come back.
TEST(InterfaceEnergy, FailureOpeningMakesTheCutCurveTakeUpFractureEnergy) {
    const double k0 = Pair().k0();
    const double peak = strength * strength / k0; // σ_c δ_0
    double worst = 0.0;
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        for (const double break_damage : {0.5, 0.9, 0.99, 0.995, 0.999, 0.9999, 1.0 - 1e-9}) {
            const double reach = 1.0 / (1.0 - break_damage) - 0.5; // G_c < σ_c δ_0 × this
            for (const double fraction : {1e-6, 1e-3, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
                InterfaceLaw law = weak_law(s, 1.0, break_damage);
                law.fracture_energy = peak * (0.5 + fraction * (reach - 0.5));
                ASSERT_EQ(cdem::interface_law_error(law, k0), "") << law.fracture_energy;
                const InterfaceCurve c = cdem::interface_curve(law, k0);
                ASSERT_GT(c.failure, c.onset);
                ASSERT_TRUE(std::isfinite(c.failure));
                const double kappa_b = break_opening_of(c, break_damage);
                const double error =
                    cdem::interface_envelope_work(c, kappa_b) / law.fracture_energy - 1.0;
                EXPECT_NEAR(error, 0.0, 1e-12)
                    << name(s) << " D_b = " << break_damage << " G_c = " << law.fracture_energy;
                worst = std::max(worst, std::abs(error));
                // The work there is the dissipation plus the elastic energy released at the
                // break; interface_break_opening (bisection on D) finds the same κ_b.
                EXPECT_NEAR(cdem::interface_dissipation(c, kappa_b) +
                                0.5 * cdem::interface_traction(c, kappa_b) * kappa_b,
                            law.fracture_energy, 1e-12 * law.fracture_energy);
                EXPECT_NEAR(cdem::interface_break_opening(c, break_damage) / kappa_b, 1.0, 1e-6)
                    << name(s) << " D_b = " << break_damage << " G_c = " << law.fracture_energy;
            }
        }
        // break_damage = 1: the whole envelope is walked, the δ_f of the uncut curve.
        const InterfaceCurve whole = cdem::interface_curve(weak_law(s, 1.0, 1.0), k0);
        EXPECT_DOUBLE_EQ(whole.failure, s == Softening::exponential
                                            ? fracture_energy / strength + 0.5 * whole.onset
                                            : 2.0 * fracture_energy / strength);
        EXPECT_NEAR(cdem::interface_envelope_area(whole), fracture_energy, 1e-12 * fracture_energy);
        // ... and it is the limit of the cut curves: δ_f decreases towards it as D_b → 1.
        double previous = std::numeric_limits<double>::infinity();
        for (const double break_damage : {0.9, 0.99, 0.999, 0.9999, 1.0 - 1e-8, 1.0 - 1e-12}) {
            const double failure =
                cdem::interface_curve(weak_law(s, 1.0, break_damage), k0).failure;
            EXPECT_LE(failure, previous) << name(s) << " " << break_damage;
            EXPECT_GE(failure, whole.failure) << name(s) << " " << break_damage;
            if (break_damage <= 0.9999) { // beyond, δ_f is the uncut value to the last bits
                EXPECT_LT(failure, previous) << name(s) << " " << break_damage;
                EXPECT_GT(failure, whole.failure) << name(s) << " " << break_damage;
            }
            previous = failure;
        }
        EXPECT_NEAR(previous / whole.failure, 1.0, 1e-9) << name(s);
    }
    std::printf("[ δ_f      ] worst |A(κ_b)/G_c − 1| over both laws, D_b ∈ [0.5, 1 − 1e-9] and "
                "the usable G_c: %.1e\n",
                worst);
    // The default law of the tests: the values printed by the monotonic test.
    const InterfaceCurve e = Pair().curve(weak_law(Softening::exponential));
    const InterfaceCurve b = Pair().curve(weak_law(Softening::bilinear));
    std::printf("[ δ_f      ] σ_c δ_0 = %.4f J/m², G_c = %.1f J/m², D_b = 0.99: exponential δ_f = "
                "%.6f δ_0 (uncut %.6f), bilinear δ_f = %.6f δ_0 (uncut %.6f)\n",
                peak, fracture_energy, e.failure / e.onset,
                fracture_energy / (strength * e.onset) + 0.5, b.failure / b.onset,
                2.0 * fracture_energy / (strength * b.onset));
}

// ---------------------------------------------------------------------------------------------
// (2) Unloading and reloading below κ follow the secant through the origin.

TEST(InterfaceUnloading, UnloadAndReloadOnTheDamagedSecant) {
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        const InterfaceLaw law = weak_law(s);
        Pair pair;
        const InterfaceCurve c = pair.curve(law);
        std::vector<InterfaceEvent> events;
        const double peak = c.onset + 0.3 * (c.failure - c.onset);
        for (int n = 1; n <= 100; ++n)
            pair.set(peak * n / 100.0, law, events);
        ASSERT_EQ(events.size(), 1u); // the onset
        EXPECT_EQ(events[0].kind, InterfaceEvent::Kind::onset);
        const double damage = pair.b.damage[0], kappa = pair.b.kappa[0];
        const double dissipated = pair.b.dissipated[0];
        EXPECT_GT(damage, 0.2) << name(s);
        EXPECT_LT(damage, law.break_damage);
        EXPECT_NEAR(damage, cdem::interface_damage(c, peak), 1e-13);
        const double secant = (1.0 - damage) * pair.axial_stiffness();
        // Unload through the origin into compression, then reload back to κ.
        for (int n = 99; n >= -50; --n) {
            const double opening = peak * n / 100.0;
            pair.set(opening, law, events);
            if (n != 0) {
                EXPECT_NEAR(pair.holding_force() / opening, secant, 1e-9 * secant)
                    << name(s) << " " << n;
            }
            EXPECT_EQ(pair.b.damage[0], damage);
            EXPECT_EQ(pair.b.kappa[0], kappa);
            EXPECT_EQ(pair.b.dissipated[0], dissipated);
        }
        for (int n = -49; n <= 100; ++n) {
            const double opening = peak * n / 100.0;
            pair.set(opening, law, events);
            if (n != 0) {
                EXPECT_NEAR(pair.holding_force() / opening, secant, 1e-9 * secant);
            }
            EXPECT_EQ(pair.b.damage[0], damage);
        }
        EXPECT_EQ(events.size(), 1u);
        // Past κ the damage grows again, and on the envelope.
        pair.set(1.05 * peak, law, events);
        EXPECT_GT(pair.b.damage[0], damage);
        EXPECT_NEAR(pair.holding_force(),
                    pair.b.beam.area[0] * cdem::interface_traction(c, pair.b.kappa[0]),
                    1e-9 * strength * pair.b.beam.area[0]);
        EXPECT_EQ(events.size(), 1u); // no second onset
    }
}

// ---------------------------------------------------------------------------------------------
// (3) Openings: pure shear damages with δ_eq = β δ_t, pure normal with δ_n, compression not at all.

TEST(InterfaceModes, PureShearOpensBetaTimesTangential) {
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        const double beta = 0.7;
        const InterfaceLaw law = weak_law(s, beta);
        Pair pair;
        const InterfaceCurve c = pair.curve(law);
        std::vector<InterfaceEvent> events;
        // Both disks rotated by θ, centres fixed: ΔL = 0, θ_i = θ_j = θ, δ_t = L0 |θ|.
        const double theta = -2.0 * c.onset / (beta * pair.l0());
        pair.set(0.0, law, events, theta, theta);
        const double tangential = pair.l0() * std::abs(theta);
        EXPECT_NEAR(pair.b.kappa[0], beta * tangential, 1e-13 * c.onset);
        EXPECT_NEAR(pair.b.damage[0], cdem::interface_damage(c, beta * tangential), 1e-13);
        ASSERT_EQ(events.size(), 1u);
        EXPECT_NEAR(events[0].opening_tangential, tangential, 1e-13 * c.onset);
        EXPECT_EQ(events[0].opening_normal, 0.0);
        // The bending stiffness is softened too.
        const cdem::BeamResponse r = cdem::bond_response(pair.b, pair.p, 0);
        const double keep = 1.0 - pair.b.damage[0];
        EXPECT_DOUBLE_EQ(pair.p.torque[0], keep * r.torque_i);
        EXPECT_DOUBLE_EQ(pair.p.torque[1], keep * r.torque_j);
        EXPECT_DOUBLE_EQ(pair.p.fy[1], -keep * r.fy);
        EXPECT_NE(r.torque_i, 0.0);
    }
    // Antisymmetric end rotations (θ_i = −θ_j) bend the beam without a tangential opening, and
    // β = 0 makes shear harmless.
    for (const auto& [beta, phi0, phi1] :
         {std::tuple{1.0, 0.01, -0.01}, std::tuple{0.0, 0.01, 0.01}}) {
        const InterfaceLaw law = weak_law(Softening::exponential, beta);
        Pair pair;
        std::vector<InterfaceEvent> events;
        pair.set(0.0, law, events, phi0, phi1);
        EXPECT_LT(pair.b.kappa[0], 1e-12 * pair.curve(law).onset);
        EXPECT_EQ(pair.b.damage[0], 0.0);
        EXPECT_TRUE(events.empty());
        EXPECT_NE(pair.p.torque[0], 0.0);
    }
}

TEST(InterfaceModes, PureNormalOpensDeltaN) {
    const InterfaceLaw law = weak_law(Softening::exponential, 0.7);
    Pair pair;
    const InterfaceCurve c = pair.curve(law);
    std::vector<InterfaceEvent> events;
    pair.set(3.0 * c.onset, law, events);
    EXPECT_NEAR(pair.b.kappa[0], 3.0 * c.onset, 1e-12 * c.onset);
    EXPECT_NEAR(pair.b.damage[0], cdem::interface_damage(c, 3.0 * c.onset), 1e-13);
    ASSERT_EQ(events.size(), 1u);
    EXPECT_EQ(events[0].opening_tangential, 0.0);
    EXPECT_NEAR(events[0].opening_normal, 3.0 * c.onset, 1e-12 * c.onset);
}

TEST(InterfaceModes, CompressionDoesNotDamage) {
    const InterfaceLaw law = weak_law(Softening::exponential);
    Pair pair;
    const InterfaceCurve c = pair.curve(law);
    std::vector<InterfaceEvent> events;
    for (const double opening : {-1.0, -10.0, -100.0}) {
        pair.set(opening * c.onset, law, events);
        EXPECT_EQ(pair.b.kappa[0], 0.0);
        EXPECT_EQ(pair.b.damage[0], 0.0);
        const cdem::BeamResponse r = cdem::bond_response(pair.b, pair.p, 0);
        EXPECT_EQ(pair.p.fx[1], -r.fx); // the undamaged beam, bit for bit
        EXPECT_LT(pair.holding_force(), 0.0);
    }
    EXPECT_TRUE(events.empty());
}

// Random mixed openings: κ is √(δ_n² + β²δ_t²) of the beam's own ΔL and θ.
TEST(InterfaceModes, MixedOpeningCombinesBothModes) {
    cdem::test::Random rng(cdem::test::test_seed(20240711));
    for (int n = 0; n < 200; ++n) {
        const double beta = rng.uniform(0.0, 2.0);
        const InterfaceLaw law = weak_law(
            rng.uniform(0.0, 1.0) < 0.5 ? Softening::exponential : Softening::bilinear, beta);
        Pair pair;
        const InterfaceCurve c = pair.curve(law);
        std::vector<InterfaceEvent> events;
        const double scale = 3.0 * c.onset;
        pair.p.y[1] = rng.uniform(-1.0, 1.0) * scale; // rotates the chord too
        pair.set(rng.uniform(-1.0, 1.0) * scale, law, events,
                 rng.uniform(-1.0, 1.0) * scale / pair.l0(),
                 rng.uniform(-1.0, 1.0) * scale / pair.l0());
        const double dx = pair.p.x[1] - pair.p.x[0], dy = pair.p.y[1] - pair.p.y[0];
        const double stretch = std::sqrt(dx * dx + dy * dy) - pair.l0();
        const cdem::BeamResponse r = cdem::bond_response(pair.b, pair.p, 0);
        const double dn = std::max(stretch, 0.0);
        const double dt = 0.5 * pair.l0() * std::abs(r.theta_i + r.theta_j);
        const double expected = std::sqrt(dn * dn + beta * beta * dt * dt);
        EXPECT_NEAR(pair.b.kappa[0], expected, 1e-9 * c.onset) << n;
        EXPECT_DOUBLE_EQ(pair.b.damage[0], cdem::interface_damage(c, pair.b.kappa[0])) << n;
        if (pair.b.state[0] == cdem::BondState::intact) {
            const double keep = 1.0 - pair.b.damage[0];
            EXPECT_DOUBLE_EQ(pair.p.fx[0], keep * r.fx);
            EXPECT_DOUBLE_EQ(pair.p.torque[1], keep * r.torque_j);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// (4) Onset exactly at δ_eq = δ_0.

TEST(InterfaceOnset, DamageStartsExactlyAtDeltaZero) {
    const Pair pair0;
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        const InterfaceLaw law = weak_law(s);
        const InterfaceCurve c = pair0.curve(law);
        EXPECT_EQ(cdem::interface_damage(c, c.onset), 0.0);
        EXPECT_EQ(cdem::interface_damage(c, std::nextafter(c.onset, 0.0)), 0.0);
        EXPECT_EQ(cdem::interface_damage(c, 0.0), 0.0);
        EXPECT_GT(cdem::interface_damage(c, std::nextafter(c.onset, 1.0)), 0.0);
        // Just past the onset D follows its slope there, with no cancellation:
        // exponential D'(δ_0) = 1/δ_0 + 1/(δ_f − δ_0), bilinear δ_f/(δ_0 (δ_f − δ_0)).
        const double soft = c.failure - c.onset;
        const double slope =
            s == Softening::exponential ? 1.0 / c.onset + 1.0 / soft : c.failure / (c.onset * soft);
        const double eps = 1e-9;
        EXPECT_NEAR(cdem::interface_damage(c, c.onset * (1.0 + eps)) / (eps * c.onset * slope), 1.0,
                    1e-6)
            << name(s);

        // Through the loop: just below, nothing; just above, one onset event.
        Pair pair;
        std::vector<InterfaceEvent> events;
        pair.set(c.onset * (1.0 - eps), law, events);
        EXPECT_EQ(pair.b.damage[0], 0.0);
        EXPECT_TRUE(events.empty());
        EXPECT_NEAR(pair.holding_force(), strength * pair.b.beam.area[0],
                    1e-8 * strength * pair.b.beam.area[0]);
        pair.set(c.onset * (1.0 + eps), law, events, 0.0, 0.0, 42);
        EXPECT_GT(pair.b.damage[0], 0.0);
        EXPECT_LT(pair.b.damage[0], 1e-7);
        ASSERT_EQ(events.size(), 1u);
        EXPECT_EQ(events[0].kind, InterfaceEvent::Kind::onset);
        EXPECT_EQ(events[0].bond, 0);
        EXPECT_EQ(events[0].step, 42);
        EXPECT_NEAR(events[0].opening / c.onset, 1.0, 2e-9);
        EXPECT_EQ(events[0].damage, pair.b.damage[0]);
        pair.set(c.onset * 1.1, law, events);
        EXPECT_EQ(events.size(), 1u); // onset is reported once
    }
}

// A bond jumping from intact to broken in one call reports the onset, then the break.
TEST(InterfaceOnset, OnsetAndBreakInOneCallAreBothReported) {
    const InterfaceLaw law = weak_law(Softening::bilinear);
    Pair pair;
    std::vector<InterfaceEvent> events{InterfaceEvent{}}; // earlier entries are kept
    const std::size_t added = pair.set(2.0 * pair.curve(law).failure, law, events, 0.0, 0.0, 7);
    ASSERT_EQ(added, 2u);
    ASSERT_EQ(events.size(), 3u);
    EXPECT_EQ(events[1].kind, InterfaceEvent::Kind::onset);
    EXPECT_EQ(events[2].kind, InterfaceEvent::Kind::broken);
    EXPECT_EQ(events[2].damage, 1.0);
    EXPECT_EQ(events[2].released_energy, 0.0); // fully damaged: nothing left
    EXPECT_EQ(pair.p.fx[0], 0.0);
    EXPECT_EQ(pair.p.fx[1], 0.0);
    EXPECT_EQ(pair.b.state[0], cdem::BondState::broken);
    // A broken bond is not read again.
    EXPECT_EQ(pair.set(0.0, law, events), 0u);
    EXPECT_EQ(pair.p.fx[1], 0.0);
}

// ---------------------------------------------------------------------------------------------
// (5) Bonds of the other families are not touched; an undamaged interface bond is the beam.

TEST(InterfaceFamilies, OtherFamiliesAreUntouched) {
    Particles p;
    using cdem::Phase;
    const double d = 2.0 * radius;
    // Pairs far apart, each bonded alone: matrix–matrix, fibre–fibre, matrix–fibre (twice).
    const Phase phases[4][2] = {{Phase::matrix, Phase::matrix},
                                {Phase::fibre, Phase::fibre},
                                {Phase::matrix, Phase::fibre},
                                {Phase::fibre, Phase::matrix}};
    for (int k = 0; k < 4; ++k) {
        p.add(0.0, 10.0 * d * k, radius, 1.0, 1.0, phases[k][0]);
        p.add(d, 10.0 * d * k, radius, 1.0, 1.0, phases[k][1]);
    }
    Bonds b;
    cdem::add_beams(p, {{0, 1}, {2, 3}, {4, 5}, {6, 7}}, materials(), b);
    ASSERT_EQ(b.family[0], cdem::BondFamily::matrix);
    ASSERT_EQ(b.family[1], cdem::BondFamily::fibre);
    ASSERT_EQ(b.family[2], cdem::BondFamily::interface);
    ASSERT_EQ(b.family[3], cdem::BondFamily::interface);
    for (std::size_t k = 0; k < b.size(); ++k) {
        EXPECT_EQ(b.damage[k], 0.0);
        EXPECT_EQ(b.kappa[k], 0.0);
        EXPECT_EQ(b.dissipated[k], 0.0);
    }
    b.state[3] = cdem::BondState::broken; // broken by something else (RDEF)
    // Open every bond far past any δ_f, with forces already on the disks.
    for (std::size_t k = 0; k < p.size(); ++k) {
        if (k % 2)
            p.x[k] += 1e-6;
        p.fx[k] = 1.0 + k, p.fy[k] = 2.0 - k, p.torque[k] = 0.5 * k;
    }
    const Particles before = p;
    const Bonds bonds_before = b;
    std::vector<InterfaceEvent> events;
    cdem::accumulate_interface_forces(b, p, weak_law(Softening::exponential), 5, events);
    ASSERT_EQ(events.size(), 2u);
    EXPECT_EQ(events[0].bond, 2);
    EXPECT_EQ(events[1].bond, 2);
    EXPECT_EQ(b.state[2], cdem::BondState::broken);
    for (const std::size_t k : {0u, 1u, 3u}) {
        EXPECT_EQ(b.state[k], bonds_before.state[k]);
        EXPECT_EQ(b.damage[k], 0.0);
        EXPECT_EQ(b.kappa[k], 0.0);
        EXPECT_EQ(b.dissipated[k], 0.0);
    }
    for (std::size_t k = 0; k < p.size(); ++k) { // the broken bond 2 added nothing either
        EXPECT_EQ(p.fx[k], before.fx[k]) << k;
        EXPECT_EQ(p.fy[k], before.fy[k]) << k;
        EXPECT_EQ(p.torque[k], before.torque[k]) << k;
    }
}

TEST(InterfaceFamilies, UndamagedInterfaceBondAddsTheBeamForcesExactly) {
    cdem::test::Random rng(cdem::test::test_seed(20240712));
    const InterfaceLaw law = weak_law(Softening::exponential);
    for (int n = 0; n < 100; ++n) {
        Pair pair;
        const double scale = 0.5 * pair.curve(law).onset; // below onset in any mode
        pair.p.y[1] += rng.uniform(-1.0, 1.0) * scale;
        pair.p.phi[0] = rng.uniform(-0.1, 0.1) * scale / pair.l0();
        pair.p.phi[1] = rng.uniform(-0.1, 0.1) * scale / pair.l0();
        pair.p.x[1] += rng.uniform(-1.0, 1.0) * scale;
        Particles beam = pair.p;
        cdem::clear_forces(beam);
        cdem::accumulate_beam_forces(pair.b, beam);
        cdem::clear_forces(pair.p);
        std::vector<InterfaceEvent> events;
        cdem::accumulate_interface_forces(pair.b, pair.p, law, 0, events);
        EXPECT_EQ(pair.b.damage[0], 0.0);
        for (std::size_t k = 0; k < 2; ++k) {
            EXPECT_EQ(pair.p.fx[k], beam.fx[k]);
            EXPECT_EQ(pair.p.fy[k], beam.fy[k]);
            EXPECT_EQ(pair.p.torque[k], beam.torque[k]);
        }
        EXPECT_EQ(cdem::interface_strain_energy(pair.b, pair.p),
                  cdem::beam_strain_energy(pair.b, pair.p));
    }
}

// The loop over a member list (what step() uses, interface_bonds) is the loop over the whole
// store: the same forces, damage, history, dissipation and events, bit for bit, as the openings
// grow through onset, softening and break.
TEST(InterfaceFamilies, TheMemberListGivesTheScanOfTheStoreBitForBit) {
    cdem::test::Random rng(cdem::test::test_seed(20250604));
    using cdem::Phase;
    const double d = 2.0 * radius;
    Particles p;
    std::vector<cdem::Pair> pairs;
    for (int k = 0; k < 60; ++k) {
        const Phase a = k % 3 == 0 ? Phase::fibre : Phase::matrix;
        const Phase c = k % 4 == 1 ? Phase::matrix : Phase::fibre;
        p.add(0.0, 10.0 * d * k, radius, 1.0, 1.0, a);
        p.add(d, 10.0 * d * k, radius, 1.0, 1.0, c);
        pairs.push_back({2 * k, 2 * k + 1});
    }
    Bonds b;
    cdem::add_beams(p, pairs, materials(), b);
    b.state[7] = cdem::BondState::broken;
    const std::vector<std::int32_t> members = cdem::interface_bonds(b);
    ASSERT_GT(members.size(), 10u);
    for (const auto k : members)
        EXPECT_EQ(b.family[static_cast<std::size_t>(k)], cdem::BondFamily::interface);
    EXPECT_TRUE(std::is_sorted(members.begin(), members.end()));
    const InterfaceLaw law = weak_law(Softening::exponential);
    const double onset = cdem::interface_curve(law, cdem::interface_stiffness(b, 2)).onset;
    Particles ps = p, pm = p;
    Bonds bs = b, bm = b;
    std::vector<InterfaceEvent> es, em;
    for (std::int64_t step = 1; step <= 40; ++step) {
        for (std::size_t k = 1; k < p.size(); k += 2) {
            const double grow = rng.uniform(0.0, 0.6) * onset, turn = rng.uniform(-1.0, 1.0);
            for (Particles* q : {&ps, &pm}) {
                q->x[k] += grow;
                q->phi[k] += 1e-3 * turn;
                q->fx[k] = q->fy[k] = q->torque[k] = 0.0;
                q->fx[k - 1] = q->fy[k - 1] = q->torque[k - 1] = 0.0;
            }
        }
        const std::size_t ns = cdem::accumulate_interface_forces(bs, ps, law, step, es);
        const std::size_t nm = cdem::accumulate_interface_forces(bm, pm, law, members, step, em);
        ASSERT_EQ(ns, nm) << "step " << step;
        ASSERT_EQ(ps.fx, pm.fx);
        ASSERT_EQ(ps.fy, pm.fy);
        ASSERT_EQ(ps.torque, pm.torque);
    }
    ASSERT_EQ(es.size(), em.size());
    std::size_t broken = 0;
    for (std::size_t q = 0; q < es.size(); ++q) {
        EXPECT_EQ(es[q].kind, em[q].kind);
        EXPECT_EQ(es[q].bond, em[q].bond);
        EXPECT_EQ(es[q].step, em[q].step);
        EXPECT_EQ(es[q].damage, em[q].damage);
        EXPECT_EQ(es[q].opening, em[q].opening);
        EXPECT_EQ(es[q].released_energy, em[q].released_energy);
        broken += es[q].kind == InterfaceEvent::Kind::broken;
    }
    EXPECT_GT(broken, 0u);
    EXPECT_EQ(bs.state, bm.state);
    EXPECT_EQ(bs.damage, bm.damage);
    EXPECT_EQ(bs.kappa, bm.kappa);
    EXPECT_EQ(bs.dissipated, bm.dissipated);
    // a list that is not an increasing list of the store's bonds is refused
    std::vector<InterfaceEvent> events;
    EXPECT_THROW(cdem::accumulate_interface_forces(bm, pm, law, {3, 2}, 1, events),
                 std::logic_error);
    EXPECT_THROW(cdem::accumulate_interface_forces(
                     bm, pm, law, {static_cast<std::int32_t>(b.size())}, 1, events),
                 std::logic_error);
    EXPECT_EQ(cdem::accumulate_interface_forces(bm, pm, law, {}, 1, events), 0u);
}

// step() keeps the member list of its store, and rebuilds it when bonds are added.
TEST(InterfaceFamilies, StepKeepsTheMemberListOfItsStore) {
    cdem::Model m;
    Pair pair;
    m.particles = pair.p;
    m.bonds = pair.b;
    m.interface.enabled = true;
    m.interface.law = weak_law(Softening::exponential);
    m.dt = 1e-12;
    cdem::step(m);
    EXPECT_EQ(m.interface.members, std::vector<std::int32_t>{0});
    m.particles.add(4.0 * radius, 0.0, radius, 2700.0, 1.0, cdem::Phase::fibre);
    cdem::add_beams(m.particles, {{1, 2}}, materials(), m.bonds);
    m.particles.add(6.0 * radius, 0.0, radius, 3950.0, 1.0, cdem::Phase::matrix);
    cdem::add_beams(m.particles, {{2, 3}}, materials(), m.bonds);
    cdem::step(m);
    EXPECT_EQ(m.interface.members, (std::vector<std::int32_t>{0, 2}));
}

// ---------------------------------------------------------------------------------------------
// Energy balance along mixed paths: the work done on the pair equals the damaged strain energy
// plus the dissipation bookkeeping, up to the break and after it.

double work_balance_error(const InterfaceLaw& law, bool proportional, int steps) {
    Pair pair;
    const InterfaceCurve c = pair.curve(law);
    std::vector<InterfaceEvent> events;
    const double end = 6.0 * c.failure;
    double work = 0.0, u = 0.0, phi = 0.0;
    double fx = 0.0, t0 = 0.0, t1 = 0.0;
    for (int n = 1; n <= steps; ++n) {
        const double s = static_cast<double>(n) / steps;
        // Proportional: opening and rotation grow together. Otherwise normal first, then shear.
        const double u_next = proportional ? 0.6 * end * s : 0.6 * end * std::min(2.0 * s, 0.15);
        const double phi_next = proportional ? 0.8 * end * s / pair.l0()
                                             : 0.8 * end * std::max(2.0 * s - 1.0, 0.0) / pair.l0();
        pair.set(u_next, law, events, phi_next, phi_next);
        // Work of the holding forces and torques (minus the bond's), trapezoid rule.
        work += 0.5 * (fx - pair.p.fx[1]) * (u_next - u) +
                0.5 * (t0 - pair.p.torque[0] + t1 - pair.p.torque[1]) * (phi_next - phi);
        fx = -pair.p.fx[1], t0 = -pair.p.torque[0], t1 = -pair.p.torque[1];
        u = u_next, phi = phi_next;
        const double stored = cdem::interface_strain_energy(pair.b, pair.p);
        const double dissipated = cdem::interface_dissipated_energy(pair.b);
        if (n % (steps / 8) == 0 || pair.b.state[0] == cdem::BondState::broken) {
            EXPECT_NEAR(stored + dissipated, work,
                        2e-3 * std::max(work, 1e-3 * c.energy * pair.b.beam.area[0]))
                << "step " << n << " of " << steps << (proportional ? " proportional" : "");
        }
        if (pair.b.state[0] == cdem::BondState::broken)
            return (stored + dissipated) / work - 1.0;
    }
    ADD_FAILURE() << "the bond never broke";
    return 0.0;
}

TEST(InterfaceEnergy, WorkEqualsStoredPlusDissipatedOnMixedPaths) {
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        const InterfaceLaw law = weak_law(s, 0.5);
        const double proportional = work_balance_error(law, true, 20'000);
        const double sequential = work_balance_error(law, false, 20'000);
        std::printf("[ balance  ] %-11s W vs stored + dissipated at the break: proportional "
                    "%+.2e, normal-then-shear %+.2e\n",
                    name(s), proportional, sequential);
        EXPECT_LT(std::abs(proportional), 1e-4);
        EXPECT_LT(std::abs(sequential), 1e-3);
    }
}

// Under pure shear the bond dissipates U_0 dD with U_0 the bending energy, which is not
// ½ k_0 S δ_eq²: with θ_i = θ_j, U_0 = 6 E I θ²/L0 against ½ k_0 S β² L0² θ², a ratio of
// 12 I/(S β² L0²) = 3 r̃²/(4 β²) for touching disks (r_μ = r̃ L0/2). The effective mode II
// toughness is that fraction of G_c (β = (√3/2) r̃ makes it G_c).
TEST(InterfaceEnergy, PureShearDissipatesTheBendingShareOfFractureEnergy) {
    for (const double beta : {0.3, 0.5, 1.0}) {
        const InterfaceLaw law = weak_law(Softening::bilinear, beta, 0.999);
        Pair pair;
        const InterfaceCurve c = pair.curve(law);
        std::vector<InterfaceEvent> events;
        const double increment = c.onset / (200.0 * beta * pair.l0()); // rotation per step
        for (int n = 1; pair.b.state[0] == cdem::BondState::intact && n < 1'000'000; ++n)
            pair.set(0.0, law, events, n * increment, n * increment);
        ASSERT_EQ(pair.b.state[0], cdem::BondState::broken);
        const double ratio = 3.0 * radius_ratio * radius_ratio / (4.0 * beta * beta);
        const double expected =
            ratio * pair.b.beam.area[0] * cdem::interface_envelope_work(c, pair.b.kappa[0]);
        std::printf("[ shear    ] β = %.1f: dissipated / (G_c S) = %.4f, 3 r̃²/(4β²) = %.4f\n", beta,
                    pair.b.dissipated[0] / (fracture_energy * pair.b.beam.area[0]), ratio);
        EXPECT_NEAR(pair.b.dissipated[0] / expected, 1.0, 1e-6) << beta;
    }
}

// ---------------------------------------------------------------------------------------------
// (6) Laws that would snap back (or are otherwise unusable) are rejected with the numbers.

TEST(InterfaceValidation, SnapBackIsRejectedWithTheNumbers) {
    const double k0 = Pair().k0();
    const double elastic = 0.5 * strength * strength / k0; // ½ σ_c δ_0
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        for (const double ratio : {0.4, 1.0}) { // G_c below, and at, ½σ_c δ_0
            Pair pair;
            InterfaceLaw law = weak_law(s);
            law.fracture_energy = ratio * elastic;
            const std::string e = cdem::interface_law_error(law, k0);
            EXPECT_NE(e.find("snaps back"), std::string::npos) << e;
            EXPECT_NE(e.find("G_c"), std::string::npos) << e;
            EXPECT_NE(e.find(std::to_string(elastic).substr(0, 4)), std::string::npos) << e;
            EXPECT_NE(e.find(name(s)), std::string::npos) << e;
            if (s == Softening::exponential && ratio == 0.4)
                std::printf("[ message  ] %s\n", e.c_str());
            try {
                cdem::validate_interface_law(law, pair.b);
                ADD_FAILURE() << "not rejected";
            } catch (const std::invalid_argument& x) {
                EXPECT_NE(std::string(x.what()).find("snaps back"), std::string::npos);
                EXPECT_NE(std::string(x.what()).find("bond 0"), std::string::npos) << x.what();
                if (s == Softening::exponential && ratio == 0.4)
                    std::printf("[ message  ] %s\n", x.what());
            }
            // The loop refuses too, as soon as the bond would soften (not before).
            std::vector<InterfaceEvent> events;
            const double onset = cdem::interface_curve(law, k0).onset;
            EXPECT_NO_THROW(pair.set(0.5 * onset, law, events));
            EXPECT_THROW(pair.set(1.5 * onset, law, events), std::invalid_argument);
            EXPECT_NEAR(pair.b.kappa[0], 0.5 * onset, 1e-12 * onset); // the store is unchanged
            EXPECT_EQ(pair.b.damage[0], 0.0);
        }
        // Just above the limit the law is accepted, and still takes up G_c before it breaks
        // (within a few increments past δ_0: the overshoot of the last one is the error).
        const Pair pair;
        InterfaceLaw law = weak_law(s);
        law.fracture_energy = 1.001 * elastic;
        EXPECT_EQ(cdem::interface_law_error(law, k0), "");
        EXPECT_NO_THROW(cdem::validate_interface_law(law, pair.b));
        const Opening o = open_to_break(law, cdem::interface_curve(law, k0).onset / 2000.0);
        EXPECT_NEAR(o.dissipated / (law.fracture_energy * pair.b.beam.area[0]), 1.0, 0.02)
            << name(s);
    }
    EXPECT_NO_THROW(cdem::validate_interface_law(weak_law(Softening::exponential), Pair().b));
}

// Two interface bonds, 10 µm (bond 0) and 5 µm (bond 1) long: bond 1 has twice the k_0, half the
// δ_0, so half of both bounds on G_c.
struct TwoBonds {
    Particles p;
    Bonds b;
    TwoBonds() {
        const double small = 0.5 * radius;
        p.add(0.0, 0.0, radius, 3950.0, 1.0, cdem::Phase::matrix);
        p.add(2.0 * radius, 0.0, radius, 2700.0, 1.0, cdem::Phase::fibre);
        p.add(0.0, 100.0 * radius, small, 3950.0, 1.0, cdem::Phase::matrix);
        p.add(2.0 * small, 100.0 * radius, small, 2700.0, 1.0, cdem::Phase::fibre);
        cdem::add_beams(p, {{0, 1}, {2, 3}}, materials(), b);
    }
};

// The snap-back check names the longest bond (largest δ_0), the reach check the shortest.
TEST(InterfaceValidation, StoreNamesTheFirstBondToFailEachBound) {
    const TwoBonds two;
    ASSERT_EQ(two.b.family[0], cdem::BondFamily::interface);
    ASSERT_EQ(two.b.family[1], cdem::BondFamily::interface);
    ASSERT_NEAR(cdem::interface_stiffness(two.b, 1) / cdem::interface_stiffness(two.b, 0), 2.0,
                1e-12);
    const double peak0 = strength * strength / cdem::interface_stiffness(two.b, 0); // σ_c δ_0
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        InterfaceLaw law = weak_law(s);
        const double reach = 1.0 / (1.0 - law.break_damage) - 0.5;
        // Between ½σ_c δ_0 of bond 1 and of bond 0: bond 0 snaps back.
        law.fracture_energy = 0.75 * 0.5 * peak0;
        try {
            cdem::validate_interface_law(law, two.b);
            ADD_FAILURE() << "not rejected";
        } catch (const std::invalid_argument& x) {
            EXPECT_NE(std::string(x.what()).find("snaps back"), std::string::npos) << x.what();
            EXPECT_NE(std::string(x.what()).find("bond 0"), std::string::npos) << x.what();
            EXPECT_NE(std::string(x.what()).find("L0 <"), std::string::npos) << x.what();
        }
        // Between the reach of bond 1 and of bond 0: bond 1 cannot take up G_c.
        law.fracture_energy = 0.75 * reach * peak0;
        try {
            cdem::validate_interface_law(law, two.b);
            ADD_FAILURE() << "not rejected";
        } catch (const std::invalid_argument& x) {
            EXPECT_NE(std::string(x.what()).find("cannot take up G_c"), std::string::npos)
                << x.what();
            EXPECT_NE(std::string(x.what()).find("bond 1"), std::string::npos) << x.what();
            EXPECT_NE(std::string(x.what()).find("L0 >"), std::string::npos) << x.what();
            if (s == Softening::exponential)
                std::printf("[ message  ] %s\n", x.what());
        }
        // Inside both.
        law.fracture_energy = fracture_energy;
        EXPECT_NO_THROW(cdem::validate_interface_law(law, two.b));
    }
}

// Past σ_c δ_0 (1/(1 − D_b) − ½) no envelope capped at σ_c takes up G_c before D reaches D_b
// (D ≥ 1 − σ_c/(k_0 κ)): rejected with the numbers; just below it the law works.
TEST(InterfaceValidation, FractureEnergyOutOfReachBeforeTheBreakIsRejected) {
    const double k0 = Pair().k0();
    const double peak = strength * strength / k0; // σ_c δ_0
    for (const Softening s : {Softening::exponential, Softening::bilinear}) {
        for (const double break_damage : {0.9, 0.99}) {
            const double reach = 1.0 / (1.0 - break_damage) - 0.5;
            const double most = peak * reach;
            for (const double ratio : {1.0, 1.5}) {
                Pair pair;
                InterfaceLaw law = weak_law(s, 1.0, break_damage);
                law.fracture_energy = ratio * most;
                EXPECT_EQ(cdem::interface_curve(law, k0).failure,
                          std::numeric_limits<double>::infinity());
                const std::string e = cdem::interface_law_error(law, k0);
                EXPECT_NE(e.find("cannot take up G_c"), std::string::npos) << e;
                EXPECT_NE(e.find(std::to_string(most).substr(0, 4)), std::string::npos) << e;
                EXPECT_NE(e.find(name(s)), std::string::npos) << e;
                EXPECT_NE(e.find("break_damage"), std::string::npos) << e;
                if (s == Softening::exponential && ratio == 1.5 && break_damage == 0.99)
                    std::printf("[ message  ] %s\n", e.c_str());
                EXPECT_THROW(cdem::validate_interface_law(law, pair.b), std::invalid_argument);
                // The loop refuses as soon as the bond would soften; the store is unchanged.
                std::vector<InterfaceEvent> events;
                const double onset = cdem::interface_curve(law, k0).onset;
                EXPECT_NO_THROW(pair.set(0.5 * onset, law, events));
                EXPECT_THROW(pair.set(1.5 * onset, law, events), std::invalid_argument);
                EXPECT_NEAR(pair.b.kappa[0], 0.5 * onset, 1e-12 * onset);
                EXPECT_EQ(pair.b.damage[0], 0.0);
                EXPECT_TRUE(events.empty());
            }
            // Just below: accepted, a long way to δ_f (beyond κ_b ≈ δ_0/(1 − D_b)), and the
            // monotonic opening takes up G_c.
            InterfaceLaw law = weak_law(s, 1.0, break_damage);
            law.fracture_energy = 0.99 * most;
            const Pair pair;
            EXPECT_EQ(cdem::interface_law_error(law, k0), "");
            EXPECT_NO_THROW(cdem::validate_interface_law(law, pair.b));
            const InterfaceCurve c = cdem::interface_curve(law, k0);
            EXPECT_GT(c.failure, 10.0 * c.onset / (1.0 - break_damage)) << name(s);
            const Opening o = open_to_break(law, c.onset / 200.0);
            const double error = o.dissipated / (law.fracture_energy * pair.b.beam.area[0]) - 1.0;
            EXPECT_LT(std::abs(error), 1e-3) << name(s) << " " << break_damage;
            EXPECT_LE(o.kappa, c.onset / (1.0 - break_damage) + c.onset / 200.0) << name(s);
        }
    }
}

TEST(InterfaceValidation, BadParametersAreRejected) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const InterfaceLaw good = weak_law(Softening::exponential);
    EXPECT_EQ(cdem::interface_law_error(good), "");
    auto with = [&](auto change) {
        InterfaceLaw l = good;
        change(l);
        return cdem::interface_law_error(l);
    };
    EXPECT_NE(with([](InterfaceLaw& l) { l.strength = 0.0; }).find("σ_c"), std::string::npos);
    EXPECT_NE(with([&](InterfaceLaw& l) { l.strength = nan; }).find("σ_c"), std::string::npos);
    EXPECT_NE(with([](InterfaceLaw& l) { l.fracture_energy = -1.0; }).find("G_c"),
              std::string::npos);
    EXPECT_NE(with([](InterfaceLaw& l) { l.mode_mixity = -0.1; }).find("β"), std::string::npos);
    EXPECT_NE(with([](InterfaceLaw& l) { l.break_damage = 0.0; }).find("break"), std::string::npos);
    EXPECT_NE(with([](InterfaceLaw& l) { l.break_damage = 1.5; }).find("break"), std::string::npos);
    EXPECT_EQ(with([](InterfaceLaw& l) { l.break_damage = 1.0; }), "");
    EXPECT_EQ(with([](InterfaceLaw& l) { l.mode_mixity = 0.0; }), "");
    EXPECT_NE(cdem::interface_law_error(good, 0.0).find("k_0"), std::string::npos);
    InterfaceLaw bad = good;
    bad.strength = -1.0;
    EXPECT_THROW(cdem::validate_interface_law(bad, Bonds{}), std::invalid_argument);

    EXPECT_EQ(cdem::softening_from_name("exponential"), Softening::exponential);
    EXPECT_EQ(cdem::softening_from_name("bilinear"), Softening::bilinear);
    EXPECT_FALSE(cdem::softening_from_name("linear").has_value());
}

} // namespace
