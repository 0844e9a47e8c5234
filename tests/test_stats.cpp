// The statistics library (stats/) against SciPy and NumPy: reference values from
// tests/data/make_stats_fixtures.py (seeded samples, SciPy 1.10 / NumPy 1.24 of Debian 12),
// included as tests/data/stats_fixtures.hpp. Each tolerance is stated beside its assertion;
// every comparison prints its deviation ("[ deviation]" lines). Randomised tests print their
// seed and take another from CDEM_TEST_SEED.
#include "stats/bootstrap.hpp"
#include "stats/compare.hpp"
#include "stats/descriptive.hpp"
#include "stats/fits.hpp"
#include "stats/goodness.hpp"
#include "stats/kolmogorov.hpp"
#include "stats/proportions.hpp"

#include "data/stats_fixtures.hpp"
#include "test_seed.hpp"

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/normal_distribution.hpp>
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
        const FitComparison cmp = compare_fits(c.x);
        EXPECT_EQ(family_name(cmp.best), c.best) << n;
        EXPECT_EQ(cmp.aic_normal, aic(nf.log_likelihood, 2));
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
