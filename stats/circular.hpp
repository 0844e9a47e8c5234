// Circular statistics of angles: crack directions (period 360°) and crack orientations, which are
// axial (a crack at 10° is the crack at 190°: period 180°). Angles in degrees.
#pragma once

#include <cstddef>
#include <limits>
#include <span>

namespace cdem::stats {

// The summary of a sample of angles θᵢ [deg] with period P [deg] (Mardia & Jupp 2000,
// "Directional Statistics", Wiley, §2.2–2.3 and §6.3.1; Zar 1999, "Biostatistical Analysis",
// 4th ed., ch. 26–27). Each angle is mapped to the circle, φᵢ = 2π θᵢ / P (so for axial data,
// P = 180, this doubles the angles, the usual treatment of axial data), and with C = Σ cos φᵢ,
// S = Σ sin φᵢ (summed left to right over the non-NaN angles, n of them):
// - resultant_length: the mean resultant length R̄ = √(C² + S²) / n in [0, 1] (clipped at 1
//   against rounding; scipy.stats.directional_stats(...).mean_resultant_length);
// - mean_direction: atan2(S, C) · P/(2π) in (−P/2, P/2] (scipy.stats.circmean(high=P, low=0)
//   gives the same angle in [0, P)); NaN when R̄ = 0, where no direction is preferred;
// - circular_std: √(−2 ln R̄) · P/(2π) (Mardia & Jupp §2.3; scipy.stats.circstd); 0 for
//   R̄ = 1, +inf for R̄ = 0;
// - rayleigh_z = n R̄² and rayleigh_p, the p-value of Rayleigh's test of uniformity against a
//   unimodal alternative (for axial data: against a preferred orientation), with the
//   approximation of Zar 1999 eq. 27.4 (Mardia & Jupp §6.3.1):
//   p = exp(√(1 + 4n + 4(n² − R_n²)) − (1 + 2n)), R_n = n R̄, clipped to [0, 1]. An asymptotic
//   approximation: for a handful of angles it is rough (n = 1 gives p = e^{√5 − 3} = 0.47, not 1).
// Everything NaN (n = 0) for a sample without angles. Throws std::invalid_argument unless
// 0 < P < ∞. SciPy 1.10 has no Rayleigh test; the tests compare with the formula.
struct CircularSummary {
    std::size_t n = 0; // non-NaN angles used (NaN dropped)
    double mean_direction = std::numeric_limits<double>::quiet_NaN();   // [deg]
    double resultant_length = std::numeric_limits<double>::quiet_NaN(); // R̄
    double circular_std = std::numeric_limits<double>::quiet_NaN();     // [deg]
    double rayleigh_z = std::numeric_limits<double>::quiet_NaN();       // n R̄²
    double rayleigh_p = std::numeric_limits<double>::quiet_NaN();
};
CircularSummary circular_summary(std::span<const double> angles_deg, double period_deg);

} // namespace cdem::stats
