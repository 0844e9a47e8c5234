#include "stats/bootstrap.hpp"

#include "stats/descriptive.hpp"

#include <boost/math/distributions/normal.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_int_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cdem::stats {

namespace {

void check(std::span<const double> sample, double level) {
    if (sample.empty())
        throw std::invalid_argument("bootstrap of an empty sample");
    if (!(level > 0.0 && level < 1.0))
        throw std::invalid_argument("bootstrap: the confidence level must lie in (0, 1)");
}

} // namespace

std::vector<double> bootstrap_replicates(std::span<const double> sample, const Statistic& statistic,
                                         std::size_t resamples, std::uint64_t seed) {
    if (sample.empty())
        throw std::invalid_argument("bootstrap of an empty sample");
    boost::random::mt19937_64 engine(seed);
    boost::random::uniform_int_distribution<std::size_t> pick(0, sample.size() - 1);
    std::vector<double> resample(sample.size());
    std::vector<double> replicates;
    replicates.reserve(resamples);
    for (std::size_t b = 0; b < resamples; ++b) {
        for (double& x : resample)
            x = sample[pick(engine)];
        replicates.push_back(statistic(resample));
    }
    return replicates;
}

double jackknife_acceleration(std::span<const double> sample, const Statistic& statistic) {
    const std::size_t n = sample.size();
    if (n < 2)
        return 0.0;
    std::vector<double> theta(n);
    std::vector<double> rest(n - 1);
    for (std::size_t i = 0; i < n; ++i) {
        std::copy(sample.begin(), sample.begin() + static_cast<std::ptrdiff_t>(i), rest.begin());
        std::copy(sample.begin() + static_cast<std::ptrdiff_t>(i) + 1, sample.end(),
                  rest.begin() + static_cast<std::ptrdiff_t>(i));
        theta[i] = statistic(rest);
    }
    const double theta_dot = mean(theta);
    double s2 = 0.0, s3 = 0.0;
    for (const double t : theta) {
        const double u = theta_dot - t;
        s2 += u * u;
        s3 += u * u * u;
    }
    if (s2 == 0.0)
        return 0.0;
    return s3 / (6.0 * std::pow(s2, 1.5));
}

BootstrapCi interval_from_replicates(std::span<const double> sample, const Statistic& statistic,
                                     std::span<const double> replicates, double level,
                                     CiMethod method) {
    check(sample, level);
    if (replicates.empty())
        throw std::invalid_argument("bootstrap: no replicates");
    BootstrapCi ci;
    ci.estimate = statistic(sample);
    ci.method = method;
    ci.resamples = replicates.size();
    std::vector<double> sorted(replicates.begin(), replicates.end());
    std::sort(sorted.begin(), sorted.end());
    const double alpha = 0.5 * (1.0 - level);
    if (method == CiMethod::percentile) {
        ci.low = quantile_sorted(sorted, alpha);
        ci.high = quantile_sorted(sorted, 1.0 - alpha);
        return ci;
    }
    // BCa. p̂ = (#{θ*_b < θ̂} + #{θ*_b ≤ θ̂}) / (2B).
    std::size_t below = 0, at_or_below = 0;
    for (const double t : replicates) {
        below += t < ci.estimate ? 1 : 0;
        at_or_below += t <= ci.estimate ? 1 : 0;
    }
    const double fraction =
        static_cast<double>(below + at_or_below) / (2.0 * static_cast<double>(replicates.size()));
    ci.acceleration = jackknife_acceleration(sample, statistic);
    if (fraction <= 0.0 || fraction >= 1.0) {
        ci.bias_correction = fraction <= 0.0 ? -std::numeric_limits<double>::infinity()
                                             : std::numeric_limits<double>::infinity();
        ci.low = ci.high = std::numeric_limits<double>::quiet_NaN();
        return ci;
    }
    const boost::math::normal_distribution<double> normal;
    const double z0 = boost::math::quantile(normal, fraction);
    ci.bias_correction = z0;
    const auto adjusted = [&](double a_level) {
        const double z = z0 + boost::math::quantile(normal, a_level);
        return boost::math::cdf(normal, z0 + z / (1.0 - ci.acceleration * z));
    };
    ci.low = quantile_sorted(sorted, adjusted(alpha));
    ci.high = quantile_sorted(sorted, adjusted(1.0 - alpha));
    return ci;
}

BootstrapCi bootstrap_ci(std::span<const double> sample, const Statistic& statistic, double level,
                         std::size_t resamples, std::uint64_t seed, CiMethod method) {
    check(sample, level);
    if (resamples == 0)
        throw std::invalid_argument("bootstrap: no resamples");
    const std::vector<double> replicates = bootstrap_replicates(sample, statistic, resamples, seed);
    return interval_from_replicates(sample, statistic, replicates, level, method);
}

} // namespace cdem::stats
