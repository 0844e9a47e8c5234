#include "stats/descriptive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cdem::stats {

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// A sorted copy; NaN would break the ordering that std::sort needs, so it is refused.
std::vector<double> sorted_copy(std::span<const double> sample) {
    for (const double x : sample)
        if (std::isnan(x))
            throw std::invalid_argument("a sample to sort holds NaN (drop_nan() first)");
    std::vector<double> s(sample.begin(), sample.end());
    std::sort(s.begin(), s.end());
    return s;
}

} // namespace

std::vector<double> drop_nan(std::span<const double> sample) {
    std::vector<double> kept;
    kept.reserve(sample.size());
    for (const double x : sample)
        if (!std::isnan(x))
            kept.push_back(x);
    return kept;
}

double mean(std::span<const double> sample) {
    if (sample.empty())
        return nan;
    double sum = 0.0;
    for (const double x : sample)
        sum += x;
    return sum / static_cast<double>(sample.size());
}

double variance(std::span<const double> sample, int ddof) {
    const auto n = static_cast<double>(sample.size());
    if (n <= ddof)
        return nan;
    const double m = mean(sample);
    double ss = 0.0;
    for (const double x : sample)
        ss += (x - m) * (x - m);
    return ss / (n - ddof);
}

double standard_deviation(std::span<const double> sample, int ddof) {
    return std::sqrt(variance(sample, ddof));
}

double skewness(std::span<const double> sample) {
    const auto n = static_cast<double>(sample.size());
    if (sample.size() < 3)
        return nan;
    const double m = mean(sample);
    double s2 = 0.0, s3 = 0.0;
    for (const double x : sample) {
        const double d = x - m;
        s2 += d * d;
        s3 += d * d * d;
    }
    const double m2 = s2 / n, m3 = s3 / n;
    // All values equal up to rounding (m2 below (10⁻¹⁵ x̄)², scipy's test): no skewness.
    if (m2 <= (1e-15 * m) * (1e-15 * m))
        return nan;
    const double g1 = m3 / std::pow(m2, 1.5);
    return g1 * std::sqrt(n * (n - 1.0)) / (n - 2.0);
}

double quantile_sorted(std::span<const double> sorted, double p) {
    if (sorted.empty())
        throw std::invalid_argument("quantile of an empty sample");
    if (!(p >= 0.0 && p <= 1.0))
        throw std::invalid_argument("quantile: p must lie in [0, 1]");
    const std::size_t n = sorted.size();
    const double h = static_cast<double>(n - 1) * p;
    const double below = std::floor(h);
    const auto i = static_cast<std::size_t>(below);
    if (i + 1 >= n)
        return sorted[n - 1];
    const double t = h - below;
    const double a = sorted[i], b = sorted[i + 1];
    const double diff = b - a;
    // numpy's _lerp: a + (b − a) t, or b − (b − a)(1 − t) for t ≥ ½ (exact at t = 1, monotone).
    return t >= 0.5 ? b - diff * (1.0 - t) : a + diff * t;
}

double quantile(std::span<const double> sample, double p) {
    const std::vector<double> s = sorted_copy(sample);
    return quantile_sorted(s, p);
}

double median(std::span<const double> sample) {
    return quantile(sample, 0.5);
}

Summary summarise(std::span<const double> sample) {
    Summary s;
    const std::vector<double> x = drop_nan(sample);
    s.n = x.size();
    s.dropped = sample.size() - x.size();
    if (x.empty()) {
        s.mean = s.std = s.cov = s.median = s.q05 = s.q25 = s.q75 = s.q95 = s.skewness = s.min =
            s.max = nan;
        return s;
    }
    s.mean = mean(x);
    s.std = standard_deviation(x, 1);
    s.cov = s.std / s.mean;
    s.skewness = skewness(x);
    const std::vector<double> sorted = sorted_copy(x);
    s.median = quantile_sorted(sorted, 0.5);
    s.q05 = quantile_sorted(sorted, 0.05);
    s.q25 = quantile_sorted(sorted, 0.25);
    s.q75 = quantile_sorted(sorted, 0.75);
    s.q95 = quantile_sorted(sorted, 0.95);
    s.min = sorted.front();
    s.max = sorted.back();
    return s;
}

Ecdf ecdf(std::span<const double> sample) {
    const std::vector<double> s = sorted_copy(sample);
    Ecdf e;
    const auto n = static_cast<double>(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (i + 1 < s.size() && s[i + 1] == s[i])
            continue; // the step is at the last of equal values
        e.x.push_back(s[i]);
        e.f.push_back(static_cast<double>(i + 1) / n);
    }
    return e;
}

} // namespace cdem::stats
