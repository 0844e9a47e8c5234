// Bootstrap confidence intervals of any statistic of one sample (Efron & Tibshirani 1993, "An
// Introduction to the Bootstrap", Chapman & Hall, ch. 13–14): the percentile interval and the
// bias-corrected and accelerated (BCa) interval, as scipy.stats.bootstrap computes them.
//
// Resamples are drawn with Boost.Random (mt19937_64 seeded with the given seed, then
// uniform_int_distribution over the indices, n per resample, resample after resample), whose
// algorithms are fixed, so a sample, statistic and seed give the same interval to the bit on
// every run and machine. The streams differ from NumPy's: intervals agree with SciPy's only
// within the resampling error; given the same replicates they agree to rounding
// (interval_from_replicates).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace cdem::stats {

using Statistic = std::function<double(std::span<const double>)>;

enum class CiMethod { percentile, bca };

struct BootstrapCi {
    double estimate = 0.0; // the statistic of the sample itself
    double low = 0.0, high = 0.0;
    CiMethod method = CiMethod::bca;
    std::size_t resamples = 0;
    double bias_correction = 0.0; // BCa's z0 (0 for the percentile interval)
    double acceleration = 0.0;    // BCa's a (0 for the percentile interval)
};

// The statistic of `resamples` resamples of the sample, drawn with replacement, in draw order.
std::vector<double> bootstrap_replicates(std::span<const double> sample, const Statistic& statistic,
                                         std::size_t resamples, std::uint64_t seed);

// BCa's acceleration from the jackknife (Efron & Tibshirani eq. 14.15): with θ₍ᵢ₎ the statistic
// without value i and θ₍·₎ their mean, a = Σ (θ₍·₎ − θ₍ᵢ₎)³ / (6 [Σ (θ₍·₎ − θ₍ᵢ₎)²]^{3/2}).
// 0 when all θ₍ᵢ₎ are equal (no information on the skewness; SciPy returns NaN there).
double jackknife_acceleration(std::span<const double> sample, const Statistic& statistic);

// The interval at confidence `level` (e.g. 0.95) from given replicates, α = (1 − level)/2:
// - percentile: the α and 1 − α quantiles of the replicates (quantile(), numpy's default);
// - BCa: z0 = Φ⁻¹(p̂), p̂ the fraction of replicates below the estimate, those equal to it
//   counted half (scipy's percentileofscore kind "mean"); α₁,₂ = Φ(z0 + (z0 + z_α)/(1 −
//   a (z0 + z_α))) for z_α = Φ⁻¹(α), Φ⁻¹(1 − α) (eq. 14.10); the α₁ and α₂ quantiles of the
//   replicates. When every replicate lies on one side of the estimate z0 is infinite and the
//   bounds are NaN (a degenerate bootstrap distribution, e.g. the minimum of a sample).
BootstrapCi interval_from_replicates(std::span<const double> sample, const Statistic& statistic,
                                     std::span<const double> replicates, double level,
                                     CiMethod method);

// bootstrap_replicates() then interval_from_replicates(). Throws std::invalid_argument for an
// empty sample, no resamples or a level outside (0, 1).
BootstrapCi bootstrap_ci(std::span<const double> sample, const Statistic& statistic, double level,
                         std::size_t resamples, std::uint64_t seed,
                         CiMethod method = CiMethod::bca);

} // namespace cdem::stats
