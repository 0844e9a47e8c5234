// Proportions: the fraction of realisations with an event (e.g. cracks initiating at the hole
// rather than in the bulk), its interval, and the comparison of two such fractions.
#pragma once

#include "stats/interval.hpp"

#include <cstddef>

namespace cdem::stats {

// Wilson's score interval for k successes in n trials at confidence `level` (Wilson 1927, JASA
// 22, 209–212; the form of Newcombe 1998, Statistics in Medicine 17, 857–872, as
// scipy.stats.binomtest(k, n).proportion_ci(method="wilson")): with p̂ = k/n and z =
// Φ⁻¹((1 + level)/2), (2np̂ + z² ± z √(4np̂(1 − p̂) + z²)) / (2(n + z²)); exactly 0 at k = 0 and 1
// at k = n. Unlike the Wald interval it stays inside [0, 1] and keeps close to its nominal
// coverage at small n and extreme p̂ (Brown, Cai & DasGupta 2001, Statist. Sci. 16, 101–133).
// Throws std::invalid_argument unless 0 ≤ k ≤ n, n > 0, 0 < level < 1.
Interval wilson_interval(long long k, long long n, double level = 0.95);

// The smallest n whose Wilson interval at the observed fraction p has a half-width at most
// `half_width`: (z / (n + z²)) √(n p (1 − p) + z²/4) ≤ half_width, a decreasing function of n
// (bisection over integers). What a study needs to know a proportion near p to ± half_width.
// Throws std::invalid_argument unless 0 ≤ p ≤ 1, half_width > 0, 0 < level < 1.
std::size_t proportion_realisations_needed(double p, double half_width, double level = 0.95);

// Fisher's exact test of the 2 × 2 table [[a, b], [c, d]] (rows: the two groups; columns:
// event, no event), two-sided (Fisher 1935; Agresti 1992, Statist. Sci. 7, 131–153):
// conditional on the margins, a is hypergeometric (population a + b + c + d, of which a + b in
// the first row, a + c drawn); p is the sum of the probabilities of all tables no more probable
// than the observed one, "no more" with the relative tolerance 1 + 10⁻⁷ of R's fisher.test
// against rounding in probabilities that are equal in exact arithmetic (SciPy 1.10 uses
// 1 + 10⁻¹⁴; the two agree unless two distinct tables differ in probability by less than that).
// Probabilities from Boost.Math's hypergeometric distribution, summed in order of a.
//
// odds_ratio is the sample odds ratio a d / (b c) (scipy.stats.fisher_exact's statistic; +inf
// when b c = 0 < a d, NaN when a row or column is empty, where p = 1); not the conditional MLE.
struct FisherExact {
    double odds_ratio = 0.0;
    double p_value = 1.0;
};
FisherExact fisher_exact(long long a, long long b, long long c, long long d);

// McNemar's exact test of paired binary outcomes (McNemar 1947, Psychometrika 12, 153–157; the
// exact conditional form): of the pairs whose outcomes differ, b have the event in the first
// member only and c in the second only; under the null each discordant pair goes either way
// with probability ½, so p = min(1, 2 P(X ≤ min(b, c))) with X ~ Binomial(b + c, ½), as
// scipy.stats.binomtest(b, b + c, 0.5).pvalue. 1 when b + c = 0. Throws std::invalid_argument
// for negative counts or b + c > 10⁶.
double mcnemar_exact_p(long long b, long long c);

} // namespace cdem::stats
