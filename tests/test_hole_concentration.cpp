// The fit that reads the hole's stress concentration (core/hole_concentration.cpp): on samples
// of the exact Kirsch field it returns 3, 90° and 2; noise and a rotated load axis move it as
// they should.
#include "core/hole_concentration.hpp"
#include "test_seed.hpp"

#include <gtest/gtest.h>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>

#include <cmath>
#include <numbers>

namespace {

constexpr double pi = std::numbers::pi;

// σ_h/σ_h∞ of Kirsch, the load axis at angle `axis`.
double kirsch(double r_over_a, double theta, double axis) {
    return 1.0 - 2.0 * std::pow(r_over_a, -2.0) * std::cos(2.0 * (theta - axis));
}

std::vector<cdem::HoleSample> samples(double a, double axis, double noise, std::uint64_t seed) {
    boost::random::mt19937_64 engine(seed);
    boost::random::normal_distribution<double> gauss(0.0, noise > 0.0 ? noise : 1.0);
    std::vector<cdem::HoleSample> out;
    for (double r = 1.02 * a; r < 4.0 * a; r += 0.05 * a)
        for (int k = 0; k < 72; ++k) {
            const double theta = -pi + 2.0 * pi * (k + 0.5) / 72.0;
            const double value =
                0.5 * (kirsch(r / a, theta, axis) + (noise > 0.0 ? gauss(engine) : 0.0));
            out.push_back({2.0 + r * std::cos(theta), 1.0 + r * std::sin(theta), value});
        }
    return out;
}

TEST(HoleConcentration, ReadsTheKirschFieldExactly) {
    const double a = 0.3;
    const auto fit =
        cdem::fit_hole_concentration(samples(a, 0.0, 0.0, 1), 2.0, 1.0, a, 0.5, 1.2 * a, 3.0 * a);
    EXPECT_NEAR(fit.peak, 3.0, 1e-6);
    EXPECT_NEAR(fit.free_peak, 3.0, 1e-5);
    EXPECT_NEAR(fit.exponent, 2.0, 1e-5);
    EXPECT_NEAR(fit.far_field, 1.0, 1e-6);
    EXPECT_NEAR(fit.peak_angle, 90.0, 1e-6);
    EXPECT_NEAR(fit.residual_std, 0.0, 1e-6);
    EXPECT_GT(fit.samples, 1000);
    EXPECT_GT(fit.edge_samples, 0);
    EXPECT_GT(fit.edge_mean, 2.5); // the samples nearest the edge at ±90°, unfitted
}

TEST(HoleConcentration, FollowsARotatedLoadAxis) {
    const double a = 0.3;
    const auto fit = cdem::fit_hole_concentration(samples(a, pi / 6.0, 0.0, 1), 2.0, 1.0, a, 0.5,
                                                  1.2 * a, 3.0 * a);
    EXPECT_NEAR(fit.peak_angle, 120.0, 1e-5);
    EXPECT_NEAR(fit.peak, 3.0, 1e-6);
}

TEST(HoleConcentration, NoiseSpreadsButDoesNotBiasTheFit) {
    const double a = 0.3;
    const auto fit = cdem::fit_hole_concentration(samples(a, 0.0, 0.3, cdem::test::test_seed(7)),
                                                  2.0, 1.0, a, 0.5, 1.2 * a, 3.0 * a);
    EXPECT_NEAR(fit.peak, 3.0, 0.15);
    EXPECT_NEAR(fit.exponent, 2.0, 0.3);
    EXPECT_NEAR(fit.peak_angle, 90.0, 3.0);
    EXPECT_NEAR(fit.residual_std, 0.3, 0.03);
}

} // namespace
