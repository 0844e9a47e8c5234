// Maximum-likelihood fits of the distribution of a positive load across realisations: the
// two-parameter Weibull distribution (weakest-link failure of brittle media), the normal and the
// log-normal, with their log-likelihoods and Akaike's information criterion to compare them.
#pragma once

#include "stats/interval.hpp"

#include <cstddef>
#include <span>
#include <string_view>

namespace cdem::stats {

// Two-parameter Weibull fit, F(x) = 1 − exp(−(x/λ)^m).
//
// The likelihood equations (Cohen 1965, "Maximum likelihood estimation in the Weibull
// distribution based on complete and on censored samples", Technometrics 7, 579–588) reduce to
// one equation in the modulus m,
//     g(m) = Σ xᵢ^m ln xᵢ / Σ xᵢ^m − 1/m − (1/n) Σ ln xᵢ = 0,
// g increasing from −∞ (m → 0) to max ln x − mean ln x > 0 (m → ∞), so its root is unique; then
// λ = ((1/n) Σ xᵢ^m)^{1/m}. The root is found by Newton's method inside a bracket that every
// evaluation narrows, bisecting whenever a Newton step would leave it, from Menon's moment
// estimate m₀ = π / (√6 sd(ln x)) (Menon 1963, Technometrics 5, 175–182). The sums run on
// x / max x, whose powers never overflow.
//
// The intervals are Wald intervals on ln m and ln λ (which keeps them positive and is closer to
// normal at small n): ln m ± z_{(1+level)/2} se, se from the inverse of the observed Fisher
// information, the negated Hessian of the log-likelihood at the estimate in (ln m, ln λ)
// (Meeker & Escobar 1998, "Statistical Methods for Reliability Data", Wiley, §8.3).
struct WeibullFit {
    std::size_t n = 0;
    double modulus = 0.0; // m, the shape
    double scale = 0.0;   // λ
    double log_likelihood = 0.0;
    double level = 0.95;
    Interval modulus_ci;
    Interval scale_ci;
    double se_log_modulus = 0.0, se_log_scale = 0.0;
    double correlation = 0.0; // of the estimates of ln m and ln λ
    int iterations = 0;       // of the root finder
};

// Throws std::invalid_argument unless the sample holds ≥ 2 distinct values, all positive and
// finite.
WeibullFit weibull_fit(std::span<const double> sample, double level = 0.95);

// Weibull log-likelihood Σ ln f(xᵢ) = n ln m − n m ln λ + (m − 1) Σ ln xᵢ − Σ (xᵢ/λ)^m.
double weibull_log_likelihood(std::span<const double> sample, double modulus, double scale);

// Normal fit: μ̂ = x̄, σ̂² = Σ (x − x̄)² / n (the MLE, ddof = 0, as scipy.stats.norm.fit), and
// ln L = −n/2 ln(2π σ̂²) − Σ (x − μ̂)² / (2σ̂²).
struct NormalFit {
    std::size_t n = 0;
    double mean = 0.0;
    double sigma = 0.0;
    double log_likelihood = 0.0;
};
NormalFit normal_fit(std::span<const double> sample);

// Log-normal fit (ln x normal): μ̂, σ̂ the normal fit of ln x, as scipy.stats.lognorm.fit with
// floc = 0 (s = σ̂, scale = e^μ̂); ln L = ln L_normal(ln x) − Σ ln xᵢ (the Jacobian of x ↦ ln x).
// Throws std::invalid_argument unless all values are positive.
struct LognormalFit {
    std::size_t n = 0;
    double mu = 0.0;
    double sigma = 0.0;
    double log_likelihood = 0.0;
};
LognormalFit lognormal_fit(std::span<const double> sample);

// Akaike's information criterion, AIC = 2k − 2 ln L for k fitted parameters (Akaike 1974, IEEE
// Trans. Automatic Control 19, 716–723): lower is better; differences below ~2 do not separate
// models (Burnham & Anderson 2002, "Model Selection and Multimodel Inference", §2.6).
double aic(double log_likelihood, int parameters);

enum class Family { weibull, normal, lognormal };
std::string_view family_name(Family f);

// The three two-parameter fits of a positive sample and the family of lowest AIC (with equal
// parameter counts, the highest likelihood); the Weibull parameters' intervals at `level`.
struct FitComparison {
    WeibullFit weibull;
    NormalFit normal;
    LognormalFit lognormal;
    double aic_weibull = 0.0, aic_normal = 0.0, aic_lognormal = 0.0;
    Family best = Family::weibull;
};
FitComparison compare_fits(std::span<const double> sample, double level);

} // namespace cdem::stats
