// Comparisons of two samples (e.g. the initiation loads of two variants): for independent
// samples the Mann–Whitney U test with its effect sizes, the two-sample Kolmogorov–Smirnov test
// and Cohen's d; for paired samples (the same packings under two variants) the Wilcoxon
// signed-rank test. Small samples (6–30 realisations) get the exact null distributions, as
// SciPy's default method="auto" chooses them.
#pragma once

#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace cdem::stats {

// Mann–Whitney U (Mann & Whitney 1947, Ann. Math. Statist. 18, 50–60), as
// scipy.stats.mannwhitneyu(x, y, alternative="two-sided", method="asymptotic"):
// - u: U of the first sample, R₁ − n₁(n₁ + 1)/2 with R₁ the sum of its ranks in the pooled sample
//   (ties get the mean of their ranks); U counts the pairs with x > y, ties counting ½;
// - p_value: two-sided, normal approximation with the tie correction and a continuity
//   correction: z = (max(U, n₁n₂ − U) − n₁n₂/2 − ½) / σ, σ² = n₁n₂/12 [(n + 1) − Σ(t³ − t) /
//   (n(n − 1))] over the tie groups of sizes t, p = 2 (1 − Φ(z)) clipped to [0, 1];
// - p_exact: the two-sided exact p-value, mann_whitney_exact_p(n₁, n₂, u), when SciPy 1.10's
//   method="auto" uses it — no tied values in the pooled sample and min(n₁, n₂) ≤ 8 (SciPy's
//   code tests `n1 > 8 and n2 > 8` for the normal approximation; its documentation says "less
//   than 8") — else NaN. It assumes no ties, like SciPy's (which applies it to tied data when
//   asked for method="exact"; here it is not computed then);
// - p_value_auto: p_exact when computed, else p_value: scipy.stats.mannwhitneyu(x, y)'s default;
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
    double p_exact = std::numeric_limits<double>::quiet_NaN();
    double p_value_auto = 1.0;
};
MannWhitney mann_whitney(std::span<const double> x, std::span<const double> y);

// The two-sided exact p-value of U for sizes n₁, n₂ without ties, as
// scipy.stats.mannwhitneyu(method="exact"): p = min(1, 2 P(U ≥ max(u, n₁n₂ − u))) under the
// null (all C(n₁+n₂, n₁) orderings equally likely; u truncated to an integer as SciPy does). The
// counts of U = k are the coefficients of the Gaussian binomial [n₁+n₂ choose n₁]_q (the
// recursion f(m, n, k) = f(m − 1, n, k − n) + f(m, n − 1, k) of Mann & Whitney 1947, summed in
// closed form as Π_{i≤m} (1 − q^{n+i}) / (1 − q^i), m = min(n₁, n₂)), in exact 128-bit integer
// arithmetic up to the needed degree; one rounding at the end. NaN when C(n₁+n₂, n₁) > 10³⁰ or
// n₁n₂ > 4·10⁶ (there the normal approximation is as good).
double mann_whitney_exact_p(std::size_t n1, std::size_t n2, double u);

// Two-sample Kolmogorov–Smirnov test (Smirnov 1939): d = sup |F₁ − F₂| over the pooled values.
// - p_value: scipy.stats.ks_2samp(method="asymp")'s, the exact one-sample law of D at the
//   effective size n_e = round(n₁n₂ / (n₁ + n₂)), kolmogorov_smirnov_sf(n_e, d);
// - p_limit: Kolmogorov's limit law kolmogorov_sf(√(n₁n₂/(n₁+n₂)) d) (Smirnov's asymptotic, as
//   older SciPy and most textbooks give it), larger than p_value at small samples.
// Both are asymptotic.
// - p_exact: the exact two-sided p-value P(D ≥ d) under the null (every arrangement of the pooled
//   sample equally likely, no ties), ks_two_sample_exact_p(n₁, n₂, d), as
//   scipy.stats.ks_2samp(method="exact"), computed when max(n₁, n₂) ≤ 10000 — the switch of
//   SciPy 1.10's method="auto" (MAX_AUTO_N, on each size, not on their product) — else NaN.
//   With ties it is the same formula at the observed d, as SciPy's (then conservative). (SciPy's
//   exact path also replaces its statistic by the lattice value h/L, an ulp from d at most; d
//   is left as it was);
// - p_value_auto: p_exact when computed, else p_value: scipy.stats.ks_2samp(x, y)'s default.
struct KsTwoSample {
    double d = 0.0;
    double p_value = 1.0;
    double p_limit = 1.0;
    double effective_n = 0.0; // n₁n₂ / (n₁ + n₂)
    double p_exact = std::numeric_limits<double>::quiet_NaN();
    double p_value_auto = 1.0;
};
KsTwoSample ks_two_sample(std::span<const double> x, std::span<const double> y);

// The exact two-sided P(D_{n₁,n₂} ≥ d) (Hodges 1957, "The significance probability of the Smirnov
// two-sample test", Arkiv för Matematik 3 (1958), 469–486), d snapped to the lattice, h = round(d
// L) with L = lcm(n₁, n₂) (SciPy's rounding). A sample is a monotone lattice path from (0, 0) to
// (n₁, n₂) (a step right per value of x, up per value of y, in pooled order), all C(n₁+n₂, n₁)
// equally likely, and D ≥ d when the path touches |n₂ x − n₁ y| / g ≥ h (g = gcd):
// - n₁ = n₂ = n: by reflection, P = 2 Σ_{k≥1} (−1)^{k−1} C(2n, n − kh) / C(2n, n), evaluated as
//   SciPy's _compute_prob_outside_square, nested 2 A₁ (1 − A₂ (1 − A₃ (…))) with A_k =
//   C(2n, n − kh) / C(2n, n − (k − 1)h) (products of h ratios: no overflow);
// - otherwise the fraction of paths through each lattice point that have already touched the
//   boundary, Q(x, y) = [x Q(x − 1, y) + y Q(x, y − 1)] / (x + y) inside the band, 1 outside,
//   column by column over the band (O(n₁n₂) at most, one column of memory); p = Q(n₁, n₂), a
//   sum of positive terms that keeps the relative accuracy of small p. This is the quantity
//   SciPy 1.10's _compute_outer_prob_inside_method carries (the test values agree bit for
//   bit).
// 1 for h = 0, clipped to [0, 1]. (At h ≤ 5 with n₁ = n₂, SciPy's nested sum can round to
// 1 + 2⁻⁵², which SciPy takes as a failure and falls back to method="asymp"; here 1.)
double ks_two_sample_exact_p(std::size_t n1, std::size_t n2, double d);

// Cohen's d = (x̄ − ȳ) / s_p with the pooled standard deviation s_p² = ((n₁ − 1) s₁² +
// (n₂ − 1) s₂²) / (n₁ + n₂ − 2) (Cohen 1988, "Statistical Power Analysis for the Behavioral
// Sciences", §2.2). NaN when a sample is empty or n₁ + n₂ < 3.
double cohen_d(std::span<const double> x, std::span<const double> y);

// Wilcoxon signed-rank test of paired samples (Wilcoxon 1945, "Individual comparisons by ranking
// methods", Biometrics Bulletin 1, 80–83), as scipy.stats.wilcoxon(x, y) (zero_method="wilcox",
// correction=False, alternative="two-sided"). Pairs with a NaN are dropped; the differences
// d = x − y that are zero are dropped (zero_method="wilcox"); the others are ranked by |d|
// (ties get the mean of their ranks), W+ and W− are the sums of the ranks of the positive and of
// the negative differences (W+ + W− = n(n + 1)/2).
// - n: the pairs with a non-zero difference;
// - w: min(W+, W−), SciPy's two-sided statistic;
// - p_value, exact: SciPy 1.10's method="auto": exact (wilcoxon_exact_p(n, W+)) when there are at
//   most 50 pairs, no zero difference and no tied |d|; otherwise the normal approximation with
//   the tie correction, z = (w − n(n + 1)/4) / σ, σ² = [n(n + 1)(2n + 1) − ½ Σ t(t² − 1)] / 24
//   over the tie groups of |d|, p = 2 (1 − Φ(|z|)), no continuity correction. (SciPy 1.10 itself
//   switches to the normal approximation on zeros only: with tied |d| and no zeros it applies
//   the no-ties exact law to the truncated int(W+); later SciPy switches on ties too, as here.);
// - matched_rank_biserial: (W+ − W−) / (W+ + W−) in [−1, 1], positive when x tends to exceed y
//   (Kerby 2014, Comprehensive Psychology 3, 11.IT.3.1);
// - median_difference: the median of x − y over the pairs kept (zeros included), numpy.median.
// All differences zero (n = 0): w = 0, p_value = 1, matched_rank_biserial = 0. Throws
// std::invalid_argument if the sizes differ or no pair is left.
struct Wilcoxon {
    std::size_t n = 0;
    double w = 0.0;
    double p_value = 1.0;
    bool exact = false;
    double matched_rank_biserial = 0.0;
    double median_difference = 0.0;
};
Wilcoxon wilcoxon_signed_rank(std::span<const double> x, std::span<const double> y);

// The two-sided exact p-value of the signed-rank sum W+ = w_plus of n differences without ties or
// zeros, as scipy.stats.wilcoxon(method="exact"): 1 at the centre ⌊n(n + 1)/4⌋ of the law, else
// min(1, 2 min(P(W+ ≤ w), P(W+ ≥ w))), w_plus truncated to an integer as SciPy does. The counts of
// the 2ⁿ sign patterns by their sum come from the subset-sum recursion over the ranks 1 … n,
// exact integers in doubles for n ≤ 53 (so the p-value is exact up to one rounding); n ≤ 1000,
// else NaN.
double wilcoxon_exact_p(std::size_t n, double w_plus);

// Kruskal–Wallis H test of k independent samples (Kruskal & Wallis 1952, JASA 47, 583–621), as
// scipy.stats.kruskal(*groups): the pooled values ranked (ties share their mean rank),
// H = [12 / (N(N + 1)) Σ R_g² / n_g − 3 (N + 1)] / (1 − Σ(t³ − t) / (N³ − N)) over the tie groups
// of sizes t, p = P(χ²_{k−1} ≥ H) (Boost.Math). NaN values are dropped and so are the groups
// left empty; k is the groups kept. With fewer than two groups, or all values equal, h = NaN and
// p = NaN (SciPy raises or returns NaN there).
struct KruskalWallis {
    std::size_t groups = 0, n = 0;
    double h = 0.0;
    double p_value = 1.0;
};
KruskalWallis kruskal_wallis(const std::vector<std::vector<double>>& groups);

} // namespace cdem::stats
