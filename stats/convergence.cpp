#include "stats/convergence.hpp"

#include <boost/math/distributions/students_t.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace cdem::stats {

namespace {

// t_{n−1,(1+level)/2}: the two-sided critical value of Student's t with n − 1 degrees of freedom.
double t_critical(double n, double level) {
    return boost::math::quantile(boost::math::students_t_distribution<double>(n - 1.0),
                                 0.5 + 0.5 * level);
}

} // namespace

std::vector<ConvergencePoint> running_mean_ci(std::span<const double> sample, double level) {
    if (!(level > 0.0 && level < 1.0))
        throw std::invalid_argument("running_mean_ci: the confidence level must lie in (0, 1)");
    std::vector<ConvergencePoint> points;
    double sum = 0.0;
    double welford_mean = 0.0, squares = 0.0; // Welford: running mean and Σ (x − x̄)²
    std::size_t n = 0;
    for (const double x : sample) {
        if (std::isnan(x))
            continue;
        ++n;
        const auto fn = static_cast<double>(n);
        sum += x;
        const double delta = x - welford_mean;
        welford_mean += delta / fn;
        squares += delta * (x - welford_mean);
        if (n < 2)
            continue;
        const double m = sum / fn;
        const double half = t_critical(fn, level) * std::sqrt(squares / (fn - 1.0)) / std::sqrt(fn);
        points.push_back({n, m, m - half, m + half});
    }
    return points;
}

std::size_t realisations_needed(double mean, double std, double relative_half_width, double level) {
    if (!std::isfinite(mean) || !std::isfinite(std) || !std::isfinite(relative_half_width) ||
        mean == 0.0 || std < 0.0 || !(relative_half_width > 0.0) || !(level > 0.0 && level < 1.0))
        return 0;
    const double target = relative_half_width * std::abs(mean);
    const auto enough = [&](std::uint64_t n) {
        const auto fn = static_cast<double>(n);
        return t_critical(fn, level) * std / std::sqrt(fn) <= target;
    };
    constexpr std::uint64_t limit = std::uint64_t{1} << 53; // n exact as a double below this
    if (enough(2))
        return 2;
    std::uint64_t low = 2, high = 4; // enough(low) is false
    while (!enough(high)) {
        if (high >= limit)
            return 0;
        low = high;
        high *= 2;
    }
    while (high - low > 1) { // enough(high), not enough(low)
        const std::uint64_t mid = low + (high - low) / 2;
        if (enough(mid))
            high = mid;
        else
            low = mid;
    }
    return static_cast<std::size_t>(high);
}

} // namespace cdem::stats
