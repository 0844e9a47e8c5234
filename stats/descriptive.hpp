// Descriptive statistics of one sample of a scalar (a crack-initiation load per realisation):
// moments, numpy's default quantiles, the empirical CDF.
//
// Sums run left to right over the sample in its given order (sorted copies where a function
// sorts), so a sample gives the same bits on every run and machine (ARCHITECTURE.md). NumPy sums
// pairwise, hence differences of a few ulps from numpy's mean and std.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace cdem::stats {

// The values of `sample` that are not NaN, in their order.
std::vector<double> drop_nan(std::span<const double> sample);

// Arithmetic mean; NaN for an empty sample.
double mean(std::span<const double> sample);

// Variance with ddof degrees of freedom removed: Σ (x − x̄)² / (n − ddof), two passes (the mean
// first) against the cancellation of Σ x² − n x̄². NaN when n ≤ ddof.
double variance(std::span<const double> sample, int ddof = 1);

// Square root of variance(sample, ddof).
double standard_deviation(std::span<const double> sample, int ddof = 1);

// Bias-corrected sample skewness, scipy.stats.skew(bias=False): the adjusted Fisher–Pearson
// coefficient G1 = g1 √(n (n − 1)) / (n − 2), with g1 = m3 / m2^{3/2} and m_k the central
// moments Σ (x − x̄)^k / n (Joanes & Gill 1998, "Comparing measures of sample skewness and
// kurtosis", The Statistician 47, 183–189). NaN when n < 3 or all values are equal.
double skewness(std::span<const double> sample);

// The p-quantile (0 ≤ p ≤ 1) of a sample, numpy.quantile's default "linear" method (Hyndman &
// Fan 1996, type 7): h = (n − 1) p, Q = x₍⌊h⌋₎ + (h − ⌊h⌋) (x₍⌊h⌋+1₎ − x₍⌊h⌋₎) on the sorted
// sample, the interpolation written as numpy writes it (from the upper neighbour when the
// weight is ≥ ½) so the result is numpy's to the last bit. Throws std::invalid_argument when
// the sample is empty or holds NaN, or p is outside [0, 1].
double quantile(std::span<const double> sample, double p);

// quantile() of a sample already sorted in ascending order (no copy, no sort).
double quantile_sorted(std::span<const double> sorted, double p);

// Median: quantile(sample, 0.5).
double median(std::span<const double> sample);

// A summary of a sample: the statistics of its non-NaN values (NaN marks a realisation that did
// not produce the quantity, e.g. one that never cracked), and how many NaN were dropped.
struct Summary {
    std::size_t n = 0;       // values used
    std::size_t dropped = 0; // NaN values ignored
    double mean = 0.0;
    double std = 0.0; // ddof = 1
    double cov = 0.0; // std / mean
    double median = 0.0;
    double q05 = 0.0, q25 = 0.0, q75 = 0.0, q95 = 0.0; // quantile(), numpy's default
    double skewness = 0.0;                             // skewness(), bias-corrected
    double min = 0.0, max = 0.0;
};

// Statistics that need more values than there are come out NaN (all of them for n = 0; std, cov
// for n < 2; skewness for n < 3).
Summary summarise(std::span<const double> sample);

// Empirical CDF: the distinct values x in ascending order and F(x) = #{xᵢ ≤ x} / n, the height
// of the step at each x (ties make one step). Throws std::invalid_argument on NaN.
struct Ecdf {
    std::vector<double> x;
    std::vector<double> f;
};
Ecdf ecdf(std::span<const double> sample);

} // namespace cdem::stats
