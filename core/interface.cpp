#include "interface.hpp"

#include "bond_force.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace cdem {

std::optional<Softening> softening_from_name(std::string_view name) {
    if (name == "exponential")
        return Softening::exponential;
    if (name == "bilinear")
        return Softening::bilinear;
    return std::nullopt;
}

const char* softening_name(Softening s) {
    return s == Softening::exponential ? "exponential" : "bilinear";
}

namespace {

// φ = δ_f/δ_0 of the bilinear law for g = G_c/(σ_c δ_0) (h = g − ½ > 0) and r = 1 − D_b ∈ [0, 1):
// the positive root of a φ² + b φ + c = 0 (header), a ≥ 0 > c. With q = −½(b + sgn(b) √disc)
// the roots are q/a and c/q, neither formed by cancellation; the positive one is c/q for b ≥ 0
// (which also covers a = 0, r = 0: φ = −c/b = 1 + 2h) and q/a for b < 0.
double bilinear_failure_ratio(double h, double r) {
    const double d = 1.0 - r;
    const double a = 2.0 * r * (d - h * r);
    const double b = d * (d - 2.0 * r - 4.0 * h * r);
    const double c = -d * d * (1.0 + 2.0 * h);
    const double root = std::sqrt(b * b - 4.0 * a * c);
    if (b >= 0.0)
        return c / (-0.5 * (b + root));
    return -0.5 * (b - root) / a;
}

// x_b = (κ_b − δ_0)/(δ_f − δ_0) of the exponential law, and 1 − e^{−x_b}: the root of
// F(x) = x + ln r + ln(1 + h q(x)), q(x) = x/(1 − e^{−x}), for h > 0 and 0 < r (1 + h) < 1.
// F is increasing and nearly straight: 1 ≤ F' ≤ 3/2 and |F''|/(2F') < 0.03 for all x > 0, h > 0
// (checked numerically for x ∈ [1e-5, 30], h ∈ [1e-10, 1e10]; it depends on x alone as h → ∞).
// Start: F and F' are known in closed form at both ends of the bracket (0, −ln r]:
//   F(0⁺) = ln(r (1 + h)) < 0, F'(0) = 1 + h/(2(1 + h));
//   F(−ln r) = ln(1 + h q_b) > 0, q_b = −ln r/(1 − r), F'(−ln r) = 1 + h q_b'/(1 + h q_b),
// so the cubic Hermite interpolant of the inverse x(F) there, at F = 0, costs no exp (its error
// is ≲ 0.6 % of x_b). Then Newton, kept in the bracket (bisection if a step would leave it): a
// step s leaves an error below 0.03 s², so once |s| ≤ 2e-6 min(x, √x) the next iterate is within
// 1.2e-13 x_b of the root and is returned (δ_f = δ_0 (1 + h/(1 − e^{−x_b})) is then as accurate:
// |d ln(δ_f − δ_0)/d ln x_b| < 1). 2 evaluations of F (one expm1, one log1p each) for most laws,
// 3 at most over 0.5 ≤ D_b ≤ 1 − 1e-12, ½ < g < 1/(1 − D_b) − ½.
std::pair<double, double> exponential_break_excess(double h, double r) {
    const double log_r = std::log(r);
    double lo = 0.0, hi = -log_r;
    double x;
    {
        const double d = 1.0 - r; // 1 − e^{−hi}
        const double f0 = log_r + std::log1p(h), df0 = 1.0 + 0.5 * h / (1.0 + h);
        const double q1 = hi / d, dq1 = (1.0 - q1 * r) / d;
        const double f1 = std::log1p(h * q1), df1 = 1.0 + h * dq1 / (1.0 + h * q1);
        const double span = f1 - f0, t = -f0 / span;
        x = t * (1.0 - t) * (1.0 - t) * span / df0 + t * t * (3.0 - 2.0 * t) * hi -
            t * t * (1.0 - t) * span / df1;
    }
    if (!(x > lo && x < hi))
        x = 0.5 * (lo + hi);
    double om = 0.0; // 1 − e^{−x}
    for (int n = 0; n < 200; ++n) {
        om = -std::expm1(-x);
        const double q = x / om;
        const double f = x + log_r + std::log1p(h * q);
        // q' = (1 − e^{−x} − x e^{−x})/(1 − e^{−x})² = (1 − q (1 − om))/om
        const double dq = (1.0 - q * (1.0 - om)) / om;
        const double step = f / (1.0 + h * dq / (1.0 + h * q));
        if (std::abs(step) <= 2e-6 * std::min(x, std::sqrt(x))) {
            // 1 − e^{−(x − s)} = om − (1 − om)(e^{s} − 1), to O(s³)
            return {x - step, om - (1.0 - om) * step * (1.0 + 0.5 * step)};
        }
        (f < 0.0 ? lo : hi) = x;
        x -= step;
        if (!(x > lo && x < hi)) // Newton left the bracket: bisect instead
            x = 0.5 * (lo + hi);
        if (hi - lo <= 1e-15 * hi)
            break;
    }
    return {x, -std::expm1(-x)};
}

} // namespace

InterfaceCurve interface_curve(const InterfaceLaw& law, double k0) {
    const double onset = law.strength / k0;
    const double g = law.fracture_energy / (law.strength * onset); // G_c/(σ_c δ_0)
    const double h = g - 0.5, r = 1.0 - law.break_damage;
    double ratio; // φ = δ_f/δ_0
    if (!(r >= 0.0 && r < 1.0)) {
        ratio = std::numeric_limits<double>::quiet_NaN(); // break_damage outside (0, 1]
    } else if (!(h > 0.0) || r == 0.0) {
        // No softening (snap-back, reported by interface_law_error), or D_b = 1: the whole
        // envelope is walked and takes up G_c (exponential φ = g + ½, bilinear 2g).
        ratio = law.softening == Softening::exponential ? 1.0 + h : 1.0 + 2.0 * h;
    } else if (!(r * (1.0 + h) < 1.0)) {
        // G_c out of reach (or h = +∞): even δ_f → ∞ breaks the bond first.
        ratio = std::numeric_limits<double>::infinity();
    } else if (law.softening == Softening::bilinear) {
        ratio = bilinear_failure_ratio(h, r);
    } else {
        ratio = 1.0 + h / exponential_break_excess(h, r).second; // 1 + h/(1 − e^{−x_b})
    }
    return {law.softening, k0, law.strength, law.fracture_energy, onset, ratio * onset};
}

double interface_break_opening(const InterfaceCurve& c, double break_damage) {
    if (c.softening == Softening::bilinear) {
        // δ_f (κ − δ_0) = d κ (δ_f − δ_0)  ⇒  κ = δ_f δ_0 / (δ_f − d (δ_f − δ_0))
        return c.failure * c.onset / (c.failure - break_damage * (c.failure - c.onset));
    }
    double lo = c.onset, hi = c.failure;
    for (int n = 0; interface_damage(c, hi) < break_damage; ++n) {
        if (n == 2000 || !std::isfinite(hi))
            return std::numeric_limits<double>::infinity();
        lo = hi;
        hi = c.onset + 2.0 * (hi - c.onset);
    }
    // D is increasing in κ: bisect until the interval is one ulp wide.
    for (int n = 0; n < 2000; ++n) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi)
            break;
        (interface_damage(c, mid) < break_damage ? lo : hi) = mid;
    }
    return hi;
}

namespace {

bool finite_positive(double v) {
    return std::isfinite(v) && v > 0.0;
}

} // namespace

std::string interface_law_error(const InterfaceLaw& law) {
    std::ostringstream s;
    s.precision(6);
    if (!finite_positive(law.strength))
        s << "interface strength σ_c = " << law.strength << " Pa must be positive and finite";
    else if (!finite_positive(law.fracture_energy))
        s << "interface fracture energy G_c = " << law.fracture_energy
          << " J/m² must be positive and finite";
    else if (!(std::isfinite(law.mode_mixity) && law.mode_mixity >= 0.0))
        s << "interface mode mixity β = " << law.mode_mixity << " must be ≥ 0 and finite";
    else if (!(law.break_damage > 0.0 && law.break_damage <= 1.0))
        s << "interface break damage = " << law.break_damage << " must be in (0, 1]";
    else if (law.softening != Softening::exponential && law.softening != Softening::bilinear)
        s << "interface softening " << static_cast<int>(law.softening)
          << " is neither exponential nor bilinear";
    return s.str();
}

std::string interface_law_error(const InterfaceLaw& law, double k0) {
    if (std::string e = interface_law_error(law); !e.empty())
        return e;
    std::ostringstream s;
    s.precision(6);
    if (!finite_positive(k0)) {
        s << "interface bond stiffness k_0 = E_int/L0 = " << k0
          << " Pa/m must be positive and finite";
        return s.str();
    }
    // Decided on the curve itself, as the loop does (it refuses δ_f ≤ δ_0 and δ_f = ∞).
    const InterfaceCurve c = interface_curve(law, k0);
    const double elastic = 0.5 * law.strength * c.onset; // ½ σ_c δ_0
    const double d = law.break_damage, r = 1.0 - d;
    if (!(c.failure > c.onset)) {
        s << "interface law snaps back: G_c = " << law.fracture_energy
          << " J/m² must exceed ½ σ_c δ_0 = " << elastic << " J/m², the elastic energy at the peak"
          << " (σ_c = " << law.strength << " Pa, k_0 = E_int/L0 = " << k0
          << " Pa/m, δ_0 = σ_c/k_0 = " << c.onset << " m): the " << softening_name(law.softening)
          << " curve, cut at the break D = " << d
          << ", takes up G_c only with δ_f beyond δ_0, and even the steepest softening (δ_f → δ_0)"
          << " takes up " << elastic << " J/m² by the break. Raise G_c above " << elastic
          << " J/m², lower σ_c below √(2 G_c k_0) = " << std::sqrt(2.0 * law.fracture_energy * k0)
          << " Pa, or make k_0 = E_int/L0 exceed σ_c²/(2 G_c) = "
          << law.strength * law.strength / (2.0 * law.fracture_energy) << " Pa/m (shorter bonds)";
    } else if (!std::isfinite(c.failure)) {
        // D ≥ 1 − σ_c/(k_0 κ) for any envelope t ≤ σ_c: D_b is reached by κ = δ_0/r, having
        // taken up at most ½σ_c δ_0 + σ_c (δ_0/r − δ_0).
        const double reach = 1.0 / r - 0.5;
        const double most = law.strength * c.onset * reach; // σ_c δ_0 (1/r − ½)
        s << "interface law cannot take up G_c before the bond breaks: G_c = "
          << law.fracture_energy << " J/m² must stay below σ_c δ_0 (1/(1 − D_b) − ½) = " << most
          << " J/m² (σ_c = " << law.strength << " Pa, k_0 = E_int/L0 = " << k0
          << " Pa/m, δ_0 = σ_c/k_0 = " << c.onset << " m, break at D_b = " << d
          << "): D = 1 − t/(k_0 κ) ≥ 1 − σ_c/(k_0 κ) reaches D_b by κ = δ_0/(1 − D_b) = "
          << c.onset / r << " m under any envelope capped at σ_c, and " << most
          << " J/m² is what the flattest one takes up by then (" << softening_name(law.softening)
          << " softening would need δ_f = ∞). Lower G_c below " << most
          << " J/m², raise break_damage above 1 − σ_c δ_0/(G_c + ½ σ_c δ_0) = "
          << 1.0 - law.strength * c.onset / (law.fracture_energy + elastic)
          << ", raise σ_c above √(G_c k_0/(1/(1 − D_b) − ½)) = "
          << std::sqrt(law.fracture_energy * k0 / reach)
          << " Pa, or make k_0 = E_int/L0 below σ_c² (1/(1 − D_b) − ½)/G_c = "
          << law.strength * law.strength * reach / law.fracture_energy << " Pa/m (longer bonds)";
    }
    return s.str();
}

void validate_interface_law(const InterfaceLaw& law, const Bonds& b) {
    if (std::string e = interface_law_error(law); !e.empty())
        throw std::invalid_argument(e);
    // The smallest k_0 has the largest δ_0: the first bond to snap back; the largest k_0 the
    // smallest δ_0: the first for which G_c is out of reach (a NaN k_0 is picked by both).
    const std::size_t none = b.size();
    std::size_t softest = none, stiffest = none;
    for (std::size_t k = 0; k < b.size(); ++k) {
        if (b.family[k] != BondFamily::interface)
            continue;
        const double k0 = interface_stiffness(b, k);
        if (softest == none || !(k0 >= interface_stiffness(b, softest)))
            softest = k;
        if (stiffest == none || !(k0 <= interface_stiffness(b, stiffest)))
            stiffest = k;
    }
    if (softest == none)
        return;
    const double l0_factor = law.fracture_energy / (law.strength * law.strength); // G_c/σ_c²
    auto fail = [&](std::size_t k, const std::string& e) {
        std::ostringstream s;
        s.precision(6);
        s << e << " [bond " << k << ", disks " << b.i[k] << "–" << b.j[k]
          << ", L0 = " << b.length0[k] << " m, E_int = " << b.beam.modulus[k] << " Pa";
        const InterfaceCurve c = interface_curve(law, interface_stiffness(b, k));
        if (!(c.failure > c.onset))
            s << ": with this E_int the law needs L0 < 2 E_int G_c/σ_c² = "
              << 2.0 * b.beam.modulus[k] * l0_factor << " m";
        else if (!std::isfinite(c.failure))
            s << ": with this E_int the law needs L0 > E_int G_c/(σ_c² (1/(1 − D_b) − ½)) = "
              << b.beam.modulus[k] * l0_factor / (1.0 / (1.0 - law.break_damage) - 0.5) << " m";
        s << "]";
        throw std::invalid_argument(s.str());
    };
    if (std::string e = interface_law_error(law, interface_stiffness(b, softest)); !e.empty())
        fail(softest, e);
    if (std::string e = interface_law_error(law, interface_stiffness(b, stiffest)); !e.empty())
        fail(stiffest, e);
}

namespace {

[[noreturn]] void throw_unusable(const InterfaceLaw& law, const Bonds& b, std::size_t k) {
    std::string e = interface_law_error(law, interface_stiffness(b, k));
    if (e.empty())
        e = "interface law: no finite softening";
    std::ostringstream s;
    s.precision(6);
    s << e << " [bond " << k << ", disks " << b.i[k] << "–" << b.j[k] << ", L0 = " << b.length0[k]
      << " m, E_int = " << b.beam.modulus[k] << " Pa]";
    throw std::invalid_argument(s.str());
}

// One loop per softening law, so the law's branch is decided once per call. next(k) gives
// the bond after k to visit (in increasing order), or a value ≥ b.size() to stop.
template <Softening Law, class Next>
std::size_t interface_loop(Bonds& b, Particles& p, const InterfaceLaw& law, std::int64_t step,
                           std::vector<InterfaceEvent>& events, std::size_t k, Next next) {
    const std::size_t first = events.size();
    const double beta2 = law.mode_mixity * law.mode_mixity;
    const std::size_t n = b.size();
    // The curve of the last softening bond, reused for the next one of the same k_0.
    double curve_k0 = std::numeric_limits<double>::quiet_NaN();
    InterfaceCurve c{};
    for (; k < n; k = next(k)) {
        if (b.family[k] != BondFamily::interface || b.state[k] != BondState::intact)
            continue;
        const std::int32_t i = b.i[k], j = b.j[k];
        const BeamResponse r = bond_response(b, p, k);
        const double l0 = b.length0[k];
        const double normal = std::max(r.axial, 0.0) / b.axial_stiffness[k];  // δ_n = ⟨ΔL⟩₊
        const double tangential = 0.5 * l0 * std::abs(r.theta_i + r.theta_j); // δ_t
        const double opening = std::sqrt(normal * normal + beta2 * tangential * tangential);

        const double damage_before = b.damage[k];
        double damage = damage_before;
        const double kappa_before = b.kappa[k];
        if (opening > kappa_before) {
            const double k0 = interface_stiffness(b, k);
            // δ_0 as interface_curve has it; the curve itself only for a bond that softens.
            if (opening > law.strength / k0) { // softening (the test of interface_damage)
                if (k0 != curve_k0) {
                    c = interface_curve(law, k0);
                    c.softening = Law; // known at compile time: the law's branches fold away
                    curve_k0 = k0;
                }
                if (!(c.failure > c.onset) || !std::isfinite(c.failure))
                    throw_unusable(law, b, k); // before any write: the store stays as it was
                const InterfacePoint now = interface_point(c, opening);
                damage = std::max(damage, now.damage);
                const double dg = now.dissipation - interface_point(c, kappa_before).dissipation;
                // U_0 × ΔG/(½ k_0 κ²): S ΔG under pure normal opening (see the header).
                b.dissipated[k] += r.energy * dg / (0.5 * k0 * opening * opening);
                b.damage[k] = damage;
            }
            b.kappa[k] = opening;
        }
        if (damage_before == 0.0 && damage > 0.0)
            events.push_back({InterfaceEvent::Kind::onset, static_cast<std::int32_t>(k), step,
                              damage, opening, normal, tangential, 0.0});
        if (damage >= law.break_damage) {
            b.state[k] = BondState::broken;
            const double released = (1.0 - damage) * r.energy;
            b.dissipated[k] += released;
            events.push_back({InterfaceEvent::Kind::broken, static_cast<std::int32_t>(k), step,
                              damage, opening, normal, tangential, released});
            continue;
        }
        const double keep = 1.0 - damage;
        p.fx[i] += keep * r.fx;
        p.fy[i] += keep * r.fy;
        p.fx[j] -= keep * r.fx;
        p.fy[j] -= keep * r.fy;
        p.torque[i] += keep * r.torque_i;
        p.torque[j] += keep * r.torque_j;
    }
    return events.size() - first;
}

void check_store(const Bonds& b) {
    if (b.damage.size() != b.size() || b.kappa.size() != b.size() ||
        b.dissipated.size() != b.size())
        throw std::logic_error("accumulate_interface_forces: the bond store has no damage state "
                               "for every bond (bonds must be created by add_beams)");
}

} // namespace

std::size_t accumulate_interface_forces(Bonds& b, Particles& p, const InterfaceLaw& law,
                                        std::int64_t step, std::vector<InterfaceEvent>& events) {
    check_store(b);
    auto next = [](std::size_t k) { return k + 1; };
    if (law.softening == Softening::exponential)
        return interface_loop<Softening::exponential>(b, p, law, step, events, 0, next);
    return interface_loop<Softening::bilinear>(b, p, law, step, events, 0, next);
}

std::vector<std::int32_t> interface_bonds(const Bonds& b) {
    std::vector<std::int32_t> out;
    for (std::size_t k = 0; k < b.size(); ++k)
        if (b.family[k] == BondFamily::interface)
            out.push_back(static_cast<std::int32_t>(k));
    return out;
}

std::size_t accumulate_interface_forces(Bonds& b, Particles& p, const InterfaceLaw& law,
                                        const std::vector<std::int32_t>& members, std::int64_t step,
                                        std::vector<InterfaceEvent>& events) {
    check_store(b);
    const std::size_t n = b.size(), m = members.size();
    for (std::size_t q = 0; q < m; ++q)
        if (static_cast<std::size_t>(members[q]) >= n || (q > 0 && members[q] <= members[q - 1]))
            throw std::logic_error("accumulate_interface_forces: the member list is not an "
                                   "increasing list of bonds of the store");
    if (m == 0)
        return 0;
    // the position in `members` of the bond visited, advanced with it
    std::size_t q = 0;
    auto next = [&](std::size_t) { return ++q < m ? static_cast<std::size_t>(members[q]) : n; };
    const auto first = static_cast<std::size_t>(members[0]);
    if (law.softening == Softening::exponential)
        return interface_loop<Softening::exponential>(b, p, law, step, events, first, next);
    return interface_loop<Softening::bilinear>(b, p, law, step, events, first, next);
}

double interface_strain_energy(const Bonds& b, const Particles& p) {
    double e = 0.0;
    for (std::size_t k = 0; k < b.size(); ++k)
        if (b.family[k] == BondFamily::interface && b.state[k] == BondState::intact)
            e += (1.0 - b.damage[k]) * bond_response(b, p, k).energy;
    return e;
}

double interface_dissipated_energy(const Bonds& b) {
    double e = 0.0;
    for (std::size_t k = 0; k < b.size(); ++k)
        if (b.family[k] == BondFamily::interface)
            e += b.dissipated[k];
    return e;
}

} // namespace cdem
