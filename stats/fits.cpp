#include "stats/fits.hpp"

#include "stats/descriptive.hpp"

#include <boost/math/constants/constants.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace cdem::stats {

namespace {

// Sums of y^m, y^m ln y, y^m (ln y)² over ln y = ln(x / max x) ≤ 0.
struct PowerSums {
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
};

PowerSums power_sums(const std::vector<double>& log_y, double m) {
    PowerSums s;
    for (const double l : log_y) {
        const double w = std::exp(m * l);
        s.s0 += w;
        s.s1 += w * l;
        s.s2 += w * l * l;
    }
    return s;
}

} // namespace

double weibull_log_likelihood(std::span<const double> sample, double modulus, double scale) {
    const auto n = static_cast<double>(sample.size());
    const double log_scale = std::log(scale);
    double sum_log = 0.0, sum_pow = 0.0;
    for (const double x : sample) {
        const double l = std::log(x);
        sum_log += l;
        sum_pow += std::exp(modulus * (l - log_scale));
    }
    return n * std::log(modulus) - n * modulus * log_scale + (modulus - 1.0) * sum_log - sum_pow;
}

WeibullFit weibull_fit(std::span<const double> sample, double level) {
    if (!(level > 0.0 && level < 1.0))
        throw std::invalid_argument("weibull_fit: the confidence level must lie in (0, 1)");
    if (sample.size() < 2)
        throw std::invalid_argument("weibull_fit: needs at least two values");
    double x_max = 0.0;
    for (const double x : sample) {
        if (!(x > 0.0) || !std::isfinite(x))
            throw std::invalid_argument("weibull_fit: values must be positive and finite");
        x_max = std::max(x_max, x);
    }
    const std::size_t count = sample.size();
    const auto n = static_cast<double>(count);
    const double log_max = std::log(x_max);
    std::vector<double> log_y(count);
    for (std::size_t i = 0; i < count; ++i)
        log_y[i] = std::log(sample[i]) - log_max;
    const double mean_log_y = mean(log_y);
    const double sd_log = standard_deviation(log_y, 1);
    if (!(sd_log > 0.0))
        throw std::invalid_argument("weibull_fit: needs at least two distinct values");

    // g(m) and g'(m) = (S2 S0 − S1²)/S0² + 1/m² > 0 (Cauchy–Schwarz).
    const auto g = [&](double m, double* slope) {
        const PowerSums s = power_sums(log_y, m);
        const double r1 = s.s1 / s.s0;
        if (slope)
            *slope = (s.s2 / s.s0 - r1 * r1) + 1.0 / (m * m);
        return r1 - 1.0 / m - mean_log_y;
    };

    const double pi = boost::math::constants::pi<double>();
    double m = pi / (std::sqrt(6.0) * sd_log);
    // Bracket [lo, hi] with g(lo) < 0 < g(hi), by halving and doubling from m₀.
    double lo = m, hi = m;
    for (int k = 0; k < 2000 && g(lo, nullptr) >= 0.0; ++k)
        lo *= 0.5;
    for (int k = 0; k < 2000 && g(hi, nullptr) <= 0.0; ++k)
        hi *= 2.0;
    if (!(g(lo, nullptr) < 0.0 && g(hi, nullptr) > 0.0))
        throw std::runtime_error("weibull_fit: could not bracket the modulus");

    // Newton converges in a handful of steps (4 to 8 on the samples of the tests); the bound is
    // only a guard, since bisection alone would reach machine precision within 200.
    int iterations = 0;
    while (iterations < 200) {
        ++iterations;
        double slope = 0.0;
        const double value = g(m, &slope);
        if (value == 0.0)
            break;
        if (value < 0.0)
            lo = m;
        else
            hi = m;
        double next = m - value / slope;
        if (!(next > lo && next < hi))
            next = 0.5 * (lo + hi);
        const double step = std::abs(next - m);
        m = next;
        if (step <= 4.0 * std::numeric_limits<double>::epsilon() * m ||
            hi - lo <= 4.0 * std::numeric_limits<double>::epsilon() * m)
            break;
    }

    WeibullFit fit;
    fit.n = count;
    fit.level = level;
    fit.iterations = iterations;
    fit.modulus = m;
    const PowerSums s = power_sums(log_y, m);
    fit.scale = x_max * std::pow(s.s0 / n, 1.0 / m);
    fit.log_likelihood = weibull_log_likelihood(sample, fit.modulus, fit.scale);

    // Observed information in (ln m, ln λ). With t = x/λ, u = ln t:
    //   ∂ℓ/∂m = n/m + Σu − Σ t^m u,           ∂ℓ/∂λ = (m/λ)(Σ t^m − n),
    //   ∂²ℓ/∂m² = −n/m² − Σ t^m u²,           ∂²ℓ/∂λ² = n m/λ² − m (m + 1)/λ² Σ t^m,
    //   ∂²ℓ/∂m∂λ = (Σ t^m − n)/λ + (m/λ) Σ t^m u;
    // in a = ln m, b = ln λ: ∂²ℓ/∂a² = m² ∂²ℓ/∂m² + m ∂ℓ/∂m (likewise for b), ∂²ℓ/∂a∂b =
    // m λ ∂²ℓ/∂m∂λ; the gradient terms vanish at the estimate up to rounding.
    const double lambda = fit.scale, log_lambda = std::log(lambda);
    double sum_u = 0.0, sum_tm = 0.0, sum_tm_u = 0.0, sum_tm_u2 = 0.0;
    for (const double x : sample) {
        const double u = std::log(x) - log_lambda;
        const double tm = std::exp(m * u);
        sum_u += u;
        sum_tm += tm;
        sum_tm_u += tm * u;
        sum_tm_u2 += tm * u * u;
    }
    const double d_m = n / m + sum_u - sum_tm_u;
    const double d_l = m / lambda * (sum_tm - n);
    const double d2_mm = -n / (m * m) - sum_tm_u2;
    const double d2_ll = n * m / (lambda * lambda) - m * (m + 1.0) / (lambda * lambda) * sum_tm;
    const double d2_ml = (sum_tm - n) / lambda + m / lambda * sum_tm_u;
    const double i_aa = -(m * m * d2_mm + m * d_m);
    const double i_bb = -(lambda * lambda * d2_ll + lambda * d_l);
    const double i_ab = -(m * lambda * d2_ml);
    const double det = i_aa * i_bb - i_ab * i_ab;
    const double var_a = i_bb / det, var_b = i_aa / det, cov_ab = -i_ab / det;
    fit.se_log_modulus = std::sqrt(var_a);
    fit.se_log_scale = std::sqrt(var_b);
    fit.correlation = cov_ab / (fit.se_log_modulus * fit.se_log_scale);
    const double z =
        boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 + 0.5 * level);
    fit.modulus_ci = {m * std::exp(-z * fit.se_log_modulus), m * std::exp(z * fit.se_log_modulus)};
    fit.scale_ci = {lambda * std::exp(-z * fit.se_log_scale),
                    lambda * std::exp(z * fit.se_log_scale)};
    return fit;
}

NormalFit normal_fit(std::span<const double> sample) {
    if (sample.size() < 2)
        throw std::invalid_argument("normal_fit: needs at least two values");
    NormalFit fit;
    fit.n = sample.size();
    const auto n = static_cast<double>(fit.n);
    fit.mean = mean(sample);
    double ss = 0.0;
    for (const double x : sample)
        ss += (x - fit.mean) * (x - fit.mean);
    const double var = ss / n;
    fit.sigma = std::sqrt(var);
    const double two_pi = boost::math::constants::two_pi<double>();
    fit.log_likelihood = -0.5 * n * std::log(two_pi * var) - ss / (2.0 * var);
    return fit;
}

LognormalFit lognormal_fit(std::span<const double> sample) {
    std::vector<double> logs(sample.size());
    double sum_log = 0.0;
    for (std::size_t i = 0; i < sample.size(); ++i) {
        if (!(sample[i] > 0.0))
            throw std::invalid_argument("lognormal_fit: values must be positive");
        logs[i] = std::log(sample[i]);
        sum_log += logs[i];
    }
    const NormalFit on_logs = normal_fit(logs);
    LognormalFit fit;
    fit.n = on_logs.n;
    fit.mu = on_logs.mean;
    fit.sigma = on_logs.sigma;
    fit.log_likelihood = on_logs.log_likelihood - sum_log;
    return fit;
}

double aic(double log_likelihood, int parameters) {
    return 2.0 * parameters - 2.0 * log_likelihood;
}

std::string_view family_name(Family f) {
    switch (f) {
    case Family::weibull:
        return "weibull";
    case Family::normal:
        return "normal";
    case Family::lognormal:
        return "lognormal";
    }
    return "unknown";
}

FitComparison compare_fits(std::span<const double> sample, double level) {
    FitComparison c;
    c.weibull = weibull_fit(sample, level);
    c.normal = normal_fit(sample);
    c.lognormal = lognormal_fit(sample);
    c.aic_weibull = aic(c.weibull.log_likelihood, 2);
    c.aic_normal = aic(c.normal.log_likelihood, 2);
    c.aic_lognormal = aic(c.lognormal.log_likelihood, 2);
    c.best = Family::weibull;
    double best = c.aic_weibull;
    if (c.aic_normal < best) {
        best = c.aic_normal;
        c.best = Family::normal;
    }
    if (c.aic_lognormal < best)
        c.best = Family::lognormal;
    return c;
}

} // namespace cdem::stats
