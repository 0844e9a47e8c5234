// The statistics library (stats/) against SciPy and NumPy: reference values from
// tests/data/make_stats_fixtures.py (seeded samples, SciPy 1.10 / NumPy 1.24 of Debian 12),
// included as tests/data/stats_fixtures.hpp. Each tolerance is stated beside its assertion;
// every comparison prints its deviation ("[ deviation]" lines). Randomised tests print their
// seed and take another from CDEM_TEST_SEED.
#include "stats/bootstrap.hpp"
#include "stats/circular.hpp"
#include "stats/compare.hpp"
#include "stats/convergence.hpp"
#include "stats/damage_map.hpp"
#include "stats/descriptive.hpp"
#include "stats/envelope.hpp"
#include "stats/fits.hpp"
#include "stats/goodness.hpp"
#include "stats/kolmogorov.hpp"
#include "stats/proportions.hpp"
#include "stats/variance.hpp"

#include "data/stats_fixtures.hpp"
#include "test_seed.hpp"

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
#include <boost/random/uniform_real_distribution.hpp>
#include <boost/random/weibull_distribution.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <string>
#include <vector>

namespace fx = cdem::test::fixtures;
using namespace cdem::stats;

namespace {

template <std::size_t N>
std::vector<double> vec(const std::array<double, N>& a) {
    return {a.begin(), a.end()};
}

// |value − reference| ≤ rel_tol |reference| + abs_tol, with the deviation printed.
void expect_close(const std::string& what, double value, double reference, double rel_tol,
                  double abs_tol = 0.0) {
    const double dev = std::abs(value - reference);
    const double rel = reference != 0.0 ? dev / std::abs(reference) : dev;
    std::cout << "[ deviation] " << std::left << std::setw(52) << what << std::right
              << std::setprecision(3) << std::scientific << rel << " relative (" << dev
              << " absolute)" << std::defaultfloat << std::setprecision(6) << "\n";
    EXPECT_LE(dev, rel_tol * std::abs(reference) + abs_tol)
        << what << " = " << std::setprecision(17) << value << ", reference " << reference;
}

double mean_of(std::span<const double> s) {
    return mean(s);
}
double median_of(std::span<const double> s) {
    return median(s);
}

std::vector<double> normal_sample(std::size_t n, double mu, double sigma, std::uint64_t seed) {
    boost::random::mt19937_64 engine(seed);
    boost::random::normal_distribution<double> draw(mu, sigma);
    std::vector<double> x(n);
    for (double& v : x)
        v = draw(engine);
    return x;
}

} // namespace

// --- Descriptive ------------------------------------------------------------------------------

// mean, std, cov, skewness: 1e-13 relative — the same formulas, but NumPy sums pairwise and this
// library left to right, so the last few bits differ (n = 40: a few ulps). Quantiles, median,
// min and max: exact, numpy's interpolation is reproduced operation for operation.
TEST(Descriptive, SummaryMatchesNumpyAndScipy) {
    const Summary s = summarise(fx::weibull_a);
    EXPECT_EQ(s.n, static_cast<std::size_t>(fx::summary_a_n));
    EXPECT_EQ(s.dropped, 0u);
    expect_close("summary mean", s.mean, fx::summary_a_mean, 1e-13);
    expect_close("summary std (ddof 1)", s.std, fx::summary_a_std, 1e-13);
    expect_close("summary cov", s.cov, fx::summary_a_cov, 1e-13);
    expect_close("summary skewness (bias=False)", s.skewness, fx::summary_a_skewness, 1e-13);
    EXPECT_EQ(s.median, fx::summary_a_median);
    EXPECT_EQ(s.q05, fx::summary_a_q05);
    EXPECT_EQ(s.q25, fx::summary_a_q25);
    EXPECT_EQ(s.q75, fx::summary_a_q75);
    EXPECT_EQ(s.q95, fx::summary_a_q95);
    EXPECT_EQ(s.min, fx::summary_a_min);
    EXPECT_EQ(s.max, fx::summary_a_max);
}

// NaN values are dropped and counted; the rest as above (same tolerances).
TEST(Descriptive, SummaryIgnoresNan) {
    const Summary s = summarise(fx::with_nan);
    EXPECT_EQ(s.n, static_cast<std::size_t>(fx::summary_nan_n));
    EXPECT_EQ(s.dropped, fx::with_nan.size() - s.n);
    EXPECT_EQ(s.dropped, 3u);
    expect_close("summary (NaN dropped) mean", s.mean, fx::summary_nan_mean, 1e-13);
    expect_close("summary (NaN dropped) std", s.std, fx::summary_nan_std, 1e-13);
    expect_close("summary (NaN dropped) cov", s.cov, fx::summary_nan_cov, 1e-13);
    expect_close("summary (NaN dropped) skewness", s.skewness, fx::summary_nan_skewness, 1e-12);
    EXPECT_EQ(s.median, fx::summary_nan_median);
    EXPECT_EQ(s.q05, fx::summary_nan_q05);
    EXPECT_EQ(s.q25, fx::summary_nan_q25);
    EXPECT_EQ(s.q75, fx::summary_nan_q75);
    EXPECT_EQ(s.q95, fx::summary_nan_q95);
    EXPECT_EQ(s.min, fx::summary_nan_min);
    EXPECT_EQ(s.max, fx::summary_nan_max);
}

TEST(Descriptive, SmallSamplesGiveNanWhereUndefined) {
    const Summary empty = summarise(std::vector<double>{});
    EXPECT_EQ(empty.n, 0u);
    EXPECT_TRUE(std::isnan(empty.mean) && std::isnan(empty.median) && std::isnan(empty.max));
    const Summary one = summarise(std::vector<double>{3.0, fx::nan});
    EXPECT_EQ(one.n, 1u);
    EXPECT_EQ(one.dropped, 1u);
    EXPECT_EQ(one.mean, 3.0);
    EXPECT_EQ(one.median, 3.0);
    EXPECT_TRUE(std::isnan(one.std) && std::isnan(one.cov) && std::isnan(one.skewness));
    EXPECT_TRUE(std::isnan(skewness(std::vector<double>{2.0, 2.0, 2.0, 2.0})));
    EXPECT_THROW(quantile(std::vector<double>{}, 0.5), std::invalid_argument);
    EXPECT_THROW(quantile(std::vector<double>{1.0}, 1.5), std::invalid_argument);
    EXPECT_THROW(quantile(std::vector<double>{1.0, fx::nan}, 0.5), std::invalid_argument);
    EXPECT_THROW(ecdf(std::vector<double>{fx::nan}), std::invalid_argument);
}

// numpy.quantile (method "linear") at p = 0, 0.01, 0.1, 1/3, 0.5, 0.9, 0.975, 1: exact.
TEST(Descriptive, QuantileIsNumpysLinearMethod) {
    for (std::size_t i = 0; i < fx::quantile_p.size(); ++i)
        EXPECT_EQ(quantile(fx::weibull_a, fx::quantile_p[i]), fx::quantile_a[i])
            << "p = " << fx::quantile_p[i];
}

// Steps of the ECDF of a sample with ties (integers): exact (k/n in both).
TEST(Descriptive, EcdfHasOneStepPerDistinctValue) {
    const Ecdf e = ecdf(fx::tied_a);
    ASSERT_EQ(e.x.size(), fx::ecdf_x.size());
    for (std::size_t i = 0; i < e.x.size(); ++i) {
        EXPECT_EQ(e.x[i], fx::ecdf_x[i]);
        EXPECT_EQ(e.f[i], fx::ecdf_f[i]);
    }
}

// --- Bootstrap --------------------------------------------------------------------------------

// scipy.stats.bootstrap's own replicates (299 of the mean and of the median of 20 values, level
// 0.9) turned into intervals here. Percentile: 1e-12 relative (the same interpolation;
// np.percentile's q·100/100 may move p by an ulp). BCa: 1e-12 relative — the jackknife means
// are summed in another order than NumPy's, which may move a by ~1e-15, and the bounds with it
// through Φ and the interpolation.
TEST(Bootstrap, IntervalsFromScipysReplicatesMatchScipy) {
    const std::vector<double> x = vec(fx::boot_sample);
    struct Case {
        const char* name;
        Statistic statistic;
        std::vector<double> replicates;
        double p_low, p_high, bca_low, bca_high;
    };
    const Case cases[] = {
        {"mean", mean_of, vec(fx::boot_mean_replicates), fx::boot_mean_percentile_low,
         fx::boot_mean_percentile_high, fx::boot_mean_bca_low, fx::boot_mean_bca_high},
        {"median", median_of, vec(fx::boot_median_replicates), fx::boot_median_percentile_low,
         fx::boot_median_percentile_high, fx::boot_median_bca_low, fx::boot_median_bca_high},
    };
    for (const Case& c : cases) {
        const std::string name = std::string("bootstrap ") + c.name;
        const BootstrapCi p = interval_from_replicates(x, c.statistic, c.replicates, fx::boot_level,
                                                       CiMethod::percentile);
        expect_close(name + " percentile low", p.low, c.p_low, 1e-12);
        expect_close(name + " percentile high", p.high, c.p_high, 1e-12);
        const BootstrapCi b =
            interval_from_replicates(x, c.statistic, c.replicates, fx::boot_level, CiMethod::bca);
        expect_close(name + " BCa low", b.low, c.bca_low, 1e-12);
        expect_close(name + " BCa high", b.high, c.bca_high, 1e-12);
        EXPECT_EQ(b.resamples, c.replicates.size());
        EXPECT_EQ(b.estimate, c.statistic(x));
    }
}

// Same sample, statistic and seed: the same bits; another seed: another interval.
TEST(Bootstrap, IsReproducibleForASeedAndChangesWithIt) {
    const std::vector<double> x = vec(fx::weibull_a);
    const BootstrapCi a = bootstrap_ci(x, mean_of, 0.95, 999, 42, CiMethod::bca);
    const BootstrapCi b = bootstrap_ci(x, mean_of, 0.95, 999, 42, CiMethod::bca);
    const BootstrapCi c = bootstrap_ci(x, mean_of, 0.95, 999, 43, CiMethod::bca);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.low), std::bit_cast<std::uint64_t>(b.low));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.high), std::bit_cast<std::uint64_t>(b.high));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a.acceleration),
              std::bit_cast<std::uint64_t>(b.acceleration));
    EXPECT_NE(a.low, c.low);
    EXPECT_NE(a.high, c.high);
    EXPECT_EQ(a.acceleration, c.acceleration); // the jackknife does not resample
    EXPECT_LT(a.low, a.estimate);
    EXPECT_GT(a.high, a.estimate);
    const std::vector<double> r1 = bootstrap_replicates(x, mean_of, 50, 7);
    const std::vector<double> r2 = bootstrap_replicates(x, mean_of, 50, 7);
    EXPECT_EQ(r1, r2);
}

// For the mean of a large normal sample (n = 400) the BCa interval tends to the t-interval
// x̄ ± t_{0.975, n−1} s/√n: both bounds within 2 % of the t-interval's width. The bootstrap's
// own error with 40 000 resamples, in units of the width (3.92 standard errors): the 2.5 %
// quantile of the replicates, √(0.025 · 0.975 / B) / φ(1.96) / 3.92 = 0.34 %, and z0 from the
// fraction of replicates below x̄, which moves both bounds by 2 z0 standard errors with z0's sd
// √(2π) · 0.5/√B, 0.32 %: together ~0.5 %, so 2 % is ~4 sd. The t-interval is wider than the
// bootstrap's x̄ ± z σ̂_ddof0/√n by 0.2 % of the width. Over the default seed and seeds 1–10 the
// bounds were off by at most 1.1 % of the width.
TEST(Bootstrap, BcaAgreesWithTheTIntervalOnALargeNormalSample) {
    const std::uint64_t seed = cdem::test::test_seed(20240611);
    const std::vector<double> x = normal_sample(400, 50.0, 4.0, seed);
    const BootstrapCi ci = bootstrap_ci(x, mean_of, 0.95, 40000, seed + 1, CiMethod::bca);
    const auto n = static_cast<double>(x.size());
    const double t =
        boost::math::quantile(boost::math::students_t_distribution<double>(n - 1.0), 0.975);
    const double half = t * standard_deviation(x, 1) / std::sqrt(n);
    const double m = mean(x);
    const double width = 2.0 * half;
    std::cout << "[ bca vs t ] BCa [" << ci.low << ", " << ci.high << "], t [" << m - half << ", "
              << m + half << "], z0 " << ci.bias_correction << ", a " << ci.acceleration
              << "; bounds off by " << 100.0 * std::abs(ci.low - (m - half)) / width << " % and "
              << 100.0 * std::abs(ci.high - (m + half)) / width << " % of the width\n";
    expect_close("BCa low vs t-interval (of width)", ci.low, m - half, 0.0, 0.02 * width);
    expect_close("BCa high vs t-interval (of width)", ci.high, m + half, 0.0, 0.02 * width);
}

// Coverage of the 95 % percentile interval of the mean of a normal sample of 30 (999 resamples)
// over 2000 seeded repetitions, within [0.92, 0.98]. At n = 30 the percentile interval is about
// x̄ ± 1.96 σ̂/√n with σ̂ the ddof-0 deviation: coverage ≈ P(|t₂₉| < 1.96 √(29/30)) = 0.936.
// Binomial error with 2000 repetitions: sd 0.0055, so 0.92 is 2.96 sd below and 0.98 is 8 sd
// above; a correct implementation fails with another CDEM_TEST_SEED about once in 550 (SciPy's
// binom). With 400 repetitions the sd would be 0.012 and 0.92 only 1.3 sd away: a failure for
// one seed in 12. 2000 × 999 resamples take ~2.5 s optimised, ~22 s under the sanitizers.
TEST(Bootstrap, PercentileIntervalCoversTheMeanOfANormalSample) {
    const std::uint64_t seed = cdem::test::test_seed(20240612);
    constexpr int repetitions = 2000;
    constexpr double mu = 10.0;
    int covered = 0;
    const auto start = std::chrono::steady_clock::now();
    for (int r = 0; r < repetitions; ++r) {
        const std::vector<double> x = normal_sample(30, mu, 2.0, seed + 2 * r);
        const BootstrapCi ci =
            bootstrap_ci(x, mean_of, 0.95, 999, seed + 2 * r + 1, CiMethod::percentile);
        covered += (ci.low <= mu && mu <= ci.high) ? 1 : 0;
    }
    const double coverage = static_cast<double>(covered) / repetitions;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "[ coverage ] " << coverage << " over " << repetitions << " repetitions ("
              << seconds << " s)\n";
    EXPECT_GE(coverage, 0.92);
    EXPECT_LE(coverage, 0.98);
}

// --- Fits -------------------------------------------------------------------------------------

namespace {

struct WeibullReference {
    const char* name;
    std::vector<double> sample;
    double m, scale, loglik, m_low, m_high, scale_low, scale_high;
    double scipy_m, scipy_scale, scipy_loglik;
};

std::vector<WeibullReference> weibull_references() {
    return {
        {"weibull sample", vec(fx::weibull_a), fx::weibull_fit_a_m, fx::weibull_fit_a_scale,
         fx::weibull_fit_a_loglik, fx::weibull_fit_a_m_low, fx::weibull_fit_a_m_high,
         fx::weibull_fit_a_scale_low, fx::weibull_fit_a_scale_high, fx::weibull_fit_a_scipy_fit_m,
         fx::weibull_fit_a_scipy_fit_scale, fx::weibull_fit_a_scipy_fit_loglik},
        {"normal sample", vec(fx::normal_sample), fx::weibull_fit_normal_m,
         fx::weibull_fit_normal_scale, fx::weibull_fit_normal_loglik, fx::weibull_fit_normal_m_low,
         fx::weibull_fit_normal_m_high, fx::weibull_fit_normal_scale_low,
         fx::weibull_fit_normal_scale_high, fx::weibull_fit_normal_scipy_fit_m,
         fx::weibull_fit_normal_scipy_fit_scale, fx::weibull_fit_normal_scipy_fit_loglik},
        {"lognormal sample", vec(fx::lognormal_sample), fx::weibull_fit_lognormal_m,
         fx::weibull_fit_lognormal_scale, fx::weibull_fit_lognormal_loglik,
         fx::weibull_fit_lognormal_m_low, fx::weibull_fit_lognormal_m_high,
         fx::weibull_fit_lognormal_scale_low, fx::weibull_fit_lognormal_scale_high,
         fx::weibull_fit_lognormal_scipy_fit_m, fx::weibull_fit_lognormal_scipy_fit_scale,
         fx::weibull_fit_lognormal_scipy_fit_loglik},
    };
}

} // namespace

// The MLE against the root of the same likelihood equation found by SciPy's brentq (xtol 1e-15)
// and the likelihood from scipy.stats.weibull_min.logpdf: m, λ, ln L 1e-12 relative (both
// solve to machine precision; the sums are formed in another order). Wald intervals from the
// closed-form observed information, which the script checks against a finite-difference Hessian
// of SciPy's log-likelihood (to 1e-5): 1e-12 relative.
// Against scipy.stats.weibull_min.fit(floc=0), a Nelder–Mead optimiser stopping at ~1e-5: the
// likelihood here is at least SciPy's (to 1e-12 relative) and the parameters within 1e-4.
TEST(Fits, WeibullMatchesScipy) {
    for (const WeibullReference& r : weibull_references()) {
        const WeibullFit f = weibull_fit(r.sample);
        const std::string n = std::string("weibull fit, ") + r.name;
        std::cout << "[ weibull  ] " << r.name << ": m " << f.modulus << ", scale " << f.scale
                  << ", " << f.iterations << " iterations\n";
        expect_close(n + " m", f.modulus, r.m, 1e-12);
        expect_close(n + " scale", f.scale, r.scale, 1e-12);
        expect_close(n + " log L", f.log_likelihood, r.loglik, 1e-12);
        expect_close(n + " m CI low", f.modulus_ci.low, r.m_low, 1e-12);
        expect_close(n + " m CI high", f.modulus_ci.high, r.m_high, 1e-12);
        expect_close(n + " scale CI low", f.scale_ci.low, r.scale_low, 1e-12);
        expect_close(n + " scale CI high", f.scale_ci.high, r.scale_high, 1e-12);
        EXPECT_GE(f.log_likelihood, r.scipy_loglik - 1e-12 * std::abs(r.scipy_loglik)) << n;
        expect_close(n + " m vs weibull_min.fit", f.modulus, r.scipy_m, 1e-4);
        expect_close(n + " scale vs weibull_min.fit", f.scale, r.scipy_scale, 1e-4);
    }
}

// Normal and log-normal MLEs (scipy.stats.norm.fit, lognorm.fit(floc=0)) and their
// log-likelihoods: 1e-12 relative (closed forms; summation order only). The AIC choice is
// SciPy's.
TEST(Fits, NormalAndLognormalMatchScipyAndAicPicksTheSame) {
    struct Case {
        const char* name;
        std::vector<double> x;
        double mean, sigma, ll_n, mu, s, ll_ln;
        std::string_view best;
    };
    const Case cases[] = {
        {"weibull sample", vec(fx::weibull_a), fx::weibull_fit_a_normal_mean,
         fx::weibull_fit_a_normal_sigma, fx::weibull_fit_a_normal_loglik,
         fx::weibull_fit_a_lognormal_mu, fx::weibull_fit_a_lognormal_sigma,
         fx::weibull_fit_a_lognormal_loglik, fx::weibull_fit_a_best},
        {"normal sample", vec(fx::normal_sample), fx::weibull_fit_normal_normal_mean,
         fx::weibull_fit_normal_normal_sigma, fx::weibull_fit_normal_normal_loglik,
         fx::weibull_fit_normal_lognormal_mu, fx::weibull_fit_normal_lognormal_sigma,
         fx::weibull_fit_normal_lognormal_loglik, fx::weibull_fit_normal_best},
        {"lognormal sample", vec(fx::lognormal_sample), fx::weibull_fit_lognormal_normal_mean,
         fx::weibull_fit_lognormal_normal_sigma, fx::weibull_fit_lognormal_normal_loglik,
         fx::weibull_fit_lognormal_lognormal_mu, fx::weibull_fit_lognormal_lognormal_sigma,
         fx::weibull_fit_lognormal_lognormal_loglik, fx::weibull_fit_lognormal_best},
    };
    for (const Case& c : cases) {
        const std::string n = c.name;
        const NormalFit nf = normal_fit(c.x);
        expect_close(n + " normal mean", nf.mean, c.mean, 1e-12);
        expect_close(n + " normal sigma", nf.sigma, c.sigma, 1e-12);
        expect_close(n + " normal log L", nf.log_likelihood, c.ll_n, 1e-12);
        const LognormalFit lf = lognormal_fit(c.x);
        expect_close(n + " lognormal mu", lf.mu, c.mu, 1e-12);
        expect_close(n + " lognormal sigma", lf.sigma, c.s, 1e-12);
        expect_close(n + " lognormal log L", lf.log_likelihood, c.ll_ln, 1e-12);
        const FitComparison cmp = compare_fits(c.x, 0.95);
        EXPECT_EQ(family_name(cmp.best), c.best) << n;
        EXPECT_EQ(cmp.aic_normal, aic(nf.log_likelihood, 2));
        // the Weibull intervals follow the level asked for
        const FitComparison at90 = compare_fits(c.x, 0.90);
        const WeibullFit w90 = weibull_fit(c.x, 0.90);
        EXPECT_EQ(at90.weibull.modulus_ci.low, w90.modulus_ci.low) << n;
        EXPECT_EQ(at90.weibull.scale_ci.high, w90.scale_ci.high) << n;
        EXPECT_GT(at90.weibull.modulus_ci.low, cmp.weibull.modulus_ci.low) << n;
    }
    EXPECT_EQ(aic(-10.0, 2), 24.0);
}

// m = 8, λ = 200 from 20 000 values drawn with Boost.Random's weibull_distribution: within 2 %.
// The standard errors are ~0.78 m/√n = 0.55 % of m and ~1.05/(m√n) = 0.09 % of λ, so 2 % is 3.6
// and 21 of them; the true values also lie within 4 standard errors of the estimates.
TEST(Fits, WeibullRecoversKnownParameters) {
    const std::uint64_t seed = cdem::test::test_seed(20240613);
    boost::random::mt19937_64 engine(seed);
    boost::random::weibull_distribution<double> draw(8.0, 200.0);
    std::vector<double> x(20000);
    for (double& v : x)
        v = draw(engine);
    const WeibullFit f = weibull_fit(x);
    std::cout << "[ weibull  ] m " << f.modulus << " [" << f.modulus_ci.low << ", "
              << f.modulus_ci.high << "], scale " << f.scale << " [" << f.scale_ci.low << ", "
              << f.scale_ci.high << "], " << f.iterations << " iterations\n";
    expect_close("weibull recovery m", f.modulus, 8.0, 0.02);
    expect_close("weibull recovery scale", f.scale, 200.0, 0.02);
    EXPECT_LT(std::abs(std::log(f.modulus / 8.0)), 4.0 * f.se_log_modulus);
    EXPECT_LT(std::abs(std::log(f.scale / 200.0)), 4.0 * f.se_log_scale);
}

TEST(Fits, RejectsSamplesWithoutALikelihood) {
    EXPECT_THROW(weibull_fit(std::vector<double>{1.0}), std::invalid_argument);
    EXPECT_THROW(weibull_fit(std::vector<double>{2.0, 2.0, 2.0}), std::invalid_argument);
    EXPECT_THROW(weibull_fit(std::vector<double>{2.0, -1.0, 3.0}), std::invalid_argument);
    EXPECT_THROW(lognormal_fit(std::vector<double>{2.0, 0.0}), std::invalid_argument);
}

// --- Goodness of fit --------------------------------------------------------------------------

// scipy.stats.kstest's D against a fixed normal: 1e-14 relative (one CDF evaluation apart,
// Boost's erfc against Cephes'). Against the fitted Weibull: 1e-11 (the fits agree to ~1e-14
// and D moves with them). A² (scipy.stats.anderson, normal with the ddof-1 deviation; for the
// Weibull the same formula on weibull_min.logcdf/logsf): 1e-12 and 1e-11 (a sum of n logs,
// each to an ulp or so, less −n).
TEST(Goodness, KsAndAndersonDarlingMatchScipy) {
    const auto normal =
        boost::math::normal_distribution<double>(fx::ks_fixed_mean, fx::ks_fixed_sigma);
    const double d =
        ks_statistic(fx::normal_sample, [&](double x) { return boost::math::cdf(normal, x); });
    expect_close("KS D, fixed normal", d, fx::ks_normal_fixed, 1e-14);
    const WeibullFit wf = weibull_fit(fx::weibull_a);
    expect_close("KS D, fitted Weibull", ks_statistic(fx::weibull_a, wf), fx::ks_weibull_fitted,
                 1e-11);
    const NormalFit nf = normal_fit(fx::normal_sample);
    const auto fitted =
        boost::math::normal_distribution<double>(nf.mean, standard_deviation(fx::normal_sample, 1));
    const double a2 = anderson_darling(
        fx::normal_sample, [&](double x) { return boost::math::cdf(fitted, x); },
        [&](double x) { return boost::math::cdf(boost::math::complement(fitted, x)); });
    expect_close("A2, normal (anderson)", a2, fx::ad_normal, 1e-12);
    expect_close("A2, fitted Weibull", anderson_darling(fx::weibull_a, wf), fx::ad_weibull_fitted,
                 1e-11);
}

// The parametric bootstrap keeps a Weibull sample (p > 0.05 for both statistics: the data were
// drawn from a Weibull distribution, and the seed is fixed, so this is a fixed number) and
// rejects a bimodal one (p ≤ 1/(B+1) · 3: D and A² of the data beyond nearly every replicate);
// same seed, same p-values.
TEST(Goodness, WeibullParametricBootstrapSeparatesWeibullFromBimodal) {
    const WeibullGof w = weibull_gof_bootstrap(fx::weibull_a, 199, 11);
    const WeibullGof b = weibull_gof_bootstrap(fx::bimodal, 199, 11);
    std::cout << "[ gof      ] Weibull sample: D " << w.ks << " p " << w.ks_p << ", A2 " << w.ad
              << " p " << w.ad_p << "; bimodal: D " << b.ks << " p " << b.ks_p << ", A2 " << b.ad
              << " p " << b.ad_p << "\n";
    EXPECT_GT(w.ks_p, 0.05);
    EXPECT_GT(w.ad_p, 0.05);
    EXPECT_LE(b.ks_p, 3.0 / 200.0);
    EXPECT_LE(b.ad_p, 3.0 / 200.0);
    const WeibullGof again = weibull_gof_bootstrap(fx::weibull_a, 199, 11);
    EXPECT_EQ(again.ks_p, w.ks_p);
    EXPECT_EQ(again.ad_p, w.ad_p);
}

// --- Kolmogorov–Smirnov distributions ---------------------------------------------------------

// scipy.special.kolmogorov and kstwobign.cdf: 1e-13 relative, or 1e-16 absolute for the tiny
// tails (the series are summed to ~1e-17 of their value).
TEST(Kolmogorov, LimitLawMatchesScipy) {
    for (const auto& c : fx::kolmogorov_cases) {
        expect_close("kolmogorov sf z=" + std::to_string(c.z), kolmogorov_sf(c.z), c.sf, 1e-13,
                     1e-16);
        expect_close("kolmogorov cdf z=" + std::to_string(c.z), kolmogorov_cdf(c.z), c.cdf, 1e-13,
                     1e-16);
    }
}

// scipy.stats.kstwo.sf(d, n). SciPy evaluates the exact law for n ≤ 140 (Durbin's matrix, the
// Pomeranz recursion, exact formulas): 1e-11 relative. For n > 140 it switches to Pelz–Good's
// expansion or to twice the one-sided tail, approximations good to ~1e-6: 2e-5 relative there.
TEST(Kolmogorov, FiniteSampleLawMatchesKstwo) {
    for (const auto& c : fx::kstwo_cases) {
        const double tol = c.n <= 140 ? 1e-11 : 2e-5;
        expect_close("kstwo n=" + std::to_string(c.n) + " d=" + std::to_string(c.d),
                     kolmogorov_smirnov_sf(c.n, c.d), c.sf, tol);
    }
    EXPECT_EQ(kolmogorov_smirnov_sf(10, 0.04), 1.0);
    EXPECT_EQ(kolmogorov_smirnov_sf(10, 1.0), 0.0);
}

// --- Two samples ------------------------------------------------------------------------------

// scipy.stats.mannwhitneyu(method="asymptotic"): U exact (a sum of half-integers), p 1e-12
// relative (Boost's erfc against Cephes'), effect sizes exact (the same divisions).
// scipy.stats.ks_2samp(method="asymp"): D exact, p 1e-11 relative (kstwo at n_e = 16 and 14,
// exact in SciPy too); the limit law (scipy.special.kolmogorov) 1e-13. Cohen's d: 1e-12
// (summation order).
TEST(TwoSample, MannWhitneyKsAndCohenMatchScipy) {
    struct Case {
        const char* name;
        std::vector<double> x, y;
        double u, u_p, cles, rb, ks_d, ks_p, ks_p_limit, cohen;
    };
    const Case cases[] = {
        {"no ties", vec(fx::weibull_a), vec(fx::weibull_b), fx::two_weibull_u, fx::two_weibull_u_p,
         fx::two_weibull_cles, fx::two_weibull_rank_biserial, fx::two_weibull_ks_d,
         fx::two_weibull_ks_p, fx::two_weibull_ks_p_limit, fx::two_weibull_cohen_d},
        {"ties", vec(fx::tied_a), vec(fx::tied_b), fx::two_tied_u, fx::two_tied_u_p,
         fx::two_tied_cles, fx::two_tied_rank_biserial, fx::two_tied_ks_d, fx::two_tied_ks_p,
         fx::two_tied_ks_p_limit, fx::two_tied_cohen_d},
    };
    for (const Case& c : cases) {
        const std::string n = c.name;
        const MannWhitney mw = mann_whitney(c.x, c.y);
        EXPECT_EQ(mw.u, c.u) << n;
        expect_close("mann-whitney p, " + n, mw.p_value, c.u_p, 1e-12);
        EXPECT_EQ(mw.cles, c.cles) << n;
        expect_close("rank-biserial, " + n, mw.rank_biserial, c.rb, 1e-15);
        const KsTwoSample ks = ks_two_sample(c.x, c.y);
        EXPECT_EQ(ks.d, c.ks_d) << n;
        expect_close("ks_2samp p, " + n, ks.p_value, c.ks_p, 1e-11);
        expect_close("ks_2samp limit p, " + n, ks.p_limit, c.ks_p_limit, 1e-13);
        expect_close("cohen d, " + n, cohen_d(c.x, c.y), c.cohen, 1e-12);
    }
    // Swapping the samples mirrors U and the effect sizes, and keeps the p-values.
    const MannWhitney ab = mann_whitney(fx::weibull_a, fx::weibull_b);
    const MannWhitney ba = mann_whitney(fx::weibull_b, fx::weibull_a);
    EXPECT_EQ(ab.u + ba.u, static_cast<double>(fx::weibull_a.size() * fx::weibull_b.size()));
    EXPECT_EQ(ab.p_value, ba.p_value);
    EXPECT_EQ(ab.rank_biserial, -ba.rank_biserial);
}

// --- Exact small-sample tests ------------------------------------------------------------------

// The samples of a case, from the flat fixture array.
template <std::size_t N>
std::span<const double> part(const std::array<double, N>& a, int offset, int size) {
    return std::span<const double>(a).subspan(static_cast<std::size_t>(offset),
                                              static_cast<std::size_t>(size));
}

// scipy.stats.ks_2samp: D within two ulps (SciPy's exact path reports h/L instead of
// i/n₁ − j/n₂, a rounding apart); p_exact 1e-13 relative against the exact fraction counted with
// big integers in the fixture script (the lattice recursion rounds O(n₁n₂) convex combinations
// of positive terms: observed ≲ 4e-16), and 1e-12 (plus 1e-15 absolute, for p near 0) against
// SciPy's method="exact" and default — the same recursion, observed bit for bit; the asymptotic
// p_value unchanged (1e-11 as above).
TEST(TwoSample, ExactKsMatchesScipyAndTheCountedFraction) {
    for (const auto& c : fx::ks_exact_cases) {
        const auto x = part(fx::ks_exact_values, c.x_off, c.n1);
        const auto y = part(fx::ks_exact_values, c.y_off, c.n2);
        const std::string n = "ks exact " + std::to_string(c.n1) + "x" + std::to_string(c.n2);
        const KsTwoSample ks = ks_two_sample(x, y);
        // SciPy's exact path reports D snapped to the lattice, h / lcm(n₁, n₂); d is i/n₁ − j/n₂.
        expect_close(n + " D vs scipy's h/L", ks.d, c.d, 5e-16);
        expect_close(n + " p_exact vs fraction", ks.p_exact, c.p_fraction, 1e-13);
        expect_close(n + " p_exact vs scipy exact", ks.p_exact, c.p_exact, 1e-12, 1e-15);
        expect_close(n + " p_value_auto vs scipy default", ks.p_value_auto, c.p_default, 1e-12,
                     1e-15);
        expect_close(n + " p_value (asymp) unchanged", ks.p_value, c.p_asymp, 1e-11, 1e-300);
        // The exact law does not depend on which sample comes first.
        EXPECT_EQ(ks_two_sample(y, x).p_exact, ks.p_exact) << n;
    }
    // D = 1 happens for the two arrangements with the samples apart: 2 / C(n₁ + n₂, n₁).
    expect_close("ks exact D=1, 6x6 (2/924)", ks_two_sample_exact_p(6, 6, 1.0), 2.0 / 924.0, 1e-15);
    expect_close("ks exact D=1, 5x7 (2/792)", ks_two_sample_exact_p(5, 7, 1.0), 2.0 / 792.0, 1e-15);
    EXPECT_EQ(ks_two_sample_exact_p(7, 11, 0.0), 1.0);
    EXPECT_EQ(ks_two_sample_exact_p(4, 4, 0.25), 1.0); // h = 1: every path leaves the diagonal
    // Past SciPy's MAX_AUTO_N (on the larger size) the default is the asymptotic value.
    std::vector<double> big(10001), small{-0.5, 0.25, 0.75};
    for (std::size_t i = 0; i < big.size(); ++i)
        big[i] = static_cast<double>(i) / 10000.0;
    const KsTwoSample large = ks_two_sample(big, small);
    EXPECT_TRUE(std::isnan(large.p_exact));
    EXPECT_EQ(large.p_value_auto, large.p_value);
    big.pop_back();
    EXPECT_FALSE(std::isnan(ks_two_sample(big, small).p_exact));
    EXPECT_THROW(ks_two_sample_exact_p(0, 3, 0.5), std::invalid_argument);
}

// scipy.stats.mannwhitneyu: U exact; the asymptotic p unchanged (1e-12 as above); p_exact 1e-14
// relative against the exact fraction (integer counts, one division: a few ulps) and 1e-12
// against SciPy's method="exact" and default (SciPy sums pmf values rounded one by one). NaN
// where SciPy's "auto" is asymptotic: both sizes above 8, or ties.
TEST(TwoSample, ExactMannWhitneyMatchesScipyAndTheCountedFraction) {
    for (const auto& c : fx::mw_exact_cases) {
        const auto x = part(fx::mw_exact_values, c.x_off, c.n1);
        const auto y = part(fx::mw_exact_values, c.y_off, c.n2);
        const std::string n = "mwu exact " + std::to_string(c.n1) + "x" + std::to_string(c.n2);
        const MannWhitney mw = mann_whitney(x, y);
        EXPECT_EQ(mw.u, c.u) << n;
        expect_close(n + " p_value (asymptotic) unchanged", mw.p_value, c.p_asymp, 1e-12);
        if (c.exact_used != 0) {
            expect_close(n + " p_exact vs fraction", mw.p_exact, c.p_fraction, 1e-14);
            expect_close(n + " p_exact vs scipy exact", mw.p_exact, c.p_exact, 1e-12);
        } else {
            EXPECT_TRUE(std::isnan(mw.p_exact)) << n;
        }
        expect_close(n + " p_value_auto vs scipy default", mw.p_value_auto, c.p_default, 1e-12);
        const MannWhitney swapped = mann_whitney(y, x);
        EXPECT_EQ(swapped.p_value_auto, mw.p_value_auto) << n;
    }
    // Closed forms: U = 0 with 5 and 5 values, 2 / C(10, 5); at the centre p = 1.
    expect_close("mwu exact 5x5 U=0 (2/252)", mann_whitney_exact_p(5, 5, 0.0), 2.0 / 252.0, 1e-15);
    EXPECT_EQ(mann_whitney_exact_p(6, 8, 24.0), 1.0);
    EXPECT_EQ(mann_whitney_exact_p(3, 9, 4.0), mann_whitney_exact_p(9, 3, 23.0));
    // SciPy takes the exact law at min(n₁, n₂) = 8 (its code tests n > 8, not n ≥ 8).
    std::vector<double> a(8), b(8);
    for (std::size_t i = 0; i < 8; ++i) {
        a[i] = static_cast<double>(2 * i);
        b[i] = static_cast<double>(2 * i) + 1.5;
    }
    EXPECT_FALSE(std::isnan(mann_whitney(a, b).p_exact));
    // Counts past 10³⁰ are not attempted.
    EXPECT_TRUE(std::isnan(mann_whitney_exact_p(100, 100, 4000.0)));
    EXPECT_THROW(mann_whitney_exact_p(3, 4, 13.0), std::invalid_argument);
}

// scipy.stats.wilcoxon(x, y) on the pairs without NaN: n and w exact; the exact p-values are
// dyadic fractions k/2ⁿ⁻¹ (n ≤ 50) computed exactly on both sides, so they must be equal (to
// the counted fraction too); the normal approximation 1e-12 relative (Boost's erfc against
// Cephes'); the matched rank-biserial 1e-15 (one division of exact sums); the median of the
// differences exact (numpy's median, operation for operation).
TEST(Paired, WilcoxonMatchesScipy) {
    for (const auto& c : fx::wx_cases) {
        const auto x = part(fx::wx_values, c.x_off, c.size);
        const auto y = part(fx::wx_values, c.y_off, c.size);
        const std::string n = "wilcoxon " + std::to_string(c.size) + " pairs";
        const Wilcoxon w = wilcoxon_signed_rank(x, y);
        EXPECT_EQ(w.n, static_cast<std::size_t>(c.n)) << n;
        EXPECT_EQ(w.w, c.w) << n;
        EXPECT_EQ(w.exact, c.exact != 0) << n;
        if (w.exact) {
            expect_close(n + " exact p", w.p_value, c.p, 0.0);
            expect_close(n + " exact p vs fraction", w.p_value, c.p_fraction, 0.0);
        } else {
            expect_close(n + " normal-approximation p", w.p_value, c.p, 1e-12);
        }
        expect_close(n + " matched rank-biserial", w.matched_rank_biserial, c.rank_biserial, 1e-15);
        EXPECT_EQ(w.median_difference, c.median_difference) << n;
        // Swapping the samples mirrors the signs and keeps the test.
        const Wilcoxon s = wilcoxon_signed_rank(y, x);
        EXPECT_EQ(s.w, w.w) << n;
        EXPECT_EQ(s.p_value, w.p_value) << n;
        EXPECT_EQ(s.matched_rank_biserial, -w.matched_rank_biserial) << n;
        EXPECT_EQ(s.median_difference, -w.median_difference) << n;
    }
    // With tied |d| and no zeros SciPy 1.10's default applies the no-ties exact law to int(W+);
    // here (as in later SciPy) the tie-corrected normal approximation: the values differ.
    const auto& tied = fx::wx_cases[7];
    ASSERT_EQ(tied.exact, 0);
    EXPECT_NE(wilcoxon_signed_rank(part(fx::wx_values, tied.x_off, tied.size),
                                   part(fx::wx_values, tied.y_off, tied.size))
                  .p_value,
              tied.p_scipy_default);
    // Closed forms: all six differences positive, 2 / 2⁶; the centre of the law, 1.
    EXPECT_EQ(wilcoxon_exact_p(6, 0.0), 2.0 / 64.0);
    EXPECT_EQ(wilcoxon_exact_p(6, 21.0), 2.0 / 64.0);
    EXPECT_EQ(wilcoxon_exact_p(7, 14.0), 1.0);
    EXPECT_THROW(wilcoxon_exact_p(4, 11.0), std::invalid_argument);
    // All differences zero: nothing to test.
    const std::vector<double> same{1.0, 2.0, 3.0};
    const Wilcoxon none = wilcoxon_signed_rank(same, same);
    EXPECT_EQ(none.n, 0u);
    EXPECT_EQ(none.p_value, 1.0);
    EXPECT_FALSE(none.exact);
    const std::vector<double> two{1.0, 2.0}, nans{std::nan(""), std::nan("")};
    EXPECT_THROW(wilcoxon_signed_rank(same, two), std::invalid_argument);
    EXPECT_THROW(wilcoxon_signed_rank(two, nans), std::invalid_argument);
}

// --- Proportions ------------------------------------------------------------------------------

// scipy.stats.binomtest(k, n).proportion_ci(method="wilson"): 1e-14 absolute (the same closed
// form; Φ⁻¹ from Boost against Cephes' ndtri).
TEST(Proportions, WilsonMatchesScipy) {
    for (const auto& c : fx::wilson_cases) {
        const Interval i = wilson_interval(c.k, c.n, c.level);
        const std::string n = "wilson " + std::to_string(c.k) + "/" + std::to_string(c.n);
        expect_close(n + " low", i.low, c.low, 0.0, 1e-14);
        expect_close(n + " high", i.high, c.high, 0.0, 1e-14);
    }
    EXPECT_THROW(wilson_interval(5, 4), std::invalid_argument);
}

// scipy.stats.fisher_exact, two-sided: odds ratio exact, p 1e-12 relative (hypergeometric
// probabilities from Boost against SciPy's, summed in another order).
TEST(Proportions, FisherExactMatchesScipy) {
    for (const auto& c : fx::fisher_cases) {
        const FisherExact f = fisher_exact(c.a, c.b, c.c, c.d);
        const std::string n = "fisher [[" + std::to_string(c.a) + "," + std::to_string(c.b) +
                              "],[" + std::to_string(c.c) + "," + std::to_string(c.d) + "]]";
        EXPECT_EQ(f.odds_ratio, c.odds_ratio) << n;
        expect_close(n + " p", f.p_value, c.p, 1e-12);
    }
    const FisherExact empty = fisher_exact(0, 0, 3, 4);
    EXPECT_TRUE(std::isnan(empty.odds_ratio));
    EXPECT_EQ(empty.p_value, 1.0);
    EXPECT_EQ(fisher_exact(3, 0, 0, 4).odds_ratio, fx::inf);
}

// The realisations a proportion needs: against the brute-force count of the script (the first n
// whose Wilson half-width is within the target, checked there against scipy's binomtest).
TEST(Proportions, RealisationsNeededMatchesBruteForce) {
    for (const auto& c : fx::proportion_needed_cases) {
        EXPECT_EQ(proportion_realisations_needed(c.p, c.half_width, c.level),
                  static_cast<std::size_t>(c.n))
            << "p " << c.p << " half-width " << c.half_width << " level " << c.level;
    }
    EXPECT_EQ(proportion_realisations_needed(0.5, 0.6), 1u);
    EXPECT_THROW(proportion_realisations_needed(1.5, 0.1), std::invalid_argument);
    EXPECT_THROW(proportion_realisations_needed(0.5, 0.0), std::invalid_argument);
}

// scipy.stats.binomtest(b, b + c, 0.5): the exact McNemar test to 1e-12 relative.
TEST(Proportions, McnemarMatchesScipy) {
    for (const auto& c : fx::mcnemar_cases)
        expect_close("mcnemar " + std::to_string(c.b) + "/" + std::to_string(c.c),
                     mcnemar_exact_p(c.b, c.c), c.p, 1e-12);
    EXPECT_THROW(mcnemar_exact_p(-1, 2), std::invalid_argument);
}

// scipy.stats.kruskal: H to 1e-12 relative (rank sums in another order), p from Boost's χ²
// against SciPy's; NaN values dropped, a group left empty dropped, a single group undefined.
TEST(Compare, KruskalWallisMatchesScipy) {
    const auto vec = [](const auto& a) { return std::vector<double>(a.begin(), a.end()); };
    const KruskalWallis k =
        kruskal_wallis({vec(fx::weibull_a), vec(fx::weibull_b), vec(fx::bimodal)});
    EXPECT_EQ(k.groups, 3u);
    expect_close("kruskal H", k.h, fx::kruskal_continuous_h, 1e-12);
    expect_close("kruskal p", k.p_value, fx::kruskal_continuous_p, 1e-10);
    std::vector<double> first_ten(fx::tied_a.begin(), fx::tied_a.begin() + 10);
    first_ten.push_back(fx::nan);
    const KruskalWallis t =
        kruskal_wallis({vec(fx::tied_a), vec(fx::tied_b), first_ten, {fx::nan}});
    EXPECT_EQ(t.groups, 3u);
    expect_close("kruskal H, ties", t.h, fx::kruskal_tied_h, 1e-12);
    expect_close("kruskal p, ties", t.p_value, fx::kruskal_tied_p, 1e-10);
    EXPECT_TRUE(std::isnan(kruskal_wallis({vec(fx::weibull_a)}).h));
    EXPECT_TRUE(std::isnan(kruskal_wallis({{1.0, 1.0}, {1.0}}).p_value));
}

// --- Circular statistics ----------------------------------------------------------------------

namespace {

template <std::size_t N>
std::vector<std::int64_t> int_vec(const std::array<double, N>& a) {
    std::vector<std::int64_t> v;
    for (const double x : a)
        v.push_back(static_cast<std::int64_t>(x));
    return v;
}

} // namespace

// scipy.stats.circmean/circstd(high=P, low=0) and directional_stats' mean resultant length on
// directions (period 360, angles beyond [0, 360)), axial orientations wrapping at 180 (period
// 180) and a sample with NaN. The mean modulo P (circmean gives [0, P)): 1e-12° absolute. R̄:
// 1e-13 relative (SciPy averages the unit vectors with NumPy's pairwise sums, and normalises
// them; the sums of 40 cosines cancel to R̄ ~ 0.7, so ~n ulps). circstd: 1e-12 relative
// (√(−2 ln R̄) amplifies R̄'s error by 1/(2 |ln R̄|) ≤ 2 here). Rayleigh z: 1e-13; p (the formula
// in the script, SciPy 1.10 having no Rayleigh test): 1e-11 relative, since p = e^{−(…)} with an
// exponent of ~20 built from 4 R_n² ~ 3000 and n ~ 40: an error of 1e-13 in R̄ moves it by
// ~4 R_n² 1e-13 / √(…) ~ 1e-11.
TEST(Circular, MatchesScipy) {
    struct Case {
        const char* name;
        std::vector<double> a;
        double period;
        long long n;
        double mean, std, r, z, p;
    };
    const Case cases[] = {
        {"directions", vec(fx::circ_dir), 360.0, fx::circ_dir_n, fx::circ_dir_mean,
         fx::circ_dir_std, fx::circ_dir_r, fx::circ_dir_z, fx::circ_dir_p},
        {"axial", vec(fx::circ_axial), 180.0, fx::circ_axial_n, fx::circ_axial_mean,
         fx::circ_axial_std, fx::circ_axial_r, fx::circ_axial_z, fx::circ_axial_p},
        {"with NaN", vec(fx::circ_nan), 360.0, fx::circ_nan_n, fx::circ_nan_mean, fx::circ_nan_std,
         fx::circ_nan_r, fx::circ_nan_z, fx::circ_nan_p},
    };
    for (const Case& c : cases) {
        const std::string n = std::string("circular ") + c.name;
        const CircularSummary s = circular_summary(c.a, c.period);
        EXPECT_EQ(s.n, static_cast<std::size_t>(c.n)) << n;
        EXPECT_GT(s.mean_direction, -0.5 * c.period) << n;
        EXPECT_LE(s.mean_direction, 0.5 * c.period) << n;
        const double off = std::remainder(s.mean_direction - c.mean, c.period);
        expect_close(n + " mean direction (mod P)", c.mean + off, c.mean, 0.0, 1e-12);
        expect_close(n + " resultant length", s.resultant_length, c.r, 1e-13);
        expect_close(n + " circular std", s.circular_std, c.std, 1e-12);
        expect_close(n + " Rayleigh z", s.rayleigh_z, c.z, 1e-13);
        expect_close(n + " Rayleigh p", s.rayleigh_p, c.p, 1e-11);
    }
}

// Small cases by hand (1e-12° / 1e-15: a few roundings of cos, sin and atan2). Axial 170° and
// 10° average to 0° (the wrap), not 90°; the direction −180° comes out +180° (atan2 gives −π,
// the range is (−P/2, P/2]); identical angles give R̄ = 1, std ~0; empty and all-NaN samples
// give n = 0 and NaN; a non-positive period is refused.
TEST(Circular, HandCases) {
    const CircularSummary wrap = circular_summary(std::vector<double>{170.0, 10.0}, 180.0);
    expect_close("axial 170/10 mean", wrap.mean_direction, 0.0, 0.0, 1e-12);
    expect_close("axial 170/10 R", wrap.resultant_length, std::cos(20.0 * std::acos(-1.0) / 180.0),
                 1e-15);
    const CircularSummary half = circular_summary(std::vector<double>{-180.0}, 360.0);
    EXPECT_EQ(half.mean_direction, 180.0);
    const CircularSummary same = circular_summary(std::vector<double>{30.0, 30.0, 30.0}, 360.0);
    expect_close("identical angles mean", same.mean_direction, 30.0, 1e-15);
    EXPECT_LE(same.resultant_length, 1.0);
    EXPECT_LT(same.circular_std, 1e-6);
    const CircularSummary opposite = circular_summary(std::vector<double>{0.0, 180.0}, 360.0);
    EXPECT_LT(opposite.resultant_length, 1e-15);
    expect_close("opposite angles Rayleigh p", opposite.rayleigh_p, 1.0, 1e-12);
    for (const auto& empty : {std::vector<double>{}, std::vector<double>{fx::nan, fx::nan}}) {
        const CircularSummary e = circular_summary(empty, 360.0);
        EXPECT_EQ(e.n, 0u);
        EXPECT_TRUE(std::isnan(e.mean_direction) && std::isnan(e.resultant_length) &&
                    std::isnan(e.circular_std) && std::isnan(e.rayleigh_p));
    }
    EXPECT_THROW(circular_summary(std::vector<double>{1.0}, 0.0), std::invalid_argument);
    EXPECT_THROW(circular_summary(std::vector<double>{1.0}, fx::nan), std::invalid_argument);
}

// Rayleigh p-values of uniform angles (30 per sample, Boost.Random) over 3000 seeded
// repetitions: the fraction below 0.05 within 0.05 ± 0.015 and below 0.5 within 0.5 ± 0.035.
// Binomial sd 0.0040 and 0.0091, so both bounds are ~3.8 sd: a correct implementation fails with
// another seed about once in 3000 (per bound pair); the approximation's own error is smaller
// (2 × 10⁵ NumPy repetitions at n = 30 gave 0.0507 and 0.5011). A concentrated sample (50
// angles, normal around 30° with sd 10°) gives p < 10⁻¹⁵ and a mean within 6° of 30° (its
// standard error is 10°/√50 = 1.4°, so 4.2 of them).
TEST(Circular, RayleighIsUniformUnderUniformityAndSmallForAConcentratedSample) {
    const std::uint64_t seed = cdem::test::test_seed(20240620);
    boost::random::mt19937_64 engine(seed);
    boost::random::uniform_real_distribution<double> angle(0.0, 360.0);
    constexpr int repetitions = 3000;
    int below_05 = 0, below_50 = 0;
    std::vector<double> a(30);
    for (int r = 0; r < repetitions; ++r) {
        for (double& v : a)
            v = angle(engine);
        const double p = circular_summary(a, 360.0).rayleigh_p;
        below_05 += p < 0.05 ? 1 : 0;
        below_50 += p < 0.5 ? 1 : 0;
    }
    const double f05 = static_cast<double>(below_05) / repetitions;
    const double f50 = static_cast<double>(below_50) / repetitions;
    std::cout << "[ rayleigh ] fraction of p < 0.05: " << f05 << ", of p < 0.5: " << f50 << "\n";
    expect_close("Rayleigh size at 0.05", f05, 0.05, 0.0, 0.015);
    expect_close("Rayleigh size at 0.5", f50, 0.5, 0.0, 0.035);
    const std::vector<double> concentrated = normal_sample(50, 30.0, 10.0, seed + 1);
    const CircularSummary c = circular_summary(concentrated, 360.0);
    std::cout << "[ rayleigh ] concentrated: mean " << c.mean_direction << ", R "
              << c.resultant_length << ", p " << c.rayleigh_p << "\n";
    EXPECT_LT(c.rayleigh_p, 1e-15);
    expect_close("concentrated mean direction", c.mean_direction, 30.0, 0.0, 6.0);
}

// --- Convergence ------------------------------------------------------------------------------

// scipy.stats.t.interval(0.9, n − 1, mean, std/√n) on every prefix of a sample of 30 with 2 NaN.
// The mean: 1e-13 relative (NumPy sums with eight accumulators, here left to right). The bounds
// against the same interval with the t quantile solved to 40 digits (mpmath, in the script):
// 1e-12 relative (Welford's variance against NumPy's two passes, ~1e-15, on a half-width ~10 %
// of the mean; Boost's quantile is good to an ulp or so). Against SciPy's own bounds: 3e-9 of
// the half-width plus 1e-12 relative, since SciPy 1.10's t quantile (Cephes' stdtrit) is off by
// up to 2.3e-9 relative at 4 degrees of freedom (the script checks it against mpmath).
TEST(Convergence, RunningMeanMatchesScipyTInterval) {
    const std::vector<ConvergencePoint> points = running_mean_ci(fx::conv_sample, fx::conv_level);
    ASSERT_EQ(points.size(), fx::conv_mean.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        const std::string n = "running mean n=" + std::to_string(points[i].n);
        EXPECT_EQ(points[i].n, i + 2);
        expect_close(n + " mean", points[i].mean, fx::conv_mean[i], 1e-13);
        expect_close(n + " low (exact t)", points[i].low, fx::conv_low_exact[i], 1e-12);
        expect_close(n + " high (exact t)", points[i].high, fx::conv_high_exact[i], 1e-12);
        const double half = 0.5 * (fx::conv_high[i] - fx::conv_low[i]);
        expect_close(n + " low (scipy)", points[i].low, fx::conv_low[i], 1e-12, 3e-9 * half);
        expect_close(n + " high (scipy)", points[i].high, fx::conv_high[i], 1e-12, 3e-9 * half);
    }
    // The running mean is mean() of the prefix, bit for bit.
    const std::vector<double> kept = drop_nan(fx::conv_sample);
    EXPECT_EQ(points.back().mean, mean(kept));
    EXPECT_TRUE(running_mean_ci(std::vector<double>{1.0, fx::nan}, 0.9).empty());
    EXPECT_THROW(running_mean_ci(kept, 1.0), std::invalid_argument);
}

// Against a brute-force search over n with scipy.stats.t.ppf (9 cases, n from 2 to 13 614):
// exact. In the cases the condition misses at n − 1 and holds at n by ≥ 10⁻⁶ relative, far
// beyond the ≤ 2.3e-9 by which SciPy's t quantile is off. Checked here with Boost as well.
TEST(Convergence, RealisationsNeededMatchesBruteForce) {
    for (const auto& c : fx::needed_cases) {
        const std::size_t n = realisations_needed(c.mean, c.std, c.rel, c.level);
        EXPECT_EQ(n, static_cast<std::size_t>(c.n))
            << "mean " << c.mean << " std " << c.std << " rel " << c.rel << " level " << c.level;
        const auto half = [&](double m) {
            return boost::math::quantile(boost::math::students_t_distribution<double>(m - 1.0),
                                         0.5 + 0.5 * c.level) *
                   c.std / std::sqrt(m);
        };
        EXPECT_LE(half(static_cast<double>(n)), c.rel * std::abs(c.mean));
        if (n > 2) {
            EXPECT_GT(half(static_cast<double>(n - 1)), c.rel * std::abs(c.mean));
        }
    }
    EXPECT_EQ(realisations_needed(0.0, 1.0, 0.1, 0.95), 0u);
    EXPECT_EQ(realisations_needed(fx::nan, 1.0, 0.1, 0.95), 0u);
    EXPECT_EQ(realisations_needed(1.0, -1.0, 0.1, 0.95), 0u);
    EXPECT_EQ(realisations_needed(1.0, 1.0, 0.0, 0.95), 0u);
    EXPECT_EQ(realisations_needed(1.0, 1.0, 0.1, 1.0), 0u);
    EXPECT_EQ(realisations_needed(1.0, 0.0, 0.1, 0.95), 2u);
    EXPECT_EQ(realisations_needed(1.0, 1.0, 1e-9, 0.95), 0u); // ~4 × 10¹⁸ > 2⁵³
}

// --- Variance components ----------------------------------------------------------------------

// An unbalanced nested sample (7 layouts of 3 to 9 packings, labels out of order, values
// interleaved, one NaN): F and p against scipy.stats.f_oneway, the components against their
// formulas in NumPy. n₀: 1e-14 (a few divisions); mean squares, components, F: 1e-12 relative
// (sums in another order, with the cancellation of MSB − MSW ~ ×2); p: 1e-12 relative (Boost's
// incomplete beta against Cephes').
TEST(Variance, MatchesFOnewayAndTheFormulas) {
    const std::vector<std::int64_t> g = int_vec(fx::var_groups);
    const VarianceComponents v = nested_variance(fx::var_values, g);
    EXPECT_EQ(v.groups, static_cast<std::size_t>(fx::var_k));
    EXPECT_EQ(v.n, static_cast<std::size_t>(fx::var_n));
    expect_close("variance n0", v.n0, fx::var_n0, 1e-14);
    expect_close("variance MSB", v.mean_square_between, fx::var_msb, 1e-12);
    expect_close("variance MSW", v.mean_square_within, fx::var_msw, 1e-12);
    expect_close("variance between", v.between, fx::var_between, 1e-12);
    expect_close("variance within", v.within, fx::var_within, 1e-12);
    expect_close("variance share between", v.share_between, fx::var_share_between, 1e-12);
    expect_close("variance share within", v.share_within, 1.0 - fx::var_share_between, 1e-12);
    expect_close("variance F", v.f_statistic, fx::var_f, 1e-12);
    expect_close("variance p", v.p_value, fx::var_p, 1e-12);
    // Other labels for the same layouts: the same components.
    std::vector<std::int64_t> relabelled = g;
    for (auto& label : relabelled)
        label = -7 * label + 1000;
    const VarianceComponents r = nested_variance(fx::var_values, relabelled);
    EXPECT_EQ(r.between, v.between);
    EXPECT_EQ(r.p_value, v.p_value);
}

TEST(Variance, DegenerateDesigns) {
    const std::vector<double> x{1.0, 2.0, 3.0, 4.0};
    EXPECT_THROW(nested_variance(x, std::vector<std::int64_t>{1, 1, 2}), std::invalid_argument);
    const VarianceComponents one = nested_variance(x, std::vector<std::int64_t>{5, 5, 5, 5});
    EXPECT_EQ(one.groups, 1u);
    EXPECT_EQ(one.n, 4u);
    EXPECT_TRUE(std::isnan(one.between) && std::isnan(one.within) && std::isnan(one.p_value));
    const VarianceComponents singletons =
        nested_variance(x, std::vector<std::int64_t>{1, 2, 3, 4}); // N = k
    EXPECT_TRUE(std::isnan(singletons.within) && std::isnan(singletons.f_statistic));
    // No scatter within layouts: F = inf, p = 0, all the variance between.
    const VarianceComponents exact = nested_variance(std::vector<double>{1.0, 1.0, 3.0, 3.0},
                                                     std::vector<std::int64_t>{1, 1, 2, 2});
    EXPECT_EQ(exact.within, 0.0);
    EXPECT_EQ(exact.f_statistic, fx::inf);
    EXPECT_EQ(exact.p_value, 0.0);
    EXPECT_EQ(exact.share_between, 1.0);
    // Equal layout means: MSB = 0 < MSW, σ²_layout truncated at 0, p = 1.
    const VarianceComponents none = nested_variance(std::vector<double>{1.0, 3.0, 1.0, 3.0},
                                                    std::vector<std::int64_t>{1, 1, 2, 2});
    EXPECT_EQ(none.between, 0.0);
    EXPECT_EQ(none.share_within, 1.0);
    EXPECT_EQ(none.p_value, 1.0);
}

// 1000 layouts × 10 packings drawn with σ²_layout = 4, σ²_packing = 1 (Boost.Random normal):
// the estimates within 4 standard errors. For a balanced design Var(MSB) = 2 (n σ²_layout +
// σ²_packing)² / (k − 1), so sd(σ̂²_layout) ≈ √(2 · 41² / 999) / 10 = 0.18 (tolerance 0.73), and
// sd(MSW) = σ²_packing √(2 / (N − k)) = 0.015 (tolerance 0.06); the intraclass correlation 0.8
// within 0.03 (its delta-method sd is ~0.008).
TEST(Variance, RecoversKnownComponents) {
    const std::uint64_t seed = cdem::test::test_seed(20240621);
    boost::random::mt19937_64 engine(seed);
    boost::random::normal_distribution<double> layout(0.0, 2.0), packing(0.0, 1.0);
    std::vector<double> x;
    std::vector<std::int64_t> g;
    for (int i = 0; i < 1000; ++i) {
        const double a = 50.0 + layout(engine);
        for (int j = 0; j < 10; ++j) {
            x.push_back(a + packing(engine));
            g.push_back(i);
        }
    }
    const VarianceComponents v = nested_variance(x, g);
    std::cout << "[ variance ] between " << v.between << ", within " << v.within << ", share "
              << v.share_between << ", F " << v.f_statistic << "\n";
    EXPECT_EQ(v.n0, 10.0);
    expect_close("recovered sigma2 layout", v.between, 4.0, 0.0, 0.73);
    expect_close("recovered sigma2 packing", v.within, 1.0, 0.0, 0.06);
    expect_close("recovered intraclass correlation", v.share_between, 0.8, 0.0, 0.03);
    EXPECT_LT(v.p_value, 1e-12);
}

// --- Damage maps ------------------------------------------------------------------------------

// rows = ceil(height/cell), a quotient within 1e-9 of an integer taken as that integer.
TEST(DamageMap, GridSizes) {
    const MapGrid a = map_grid(-1.0, 0.5, 4.0, 2.5, 8);
    EXPECT_EQ(a.cell, 0.5);
    EXPECT_EQ(a.rows, 5u);
    EXPECT_EQ(a.columns, 8u);
    EXPECT_EQ(a.x0, -1.0);
    EXPECT_EQ(a.y0, 0.5);
    EXPECT_EQ(map_grid(0.0, 0.0, 0.3, 0.3, 3).rows, 3u); // 0.3/(0.3/3) = 3.0000000000000004
    EXPECT_EQ(map_grid(0.0, 0.0, 1.0, 0.8, 4).rows, 4u); // 3.2 cells: the last one sticks out
    EXPECT_EQ(map_grid(0.0, 0.0, 1.0, 1e-6, 4).rows, 1u);
    EXPECT_THROW(map_grid(0.0, 0.0, 1.0, 1.0, 0), std::invalid_argument);
    EXPECT_THROW(map_grid(0.0, 0.0, -1.0, 1.0, 2), std::invalid_argument);
    EXPECT_THROW(map_grid(0.0, 0.0, 1.0, 0.0, 2), std::invalid_argument);
}

// A 2 × 2 grid of unit cells over [0, 2]², three realisations, fractions exact (k/3):
// realisation 0 puts a point on the inner edge x = 1 (the right cell) and one on the far corner
// (2, 2), which clamps into the last cell; realisation 1 puts two points in one cell (counted
// once), one in realisation 0's cell, and three outside or NaN (ignored); realisation 2 has none.
TEST(DamageMap, HandCases) {
    const MapGrid grid = map_grid(0.0, 0.0, 2.0, 2.0, 2);
    const std::vector<double> xy{
        1.0, 0.5, 2.0, 2.0,                                                 // realisation 0
        0.2, 0.2, 0.3, 0.3, 1.5, 0.5, -0.1, 0.5, 2.0001, 1.0, fx::nan, 1.0, // realisation 1
    };
    const std::vector<std::int64_t> offsets{0, 2, 8, 8};
    const xt::xtensor<double, 2> p = damage_probability(xy, offsets, grid);
    ASSERT_EQ(p.shape(0), 2u);
    ASSERT_EQ(p.shape(1), 2u);
    EXPECT_EQ(p(0, 0), 1.0 / 3.0);
    EXPECT_EQ(p(0, 1), 2.0 / 3.0);
    EXPECT_EQ(p(1, 0), 0.0);
    EXPECT_EQ(p(1, 1), 1.0 / 3.0);
    // On an inner y edge: the upper row.
    const xt::xtensor<double, 2> up =
        damage_probability(std::vector<double>{0.5, 1.0}, std::vector<std::int64_t>{0, 1}, grid);
    EXPECT_EQ(up(1, 0), 1.0);
    EXPECT_EQ(up(0, 0), 0.0);
    // No realisations: NaN everywhere.
    const xt::xtensor<double, 2> none =
        damage_probability(std::vector<double>{}, std::vector<std::int64_t>{0}, grid);
    EXPECT_TRUE(std::isnan(none(0, 0)) && std::isnan(none(1, 1)));
    // Inconsistent layouts.
    EXPECT_THROW(damage_probability(xy, std::vector<std::int64_t>{0, 2, 7}, grid),
                 std::invalid_argument);
    EXPECT_THROW(damage_probability(xy, std::vector<std::int64_t>{0, 5, 2, 8}, grid),
                 std::invalid_argument);
    EXPECT_THROW(damage_probability(xy, std::vector<std::int64_t>{1, 8}, grid),
                 std::invalid_argument);
    EXPECT_THROW(damage_probability(xy, std::vector<std::int64_t>{}, grid), std::invalid_argument);
    EXPECT_THROW(
        damage_probability(std::vector<double>{1.0}, std::vector<std::int64_t>{0, 0}, grid),
        std::invalid_argument);
}

// 12 seeded realisations of 0 to 30 points, a third on multiples of 0.25 (cell edges of the
// first grid), some outside both grids: per realisation numpy.histogram2d(...) > 0, averaged
// (transposed to rows × columns). Exact: the same edges x0 + i·cell, the same binning rule, the
// same k/12. The second grid's cell 3/7 has inexact edges.
TEST(DamageMap, MatchesHistogram2d) {
    const std::vector<std::int64_t> offsets = int_vec(fx::map_offsets);
    struct Case {
        const char* name;
        std::vector<double> grid, p;
        long long rows;
        double cell;
    };
    const Case cases[] = {
        {"map a", vec(fx::map_a_grid), vec(fx::map_a_p), fx::map_a_rows, fx::map_a_cell},
        {"map b", vec(fx::map_b_grid), vec(fx::map_b_p), fx::map_b_rows, fx::map_b_cell},
    };
    for (const Case& c : cases) {
        const MapGrid grid = map_grid(c.grid[0], c.grid[1], c.grid[2], c.grid[3],
                                      static_cast<std::size_t>(c.grid[4]));
        EXPECT_EQ(grid.rows, static_cast<std::size_t>(c.rows)) << c.name;
        EXPECT_EQ(grid.cell, c.cell) << c.name;
        const xt::xtensor<double, 2> p = damage_probability(fx::map_xy, offsets, grid);
        ASSERT_EQ(p.size(), c.p.size()) << c.name;
        int differ = 0;
        double total = 0.0;
        for (std::size_t i = 0; i < c.p.size(); ++i) {
            differ += p.data()[i] == c.p[i] ? 0 : 1;
            total += p.data()[i];
        }
        std::cout << "[ map      ] " << c.name << ": " << grid.rows << " x " << grid.columns
                  << " cells, mean probability " << total / static_cast<double>(c.p.size()) << ", "
                  << differ << " cells differ from histogram2d\n";
        EXPECT_EQ(differ, 0) << c.name;
    }
}

// --- Envelopes --------------------------------------------------------------------------------

// Three curves (a load drop at a repeated x, one ending early, one starting late) against
// numpy.interp + numpy.quantile(0.5, 0.1, 0.9), on envelope_grid's 11 values (numpy.linspace,
// exact) and on a grid reaching beyond all curves. Counts exact; median, low, high 1e-15
// relative + 1e-15 absolute: NumPy's interpolation formula and quantile() are reproduced
// operation for operation, so they agree bit for bit unless NumPy's build contracts a·b + c
// into an FMA.
TEST(Envelope, MatchesNumpyInterpAndQuantile) {
    const std::vector<std::int64_t> offsets = int_vec(fx::env_offsets);
    const std::vector<double> grid = envelope_grid(fx::env_x, fx::env_grid.size());
    ASSERT_EQ(grid.size(), fx::env_grid.size());
    for (std::size_t i = 0; i < grid.size(); ++i)
        EXPECT_EQ(grid[i], fx::env_grid[i]) << i;
    struct Case {
        const char* name;
        std::vector<double> grid, median, low, high, count;
    };
    const Case cases[] = {
        {"envelope_grid", grid, vec(fx::env_median), vec(fx::env_low), vec(fx::env_high),
         vec(fx::env_count)},
        {"custom grid", vec(fx::env_custom_grid), vec(fx::env_custom_median),
         vec(fx::env_custom_low), vec(fx::env_custom_high), vec(fx::env_custom_count)},
    };
    for (const Case& c : cases) {
        const Envelope e =
            curve_envelope(fx::env_x, fx::env_y, offsets, c.grid, fx::env_low_q, fx::env_high_q);
        ASSERT_EQ(e.x.size(), c.grid.size());
        for (std::size_t i = 0; i < c.grid.size(); ++i) {
            const std::string n = std::string(c.name) + " x=" + std::to_string(c.grid[i]);
            EXPECT_EQ(e.x[i], c.grid[i]);
            EXPECT_EQ(e.count[i], static_cast<std::size_t>(c.count[i])) << n;
            if (e.count[i] == 0) {
                EXPECT_TRUE(std::isnan(e.median[i]) && std::isnan(e.low[i]) &&
                            std::isnan(e.high[i]))
                    << n;
                continue;
            }
            expect_close(n + " median", e.median[i], c.median[i], 1e-15, 1e-15);
            expect_close(n + " low", e.low[i], c.low[i], 1e-15, 1e-15);
            expect_close(n + " high", e.high[i], c.high[i], 1e-15, 1e-15);
        }
    }
}

TEST(Envelope, HandCasesAndRefusals) {
    // One curve with a drop at x = 1: at 1 the value after the drop; between, linear.
    const std::vector<double> x{0.0, 1.0, 1.0, 2.0}, y{0.0, 10.0, 4.0, 6.0};
    const std::vector<std::int64_t> one{0, 4};
    const Envelope e =
        curve_envelope(x, y, one, std::vector<double>{0.5, 1.0, 1.5, 2.0, 2.5}, 0.1, 0.9);
    EXPECT_EQ(e.median[0], 5.0);
    EXPECT_EQ(e.median[1], 4.0);
    EXPECT_EQ(e.median[2], 5.0);
    EXPECT_EQ(e.median[3], 6.0);
    EXPECT_EQ(e.count[4], 0u);
    EXPECT_TRUE(std::isnan(e.median[4]));
    // An empty curve beside it contributes nothing; a NaN y contributes nothing.
    const Envelope with_empty = curve_envelope(x, y, std::vector<std::int64_t>{0, 0, 4},
                                               std::vector<double>{0.5}, 0.1, 0.9);
    EXPECT_EQ(with_empty.count[0], 1u);
    const std::vector<double> y_nan{0.0, fx::nan, 4.0, 6.0};
    const Envelope nan_y = curve_envelope(x, y_nan, one, std::vector<double>{0.5, 1.5}, 0.1, 0.9);
    EXPECT_EQ(nan_y.count[0], 0u);
    EXPECT_EQ(nan_y.count[1], 1u);
    const std::vector<double> g{0.5};
    EXPECT_THROW(curve_envelope(std::vector<double>{0.0, 2.0, 1.0}, std::vector<double>{0, 0, 0},
                                std::vector<std::int64_t>{0, 3}, g, 0.1, 0.9),
                 std::invalid_argument);
    // The same x values as two curves are fine: each is non-decreasing.
    EXPECT_NO_THROW(curve_envelope(std::vector<double>{0.0, 2.0, 1.0}, std::vector<double>{0, 0, 0},
                                   std::vector<std::int64_t>{0, 2, 3}, g, 0.1, 0.9));
    EXPECT_THROW(curve_envelope(x, std::vector<double>{1.0}, one, g, 0.1, 0.9),
                 std::invalid_argument);
    EXPECT_THROW(curve_envelope(x, y, std::vector<std::int64_t>{0, 3}, g, 0.1, 0.9),
                 std::invalid_argument);
    EXPECT_THROW(curve_envelope(x, y, std::vector<std::int64_t>{0, 10, 4}, g, 0.1, 0.9),
                 std::invalid_argument);
    EXPECT_THROW(curve_envelope(x, y, one, g, -0.1, 0.9), std::invalid_argument);
    EXPECT_EQ(envelope_grid(x, 0).size(), 0u);
    EXPECT_EQ(envelope_grid(x, 1), std::vector<double>{0.0});
    EXPECT_EQ(envelope_grid(std::vector<double>{fx::nan, 3.0}, 4),
              (std::vector<double>{0.0, 1.0, 2.0, 3.0}));
    EXPECT_THROW(envelope_grid(std::vector<double>{fx::nan}, 3), std::invalid_argument);
}
