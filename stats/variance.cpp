#include "stats/variance.hpp"

#include <boost/math/distributions/fisher_f.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

namespace cdem::stats {

VarianceComponents nested_variance(std::span<const double> values,
                                   std::span<const std::int64_t> group) {
    if (values.size() != group.size())
        throw std::invalid_argument("nested_variance: values and group differ in length");
    // Layout index of each label, in the order of the layouts' first values.
    std::map<std::int64_t, std::size_t> index;
    std::vector<std::size_t> of(values.size());
    std::vector<double> sums;
    std::vector<std::size_t> counts;
    double total = 0.0;
    VarianceComponents v;
    for (std::size_t i = 0; i < values.size(); ++i) {
        if (std::isnan(values[i]))
            continue;
        const auto [it, added] = index.try_emplace(group[i], sums.size());
        if (added) {
            sums.push_back(0.0);
            counts.push_back(0);
        }
        of[i] = it->second;
        sums[it->second] += values[i];
        ++counts[it->second];
        total += values[i];
        ++v.n;
    }
    v.groups = sums.size();
    const std::size_t k = v.groups;
    if (k < 2 || v.n <= k)
        return v;
    const auto fk = static_cast<double>(k), fn = static_cast<double>(v.n);
    const double grand = total / fn;
    std::vector<double> means(k);
    double ssb = 0.0, sum_n2 = 0.0;
    for (std::size_t g = 0; g < k; ++g) {
        const auto ng = static_cast<double>(counts[g]);
        means[g] = sums[g] / ng;
        ssb += ng * (means[g] - grand) * (means[g] - grand);
        sum_n2 += ng * ng;
    }
    double ssw = 0.0;
    for (std::size_t i = 0; i < values.size(); ++i)
        if (!std::isnan(values[i]))
            ssw += (values[i] - means[of[i]]) * (values[i] - means[of[i]]);
    const double dfb = fk - 1.0, dfw = fn - fk;
    v.n0 = (fn - sum_n2 / fn) / dfb;
    v.mean_square_between = ssb / dfb;
    v.mean_square_within = ssw / dfw;
    v.within = v.mean_square_within;
    v.between = std::max(0.0, (v.mean_square_between - v.mean_square_within) / v.n0);
    const double sum = v.between + v.within;
    if (sum > 0.0) {
        v.share_between = v.between / sum;
        v.share_within = v.within / sum;
    }
    if (v.mean_square_within > 0.0) {
        v.f_statistic = v.mean_square_between / v.mean_square_within;
        v.p_value = boost::math::cdf(boost::math::complement(
            boost::math::fisher_f_distribution<double>(dfb, dfw), v.f_statistic));
    } else if (v.mean_square_between > 0.0) {
        v.f_statistic = std::numeric_limits<double>::infinity();
        v.p_value = 0.0;
    }
    return v;
}

} // namespace cdem::stats
