#include "stats/compare.hpp"

#include "stats/descriptive.hpp"
#include "stats/kolmogorov.hpp"

#include <boost/math/distributions/chi_squared.hpp>
#include <boost/math/distributions/normal.hpp>
#include <boost/multiprecision/cpp_int.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace cdem::stats {

namespace {

void check(std::span<const double> x, std::span<const double> y, const char* what) {
    if (x.empty() || y.empty())
        throw std::invalid_argument(std::string(what) + ": both samples must be non-empty");
    for (const auto s : {x, y})
        for (const double v : s)
            if (std::isnan(v))
                throw std::invalid_argument(std::string(what) + ": samples must not hold NaN");
}

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// SciPy 1.10's method="auto" switches (mannwhitneyu: asymptotic when both sizes exceed 8;
// ks_2samp: MAX_AUTO_N; wilcoxon: exact up to 50 pairs).
constexpr std::size_t mann_whitney_exact_max_small = 8;
constexpr std::size_t ks_exact_max_n = 10000;
constexpr std::size_t wilcoxon_exact_max_n = 50;

// ⌊a / b⌋ and ⌈a / b⌉ for b > 0 and a of either sign.
std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}
std::int64_t ceil_div(std::int64_t a, std::int64_t b) {
    const std::int64_t q = a / b;
    return (a % b != 0 && a > 0) ? q + 1 : q;
}

// P(D_{n,n} ≥ h/n) by reflection, nested as 2 A₁ (1 − A₂ (1 − …)).
double ks_exact_square(std::int64_t n, std::int64_t h) {
    double p = 0.0;
    for (std::int64_t k = n / h; k >= 0; --k) {
        // A_{k+1} = C(2n, n − (k+1)h) / C(2n, n − kh), h ratios.
        double a = 1.0;
        for (std::int64_t j = 0; j < h; ++j)
            a = static_cast<double>(n - k * h - j) * a / static_cast<double>(n + k * h + j + 1);
        p = a * (1.0 - p);
    }
    return 2.0 * p;
}

// P(D_{m,n} ≥ h/L) for m ≥ n: the fraction of the paths to each lattice point (x, y) that have
// touched |ng x − mg y| ≥ h, column x by column; q[y] holds the current column.
double ks_exact_lattice(std::int64_t m, std::int64_t n, std::int64_t h) {
    const std::int64_t g = std::gcd(m, n), mg = m / g, ng = n / g;
    // Column x = 0: (0, y) is inside for mg y < h; beyond, every path has touched.
    std::int64_t lo = 0, hi = std::min(ceil_div(h, mg), n + 1);
    std::vector<double> q(static_cast<std::size_t>(n + 1), 1.0);
    std::fill(q.begin(), q.begin() + hi, 0.0);
    for (std::int64_t x = 1; x <= m; ++x) {
        // Inside: ng x − h < mg y < ng x + h, y in [lo, hi).
        const std::int64_t new_lo = std::max<std::int64_t>(floor_div(ng * x - h, mg) + 1, 0);
        hi = std::min(ceil_div(ng * x + h, mg), n + 1);
        if (new_lo >= hi)
            return 1.0; // the whole column is outside: every path touches
        std::fill(q.begin() + lo, q.begin() + new_lo, 1.0);
        lo = new_lo;
        const auto fx = static_cast<double>(x);
        for (std::int64_t y = lo; y < hi; ++y) {
            const auto fy = static_cast<double>(y);
            const double below = y > 0 ? q[static_cast<std::size_t>(y - 1)] : 0.0;
            double& here = q[static_cast<std::size_t>(y)];
            here = (fx * here + fy * below) / (fx + fy);
        }
    }
    return q[static_cast<std::size_t>(n)];
}

// Ranks 1 … n of sorted values, ties sharing their mean; returns Σ(t³ − t) over the tie groups.
double midranks_sorted(std::span<const double> sorted, std::vector<double>& rank) {
    const std::size_t n = sorted.size();
    rank.assign(n, 0.0);
    double tie_term = 0.0;
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i + 1;
        while (j < n && sorted[j] == sorted[i])
            ++j;
        const double r = 0.5 * static_cast<double>(i + 1 + j);
        for (std::size_t l = i; l < j; ++l)
            rank[l] = r;
        const auto t = static_cast<double>(j - i);
        tie_term += t * t * t - t;
        i = j;
    }
    return tie_term;
}

} // namespace

double ks_two_sample_exact_p(std::size_t n1, std::size_t n2, double d) {
    if (n1 == 0 || n2 == 0)
        throw std::invalid_argument("ks_two_sample_exact_p: sizes must be positive");
    if (!(d >= 0.0))
        throw std::invalid_argument("ks_two_sample_exact_p: d must be ≥ 0");
    const auto m = static_cast<std::int64_t>(std::max(n1, n2)),
               n = static_cast<std::int64_t>(std::min(n1, n2));
    const std::int64_t g = std::gcd(m, n);
    const std::int64_t lcm = (m / g) * n;
    // np.round: half to even, the default rounding mode of nearbyint.
    const auto h =
        static_cast<std::int64_t>(std::nearbyint(std::min(d, 1.0) * static_cast<double>(lcm)));
    if (h == 0)
        return 1.0;
    const double p = (m == n) ? ks_exact_square(n, h) : ks_exact_lattice(m, n, h);
    return std::clamp(p, 0.0, 1.0);
}

double mann_whitney_exact_p(std::size_t n1, std::size_t n2, double u) {
    if (n1 == 0 || n2 == 0)
        throw std::invalid_argument("mann_whitney_exact_p: sizes must be positive");
    const std::size_t m = std::min(n1, n2), n = std::max(n1, n2);
    const double mn = static_cast<double>(m) * static_cast<double>(n);
    if (!(u >= 0.0 && u <= mn))
        throw std::invalid_argument("mann_whitney_exact_p: u must lie in [0, n1 n2]");
    if (mn > 4e6)
        return nan;
    // log C(n + m, m), to keep the 128-bit counts (and C(n + m, m) (n + m)) from overflowing.
    double log_total = 0.0;
    for (std::size_t i = 1; i <= m; ++i)
        log_total += std::log(static_cast<double>(n + i) / static_cast<double>(i));
    if (log_total > 30.0 * std::log(10.0))
        return nan;
    // P(U ≥ u_max) = P(U ≤ n₁n₂ − u_max) by symmetry: the counts of U = 0 … top.
    const auto u_max = static_cast<std::size_t>(std::max(u, mn - u)); // truncated, as SciPy
    const std::size_t top = m * n - u_max;
    using Int = boost::multiprecision::int128_t;
    std::vector<Int> c(top + 1, Int(0));
    c[0] = 1;
    Int total = 1; // C(n + i, i) after step i
    for (std::size_t i = 1; i <= m; ++i) {
        // [n+i choose i]_q = [n+i−1 choose i−1]_q (1 − q^{n+i}) / (1 − q^i), truncated at top.
        for (std::size_t k = top; k >= n + i && k <= top; --k)
            c[k] -= c[k - n - i];
        for (std::size_t k = i; k <= top; ++k)
            c[k] += c[k - i];
        total = total * static_cast<unsigned>(n + i) / static_cast<unsigned>(i);
    }
    Int tail = 0;
    for (const Int& v : c)
        tail += v;
    const double p = 2.0 * (static_cast<double>(tail) / static_cast<double>(total));
    return std::clamp(p, 0.0, 1.0);
}

double wilcoxon_exact_p(std::size_t n, double w_plus) {
    const double total = static_cast<double>(n) * static_cast<double>(n + 1) / 2.0;
    if (!(w_plus >= 0.0 && w_plus <= total))
        throw std::invalid_argument("wilcoxon_exact_p: w_plus must lie in [0, n(n + 1)/2]");
    if (n > 1000)
        return nan;
    const auto t = static_cast<std::size_t>(total);
    const auto w = static_cast<std::size_t>(w_plus); // truncated, as SciPy's int(r_plus)
    if (w == t / 2)
        return 1.0; // the centre of the law
    // counts[s]: the sign patterns of the ranks 1 … k whose positive ranks sum to s.
    std::vector<double> counts(t + 1, 0.0);
    counts[0] = 1.0;
    for (std::size_t k = 1; k <= n; ++k)
        for (std::size_t s = k * (k + 1) / 2; s >= k; --s)
            counts[s] += counts[s - k];
    double below = 0.0, above = 0.0;
    for (std::size_t s = 0; s <= w; ++s)
        below += counts[s];
    for (std::size_t s = w; s <= t; ++s)
        above += counts[s];
    const double p = 2.0 * std::ldexp(std::min(below, above), -static_cast<int>(n));
    return std::min(p, 1.0);
}

MannWhitney mann_whitney(std::span<const double> x, std::span<const double> y) {
    check(x, y, "mann_whitney");
    const std::size_t n1 = x.size(), n2 = y.size(), n = n1 + n2;
    // Pooled values with their origin, sorted by value (ties by origin, for a fixed order).
    std::vector<std::pair<double, bool>> pooled;
    pooled.reserve(n);
    for (const double v : x)
        pooled.emplace_back(v, true);
    for (const double v : y)
        pooled.emplace_back(v, false);
    std::sort(pooled.begin(), pooled.end());
    double rank_sum_x = 0.0, tie_term = 0.0;
    for (std::size_t i = 0; i < n;) {
        std::size_t j = i + 1;
        while (j < n && pooled[j].first == pooled[i].first)
            ++j;
        // Ranks i+1 … j share their mean (i + 1 + j) / 2.
        const double rank = 0.5 * static_cast<double>(i + 1 + j);
        for (std::size_t l = i; l < j; ++l)
            if (pooled[l].second)
                rank_sum_x += rank;
        const auto t = static_cast<double>(j - i);
        tie_term += t * t * t - t;
        i = j;
    }
    MannWhitney r;
    const auto f1 = static_cast<double>(n1), f2 = static_cast<double>(n2),
               fn = static_cast<double>(n);
    r.u = rank_sum_x - f1 * (f1 + 1.0) / 2.0;
    const double u_max = std::max(r.u, f1 * f2 - r.u);
    const double mu = f1 * f2 / 2.0;
    const double sigma = std::sqrt(f1 * f2 / 12.0 * ((fn + 1.0) - tie_term / (fn * (fn - 1.0))));
    r.z = (u_max - mu - 0.5) / sigma;
    const boost::math::normal_distribution<double> normal;
    if (std::isfinite(r.z))
        r.p_value =
            std::clamp(2.0 * boost::math::cdf(boost::math::complement(normal, r.z)), 0.0, 1.0);
    else
        r.p_value = 1.0; // all values tied: no evidence of a difference
    r.cles = r.u / (f1 * f2);
    r.rank_biserial = 2.0 * r.cles - 1.0;
    if (tie_term == 0.0 && std::min(n1, n2) <= mann_whitney_exact_max_small)
        r.p_exact = mann_whitney_exact_p(n1, n2, r.u);
    r.p_value_auto = std::isnan(r.p_exact) ? r.p_value : r.p_exact;
    return r;
}

KsTwoSample ks_two_sample(std::span<const double> x, std::span<const double> y) {
    check(x, y, "ks_two_sample");
    std::vector<double> a(x.begin(), x.end()), b(y.begin(), y.end());
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    const std::size_t n1 = a.size(), n2 = b.size();
    // Walk both sorted samples; after all values equal to the current one are taken, the ECDFs
    // are i/n₁ and j/n₂.
    std::size_t i = 0, j = 0;
    double d = 0.0;
    while (i < n1 || j < n2) {
        const double v = (j >= n2 || (i < n1 && a[i] <= b[j])) ? a[i] : b[j];
        while (i < n1 && a[i] == v)
            ++i;
        while (j < n2 && b[j] == v)
            ++j;
        const double diff = static_cast<double>(i) / static_cast<double>(n1) -
                            static_cast<double>(j) / static_cast<double>(n2);
        d = std::max(d, std::abs(diff));
    }
    KsTwoSample r;
    r.d = d;
    const auto f1 = static_cast<double>(n1), f2 = static_cast<double>(n2);
    // The larger size first, as scipy orders them (the product is symmetric up to rounding).
    const double big = std::max(f1, f2), small = std::min(f1, f2);
    r.effective_n = big * small / (big + small);
    const auto ne = static_cast<int>(std::nearbyint(r.effective_n));
    r.p_value = kolmogorov_smirnov_sf(std::max(ne, 1), d);
    r.p_limit = kolmogorov_sf(std::sqrt(r.effective_n) * d);
    if (std::max(n1, n2) <= ks_exact_max_n)
        r.p_exact = ks_two_sample_exact_p(n1, n2, d);
    r.p_value_auto = std::isnan(r.p_exact) ? r.p_value : r.p_exact;
    return r;
}

double cohen_d(std::span<const double> x, std::span<const double> y) {
    const auto n1 = static_cast<double>(x.size()), n2 = static_cast<double>(y.size());
    if (n1 + n2 < 3.0 || x.empty() || y.empty())
        return std::numeric_limits<double>::quiet_NaN();
    const double v1 = x.size() > 1 ? variance(x, 1) : 0.0;
    const double v2 = y.size() > 1 ? variance(y, 1) : 0.0;
    const double pooled = std::sqrt(((n1 - 1.0) * v1 + (n2 - 1.0) * v2) / (n1 + n2 - 2.0));
    return (mean(x) - mean(y)) / pooled;
}

Wilcoxon wilcoxon_signed_rank(std::span<const double> x, std::span<const double> y) {
    if (x.size() != y.size())
        throw std::invalid_argument("wilcoxon_signed_rank: the samples must have the same size");
    std::vector<double> d;
    d.reserve(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
        if (!std::isnan(x[i]) && !std::isnan(y[i]))
            d.push_back(x[i] - y[i]);
    if (d.empty())
        throw std::invalid_argument("wilcoxon_signed_rank: no pair without NaN");
    Wilcoxon r;
    r.median_difference = median(d);
    // The non-zero differences, ordered by |d| (ties by sign, for a fixed order).
    std::vector<std::pair<double, double>> nz; // (|d|, d)
    for (const double v : d)
        if (v != 0.0)
            nz.emplace_back(std::abs(v), v);
    std::sort(nz.begin(), nz.end());
    const std::size_t n = nz.size();
    r.n = n;
    if (n == 0)
        return r; // w 0, p 1, rank-biserial 0
    std::vector<double> magnitude(n), rank;
    for (std::size_t i = 0; i < n; ++i)
        magnitude[i] = nz[i].first;
    const double tie_term = midranks_sorted(magnitude, rank);
    double w_plus = 0.0, w_minus = 0.0;
    for (std::size_t i = 0; i < n; ++i)
        (nz[i].second > 0.0 ? w_plus : w_minus) += rank[i];
    r.w = std::min(w_plus, w_minus);
    r.matched_rank_biserial = (w_plus - w_minus) / (w_plus + w_minus);
    const bool zeros = n < d.size();
    if (d.size() <= wilcoxon_exact_max_n && !zeros && tie_term == 0.0) {
        r.exact = true;
        r.p_value = wilcoxon_exact_p(n, w_plus);
        return r;
    }
    const auto fn = static_cast<double>(n);
    const double mu = fn * (fn + 1.0) * 0.25;
    // Σ t(t² − 1) = Σ(t³ − t); SciPy subtracts half of it.
    const double sigma = std::sqrt((fn * (fn + 1.0) * (2.0 * fn + 1.0) - 0.5 * tie_term) / 24.0);
    const double z = (r.w - mu) / sigma;
    const boost::math::normal_distribution<double> normal;
    r.p_value =
        std::isfinite(z)
            ? std::min(1.0, 2.0 * boost::math::cdf(boost::math::complement(normal, std::abs(z))))
            : 1.0;
    return r;
}

KruskalWallis kruskal_wallis(const std::vector<std::vector<double>>& groups) {
    KruskalWallis r;
    std::vector<std::pair<double, std::size_t>> pooled; // value, group
    std::vector<double> size;
    for (const std::vector<double>& g : groups) {
        const std::size_t before = pooled.size();
        for (const double v : g)
            if (!std::isnan(v))
                pooled.emplace_back(v, size.size());
        if (pooled.size() > before)
            size.push_back(static_cast<double>(pooled.size() - before));
    }
    r.groups = size.size();
    r.n = pooled.size();
    r.h = r.p_value = nan;
    if (r.groups < 2)
        return r;
    std::sort(pooled.begin(), pooled.end());
    std::vector<double> sorted(pooled.size()), rank;
    for (std::size_t i = 0; i < pooled.size(); ++i)
        sorted[i] = pooled[i].first;
    const double tie_term = midranks_sorted(sorted, rank);
    std::vector<double> rank_sum(r.groups, 0.0);
    for (std::size_t i = 0; i < pooled.size(); ++i)
        rank_sum[pooled[i].second] += rank[i];
    const auto n = static_cast<double>(r.n);
    const double correction = 1.0 - tie_term / (n * n * n - n);
    if (!(correction > 0.0))
        return r; // all values equal
    double sum = 0.0;
    for (std::size_t g = 0; g < r.groups; ++g)
        sum += rank_sum[g] * rank_sum[g] / size[g];
    r.h = (12.0 / (n * (n + 1.0)) * sum - 3.0 * (n + 1.0)) / correction;
    const boost::math::chi_squared_distribution<double> law(static_cast<double>(r.groups - 1));
    r.p_value = boost::math::cdf(boost::math::complement(law, std::max(r.h, 0.0)));
    return r;
}

} // namespace cdem::stats
