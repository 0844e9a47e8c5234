// Fibre–matrix interface damage (MODEL.md §7, the DDZM paragraph; after Liu, Duddu & Waisman
// 2012): an interface bond is a cohesive beam (core/beam.hpp) whose whole stiffness, axial and
// bending, is multiplied by (1 − D), with D an irreversible damage driven by the largest opening
// the bond has seen.
//
// The law, per bond (all per unit area of the beam section S):
//   openings        δ_n = ⟨ΔL⟩₊,  δ_t = (L0/2)|θ_i + θ_j|  (θ of beam_response),
//                   δ_eq = √(δ_n² + β² δ_t²);
//   history         κ = max over the past of δ_eq (damage never heals);
//   elastic part    k_0 = E_int/L0 [Pa/m] (so that N/S = k_0 δ_n), onset δ_0 = σ_c/k_0;
//   envelope        the monotonic traction–separation curve t(κ) = (1 − D(κ)) k_0 κ:
//                   k_0 κ up to the peak σ_c at δ_0, then softening towards zero;
//   exponential (default)
//                   D = 1 − (δ_0/κ) exp(−x),  t = σ_c exp(−x),  x = (κ − δ_0)/(δ_f − δ_0);
//   bilinear        D = δ_f (κ − δ_0)/(κ (δ_f − δ_0)) (1 beyond δ_f),
//                   t = σ_c (δ_f − κ)/(δ_f − δ_0);
//   break           the bond is flagged broken at D ≥ D_b (break_damage, MODEL.md: 0.99), i.e. at
//                   the opening κ_b with D(κ_b) = D_b (interface_break_opening).
// Unloading and reloading below κ follow the secant to the origin, slope (1 − D) k_0.
//
// δ_f: the envelope is cut at κ_b, so δ_f is chosen for the CUT curve to take up G_c,
//   A(κ_b) = G_c  (A the envelope work below): what the damage has dissipated by κ_b plus the
//   elastic energy ½ t(κ_b) κ_b the bond still holds, which leaves with it at the break and is
//   booked as dissipated too. With g = G_c/(σ_c δ_0) = G_c k_0/σ_c², h = g − ½, r = 1 − D_b and
//   φ = δ_f/δ_0 (dimensionless: the curve depends on k_0 only through g):
//   bilinear      κ_b/δ_0 = φ/(rφ + D_b), t(κ_b)/σ_c = rφ/(rφ + D_b), and A(κ_b) = G_c is
//                   2r (D_b − h r) φ² + D_b (D_b − 2r − 4h r) φ − D_b² (1 + 2h) = 0,
//                 whose one positive root is taken in the cancellation-free form (closed form);
//   exponential   with x_b = (κ_b − δ_0)/(δ_f − δ_0), D(κ_b) = D_b reads
//                 e^{−x_b} = r (1 + (φ − 1) x_b) and A(κ_b) = G_c reads (φ − 1)(1 − e^{−x_b}) = h;
//                 eliminating φ, x_b is the one root of the increasing, nearly straight
//                   F(x) = x + ln r + ln(1 + h x/(1 − e^{−x})),
//                 F(0⁺) = ln(r (1 + h)) < 0 < F(−ln r), and φ = 1 + h/(1 − e^{−x_b}). Solved by
//                 Newton safeguarded by bisection on that bracket, started from the cubic
//                 Hermite inverse interpolant of the two ends (no exp), stopped by an a priori
//                 bound on Newton's error: x_b, hence δ_f, to 1.2e-13 relative (short of the
//                 rounding of F near the reach limit below, where δ_f ∝ 1/(1 − r (1 + h)) is
//                 ill-conditioned in the data themselves; A(κ_b) = G_c holds to
//                 2e-14 over 0.5 ≤ D_b ≤ 1 − 1e-9 and the whole usable g in
//                 tests/test_interface.cpp); 2 evaluations of F (one expm1 and one log1p each)
//                 for most laws, 3 at most; ~0.15 µs per curve.
//   D_b = 1 (r = 0) gives back the whole-curve values, exponential δ_f = G_c/σ_c + δ_0/2 and
//   bilinear δ_f = 2G_c/σ_c, and they are the limits as D_b → 1. interface_curve does the
//   solve; the interface loop computes a curve only for a bond whose κ grows past δ_0, and reuses
//   it while consecutive such bonds share k_0.
// A usable law needs ½ σ_c δ_0 < G_c < σ_c δ_0 (1/(1 − D_b) − ½):
//   below, no softening branch (δ_f ≤ δ_0: the curve would snap back; cut at the peak it takes up
//   ½σ_c δ_0); above, no envelope capped at σ_c can take up G_c before the break, since
//   D ≥ 1 − σ_c/(k_0 κ) reaches D_b by κ = δ_0/(1 − D_b) (δ_f → ∞). Both are rejected
//   (interface_law_error) rather than evaluated. (Alumina/aluminium, 10 µm bonds, σ_c = 150 MPa:
//   0.96 J/m² < G_c < 190 J/m² at D_b = 0.99.)
//
// Energy per unit area (closed forms of the envelope, x = (κ − δ_0)/(δ_f − δ_0)); A_∞ is the area
// of the uncut envelope, exponential ½σ_c δ_0 + σ_c (δ_f − δ_0), bilinear ½σ_c δ_f (> G_c for
// D_b < 1: the part beyond κ_b is never walked):
//   work done on the envelope up to κ   A(κ) = ½k_0κ² (κ ≤ δ_0);
//                                        exponential ½σ_c δ_0 + σ_c (δ_f − δ_0)(1 − e^{−x});
//                                        bilinear ½σ_c δ_0 + ½(σ_c + t)(κ − δ_0) (A_∞ beyond δ_f);
//   elastic energy stored at κ           ½ t(κ) κ = ½ (1 − D) k_0 κ²;
//   dissipated by damage                 G(κ) = A(κ) − ½ t(κ) κ = ∫ ½k_0κ² dD, i.e.
//                                        exponential A_∞ (1 − e^{−x}) − ½σ_c (κ − δ_0) e^{−x},
//                                        bilinear   A_∞ (κ − δ_0)/(δ_f − δ_0) (A_∞ beyond δ_f);
// G(δ_0) = 0, and at the break G(κ_b) + ½ t(κ_b) κ_b = A(κ_b) = G_c: a bond opened monotonically
// to its break dissipates G_c S (tests/test_interface.cpp prints the error of the loop: 4e-5 and
// 1e-5 at D_b = 0.99, from the last opening increment and the trapezoid rule).
//
// Mixed mode: the beam's energy is not ½ k_0 S δ_eq² once it bends, so a bond dissipates U_0 dD
// (U_0 the undamaged beam energy), not S dG. Under pure shear (θ_i = θ_j) that is
// 12 I/(S β² L0²) = 3 r̃²/(4β²) times S A(κ_b) = S G_c for touching disks: the effective mode II
// toughness is G_c only for β = (√3/2) r̃.
#pragma once

#include "bonds.hpp"
#include "particles.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cdem {

enum class Softening : std::uint8_t { exponential = 0, bilinear = 1 };

// "exponential" or "bilinear" (config values); nullopt for anything else.
std::optional<Softening> softening_from_name(std::string_view name);
const char* softening_name(Softening s);

// The parameters of the interface law, the same for every interface bond (plain values, no
// defaults: the config keys carry them).
struct InterfaceLaw {
    double strength;        // σ_c [Pa]
    double fracture_energy; // G_c [J/m²]
    double mode_mixity;     // β [-]: weight of the tangential opening in δ_eq
    Softening softening;    // envelope after the peak
    double break_damage;    // the bond is flagged broken at D ≥ this (MODEL.md: 0.99)
};

// The envelope of one bond: the law with its k_0 = E_int/L0 [Pa/m].
struct InterfaceCurve {
    Softening softening;
    double stiffness; // k_0 [Pa/m]
    double strength;  // σ_c [Pa]
    double energy;    // G_c [J/m²]
    double onset;     // δ_0 = σ_c/k_0 [m]
    double failure;   // δ_f [m]: A(κ_b) = G_c at the break opening κ_b of break_damage (see the
                      // top); ≤ δ_0 if the law snaps back, +∞ if G_c is out of reach
};

// The curve of the law for k_0 = E_int/L0: δ_0 = σ_c/k_0, and δ_f from A(κ_b) = G_c (closed form
// for the bilinear law, a safeguarded Newton solve of 2–3 steps for the exponential one; see
// the top). For an unusable law (interface_law_error(law, k0) not empty) δ_f is still returned:
// ≤ δ_0 for G_c ≤ ½σ_c δ_0 (snap-back, the D_b = 1 value), +∞ for G_c ≥ σ_c δ_0 (1/(1 − D_b) − ½),
// NaN for a break_damage outside (0, 1] (other invalid parameters: whatever the arithmetic gives).
InterfaceCurve interface_curve(const InterfaceLaw& law, double k0);

// k_0 = E_int/L0 of bond k [Pa/m].
inline double interface_stiffness(const Bonds& b, std::size_t k) {
    return b.beam.modulus[k] / b.length0[k];
}

// A_∞: the area of the whole, uncut envelope [J/m²] (exponential ½σ_c δ_0 + σ_c (δ_f − δ_0),
// bilinear ½σ_c δ_f); larger than G_c = A(κ_b) for break_damage < 1.
inline double interface_envelope_area(const InterfaceCurve& c) {
    return c.softening == Softening::exponential
               ? c.strength * (0.5 * c.onset + (c.failure - c.onset))
               : 0.5 * c.strength * c.failure;
}

// D(κ) and G(κ) together, from one expm1 (the loop needs both each time κ grows).
struct InterfacePoint {
    double damage;      // D(κ) ∈ [0, 1]
    double dissipation; // G(κ) [J/m²]
};
inline InterfacePoint interface_point(const InterfaceCurve& c, double kappa) {
    if (!(kappa > c.onset))
        return {0.0, 0.0};
    const double excess = kappa - c.onset, softening = c.failure - c.onset;
    const double area = interface_envelope_area(c);
    if (c.softening == Softening::exponential) {
        // e^{−x} − 1, exact near the onset: D = ((κ − δ_0) − δ_0 (e^{−x} − 1))/κ has no
        // cancellation there, nor G = −A_∞ (e^{−x} − 1) − ½σ_c (κ − δ_0) e^{−x}.
        const double em1 = std::expm1(-excess / softening);
        const double d = (excess - c.onset * em1) / kappa;
        return {d < 1.0 ? d : 1.0, -area * em1 - 0.5 * c.strength * excess * (1.0 + em1)};
    }
    if (kappa >= c.failure)
        return {1.0, area};
    const double d = c.failure * excess / (kappa * softening);
    return {d < 1.0 ? d : 1.0, area * excess / softening};
}

// D(κ) ∈ [0, 1]: exactly 0 for κ ≤ δ_0.
inline double interface_damage(const InterfaceCurve& c, double kappa) {
    return interface_point(c, kappa).damage;
}

// The envelope t(κ) = (1 − D(κ)) k_0 κ [Pa].
inline double interface_traction(const InterfaceCurve& c, double kappa) {
    if (!(kappa > c.onset))
        return c.stiffness * kappa;
    const double excess = kappa - c.onset, softening = c.failure - c.onset;
    if (c.softening == Softening::exponential)
        return c.strength * std::exp(-excess / softening);
    return kappa >= c.failure ? 0.0 : c.strength * (c.failure - kappa) / softening;
}

// A(κ): the work per unit area done along the envelope from 0 to κ [J/m²]; A(κ_b) = G_c at the
// break opening, A(∞) = A_∞.
inline double interface_envelope_work(const InterfaceCurve& c, double kappa) {
    if (!(kappa > c.onset))
        return 0.5 * c.stiffness * kappa * kappa;
    const double excess = kappa - c.onset, softening = c.failure - c.onset;
    if (c.softening == Softening::exponential)
        return c.strength * (0.5 * c.onset - softening * std::expm1(-excess / softening));
    if (kappa >= c.failure)
        return 0.5 * c.strength * c.failure;
    const double t = c.strength * (c.failure - kappa) / softening;
    return 0.5 * c.strength * c.onset + 0.5 * (c.strength + t) * excess;
}

// G(κ): the energy per unit area dissipated by damage once the history has reached κ [J/m²],
// A(κ) minus the elastic energy ½(1 − D)k_0κ² still stored at κ; 0 up to δ_0, → A_∞ (the bond
// breaks before: G(κ_b) = G_c − ½ t(κ_b) κ_b).
inline double interface_dissipation(const InterfaceCurve& c, double kappa) {
    return interface_point(c, kappa).dissipation;
}

// κ_b with D(κ_b) = break_damage: closed form for the bilinear law, bisection to the last bit for
// the exponential one (+∞ if D never reaches it). The energy a bond takes up before it is flagged
// broken is S·A(κ_b) = S·G_c under pure normal opening.
double interface_break_opening(const InterfaceCurve& c, double break_damage);

// Empty if the law is usable for a bond of stiffness k0 = E_int/L0, otherwise what is wrong, with
// the numbers: σ_c, G_c > 0, β ≥ 0, 0 < break_damage ≤ 1, no snap-back (G_c > ½σ_c δ_0) and G_c
// within reach of the curve cut at the break (G_c < σ_c δ_0 (1/(1 − break_damage) − ½)).
std::string interface_law_error(const InterfaceLaw& law, double k0);
// The checks that do not depend on a bond (everything but the two bounds on G_c).
std::string interface_law_error(const InterfaceLaw& law);
// Throws std::invalid_argument if the law is unusable for any interface bond of the store, naming
// the bond with the largest δ_0 (the first to snap back) or the one with the smallest δ_0 (the
// first for which G_c is out of reach before the break).
void validate_interface_law(const InterfaceLaw& law, const Bonds& b);

struct InterfaceEvent {
    enum class Kind : std::uint8_t { onset = 0, broken = 1 };
    Kind kind;
    std::int32_t bond;
    std::int64_t step;
    double damage;             // D after this call
    double opening;            // δ_eq at the event (= κ) [m]
    double opening_normal;     // δ_n [m]
    double opening_tangential; // δ_t [m]
    double released_energy; // broken: strain energy (1 − D) U_0 the beam held, lost [J]; onset: 0
};

// The one loop over the interface family (stage 4b of the step, beside accumulate_beam_forces,
// which leaves this family out). For every intact interface bond: the beam response
// (bond_response), its openings, κ ← max(κ, δ_eq), D ← D(κ); forces and torques × (1 − D) added
// to p.fx, p.fy, p.torque as accumulate_beam_forces does (an undamaged bond adds exactly the
// beam's forces). A bond reaching D ≥ break_damage is flagged BondState::broken and adds no
// force. Bonds of other families, and broken ones, are not read or written.
//
// Events of this call are appended to `events` in bond order (onset before broken for a bond that
// does both at once); the return value is how many. The vector only grows when something
// happens: the caller keeps it (a run's event log, or a buffer it clears).
//
// Dissipation bookkeeping, b.dissipated [J]: when κ grows from κ₁ to κ₂ the bond dissipates
// U_0 [G(κ₂) − G(κ₁)] / (½ k_0 κ₂²), U_0 the undamaged beam energy of the current configuration:
// S [G(κ₂) − G(κ₁)] exactly under pure normal opening (U_0 = ½ k_0 S δ_n²), the exact ∫U_0 dD on
// any proportional path, and converging to it on any path as the steps shrink. At the break the
// strain energy left, (1 − D) U_0, is added too: it leaves the system with the bond. Under pure
// normal opening the total is S A(κ) at the break, S G_c up to the overshoot of the last step.
//
// The curve (δ_f, hence the Newton solve of the exponential law) is computed only for a bond whose
// κ grows past δ_0 in this call, and reused while consecutive such bonds share k_0 (all of them,
// in a packing of one disk size).
//
// Throws std::invalid_argument (interface_law_error) if a bond starts softening under a law that
// is unusable for it (snap-back, or G_c out of reach before the break); call
// validate_interface_law once before the run to hear it at once.
std::size_t accumulate_interface_forces(Bonds& b, Particles& p, const InterfaceLaw& law,
                                        std::int64_t step, std::vector<InterfaceEvent>& events);
// The same over a list of bonds: `members` must hold every interface bond of the store, in
// increasing order (interface_bonds(b)); other bonds in it are skipped as above. Same results,
// same events, but the loop visits the few hundred interface bonds instead of scanning the whole
// store every step. Throws std::logic_error for a list that is not increasing or out of range.
std::size_t accumulate_interface_forces(Bonds& b, Particles& p, const InterfaceLaw& law,
                                        const std::vector<std::int32_t>& members, std::int64_t step,
                                        std::vector<InterfaceEvent>& events);
// The interface bonds of the store, in increasing order. Families are set at creation and bonds
// are never erased, so the list changes only when bonds are added.
std::vector<std::int32_t> interface_bonds(const Bonds& b);

// Σ over intact interface bonds of the damaged strain energy (1 − D) U_0 [J]. beam_strain_energy
// (core/step.hpp) counts every intact bond undamaged.
double interface_strain_energy(const Bonds& b, const Particles& p);
// Σ b.dissipated over interface bonds [J]: what an energy balance counts as debonding.
double interface_dissipated_energy(const Bonds& b);

} // namespace cdem
