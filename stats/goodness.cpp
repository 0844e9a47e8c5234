#include "stats/goodness.hpp"

#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/weibull.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/weibull_distribution.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace cdem::stats {

namespace {

std::vector<double> sorted_copy(std::span<const double> sample) {
    if (sample.empty())
        throw std::invalid_argument("goodness of fit of an empty sample");
    std::vector<double> s(sample.begin(), sample.end());
    std::sort(s.begin(), s.end());
    return s;
}

template <class Dist>
double ks_of(std::span<const double> sample, const Dist& dist) {
    return ks_statistic(sample, [&](double x) { return boost::math::cdf(dist, x); });
}

template <class Dist>
double ad_of(std::span<const double> sample, const Dist& dist) {
    return anderson_darling(
        sample, [&](double x) { return boost::math::cdf(dist, x); },
        [&](double x) { return boost::math::cdf(boost::math::complement(dist, x)); });
}

boost::math::weibull_distribution<double> weibull_of(const WeibullFit& f) {
    return boost::math::weibull_distribution<double>(f.modulus, f.scale);
}

} // namespace

double ks_statistic(std::span<const double> sample, const Distribution& cdf) {
    const std::vector<double> x = sorted_copy(sample);
    const auto n = static_cast<double>(x.size());
    double d = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double f = cdf(x[i]);
        d = std::max(d, static_cast<double>(i + 1) / n - f);
        d = std::max(d, f - static_cast<double>(i) / n);
    }
    return d;
}

double anderson_darling(std::span<const double> sample, const Distribution& cdf,
                        const Distribution& sf) {
    const std::vector<double> x = sorted_copy(sample);
    const std::size_t count = x.size();
    const auto n = static_cast<double>(count);
    std::vector<double> log_sf(count);
    for (std::size_t i = 0; i < count; ++i)
        log_sf[i] = std::log(sf(x[i]));
    double sum = 0.0;
    for (std::size_t i = 0; i < count; ++i) {
        const double weight = (2.0 * static_cast<double>(i + 1) - 1.0) / n;
        sum += weight * (std::log(cdf(x[i])) + log_sf[count - 1 - i]);
    }
    return -n - sum;
}

double ks_statistic(std::span<const double> sample, const WeibullFit& fit) {
    return ks_of(sample, weibull_of(fit));
}
double anderson_darling(std::span<const double> sample, const WeibullFit& fit) {
    // S = exp(−(x/λ)^m), whose logarithm keeps full precision in the upper tail.
    const auto dist = weibull_of(fit);
    return anderson_darling(
        sample, [&](double x) { return boost::math::cdf(dist, x); },
        [&](double x) { return std::exp(-std::pow(x / fit.scale, fit.modulus)); });
}
double ks_statistic(std::span<const double> sample, const NormalFit& fit) {
    return ks_of(sample, boost::math::normal_distribution<double>(fit.mean, fit.sigma));
}
double anderson_darling(std::span<const double> sample, const NormalFit& fit) {
    return ad_of(sample, boost::math::normal_distribution<double>(fit.mean, fit.sigma));
}
double ks_statistic(std::span<const double> sample, const LognormalFit& fit) {
    return ks_of(sample, boost::math::lognormal_distribution<double>(fit.mu, fit.sigma));
}
double anderson_darling(std::span<const double> sample, const LognormalFit& fit) {
    return ad_of(sample, boost::math::lognormal_distribution<double>(fit.mu, fit.sigma));
}

WeibullGof weibull_gof_bootstrap(std::span<const double> sample, std::size_t resamples,
                                 std::uint64_t seed) {
    if (resamples == 0)
        throw std::invalid_argument("weibull_gof_bootstrap: no resamples");
    WeibullGof g;
    g.fit = weibull_fit(sample);
    g.ks = ks_statistic(sample, g.fit);
    g.ad = anderson_darling(sample, g.fit);
    g.resamples = resamples;
    boost::random::mt19937_64 engine(seed);
    boost::random::weibull_distribution<double> draw(g.fit.modulus, g.fit.scale);
    std::vector<double> simulated(sample.size());
    std::size_t ks_exceed = 0, ad_exceed = 0;
    for (std::size_t b = 0; b < resamples; ++b) {
        for (double& x : simulated)
            x = draw(engine);
        const WeibullFit refit = weibull_fit(simulated);
        ks_exceed += ks_statistic(simulated, refit) >= g.ks ? 1 : 0;
        ad_exceed += anderson_darling(simulated, refit) >= g.ad ? 1 : 0;
    }
    const auto denominator = static_cast<double>(resamples + 1);
    g.ks_p = static_cast<double>(ks_exceed + 1) / denominator;
    g.ad_p = static_cast<double>(ad_exceed + 1) / denominator;
    return g;
}

} // namespace cdem::stats
