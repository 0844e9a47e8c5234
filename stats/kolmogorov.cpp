#include "stats/kolmogorov.hpp"

#include <boost/math/constants/constants.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace cdem::stats {

namespace {

// P(K ≤ z) for 0 < z < 1 from the theta-transformed series.
double kolmogorov_cdf_small(double z) {
    const double pi2_8 = boost::math::constants::pi_sqr<double>() / 8.0;
    const double w = pi2_8 / (z * z);
    double sum = 0.0;
    for (int k = 1; k < 50; ++k) {
        const double j = 2.0 * k - 1.0;
        const double term = std::exp(-j * j * w);
        sum += term;
        if (term <= 1e-17 * sum)
            break;
    }
    return boost::math::constants::root_two_pi<double>() / z * sum;
}

// P(K > z) for z ≥ 1 from the alternating series.
double kolmogorov_sf_large(double z) {
    double sum = 0.0;
    for (int k = 1; k < 50; ++k) {
        const double term = std::exp(-2.0 * k * k * z * z);
        sum += (k % 2 == 1) ? term : -term;
        if (term <= 1e-17 * sum)
            break;
    }
    return std::clamp(2.0 * sum, 0.0, 1.0);
}

using Matrix = std::vector<double>; // m × m, row-major

Matrix multiply(const Matrix& a, const Matrix& b, int m) {
    Matrix c(static_cast<std::size_t>(m) * m, 0.0);
    for (int i = 0; i < m; ++i)
        for (int l = 0; l < m; ++l) {
            const double ail = a[static_cast<std::size_t>(i) * m + l];
            if (ail == 0.0)
                continue;
            for (int j = 0; j < m; ++j)
                c[static_cast<std::size_t>(i) * m + j] +=
                    ail * b[static_cast<std::size_t>(l) * m + j];
        }
    return c;
}

double max_abs(const Matrix& a) {
    double r = 0.0;
    for (const double v : a)
        r = std::max(r, std::abs(v));
    return r;
}

// P(D_n < d) by Durbin's matrix (Marsaglia, Tsang & Wang 2003), for n d > 1.
double durbin_cdf(int n, double d) {
    const double nd = n * d;
    const int k = static_cast<int>(std::ceil(nd));
    const double h = k - nd;
    const int m = 2 * k - 1;
    const auto at = [m](int i, int j) { return static_cast<std::size_t>(i) * m + j; };
    // v[j] = (1 − h^{j+1}) / (j+1)!, w[j] = 1/j!.
    std::vector<double> v(m), w(m);
    double inverse_factorial = 1.0;
    for (int j = 0; j < m; ++j) {
        w[j] = inverse_factorial;
        inverse_factorial /= (j + 1);
        v[j] = (1.0 - std::pow(h, j + 1)) * inverse_factorial;
    }
    v[m - 1] = (1.0 - 2.0 * std::pow(h, m) + std::pow(std::max(2.0 * h - 1.0, 0.0), m)) *
               inverse_factorial;
    Matrix hm(static_cast<std::size_t>(m) * m, 0.0);
    for (int j = 1; j < m; ++j)
        for (int i = j - 1; i < m; ++i)
            hm[at(i, j)] = w[i - j + 1];
    for (int i = 0; i < m; ++i)
        hm[at(i, 0)] = v[i];
    for (int j = 0; j < m; ++j)
        hm[at(m - 1, j)] = v[m - 1 - j];

    // Hⁿ by squaring; entries rescaled by 2^-128 whenever they pass 2^128 (exact in binary).
    constexpr int e128 = 128;
    const double big = std::ldexp(1.0, e128);
    Matrix power(static_cast<std::size_t>(m) * m, 0.0);
    for (int i = 0; i < m; ++i)
        power[at(i, i)] = 1.0;
    long long power_exponent = 0, h_exponent = 0;
    for (int e = n; e > 0; e /= 2) {
        if (e % 2 == 1) {
            power = multiply(power, hm, m);
            power_exponent += h_exponent;
            if (max_abs(power) > big) {
                for (double& x : power)
                    x = std::ldexp(x, -e128);
                power_exponent += e128;
            }
        }
        if (e / 2 > 0) {
            hm = multiply(hm, hm, m);
            h_exponent *= 2;
            if (max_abs(hm) > big) {
                for (double& x : hm)
                    x = std::ldexp(x, -e128);
                h_exponent += e128;
            }
        }
    }
    double p = power[at(k - 1, k - 1)];
    // times n!/nⁿ = Π i/n, rescaled on the way up from underflow.
    const double small = std::ldexp(1.0, -e128);
    for (int i = 1; i <= n; ++i) {
        p = p * i / n;
        if (p < small) {
            p = std::ldexp(p, e128);
            power_exponent -= e128;
        }
    }
    return std::ldexp(p, static_cast<int>(power_exponent));
}

} // namespace

double kolmogorov_sf(double z) {
    if (!(z > 0.0))
        return 1.0;
    if (z < 1.0)
        return 1.0 - kolmogorov_cdf_small(z);
    return kolmogorov_sf_large(z);
}

double kolmogorov_cdf(double z) {
    if (!(z > 0.0))
        return 0.0;
    if (z < 1.0)
        return kolmogorov_cdf_small(z);
    return 1.0 - kolmogorov_sf_large(z);
}

double kolmogorov_smirnov_sf(int n, double d) {
    if (n < 1)
        throw std::invalid_argument("kolmogorov_smirnov_sf: n must be positive");
    if (d >= 1.0)
        return 0.0;
    const double nd = n * d;
    if (nd <= 0.5)
        return 1.0;
    if (nd <= 1.0) {
        // P(D_n < d) = n!/nⁿ (2nd − 1)ⁿ, as a product that neither overflows nor underflows early.
        double p = 1.0;
        for (int i = 1; i <= n; ++i)
            p *= (static_cast<double>(i) / n) * (2.0 * nd - 1.0);
        return 1.0 - p;
    }
    if (nd >= n - 1.0)
        return 2.0 * std::pow(1.0 - d, n);
    if (nd * d >= 18.0)
        return kolmogorov_sf(std::sqrt(static_cast<double>(n)) * d);
    if (std::ceil(nd) > 160.0) {
        const double rn = std::sqrt(static_cast<double>(n));
        return kolmogorov_sf((rn + 0.12 + 0.11 / rn) * d);
    }
    return std::clamp(1.0 - durbin_cdf(n, d), 0.0, 1.0);
}

} // namespace cdem::stats
