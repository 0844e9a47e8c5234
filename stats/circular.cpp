#include "stats/circular.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace cdem::stats {

CircularSummary circular_summary(std::span<const double> angles_deg, double period_deg) {
    if (!(period_deg > 0.0 && std::isfinite(period_deg)))
        throw std::invalid_argument("circular_summary: the period must be positive and finite");
    CircularSummary s;
    constexpr double two_pi = 2.0 * std::numbers::pi;
    double c = 0.0, sn = 0.0;
    for (const double theta : angles_deg) {
        if (std::isnan(theta))
            continue;
        const double phi = two_pi * theta / period_deg;
        c += std::cos(phi);
        sn += std::sin(phi);
        ++s.n;
    }
    if (s.n == 0)
        return s;
    const auto n = static_cast<double>(s.n);
    const double r = std::min(1.0, std::sqrt(c * c + sn * sn) / n);
    s.resultant_length = r;
    if (r > 0.0) {
        double m = std::atan2(sn, c) * period_deg / two_pi;
        // atan2 gives (−π, π]; −π (S = −0) or a product rounded onto −P/2 moves to +P/2.
        if (m <= -0.5 * period_deg)
            m += period_deg;
        s.mean_direction = m;
    }
    s.circular_std = std::sqrt(-2.0 * std::log(r)) * period_deg / two_pi;
    s.rayleigh_z = n * r * r;
    const double rn = n * r;
    const double p = std::exp(std::sqrt(1.0 + 4.0 * n + 4.0 * (n * n - rn * rn)) - (1.0 + 2.0 * n));
    s.rayleigh_p = std::clamp(p, 0.0, 1.0);
    return s;
}

} // namespace cdem::stats
