#include "stats/compare.hpp"

#include "stats/descriptive.hpp"
#include "stats/kolmogorov.hpp"

#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cdem::stats {

namespace {

void check(std::span<const double> x, std::span<const double> y, const char* what) {
    if (x.empty() || y.empty())
        throw std::invalid_argument(std::string(what) + ": both samples must be non-empty");
    for (const auto s : {x, y})
        for (const double v : s)
            if (std::isnan(v))
                throw std::invalid_argument(std::string(what) + ": samples must not hold NaN");
}

} // namespace

MannWhitney mann_whitney(std::span<const double> x, std::span<const double> y) {
    check(x, y, "mann_whitney");
    const std::size_t n1 = x.size(), n2 = y.size(), n = n1 + n2;
    // Pooled values with their origin, sorted by value (ties by origin, for a fixed order).
    std::vector<std::pair<double, bool>> pooled;
    pooled.reserve(n);
    for (const double v : x)
        pooled.emplace_back(v, true);
    for (const double v : y)
        pooled.emplace_back(v, false);
    std::sort(pooled.begin(), pooled.end());
    double rank_sum_x = 0.0, tie_term = 0.0;
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i + 1;
        while (j < n && pooled[j].first == pooled[i].first)
            ++j;
        // Ranks i+1 … j share their mean (i + 1 + j) / 2.
        const double rank = 0.5 * static_cast<double>(i + 1 + j);
        for (std::size_t l = i; l < j; ++l)
            if (pooled[l].second)
                rank_sum_x += rank;
        const auto t = static_cast<double>(j - i);
        tie_term += t * t * t - t;
        i = j;
    }
    MannWhitney r;
    const auto f1 = static_cast<double>(n1), f2 = static_cast<double>(n2),
               fn = static_cast<double>(n);
    r.u = rank_sum_x - f1 * (f1 + 1.0) / 2.0;
    const double u_max = std::max(r.u, f1 * f2 - r.u);
    const double mu = f1 * f2 / 2.0;
    const double sigma = std::sqrt(f1 * f2 / 12.0 * ((fn + 1.0) - tie_term / (fn * (fn - 1.0))));
    r.z = (u_max - mu - 0.5) / sigma;
    const boost::math::normal_distribution<double> normal;
    if (std::isfinite(r.z))
        r.p_value =
            std::clamp(2.0 * boost::math::cdf(boost::math::complement(normal, r.z)), 0.0, 1.0);
    else
        r.p_value = 1.0; // all values tied: no evidence of a difference
    r.cles = r.u / (f1 * f2);
    r.rank_biserial = 2.0 * r.cles - 1.0;
    return r;
}

KsTwoSample ks_two_sample(std::span<const double> x, std::span<const double> y) {
    check(x, y, "ks_two_sample");
    std::vector<double> a(x.begin(), x.end()), b(y.begin(), y.end());
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    const std::size_t n1 = a.size(), n2 = b.size();
    // Walk both sorted samples; after all values equal to the current one are taken, the ECDFs
    // are i/n₁ and j/n₂.
    std::size_t i = 0, j = 0;
    double d = 0.0;
    while (i < n1 || j < n2) {
        const double v = (j >= n2 || (i < n1 && a[i] <= b[j])) ? a[i] : b[j];
        while (i < n1 && a[i] == v)
            ++i;
        while (j < n2 && b[j] == v)
            ++j;
        const double diff = static_cast<double>(i) / static_cast<double>(n1) -
                            static_cast<double>(j) / static_cast<double>(n2);
        d = std::max(d, std::abs(diff));
    }
    KsTwoSample r;
    r.d = d;
    const auto f1 = static_cast<double>(n1), f2 = static_cast<double>(n2);
    // The larger size first, as scipy orders them (the product is symmetric up to rounding).
    const double big = std::max(f1, f2), small = std::min(f1, f2);
    r.effective_n = big * small / (big + small);
    const auto ne = static_cast<int>(std::nearbyint(r.effective_n));
    r.p_value = kolmogorov_smirnov_sf(std::max(ne, 1), d);
    r.p_limit = kolmogorov_sf(std::sqrt(r.effective_n) * d);
    return r;
}

double cohen_d(std::span<const double> x, std::span<const double> y) {
    const auto n1 = static_cast<double>(x.size()), n2 = static_cast<double>(y.size());
    if (n1 + n2 < 3.0 || x.empty() || y.empty())
        return std::numeric_limits<double>::quiet_NaN();
    const double v1 = x.size() > 1 ? variance(x, 1) : 0.0;
    const double v2 = y.size() > 1 ? variance(y, 1) : 0.0;
    const double pooled = std::sqrt(((n1 - 1.0) * v1 + (n2 - 1.0) * v2) / (n1 + n2 - 2.0));
    return (mean(x) - mean(y)) / pooled;
}

} // namespace cdem::stats
