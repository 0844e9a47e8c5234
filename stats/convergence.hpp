// Convergence with the number of realisations: the running mean of a Monte Carlo estimate with
// its confidence interval, and the number of realisations a requested precision needs.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace cdem::stats {

// The mean of the first n realisations and its Student-t interval at that n.
struct ConvergencePoint {
    std::size_t n = 0;
    double mean = 0, low = 0, high = 0;
};

// For n = 2 .. m (m the number of non-NaN values; NaN values are dropped first, the order of the
// others kept): the mean x̄ₙ of the first n values and the t-interval
// x̄ₙ ± t_{n−1,(1+level)/2} sₙ/√n (Student 1908; sₙ the ddof-1 deviation of the first n values,
// t from boost::math::students_t; scipy.stats.t.interval(level, n − 1, x̄ₙ, sₙ/√n)). x̄ₙ is
// the running sum over n, the bits of mean() of the prefix; sₙ² from Welford's update of the
// sum of squared deviations (Welford 1962, Technometrics 4, 419–420), within rounding of the
// two-pass variance(). Empty when m < 2. Throws std::invalid_argument unless 0 < level < 1.
// The interval is pointwise: the band over all n is not a simultaneous confidence band, and it
// assumes the realisations independent (as they are, each with its own seed).
std::vector<ConvergencePoint> running_mean_ci(std::span<const double> sample, double level);

// The smallest n ≥ 2 with t_{n−1,(1+level)/2} · std/√n ≤ relative_half_width · |mean|: the
// number of realisations for which the t-interval's half-width is the requested fraction of the
// mean, with `mean` and `std` estimated from a pilot sample (the classical two-stage sample size,
// e.g. Law 2015, "Simulation Modeling and Analysis", 5th ed., §9.4.1; the pilot's estimates are
// taken as the truth, so the answer is itself uncertain). The left side decreases with n, so the
// search brackets the answer by doubling n from 2 and bisects to the exact smallest n.
// std = 0 gives 2. Returns 0 ("cannot say") when mean == 0, when any input is NaN or infinite,
// std < 0, relative_half_width ≤ 0, level outside (0, 1), or the answer exceeds 2⁵³.
std::size_t realisations_needed(double mean, double std, double relative_half_width, double level);

} // namespace cdem::stats
