// Variance decomposition between the sources of variability of a study with a nested design:
// several fibre layouts, several packings within each layout. How much of the scatter of a
// strength comes from the layout, how much from the packing?
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

namespace cdem::stats {

// One-way random-effects analysis of variance (Searle, Casella & McCulloch 1992, "Variance
// Components", Wiley, ch. 3, the 1-way classification, balanced and unbalanced): value x_ij of
// packing j in layout i is μ + aᵢ + e_ij with aᵢ ~ (0, σ²_layout) and e_ij ~ (0, σ²_packing)
// independent. With k layouts of nᵢ values, N = Σ nᵢ, layout means x̄ᵢ and grand mean x̄:
//   MSB = Σ nᵢ (x̄ᵢ − x̄)² / (k − 1),  MSW = Σᵢ Σⱼ (x_ij − x̄ᵢ)² / (N − k),
//   n₀ = (N − Σ nᵢ²/N) / (k − 1)  (the effective group size, nᵢ for balanced designs),
//   σ²_packing = MSW,  σ²_layout = max(0, (MSB − MSW) / n₀)  (the ANOVA estimators, unbiased
// before the truncation). The truncation at 0: MSB < MSW happens by chance when σ²_layout is
// small, and the untruncated estimate would be negative; truncated, σ²_layout is biased upwards
// near 0. share_between = σ²_layout / (σ²_layout + σ²_packing) is the intraclass correlation
// (NaN when both are 0). F = MSB/MSW with p = P(F_{k−1, N−k} > F) (boost::math::fisher_f) tests
// σ²_layout = 0, as scipy.stats.f_oneway; F = +inf and p = 0 when MSW = 0 < MSB, NaN when both 0.
// The F test assumes normal effects; the estimators do not.
//
// NaN values are dropped with their layout label. Layouts are the distinct labels of `group`
// (any integers, in any order); sums run left to right in the order of the values, over the
// layouts in the order of their first value. groups and n count the layouts and values that
// remain; everything else is NaN when k < 2 or N ≤ k. Throws std::invalid_argument when the
// spans differ in length.
struct VarianceComponents {
    std::size_t groups = 0, n = 0;                        // layouts, values (NaN dropped)
    double n0 = std::numeric_limits<double>::quiet_NaN(); // effective group size
    double mean_square_between = std::numeric_limits<double>::quiet_NaN();
    double mean_square_within = std::numeric_limits<double>::quiet_NaN();
    double between = std::numeric_limits<double>::quiet_NaN();       // σ²_layout, truncated at 0
    double within = std::numeric_limits<double>::quiet_NaN();        // σ²_packing = MSW
    double share_between = std::numeric_limits<double>::quiet_NaN(); // intraclass correlation
    double share_within = std::numeric_limits<double>::quiet_NaN();
    double f_statistic = std::numeric_limits<double>::quiet_NaN();
    double p_value = std::numeric_limits<double>::quiet_NaN();
};
VarianceComponents nested_variance(std::span<const double> values,
                                   std::span<const std::int64_t> group);

} // namespace cdem::stats
