#include "stats/proportions.hpp"

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/hypergeometric.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

namespace cdem::stats {

Interval wilson_interval(long long k, long long n, double level) {
    if (n <= 0 || k < 0 || k > n)
        throw std::invalid_argument("wilson_interval: needs 0 <= k <= n and n > 0");
    if (!(level > 0.0 && level < 1.0))
        throw std::invalid_argument("wilson_interval: the confidence level must lie in (0, 1)");
    const double z =
        boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 + 0.5 * level);
    const auto fn = static_cast<double>(n);
    const double p = static_cast<double>(k) / fn, q = 1.0 - p;
    const double denominator = 2.0 * (fn + z * z);
    const double centre = (2.0 * fn * p + z * z) / denominator;
    const double delta = z / denominator * std::sqrt(4.0 * fn * p * q + z * z);
    return {k == 0 ? 0.0 : centre - delta, k == n ? 1.0 : centre + delta};
}

std::size_t proportion_realisations_needed(double p, double half_width, double level) {
    if (!(p >= 0.0 && p <= 1.0) || !(half_width > 0.0) || !(level > 0.0 && level < 1.0))
        throw std::invalid_argument("proportion_realisations_needed: needs 0 <= p <= 1, a "
                                    "half-width > 0 and a level in (0, 1)");
    const double z =
        boost::math::quantile(boost::math::normal_distribution<double>(), 0.5 + 0.5 * level);
    const auto wide = [&](double n) {
        return z / (n + z * z) * std::sqrt(n * p * (1.0 - p) + 0.25 * z * z) > half_width;
    };
    std::size_t low = 0, high = 1; // wide(low), !wide(high)
    while (wide(static_cast<double>(high)))
        low = high, high *= 2;
    while (high - low > 1) {
        const std::size_t mid = low + (high - low) / 2;
        (wide(static_cast<double>(mid)) ? low : high) = mid;
    }
    return std::max<std::size_t>(high, 1);
}

FisherExact fisher_exact(long long a, long long b, long long c, long long d) {
    if (a < 0 || b < 0 || c < 0 || d < 0)
        throw std::invalid_argument("fisher_exact: counts must be non-negative");
    FisherExact r;
    const long long row1 = a + b, row2 = c + d, col1 = a + c, col2 = b + d;
    if (row1 == 0 || row2 == 0 || col1 == 0 || col2 == 0) {
        r.odds_ratio = std::numeric_limits<double>::quiet_NaN();
        r.p_value = 1.0;
        return r;
    }
    r.odds_ratio = (b > 0 && c > 0) ? static_cast<double>(a) * static_cast<double>(d) /
                                          (static_cast<double>(b) * static_cast<double>(c))
                                    : std::numeric_limits<double>::infinity();
    const long long total = row1 + row2;
    const boost::math::hypergeometric_distribution<double> h(
        static_cast<unsigned>(row1), static_cast<unsigned>(col1), static_cast<unsigned>(total));
    const double observed = boost::math::pdf(h, static_cast<unsigned>(a));
    const double threshold = observed * (1.0 + 1e-7);
    const long long lo = std::max(0LL, col1 - row2), hi = std::min(row1, col1);
    double p = 0.0;
    for (long long x = lo; x <= hi; ++x) {
        const double px = boost::math::pdf(h, static_cast<unsigned>(x));
        if (px <= threshold)
            p += px;
    }
    r.p_value = std::min(p, 1.0);
    return r;
}

double mcnemar_exact_p(long long b, long long c) {
    if (b < 0 || c < 0 || b + c > 1'000'000)
        throw std::invalid_argument("mcnemar_exact_p: needs counts >= 0 and at most 10^6 "
                                    "discordant pairs");
    if (b + c == 0)
        return 1.0;
    const boost::math::binomial_distribution<double> law(static_cast<double>(b + c), 0.5);
    return std::min(1.0, 2.0 * boost::math::cdf(law, static_cast<double>(std::min(b, c))));
}

} // namespace cdem::stats
