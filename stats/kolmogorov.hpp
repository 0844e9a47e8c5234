// Distributions of the Kolmogorov–Smirnov statistic D_n = sup |F_n − F|: its limit (Kolmogorov
// 1933), the law of √n D_n as n → ∞, and its exact law at finite n (Durbin 1968). Boost 1.74
// (Debian 12) has neither (kolmogorov_smirnov_distribution came with Boost 1.75, and it is the
// limit law only), so both are written out here from their series and matrix formulas.
#pragma once

namespace cdem::stats {

// Kolmogorov's limit law of √n D_n, P(K > z) = 2 Σ_{k≥1} (−1)^{k−1} e^{−2k²z²}, and its CDF,
// evaluated for z < 1 from the Jacobi-theta transform P(K ≤ z) = (√(2π)/z) Σ_{k≥1}
// e^{−(2k−1)²π²/(8z²)}, which converges fast there (and the first series fast for z ≥ 1): each
// to full double precision in a handful of terms (scipy.special.kolmogorov, kolmogi's
// complement scipy.stats.kstwobign.cdf).
double kolmogorov_sf(double z);
double kolmogorov_cdf(double z);

// The exact P(D_n ≥ d) of the two-sided one-sample statistic for a continuous F, n ≥ 1
// (scipy.stats.kstwo.sf(d, n)), by Durbin's matrix formula as Marsaglia, Tsang & Wang (2003,
// "Evaluating Kolmogorov's distribution", J. Statistical Software 8(18)) evaluate it: with
// k = ⌈n d⌉, h = k − n d and the (2k−1)-square matrix H of their paper, P(D_n < d) =
// n!/nⁿ (Hⁿ)_{kk}, the power by repeated squaring with exact power-of-two rescaling. Exact
// shortcuts at the ends (Ruben & Gambino 1982): P = 1 for n d ≤ ½, P(D_n < d) = n!/nⁿ
// (2nd − 1)ⁿ for n d ≤ 1, P = 2 (1 − d)ⁿ for n d ≥ n − 1; P < 5·10⁻¹⁶ is returned from the
// limit law once n d² ≥ 18.
//
// The matrix costs (2k)³ log₂ n operations: past k = 160 (n above ~1400 for every d) the value
// is Kolmogorov's limit with Stephens' correction, kolmogorov_sf((√n + 0.12 + 0.11/√n) d)
// (Stephens 1970, JRSS B 32, 115–122), within ~1 % of the exact value there. SciPy uses the
// Pomeranz recursion or Pelz–Good's expansion in places: the law is the same; values agree to
// ~1e-12 where SciPy evaluates it exactly, to ~1e-5 relative where SciPy approximates it by
// twice the one-sided tail (n > 140, n d² ≥ 2.2; the neglected term is ~2 e^{−8nd²}).
double kolmogorov_smirnov_sf(int n, double d);

} // namespace cdem::stats
