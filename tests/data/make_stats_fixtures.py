#!/usr/bin/python3
"""Reference values of the statistics library (stats/) from SciPy and NumPy.

Draws small fixed samples (seeded NumPy generator), evaluates each estimator of stats/ with
SciPy/NumPy, and writes them twice: tests/data/stats_fixtures.json (to read) and
tests/data/stats_fixtures.hpp (constexpr arrays and values that tests/test_stats.cpp includes;
the project has no JSON reader). Run with Debian's python3 (python3-scipy, python3-numpy,
python3-mpmath):

    /usr/bin/python3 tests/data/make_stats_fixtures.py

Where SciPy has no function for a quantity (the Weibull profile-likelihood root, the observed
information, Cohen's d), the reference is computed here from its formula with SciPy's root
finder and distributions, independently of the C++ code, and cross-checked numerically.
"""

import json
import math
import pathlib
import warnings
from fractions import Fraction

import mpmath
import numpy as np
import scipy
from scipy import optimize, special, stats

HERE = pathlib.Path(__file__).resolve().parent
SEED = 20240607


def rounded(a, digits):
    """Values rounded to `digits` decimals: readable, and exactly the doubles C++ parses."""
    return [float(round(float(v), digits)) for v in a]


rng = np.random.default_rng(SEED)
weibull_a = rounded(stats.weibull_min.rvs(6.0, scale=150.0, size=40, random_state=rng), 3)
weibull_b = rounded(stats.weibull_min.rvs(4.5, scale=135.0, size=35, random_state=rng), 3)
normal_s = rounded(rng.normal(10.0, 2.0, size=50), 4)
lognormal_s = rounded(rng.lognormal(3.0, 0.4, size=45), 4)
tied_a = [float(v) for v in rng.integers(0, 12, size=25)]
tied_b = [float(v) for v in rng.integers(2, 14, size=30)]
bimodal = rounded(np.concatenate([rng.normal(100.0, 5.0, 30), rng.normal(160.0, 5.0, 30)]), 3)
with_nan = list(weibull_a[:20])
with_nan[3] = math.nan
with_nan[11] = math.nan
with_nan[17] = math.nan

out = {}  # name -> value (float, int, list of floats, or list of dicts for cases)
out["seed"] = SEED
out["weibull_a"] = weibull_a
out["weibull_b"] = weibull_b
out["normal_sample"] = normal_s
out["lognormal_sample"] = lognormal_s
out["tied_a"] = tied_a
out["tied_b"] = tied_b
out["bimodal"] = bimodal
out["with_nan"] = with_nan


# --- Descriptive ------------------------------------------------------------------------------
def summary(name, x):
    x = np.asarray(x)
    x = x[~np.isnan(x)]
    out[name + "_n"] = int(x.size)
    out[name + "_mean"] = float(np.mean(x))
    out[name + "_std"] = float(np.std(x, ddof=1))
    out[name + "_cov"] = float(np.std(x, ddof=1) / np.mean(x))
    out[name + "_median"] = float(np.median(x))
    for p in (5, 25, 75, 95):
        out[name + f"_q{p:02d}"] = float(np.quantile(x, p / 100))
    out[name + "_skewness"] = float(stats.skew(x, bias=False))
    out[name + "_min"] = float(np.min(x))
    out[name + "_max"] = float(np.max(x))


summary("summary_a", weibull_a)
summary("summary_nan", with_nan)
quantile_p = [0.0, 0.01, 0.1, 1 / 3, 0.5, 0.9, 0.975, 1.0]
out["quantile_p"] = quantile_p
out["quantile_a"] = [float(np.quantile(weibull_a, p)) for p in quantile_p]
xs = np.sort(tied_a)
ux = np.unique(xs)
out["ecdf_x"] = [float(v) for v in ux]
out["ecdf_f"] = [float(v) for v in np.searchsorted(xs, ux, side="right") / xs.size]

# --- Bootstrap: scipy.stats.bootstrap's intervals from its own replicates ---------------------
# The C++ code draws other resamples (Boost.Random), so the comparison is of the interval given
# the replicates: the replicates are written out, and the C++ code turns them into intervals.
boot_x = np.asarray(weibull_a[:20])
out["boot_sample"] = [float(v) for v in boot_x]
out["boot_resamples"] = 299
out["boot_level"] = 0.9
for stat_name, fn in (("mean", np.mean), ("median", np.median)):
    for method in ("percentile", "BCa"):
        res = stats.bootstrap((boot_x,), fn, n_resamples=299, confidence_level=0.9,
                              method=method, random_state=np.random.default_rng(SEED + 1))
        reps = res.bootstrap_distribution
        # The same generator state gives the same resamples for both methods.
        key = f"boot_{stat_name}"
        if key + "_replicates" in out:
            assert out[key + "_replicates"] == [float(v) for v in reps]
        out[key + "_replicates"] = [float(v) for v in reps]
        out[key + f"_{method.lower()}_low"] = float(res.confidence_interval.low)
        out[key + f"_{method.lower()}_high"] = float(res.confidence_interval.high)

# --- Fits -------------------------------------------------------------------------------------
def weibull_mle(x):
    x = np.asarray(x, dtype=float)
    lx = np.log(x)

    def profile(m):  # d/dm of the profile log-likelihood, scaled: zero at the MLE
        w = np.exp(m * (lx - lx.max()))
        return np.sum(w * lx) / np.sum(w) - 1.0 / m - lx.mean()

    m = optimize.brentq(profile, 0.05, 200.0, xtol=1e-15, rtol=4 * np.finfo(float).eps,
                        maxiter=500)
    lam = float(np.mean(x ** m) ** (1.0 / m))
    ll = float(np.sum(stats.weibull_min.logpdf(x, m, scale=lam)))
    return m, lam, ll


def weibull_observed_information_log(x, m, lam):
    """-Hessian of the log-likelihood in (log m, log λ), closed form."""
    x = np.asarray(x, dtype=float)
    n = x.size
    t = x / lam
    u = np.log(t)
    tm = t ** m
    d2_mm = -n / m**2 - np.sum(tm * u * u)
    d2_ll = n * m / lam**2 - m * (m + 1) / lam**2 * np.sum(tm)
    d2_ml = -n / lam + np.sum(tm) / lam + m / lam * np.sum(tm * u)
    d_m = n / m + np.sum(u) - np.sum(tm * u)
    d_l = -n * m / lam + m / lam * np.sum(tm)
    # chain rule to a = log m, b = log λ (the gradient terms vanish at the MLE)
    h = np.array([[m * m * d2_mm + m * d_m, m * lam * d2_ml],
                  [m * lam * d2_ml, lam * lam * d2_ll + lam * d_l]])
    return -h


def weibull_hessian_numeric(x, m, lam, h=1e-4):
    def ll(a, b):
        return np.sum(stats.weibull_min.logpdf(x, math.exp(a), scale=math.exp(b)))

    a0, b0 = math.log(m), math.log(lam)
    H = np.zeros((2, 2))
    H[0, 0] = (ll(a0 + h, b0) - 2 * ll(a0, b0) + ll(a0 - h, b0)) / h**2
    H[1, 1] = (ll(a0, b0 + h) - 2 * ll(a0, b0) + ll(a0, b0 - h)) / h**2
    H[0, 1] = H[1, 0] = (ll(a0 + h, b0 + h) - ll(a0 + h, b0 - h) - ll(a0 - h, b0 + h)
                         + ll(a0 - h, b0 - h)) / (4 * h * h)
    return -H


def weibull_refs(name, x):
    m, lam, ll = weibull_mle(x)
    info = weibull_observed_information_log(x, m, lam)
    num = weibull_hessian_numeric(np.asarray(x), m, lam)
    assert np.allclose(info, num, rtol=1e-5), (info, num)
    cov = np.linalg.inv(info)
    z = stats.norm.ppf(0.975)
    se_a, se_b = math.sqrt(cov[0, 0]), math.sqrt(cov[1, 1])
    out[name + "_m"] = m
    out[name + "_scale"] = lam
    out[name + "_loglik"] = ll
    out[name + "_m_low"] = m * math.exp(-z * se_a)
    out[name + "_m_high"] = m * math.exp(z * se_a)
    out[name + "_scale_low"] = lam * math.exp(-z * se_b)
    out[name + "_scale_high"] = lam * math.exp(z * se_b)
    c, loc, scale = stats.weibull_min.fit(x, floc=0)
    out[name + "_scipy_fit_m"] = float(c)
    out[name + "_scipy_fit_scale"] = float(scale)
    out[name + "_scipy_fit_loglik"] = float(np.sum(stats.weibull_min.logpdf(x, c, scale=scale)))
    return m, lam


def other_fits(name, x):
    mu, sigma = stats.norm.fit(x)
    out[name + "_normal_mean"] = float(mu)
    out[name + "_normal_sigma"] = float(sigma)
    out[name + "_normal_loglik"] = float(np.sum(stats.norm.logpdf(x, mu, sigma)))
    s, loc, scale = stats.lognorm.fit(x, floc=0)
    out[name + "_lognormal_mu"] = float(math.log(scale))
    out[name + "_lognormal_sigma"] = float(s)
    out[name + "_lognormal_loglik"] = float(np.sum(stats.lognorm.logpdf(x, s, scale=scale)))
    lls = {"weibull": out[name + "_loglik"], "normal": out[name + "_normal_loglik"],
           "lognormal": out[name + "_lognormal_loglik"]}
    aics = {k: 2 * 2 - 2 * v for k, v in lls.items()}
    out[name + "_best"] = min(aics, key=aics.get)


wa_m, wa_lam = weibull_refs("weibull_fit_a", weibull_a)
other_fits("weibull_fit_a", weibull_a)
weibull_refs("weibull_fit_normal", normal_s)
other_fits("weibull_fit_normal", normal_s)
weibull_refs("weibull_fit_lognormal", lognormal_s)
other_fits("weibull_fit_lognormal", lognormal_s)

# --- Goodness of fit --------------------------------------------------------------------------
out["ks_fixed_mean"], out["ks_fixed_sigma"] = 10.5, 2.2
out["ks_normal_fixed"] = float(stats.kstest(normal_s, stats.norm(10.5, 2.2).cdf).statistic)
out["ks_weibull_fitted"] = float(
    stats.kstest(weibull_a, stats.weibull_min(wa_m, scale=wa_lam).cdf).statistic)
out["ad_normal"] = float(stats.anderson(normal_s, "norm").statistic)
xw = np.sort(weibull_a)
i = np.arange(1, xw.size + 1)
logcdf = stats.weibull_min.logcdf(xw, wa_m, scale=wa_lam)
logsf = stats.weibull_min.logsf(xw, wa_m, scale=wa_lam)
out["ad_weibull_fitted"] = float(
    -xw.size - np.sum((2 * i - 1.0) / xw.size * (logcdf + logsf[::-1])))

# --- Two samples ------------------------------------------------------------------------------
def two_sample(name, x, y):
    r = stats.mannwhitneyu(x, y, alternative="two-sided", method="asymptotic",
                           use_continuity=True)
    n1, n2 = len(x), len(y)
    out[name + "_u"] = float(r.statistic)
    out[name + "_u_p"] = float(r.pvalue)
    out[name + "_cles"] = float(r.statistic / (n1 * n2))
    out[name + "_rank_biserial"] = float(2 * r.statistic / (n1 * n2) - 1)
    k = stats.ks_2samp(x, y, alternative="two-sided", method="asymp")
    out[name + "_ks_d"] = float(k.statistic)
    out[name + "_ks_p"] = float(k.pvalue)
    en = n1 * n2 / (n1 + n2)
    out[name + "_ks_p_limit"] = float(special.kolmogorov(math.sqrt(en) * k.statistic))
    s1, s2 = np.var(x, ddof=1), np.var(y, ddof=1)
    pooled = math.sqrt(((n1 - 1) * s1 + (n2 - 1) * s2) / (n1 + n2 - 2))
    out[name + "_cohen_d"] = float((np.mean(x) - np.mean(y)) / pooled)


two_sample("two_weibull", weibull_a, weibull_b)
two_sample("two_tied", tied_a, tied_b)

# The finite-n Kolmogorov-Smirnov distribution (scipy.stats.kstwo) and its limit (kstwobign).
ks_cases = []
for n, d in ((5, 0.3), (5, 0.55), (10, 0.25), (25, 0.12), (25, 0.3), (60, 0.1), (100, 0.15),
             (140, 0.05), (150, 0.08), (300, 0.06), (300, 0.09)):
    ks_cases.append({"n": n, "d": d, "sf": float(stats.kstwo.sf(d, n))})
out["kstwo_cases"] = ks_cases
kolm = []
for z in (0.05, 0.3, 0.5, 0.8, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0):
    kolm.append({"z": z, "sf": float(special.kolmogorov(z)),
                 "cdf": float(stats.kstwobign.cdf(z))})
out["kolmogorov_cases"] = kolm

# --- Proportions ------------------------------------------------------------------------------
wilson = []
for k, n, level in ((7, 20, 0.95), (0, 15, 0.95), (15, 15, 0.95), (43, 120, 0.9),
                    (1, 3, 0.99), (250, 1000, 0.95)):
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=level, method="wilson")
    wilson.append({"k": k, "n": n, "level": level, "low": float(ci.low), "high": float(ci.high)})
out["wilson_cases"] = wilson


def fisher_tolerance_1e7(a, b, c, d):
    """Two-sided p-value with the relative tolerance 1 + 1e-7 (R's fisher.test)."""
    n1, n2, col = a + b, c + d, a + c
    support = range(max(0, col - n2), min(n1, col) + 1)
    pmf = stats.hypergeom.pmf(list(support), n1 + n2, n1, col)
    p_obs = stats.hypergeom.pmf(a, n1 + n2, n1, col)
    return float(min(1.0, np.sum(pmf[pmf <= p_obs * (1 + 1e-7)])))


fisher = []
for a, b, c, d in ((3, 7, 9, 2), (12, 5, 4, 10), (0, 5, 6, 1), (20, 15, 18, 17), (1, 9, 11, 3),
                   (8, 2, 1, 5), (5, 5, 5, 5), (40, 10, 25, 25)):
    r = stats.fisher_exact([[a, b], [c, d]], alternative="two-sided")
    p7 = fisher_tolerance_1e7(a, b, c, d)
    assert math.isclose(p7, r.pvalue, rel_tol=1e-12), (a, b, c, d, p7, r.pvalue)
    odds = float(r.statistic)
    fisher.append({"a": a, "b": b, "c": c, "d": d, "odds_ratio": odds, "p": float(r.pvalue)})
out["fisher_cases"] = fisher

# --- Paths, maps, convergence (a generator of its own: the samples above keep their values) ---
rng2 = np.random.default_rng(SEED + 100)

# Circular: directions (period 360, von Mises around 40 deg, some angles beyond [0, 360)), crack
# orientations (axial, period 180, around 170 deg so that they wrap), and a sample with NaN.
circ_dir = rounded(np.degrees(rng2.vonmises(math.radians(40.0), 2.0, size=40))
                   + 360.0 * rng2.integers(-1, 2, size=40), 4)
circ_axial = rounded(np.mod(np.degrees(rng2.vonmises(0.0, 1.5, size=35)) / 2.0 + 170.0, 180.0),
                     4)
circ_nan = list(circ_dir[:15])
circ_nan[2] = math.nan
circ_nan[9] = math.nan
out["circ_dir"] = circ_dir
out["circ_axial"] = circ_axial
out["circ_nan"] = circ_nan


def circular(name, a, period):
    a = np.asarray(a, dtype=float)
    a = a[~np.isnan(a)]
    n = a.size
    out[name + "_n"] = int(n)
    out[name + "_mean"] = float(stats.circmean(a, high=period, low=0))  # in [0, period)
    out[name + "_std"] = float(stats.circstd(a, high=period, low=0))
    phi = 2 * np.pi * a / period
    r = float(stats.directional_stats(np.column_stack([np.cos(phi), np.sin(phi)]))
              .mean_resultant_length)
    out[name + "_r"] = r
    # Rayleigh test (SciPy 1.10 has none): Zar 1999 eq. 27.4, from the R above.
    rn = n * r
    out[name + "_z"] = n * r * r
    out[name + "_p"] = float(min(1.0, max(0.0, math.exp(
        math.sqrt(1 + 4 * n + 4 * (n * n - rn * rn)) - (1 + 2 * n)))))


circular("circ_dir", circ_dir, 360.0)
circular("circ_axial", circ_axial, 180.0)
circular("circ_nan", circ_nan, 360.0)

# Convergence: scipy.stats.t.interval on the prefixes of a sample with NaN; the realisations
# needed by brute force (n = 2, 3, ... with scipy.stats.t.ppf). SciPy 1.10's t quantile (Cephes'
# stdtrit) is off by up to ~2e-9 relative at 1 to 8 degrees of freedom, so the intervals are
# also given with the quantile solved to 40 digits with mpmath (Debian's python3-mpmath).
conv = list(rounded(rng2.weibull(5.0, size=30) * 140.0, 3))
conv[4] = math.nan
conv[17] = math.nan
out["conv_sample"] = conv
out["conv_level"] = 0.9
cv = np.asarray([v for v in conv if not math.isnan(v)])


def t_quantile_exact(q, df):
    """Student's t quantile (q > 1/2) to 40 digits: 1 − q = I_{df/(df+t²)}(df/2, 1/2) / 2."""
    with mpmath.workdps(40):
        tail = 1 - mpmath.mpf(q)
        f = lambda t: mpmath.betainc(mpmath.mpf(df) / 2, mpmath.mpf(1) / 2, 0, df / (df + t * t),
                                     regularized=True) / 2 - tail
        return float(mpmath.findroot(f, mpmath.mpf(stats.t.ppf(q, df))))


lows, highs, means, lows_exact, highs_exact = [], [], [], [], []
for n in range(2, cv.size + 1):
    p = cv[:n]
    sem = np.std(p, ddof=1) / math.sqrt(n)
    lo, hi = stats.t.interval(0.9, n - 1, loc=np.mean(p), scale=sem)
    means.append(float(np.mean(p)))
    lows.append(float(lo))
    highs.append(float(hi))
    t = t_quantile_exact(0.95, n - 1)
    assert math.isclose(t, stats.t.ppf(0.95, n - 1), rel_tol=3e-9)
    lows_exact.append(float(np.mean(p) - t * sem))
    highs_exact.append(float(np.mean(p) + t * sem))
out["conv_mean"] = means
out["conv_low"] = lows
out["conv_high"] = highs
out["conv_low_exact"] = lows_exact
out["conv_high_exact"] = highs_exact


def needed_brute(mean, sd, rel, level):
    n = np.arange(2, 200001)
    ok = stats.t.ppf((1 + level) / 2, n - 1) * sd / np.sqrt(n) <= rel * abs(mean)
    first = int(n[np.argmax(ok)])
    assert ok.any() and ok[first - 2:].all()  # monotone: every larger n is enough too
    return first


needed = []
for mean, sd, rel, level in ((150.0, 20.0, 0.05, 0.95), (150.0, 20.0, 0.01, 0.95),
                             (10.0, 2.0, 0.1, 0.9), (-5.0, 3.0, 0.02, 0.99),
                             (100.0, 50.0, 0.5, 0.95), (1.0, 10.0, 0.5, 0.95),
                             (100.0, 1.0, 0.5, 0.95), (42.0, 7.5, 0.003, 0.95),
                             (3.0, 1.2, 0.25, 0.8)):
    needed.append({"mean": mean, "std": sd, "rel": rel, "level": level,
                   "n": needed_brute(mean, sd, rel, level)})
out["needed_cases"] = needed

# Variance components: an unbalanced nested sample (7 layouts of 3 to 9 packings, labels not in
# order), F and p from scipy.stats.f_oneway, the components from their formulas.
labels = [11, 3, 25, 7, 19, 2, 40]
sizes = [5, 3, 9, 6, 4, 8, 7]
vg, vv = [], []
for lab, size in zip(labels, sizes):
    mu = 100.0 + rng2.normal(0.0, 6.0)
    vv += rounded(mu + rng2.normal(0.0, 4.0, size=size), 3)
    vg += [lab] * size
order = rng2.permutation(len(vv))  # interleave the layouts
vv = [vv[i] for i in order]
vg = [vg[i] for i in order]
vv[5] = math.nan  # dropped with its label
out["var_values"] = vv
out["var_groups"] = [float(g) for g in vg]
va, ga = np.asarray(vv), np.asarray(vg)
keep = ~np.isnan(va)
va, ga = va[keep], ga[keep]
groups = [va[ga == lab] for lab in labels]
f = stats.f_oneway(*groups)
N, k = va.size, len(groups)
ni = np.asarray([g.size for g in groups], dtype=float)
gm = va.mean()
msb = float(np.sum(ni * (np.asarray([g.mean() for g in groups]) - gm) ** 2) / (k - 1))
msw = float(sum(np.sum((g - g.mean()) ** 2) for g in groups) / (N - k))
n0 = float((N - np.sum(ni ** 2) / N) / (k - 1))
between = max(0.0, (msb - msw) / n0)
out["var_n"] = int(N)
out["var_k"] = int(k)
out["var_n0"] = n0
out["var_msb"] = msb
out["var_msw"] = msw
out["var_between"] = between
out["var_within"] = msw
out["var_share_between"] = between / (between + msw)
out["var_f"] = float(f.statistic)
out["var_p"] = float(f.pvalue)
assert math.isclose(msb / msw, f.statistic, rel_tol=1e-12)

# Damage maps: 12 realisations of 0 to 30 points over [-1.5, 3.5] × [0, 3.5], a third of them on
# multiples of 0.25 (on cell edges), per realisation numpy.histogram2d(...) > 0, averaged.
counts = rng2.integers(0, 31, size=12)
counts[3] = 0  # a realisation without damage
mx, my, moff = [], [], [0]
for c in counts:
    px = rng2.uniform(-1.5, 3.5, size=c)
    py = rng2.uniform(0.0, 3.5, size=c)
    on_edge = rng2.random(size=c) < 1 / 3
    px = np.where(on_edge, np.round(px * 4) / 4, np.round(px, 3))
    py = np.where(on_edge, np.round(py * 4) / 4, np.round(py, 3))
    mx += [float(v) for v in px]
    my += [float(v) for v in py]
    moff.append(moff[-1] + int(c))
out["map_xy"] = [float(v) for pair in zip(mx, my) for v in pair]
out["map_offsets"] = [float(v) for v in moff]


def damage_map(name, x0, y0, width, height, columns):
    cell = width / columns
    rows = int(math.ceil(height / cell))
    assert abs(height / cell - round(height / cell)) > 1e-6 or rows == round(height / cell)
    xe = x0 + np.arange(columns + 1) * cell
    ye = y0 + np.arange(rows + 1) * cell
    hit = np.zeros((rows, columns))
    X, Y = np.asarray(mx), np.asarray(my)
    for r in range(len(moff) - 1):
        h, _, _ = np.histogram2d(X[moff[r]:moff[r + 1]], Y[moff[r]:moff[r + 1]], bins=(xe, ye))
        hit += (h.T > 0)
    out[name + "_grid"] = [x0, y0, width, height, float(columns)]
    out[name + "_rows"] = rows
    out[name + "_cell"] = float(cell)
    out[name + "_p"] = [float(v) for v in (hit / (len(moff) - 1)).ravel()]


damage_map("map_a", -1.0, 0.5, 4.0, 2.5, 8)  # cell 0.5: edges on the multiples of 0.25
damage_map("map_b", -1.2, 0.1, 3.0, 2.9, 7)  # cell 3/7, inexact edges

# Envelopes: three small load-displacement curves (one with a load drop at a repeated x, one
# ending early, one starting late), numpy.interp and numpy.quantile at each grid value.
env_curves = [
    ([0.0, 0.1, 0.2, 0.2, 0.3, 0.5], [0.0, 10.0, 18.0, 5.0, 6.0, 2.0]),
    ([0.0, 0.05, 0.15, 0.25], [0.0, 4.5, 13.0, 1.0]),
    ([0.05, 0.1, 0.1, 0.1, 0.35, 0.45], [0.0, 7.0, 9.0, 3.0, 8.5, 4.25]),
]
ex = [v for c in env_curves for v in c[0]]
ey = [v for c in env_curves for v in c[1]]
eoff = [0]
for c in env_curves:
    eoff.append(eoff[-1] + len(c[0]))
out["env_x"] = ex
out["env_y"] = ey
out["env_offsets"] = [float(v) for v in eoff]
out["env_grid"] = [float(v) for v in np.linspace(0.0, max(ex), 11)]
out["env_custom_grid"] = [-0.05, 0.0, 0.05, 0.1, 0.2, 0.25, 0.33, 0.45, 0.5, 0.6]
out["env_low_q"], out["env_high_q"] = 0.1, 0.9


def envelope(name, grid):
    med, lo, hi, cnt = [], [], [], []
    for g in grid:
        vals = [float(np.interp(g, cx, cy)) for cx, cy in env_curves if cx[0] <= g <= cx[-1]]
        cnt.append(float(len(vals)))
        med.append(float(np.quantile(vals, 0.5)) if vals else math.nan)
        lo.append(float(np.quantile(vals, 0.1)) if vals else math.nan)
        hi.append(float(np.quantile(vals, 0.9)) if vals else math.nan)
    out[name + "_median"] = med
    out[name + "_low"] = lo
    out[name + "_high"] = hi
    out[name + "_count"] = cnt


envelope("env", out["env_grid"])
envelope("env_custom", out["env_custom_grid"])

# --- Exact small-sample tests (a third generator: the samples above keep their values) --------
# Each case's samples go into one flat array (x then y), the case records its offsets and sizes.
# Besides SciPy's values, the exact p-values are computed here from integer counts (Python's
# big integers, fractions.Fraction), independently of SciPy and of the C++ code.
rng3 = np.random.default_rng(SEED + 200)


def exact_ks_fraction(n1, n2, d):
    """P(D >= d): 1 - (lattice paths staying strictly inside the band) / C(n1 + n2, n1)."""
    m, n = max(n1, n2), min(n1, n2)
    g = math.gcd(m, n)
    h = int(np.round(d * (m // g) * n))
    if h == 0:
        return Fraction(1)
    mg, ng = m // g, n // g
    col = [1 if mg * y < h else 0 for y in range(n + 1)]
    for y in range(1, n + 1):
        col[y] = col[y] and col[y - 1]
    for x in range(1, m + 1):
        new = [0] * (n + 1)
        for y in range(n + 1):
            if abs(ng * x - mg * y) < h:
                new[y] = col[y] + (new[y - 1] if y > 0 else 0)
        col = new
    return 1 - Fraction(col[n], math.comb(m + n, n))


def exact_mw_fraction(n1, n2, u):
    """2 P(U >= max(u, n1 n2 - u)) from the counts of U (partitions in an n1 x n2 box)."""
    m, n = min(n1, n2), max(n1, n2)
    # counts[k] of U = k for m values among m + n: f(m, n, k) = f(m-1, n, k-n) + f(m, n-1, k)
    f = {(0, b): [1] for b in range(n + 1)}
    for a in range(1, m + 1):
        f[(a, 0)] = [1]
        for b in range(1, n + 1):
            size = a * b + 1
            c = [0] * size
            for k, v in enumerate(f[(a - 1, b)]):
                c[k + b] += v
            for k, v in enumerate(f[(a, b - 1)]):
                c[k] += v
            f[(a, b)] = c
    counts = f[(m, n)]
    umax = int(max(u, n1 * n2 - u))
    return min(Fraction(1), 2 * Fraction(sum(counts[umax:]), math.comb(m + n, m)))


def exact_wilcoxon_fraction(n, r_plus):
    counts = [1] + [0] * (n * (n + 1) // 2)
    for k in range(1, n + 1):
        for s in range(len(counts) - 1, k - 1, -1):
            counts[s] += counts[s - k]
    r = int(r_plus)
    if r == (len(counts) - 1) // 2:
        return Fraction(1)
    low, high = sum(counts[:r + 1]), sum(counts[r:])
    return min(Fraction(1), 2 * Fraction(min(low, high), 2 ** n))


def has_ties(*samples):
    v = np.concatenate([np.asarray(a, dtype=float) for a in samples])
    return np.unique(v).size != v.size


# Two-sample KS, exact: D = 1 at n = 6, 6 (p = 2/924), equal sizes (the reflection sum), unequal
# sizes, ties, a tiny p (where SciPy's 1 - P_inside loses relative digits) and n1 n2 > 10000
# (SciPy's method="auto" still exact: its switch is max(n1, n2) <= 10000).
ks_specs = [
    ("d1_6_6", rng3.normal(0.0, 1.0, 6), rng3.normal(8.0, 1.0, 6)),
    ("equal_15", rng3.normal(0.0, 1.0, 15), rng3.normal(0.8, 1.0, 15)),
    ("n7_11", rng3.normal(0.0, 1.0, 7), rng3.normal(1.0, 1.0, 11)),
    ("n12_18", rng3.weibull(5.0, 12) * 140.0, rng3.weibull(5.0, 18) * 125.0),
    ("ties_9_13", rng3.integers(0, 6, 9), rng3.integers(1, 8, 13)),
    ("n30_25", rng3.normal(0.0, 1.0, 30), rng3.normal(0.3, 1.0, 25)),
    ("tiny_p_20_24", rng3.normal(0.0, 1.0, 20), rng3.normal(2.5, 1.0, 24)),
    ("n120_100", rng3.normal(0.0, 1.0, 120), rng3.normal(0.25, 1.0, 100)),
]
ks_values, ks_cases = [], []
for name, a, b in ks_specs:
    a, b = rounded(a, 3), rounded(b, 3)
    k_default = stats.ks_2samp(a, b)
    k_exact = stats.ks_2samp(a, b, method="exact")
    k_asymp = stats.ks_2samp(a, b, method="asymp")
    exact = exact_ks_fraction(len(a), len(b), k_exact.statistic)
    # SciPy's default is its exact value here, within 2e-16 absolute of the exact fraction.
    assert k_default.pvalue == k_exact.pvalue, name
    assert abs(k_exact.pvalue - float(exact)) <= 2e-16 + 1e-13 * float(exact), name
    ks_cases.append({"x_off": len(ks_values), "n1": len(a), "y_off": len(ks_values) + len(a),
                     "n2": len(b), "d": float(k_exact.statistic),
                     "p_exact": float(k_exact.pvalue), "p_default": float(k_default.pvalue),
                     "p_fraction": float(exact), "p_asymp": float(k_asymp.pvalue)})
    ks_values += a + b
assert ks_cases[0]["d"] == 1.0 and ks_cases[0]["p_fraction"] == 2 / 924
out["ks_exact_values"] = ks_values
out["ks_exact_cases"] = ks_cases

# Mann-Whitney, exact: SciPy's method="auto" takes the exact law when there are no ties and
# min(n1, n2) <= 8 (its code: asymptotic if n1 > 8 and n2 > 8), so (8, 20) is exact and (9, 9)
# and the tied (7, 7) are not (p_exact NaN there, exact_used 0).
mw_specs = [
    ("n6_9", rng3.normal(0.0, 1.0, 6), rng3.normal(1.2, 1.0, 9)),
    ("n5_5", rng3.normal(0.0, 1.0, 5), rng3.normal(2.0, 1.0, 5)),
    ("n8_20", rng3.normal(0.0, 1.0, 8), rng3.normal(0.7, 1.0, 20)),
    ("n3_12", rng3.normal(0.0, 1.0, 3), rng3.normal(-0.5, 1.0, 12)),
    ("n1_6", rng3.normal(5.0, 1.0, 1), rng3.normal(0.0, 1.0, 6)),
    ("n4_60", rng3.normal(0.0, 1.0, 4), rng3.normal(0.6, 1.0, 60)),
    ("n9_9", rng3.normal(0.0, 1.0, 9), rng3.normal(1.0, 1.0, 9)),
    ("ties_7_7", rng3.integers(0, 5, 7), rng3.integers(1, 6, 7)),
]
mw_values, mw_cases = [], []
for name, a, b in mw_specs:
    a, b = rounded(a, 3), rounded(b, 3)
    ties = has_ties(a, b)
    assert ties == name.startswith("ties"), name
    exact_used = (not ties) and min(len(a), len(b)) <= 8
    r_default = stats.mannwhitneyu(a, b)
    r_asymp = stats.mannwhitneyu(a, b, method="asymptotic")
    r_exact = stats.mannwhitneyu(a, b, method="exact")
    p_exact, p_fraction = math.nan, math.nan
    if exact_used:
        p_exact = float(r_exact.pvalue)
        p_fraction = float(exact_mw_fraction(len(a), len(b), r_exact.statistic))
        assert math.isclose(p_exact, p_fraction, rel_tol=1e-12), name
        assert r_default.pvalue == r_exact.pvalue, name
    else:
        assert r_default.pvalue == r_asymp.pvalue, name
    mw_cases.append({"x_off": len(mw_values), "n1": len(a), "y_off": len(mw_values) + len(a),
                     "n2": len(b), "u": float(r_default.statistic),
                     "p_asymp": float(r_asymp.pvalue), "p_exact": p_exact,
                     "p_fraction": p_fraction, "p_default": float(r_default.pvalue),
                     "exact_used": int(exact_used)})
    mw_values += a + b
out["mw_exact_values"] = mw_values
out["mw_exact_cases"] = mw_cases


# Wilcoxon signed-rank (paired): exact up to 50 pairs without zeros or tied |d|; the normal
# approximation (tie-corrected, no continuity correction) with 51 pairs, with zero differences,
# and with tied |d| (where SciPy 1.10's default still applies the exact law to int(W+): the
# reference there is method="approx", and SciPy's default is recorded beside it); NaN pairs
# dropped before SciPy sees them.
def paired(n, shift, scale=1.0):
    y = rng3.normal(10.0, 2.0, n)
    return y + rng3.normal(shift, scale, n), y


wx_specs = []
y6 = rng3.normal(10.0, 2.0, 6)
wx_specs.append(("all_positive_6", y6 + np.abs(rng3.normal(1.0, 0.5, 6)), y6))
for name, n, shift in (("n10", 10, 0.3), ("n20", 20, 0.5), ("n30", 30, -0.4), ("n50", 50, 0.2),
                       ("n51", 51, 0.2)):
    wx_specs.append((name,) + paired(n, shift))
yz = rounded(rng3.normal(10.0, 2.0, 16), 3)
dz = rounded(rng3.normal(0.4, 1.0, 16), 3)
for i in (2, 7, 11):
    dz[i] = 0.0
wx_specs.append(("zeros_16", [a + b for a, b in zip(yz, dz)], yz))
yt = [float(v) for v in rng3.integers(5, 15, 14)]
dt = [float(v) for v in rng3.choice([-3, -2, -1, 1, 2, 3, 4], 14)]
wx_specs.append(("ties_14", [a + b for a, b in zip(yt, dt)], yt))
xn, yn = paired(12, 0.6)
xn, yn = list(xn), list(yn)
xn[4] = math.nan
yn[9] = math.nan
wx_specs.append(("nan_12", xn, yn))

wx_values, wx_cases = [], []
for name, a, b in wx_specs:
    digits = 3 if name.startswith(("ties", "zeros")) else 6  # 6: no tied |d| by chance
    a, b = rounded(a, digits), rounded(b, digits)
    keep = ~(np.isnan(a) | np.isnan(b))
    xa, ya = np.asarray(a)[keep], np.asarray(b)[keep]
    d = xa - ya
    dn = d[d != 0]
    zeros = dn.size < d.size
    ties = np.unique(np.abs(dn)).size != dn.size
    assert ties == name.startswith("ties") and zeros == name.startswith("zeros"), name
    exact_used = d.size <= 50 and not zeros and not ties
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r_default = stats.wilcoxon(xa, ya)
        r_ref = stats.wilcoxon(xa, ya, method="exact" if exact_used else "approx")
    ranks = stats.rankdata(np.abs(dn))
    r_plus, r_minus = float(np.sum(ranks[dn > 0])), float(np.sum(ranks[dn < 0]))
    assert r_ref.statistic == min(r_plus, r_minus), name
    p_fraction = math.nan
    if exact_used:
        assert r_default.pvalue == r_ref.pvalue, name
        p_fraction = float(exact_wilcoxon_fraction(dn.size, r_plus))
        assert r_ref.pvalue == p_fraction, name  # SciPy's halvings are exact up to n = 50
    elif not ties:
        assert r_default.pvalue == r_ref.pvalue, name
    wx_cases.append({"x_off": len(wx_values), "y_off": len(wx_values) + len(a), "size": len(a),
                     "n": int(dn.size), "w": float(r_ref.statistic), "p": float(r_ref.pvalue),
                     "p_fraction": p_fraction, "p_scipy_default": float(r_default.pvalue),
                     "exact": int(exact_used),
                     "rank_biserial": (r_plus - r_minus) / (r_plus + r_minus),
                     "median_difference": float(np.median(d))})
    wx_values += a + b
out["wx_values"] = wx_values
out["wx_cases"] = wx_cases


out["versions"] = {"scipy": scipy.__version__, "numpy": np.__version__}


# --- k samples and proportion sample sizes (no draws: the samples above keep their values) ----

# scipy.stats.kruskal: three continuous samples, and tied integer samples (the tie correction)
kw = stats.kruskal(weibull_a, weibull_b, bimodal)
out["kruskal_continuous_h"] = float(kw.statistic)
out["kruskal_continuous_p"] = float(kw.pvalue)
kw = stats.kruskal(tied_a, tied_b, tied_a[:10])
out["kruskal_tied_h"] = float(kw.statistic)
out["kruskal_tied_p"] = float(kw.pvalue)


def wilson_half_width(p, n, level):
    # the half-width of scipy's Wilson interval at k = p n, from binomtest where p n is whole,
    # else from the same closed form (SciPy's _binom_wilson_conf_int)
    z = stats.norm.ppf(0.5 + 0.5 * level)
    return z / (n + z * z) * math.sqrt(n * p * (1 - p) + z * z / 4)


proportion_needed = []
for p, h, level in [(0.5, 0.1, 0.95), (0.2, 0.1, 0.95), (0.05, 0.05, 0.95), (0.0, 0.1, 0.95),
                    (1.0, 0.1, 0.9), (0.5, 0.05, 0.9), (0.3, 0.02, 0.99)]:
    n = 1
    while wilson_half_width(p, n, level) > h:
        n += 1
    if p in (0.0, 0.5, 1.0) and n % 2 == 0:
        ci = stats.binomtest(int(p * n), n).proportion_ci(level, method="wilson")
        assert abs(0.5 * (ci.high - ci.low) - wilson_half_width(p, n, level)) < 1e-12
    proportion_needed.append({"p": p, "half_width": h, "level": level, "n": n})
out["proportion_needed_cases"] = proportion_needed

mcnemar = []
for b, c in [(0, 0), (3, 0), (0, 5), (2, 7), (7, 2), (10, 10), (1, 12), (25, 40)]:
    p = 1.0 if b + c == 0 else float(stats.binomtest(b, b + c, 0.5).pvalue)
    mcnemar.append({"b": b, "c": c, "p": p})
out["mcnemar_cases"] = mcnemar

# --- Writers ----------------------------------------------------------------------------------
def cxx_double(v):
    v = float(v)
    if math.isnan(v):
        return "nan"
    if math.isinf(v):
        return "inf" if v > 0 else "-inf"
    r = repr(v)
    if "e" not in r and "." not in r:
        r += ".0"
    return r


def cxx_field(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    return cxx_double(v)


def json_value(v):
    if isinstance(v, float) and not math.isfinite(v):
        return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
    if isinstance(v, list):
        return [json_value(e) for e in v]
    if isinstance(v, dict):
        return {k: json_value(e) for k, e in v.items()}
    return v


def write_json():
    with open(HERE / "stats_fixtures.json", "w") as f:
        f.write("{\n")
        items = list(out.items())
        for idx, (k, v) in enumerate(items):
            sep = "," if idx + 1 < len(items) else ""
            if isinstance(v, list) and v and isinstance(v[0], dict):
                f.write(f'  "{k}": [\n')
                for j, e in enumerate(v):
                    f.write("    " + json.dumps(json_value(e)) + ("," if j + 1 < len(v) else "")
                            + "\n")
                f.write(f"  ]{sep}\n")
            else:
                f.write(f'  "{k}": {json.dumps(json_value(v))}{sep}\n')
        f.write("}\n")


STRUCTS = {
    "kstwo_cases": ("KsCase", [("n", "int"), ("d", "double"), ("sf", "double")]),
    "kolmogorov_cases": ("KolmogorovCase", [("z", "double"), ("sf", "double"), ("cdf", "double")]),
    "wilson_cases": ("WilsonCase", [("k", "int"), ("n", "int"), ("level", "double"),
                                    ("low", "double"), ("high", "double")]),
    "fisher_cases": ("FisherCase", [("a", "int"), ("b", "int"), ("c", "int"), ("d", "int"),
                                    ("odds_ratio", "double"), ("p", "double")]),
    "mcnemar_cases": ("McnemarCase", [("b", "int"), ("c", "int"), ("p", "double")]),
    "proportion_needed_cases": ("ProportionNeededCase", [("p", "double"),
                                                         ("half_width", "double"),
                                                         ("level", "double"), ("n", "int")]),
    "needed_cases": ("NeededCase", [("mean", "double"), ("std", "double"), ("rel", "double"),
                                    ("level", "double"), ("n", "int")]),
    "ks_exact_cases": ("KsExactCase", [("x_off", "int"), ("n1", "int"), ("y_off", "int"),
                                       ("n2", "int"), ("d", "double"), ("p_exact", "double"),
                                       ("p_default", "double"), ("p_fraction", "double"),
                                       ("p_asymp", "double")]),
    "mw_exact_cases": ("MwExactCase", [("x_off", "int"), ("n1", "int"), ("y_off", "int"),
                                       ("n2", "int"), ("u", "double"), ("p_asymp", "double"),
                                       ("p_exact", "double"), ("p_fraction", "double"),
                                       ("p_default", "double"), ("exact_used", "int")]),
    "wx_cases": ("WilcoxonCase", [("x_off", "int"), ("y_off", "int"), ("size", "int"),
                                  ("n", "int"), ("w", "double"), ("p", "double"),
                                  ("p_fraction", "double"), ("p_scipy_default", "double"),
                                  ("exact", "int"), ("rank_biserial", "double"),
                                  ("median_difference", "double")]),
}


def write_header():
    lines = [
        "// Reference values of the statistics library, from SciPy " + scipy.__version__
        + " and NumPy " + np.__version__ + ".",
        "// Generated by tests/data/make_stats_fixtures.py (seed " + str(SEED)
        + ") with stats_fixtures.json:",
        "// do not edit, re-run the script.",
        "#pragma once",
        "",
        "#include <array>",
        "#include <limits>",
        "#include <string_view>",
        "",
        "// Laid out by the script, not by clang-format, so that re-running it changes no byte.",
        "// clang-format off",
        "namespace cdem::test::fixtures {",
        "",
        "inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();",
        "inline constexpr double inf = std::numeric_limits<double>::infinity();",
        "",
    ]
    for sname, fields in STRUCTS.values():
        lines.append(f"struct {sname} {{")
        for fname, ftype in fields:
            lines.append(f"    {ftype} {fname};")
        lines.append("};")
        lines.append("")
    for k, v in out.items():
        if k == "versions":
            continue
        if k in STRUCTS:
            sname, fields = STRUCTS[k]
            lines.append(f"inline constexpr std::array<{sname}, {len(v)}> {k}{{{{")
            for e in v:
                lines.append("    {" + ", ".join(cxx_field(e[f]) for f, _ in fields) + "},")
            lines.append("}};")
        elif isinstance(v, list):
            lines.append(f"inline constexpr std::array<double, {len(v)}> {k}{{")
            line = "   "
            for e in v:
                item = " " + cxx_double(e) + ","
                if len(line) + len(item) > 100:
                    lines.append(line)
                    line = "   "
                line += item
            lines.append(line)
            lines.append("};")
        elif isinstance(v, str):
            lines.append(f'inline constexpr std::string_view {k} = "{v}";')
        elif isinstance(v, int):
            lines.append(f"inline constexpr long long {k} = {v};")
        else:
            lines.append(f"inline constexpr double {k} = {cxx_double(v)};")
    lines += ["", "} // namespace cdem::test::fixtures", "// clang-format on", ""]
    (HERE / "stats_fixtures.hpp").write_text("\n".join(lines))


write_json()
write_header()
print("wrote", HERE / "stats_fixtures.json", "and", HERE / "stats_fixtures.hpp")
