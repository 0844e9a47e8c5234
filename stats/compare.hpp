// Comparisons of two independent samples (e.g. the initiation loads of two variants): the
// Mann–Whitney U test with its effect sizes, the two-sample Kolmogorov–Smirnov test, and
// Cohen's d.
#pragma once

#include <span>

namespace cdem::stats {

// Mann–Whitney U (Mann & Whitney 1947, Ann. Math. Statist. 18, 50–60), as
// scipy.stats.mannwhitneyu(x, y, alternative="two-sided", method="asymptotic"):
// - u: U of the first sample, R₁ − n₁(n₁ + 1)/2 with R₁ the sum of its ranks in the pooled sample
//   (ties get the mean of their ranks); U counts the pairs with x > y, ties counting ½;
// - p_value: two-sided, normal approximation with the tie correction and a continuity
//   correction: z = (max(U, n₁n₂ − U) − n₁n₂/2 − ½) / σ, σ² = n₁n₂/12 [(n + 1) − Σ(t³ − t) /
//   (n(n − 1))] over the tie groups of sizes t, p = 2 (1 − Φ(z)) clipped to [0, 1]. For small
//   samples without ties the exact null distribution (not computed here) is better;
// - cles: the common-language effect size U/(n₁n₂), P(X > Y) + ½ P(X = Y) (McGraw & Wong 1992,
//   Psychological Bulletin 111, 361–365);
// - rank_biserial: 2 U/(n₁n₂) − 1 in [−1, 1], positive when x tends to be larger (Kerby 2014,
//   Comprehensive Psychology 3, 11.IT.3.1).
struct MannWhitney {
    double u = 0.0;
    double z = 0.0;
    double p_value = 1.0;
    double cles = 0.5;
    double rank_biserial = 0.0;
};
MannWhitney mann_whitney(std::span<const double> x, std::span<const double> y);

// Two-sample Kolmogorov–Smirnov test (Smirnov 1939): d = sup |F₁ − F₂| over the pooled values.
// - p_value: scipy.stats.ks_2samp(method="asymp")'s, the exact one-sample law of D at the
//   effective size n_e = round(n₁n₂ / (n₁ + n₂)), kolmogorov_smirnov_sf(n_e, d);
// - p_limit: Kolmogorov's limit law kolmogorov_sf(√(n₁n₂/(n₁+n₂)) d) (Smirnov's asymptotic, as
//   older SciPy and most textbooks give it), larger than p_value at small samples.
// Both are asymptotic: at small samples with ties the exact permutation law differs.
struct KsTwoSample {
    double d = 0.0;
    double p_value = 1.0;
    double p_limit = 1.0;
    double effective_n = 0.0; // n₁n₂ / (n₁ + n₂)
};
KsTwoSample ks_two_sample(std::span<const double> x, std::span<const double> y);

// Cohen's d = (x̄ − ȳ) / s_p with the pooled standard deviation s_p² = ((n₁ − 1) s₁² +
// (n₂ − 1) s₂²) / (n₁ + n₂ − 2) (Cohen 1988, "Statistical Power Analysis for the Behavioral
// Sciences", §2.2). NaN when a sample is empty or n₁ + n₂ < 3.
double cohen_d(std::span<const double> x, std::span<const double> y);

} // namespace cdem::stats
