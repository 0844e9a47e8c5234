// Goodness of fit of a fitted distribution to a sample: the Kolmogorov–Smirnov statistic D and
// the Anderson–Darling statistic A², and for the Weibull fit a parametric-bootstrap p-value.
//
// The p-values tabulated for D and A² (and those of scipy.stats.kstest) assume a distribution
// fixed in advance. With its parameters estimated from the same sample the fit follows the
// sample, D and A² come out smaller, and those p-values are far too large (Lilliefors 1967,
// JASA 62, 399–402; Stephens 1974, JASA 69, 730–737). So this file gives the statistics, and
// the p-value of the Weibull fit by the parametric bootstrap, which refits every simulated
// sample as the data were fitted.
#pragma once

#include "stats/fits.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

namespace cdem::stats {

using Distribution = std::function<double(double)>;

// D = max_i max(i/n − F(x₍ᵢ₎), F(x₍ᵢ₎) − (i−1)/n) over the sorted sample (scipy.stats.kstest's
// statistic, two-sided).
double ks_statistic(std::span<const double> sample, const Distribution& cdf);

// A² = −n − (1/n) Σᵢ (2i − 1) [ln F(x₍ᵢ₎) + ln S(x₍ₙ₊₁₋ᵢ₎)] with S = 1 − F the survival function,
// passed separately so that ln S keeps its precision in the upper tail (Anderson & Darling
// 1954, JASA 49, 765–769; the statistic of scipy.stats.anderson).
double anderson_darling(std::span<const double> sample, const Distribution& cdf,
                        const Distribution& sf);

// The same for the fitted distributions of stats/fits.hpp (CDF and SF from Boost.Math).
double ks_statistic(std::span<const double> sample, const WeibullFit& fit);
double anderson_darling(std::span<const double> sample, const WeibullFit& fit);
double ks_statistic(std::span<const double> sample, const NormalFit& fit);
double anderson_darling(std::span<const double> sample, const NormalFit& fit);
double ks_statistic(std::span<const double> sample, const LognormalFit& fit);
double anderson_darling(std::span<const double> sample, const LognormalFit& fit);

// Parametric-bootstrap p-values of the Weibull fit (Stute, Gonzáles Manteiga & Presedo Quindimil
// 1993, "Bootstrap based goodness-of-fit tests", Metrika 40, 243–256): fit the sample, draw
// `resamples` samples of its size from the fitted Weibull distribution (Boost.Random's
// mt19937_64 seeded with `seed`, weibull_distribution), refit each and compute its D and A²
// against its own fit; p = (1 + #{replicate ≥ observed}) / (1 + resamples) (Davison & Hinkley
// 1997, "Bootstrap Methods and their Application", §4.2), never 0.
struct WeibullGof {
    WeibullFit fit;
    double ks = 0.0, ks_p = 0.0;
    double ad = 0.0, ad_p = 0.0;
    std::size_t resamples = 0;
};
WeibullGof weibull_gof_bootstrap(std::span<const double> sample, std::size_t resamples,
                                 std::uint64_t seed);

} // namespace cdem::stats
