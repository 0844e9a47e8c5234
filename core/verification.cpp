#include "verification.hpp"

#include "bonding.hpp"
#include "specimen.hpp"
#include "step.hpp"
#include "uniaxial_tension.hpp"

#include <cmath>
#include <numbers>

namespace cdem {

namespace {
VerificationResult judged(std::string name, std::string quantity, double measured, double reference,
                          double tolerance) {
    const double error = reference != 0.0 ? std::abs(measured - reference) / std::abs(reference)
                                          : std::abs(measured);
    return {std::move(name), std::move(quantity), measured,
            reference,       tolerance,           std::isfinite(measured) && error <= tolerance};
}

// Alumina-like disks of 1 mm; the values only set the time scale, the checks are dimensionless.
constexpr double radius = 1e-3, density = 3950.0, thickness = 1.0, modulus = 370e9;
constexpr double default_safety = 0.1;

Model chain(int disks, double radius_ratio) {
    Model m;
    for (int k = 0; k < disks; ++k)
        m.particles.add(2.0 * radius * k, 0.0, radius, density, thickness);
    std::vector<Pair> pairs;
    for (int k = 0; k + 1 < disks; ++k)
        pairs.emplace_back(k, k + 1);
    add_beams(m.particles, pairs, {modulus, radius_ratio}, m.bonds);
    return m;
}
} // namespace

VerificationResult verify_cantilever() {
    constexpr int disks = 11;
    constexpr double radius_ratio = 0.5;
    Model m = chain(disks, radius_ratio);
    m.boundaries.push_back({"clamp", {0}, dof::all, {}});
    hold(m.boundaries[0], m.particles);
    const double length = 2.0 * radius * (disks - 1);
    const double I = m.bonds.second_moment[0];
    // Tip deflection of 1e-5 L: geometric non-linearity enters at (1e-5)², far below the tolerance.
    const double reference = 1e-5 * length;
    const double force = reference * 3.0 * modulus * I / (length * length * length);
    m.loads.push_back({disks - 1, 0.0, force, 0.0});
    m.damping = {0.7, 0.0};
    m.dt = stable_time_step(m.particles, m.bonds, default_safety);

    // Relax until the tip stops moving: change over a window below 1e-9 of the deflection.
    compute_initial_forces(m);
    double previous = 0.0;
    constexpr int window = 2000, max_windows = 500;
    for (int w = 0; w < max_windows; ++w) {
        for (int s = 0; s < window; ++s)
            step(m);
        const double tip = m.particles.y[disks - 1] - m.particles.y0[disks - 1];
        if (std::abs(tip - previous) < 1e-9 * reference)
            break;
        previous = tip;
    }
    const double tip = m.particles.y[disks - 1] - m.particles.y0[disks - 1];
    return judged("cantilever", "tip deflection [m]", tip, reference, 5e-3);
}

VerificationResult verify_two_disk_energy() {
    Model m = chain(2, 1.0);
    m.dt = stable_time_step(m.particles, m.bonds, default_safety);
    // Initial velocities exciting every mode (stretch, shear, bending) with zero net momentum,
    // large enough (strain ~1e-2) that a non-conservative law shows: with the MODEL.md §3 shear V
    // in place of the exact V L0/L the drift measured here is ~9e-6, with the exact law ~1e-9.
    const double v = 3.0;
    m.particles.vx = {-v, v};
    m.particles.vy = {0.5 * v, -0.5 * v};
    m.particles.omega = {3.0 * v / radius, -1.0 * v / radius};
    compute_initial_forces(m);

    // Velocity Verlet keeps a bounded O(Δt²) oscillation of the energy (2.5e-3 here), which is
    // not a drift. Hann-weighted means over the first and last quarters remove it (their leakage
    // falls as the cube of the number of periods), so what remains is the secular trend.
    constexpr int steps = 10000;
    constexpr int quarter = steps / 4;
    auto hann = [](int k) {
        return 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * (k + 0.5) / quarter);
    };
    double first = 0.0, last = 0.0, weights = 0.0;
    const double e0 = kinetic_energy(m.particles) + beam_strain_energy(m.bonds, m.particles);
    for (int s = 0; s < steps; ++s) {
        step(m);
        const double e = kinetic_energy(m.particles) + beam_strain_energy(m.bonds, m.particles);
        if (s < quarter)
            first += hann(s) * e, weights += hann(s);
        if (s >= steps - quarter)
            last += hann(s - (steps - quarter)) * e;
    }
    const double drift = std::abs(last - first) / weights / e0;
    return judged("two_disk_energy", "relative energy drift [-]", drift, 0.0, 1e-6);
}

VerificationResult verify_volume_average(const RunSettings& defaults) {
    RunSettings s = defaults;
    s.specimen.kind = "triangular_lattice";
    const TensionResult r = run_uniaxial_tension(s);
    return judged("volume_average", "sum V_i sigma_xx,i / (sigma_xx V) [-]", r.volume_average_ratio,
                  1.0, 0.01);
}

std::vector<VerificationResult> verify_packing(const RunSettings& defaults) {
    RunSettings s = defaults;
    s.specimen.kind = "packing";
    s.packing.disks = 4000; // CI-sized: 3 s; compacity rises with N (walls), 0.843 at 10⁴
    const Specimen specimen = build_specimen(s);
    const SpecimenQuality q = specimen_quality(specimen);
    return {
        judged("packing.compacity", "area fraction [-]", q.compacity, 0.85, 0.01 / 0.85),
        judged("packing.coordination", "mean bonds per disk [-]", q.coordination_mean, 4.5,
               0.2 / 4.5),
        judged("packing.fabric_anisotropy", "F1 - F2 [-]", q.fabric_anisotropy, 0.0, 0.03),
        judged("packing.max_overlap", "largest overlap [mean radii]", q.max_overlap, 0.0, 1e-9),
    };
}

std::vector<VerificationCase> verification_cases(const RunSettings& defaults) {
    auto one = [](VerificationResult (*f)()) {
        return [f] { return std::vector<VerificationResult>{f()}; };
    };
    return {
        {"cantilever", "clamped chain of 11 disks under a tip force vs F L^3/(3 E I)",
         one(verify_cantilever)},
        {"two_disk_energy", "undamped two-disk bond, 1e4 velocity-Verlet steps, energy drift",
         one(verify_two_disk_energy)},
        {"packing",
         "4000-disk Lubachevsky-Stillinger packing: compacity, coordination, fabric, "
         "overlap",
         [defaults] { return verify_packing(defaults); }},
    };
}

} // namespace cdem
