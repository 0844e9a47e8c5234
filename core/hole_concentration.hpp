// The stress concentration around a circular hole in a plate under remote uniaxial tension along
// x (MODEL.md §8, Kirsch): σ_h/σ_h∞ = 1 − 2 (a/r)² cos 2θ, i.e. 3 at the hole edge at θ = ±90°
// from the load axis, decaying as (a/r)². Measured fields are fitted by least squares to
//   σ_h/σ_h∞ = c0 + (a/r)^p (c1 cos 2θ + c2 sin 2θ)
// over an annulus r ∈ [r_min, r_max] (c0, c1, c2 linear; p by golden-section search), which
// reads the decay exponent p and the angle of the peak without trusting the noisy samples nearest
// the rough, discrete hole edge. The concentration at r = a is read from the Kirsch form, p = 2:
// extrapolating with a free p amplifies its error (at p = 2.2 it adds ~0.2 to the peak).
#pragma once

#include <cstdint>
#include <vector>

namespace cdem {

struct HoleSample {
    double x, y;  // where the value was measured (cell centre, disk centre) [m]
    double value; // σ_h there [Pa]
};

struct ConcentrationFit {
    double far_field;     // c0: the fitted far field over σ_h∞ (1 for Kirsch)
    double amplitude;     // √(c1² + c2²) (2 for Kirsch)
    double exponent;      // p (2 for Kirsch)
    double peak;          // c0 + √(c1² + c2²) of the p = 2 fit: the concentration at r = a (3)
    double free_peak;     // c0 + amplitude of the free-p fit
    double peak_angle;    // θ of the peak from the load axis, in degrees, in [0, 180) (90)
    double residual_std;  // of the normalised samples about the fit
    double edge_mean;     // mean normalised σ_h of samples with r < r_min and |θ ∓ 90°| < 15°
    std::int64_t samples; // in the annulus
    std::int64_t edge_samples;
};

// `far_field`: σ_h∞ the values are normalised by; hole centre (cx, cy), radius a.
ConcentrationFit fit_hole_concentration(const std::vector<HoleSample>& samples, double cx,
                                        double cy, double a, double far_field, double r_min,
                                        double r_max);

} // namespace cdem
