#!/usr/bin/python3
"""Checks of `cdem stats` and `cdem report` through the command line (ctest runs each part).

Usage: tests/check_stats.py CDEM STUDY.toml WORK_DIR PART
PART:
  values   the statistics of a small study against SciPy/NumPy computed here from the study's
           own table: summaries, Weibull MLE, Wilson intervals, Fisher's exact test,
           Mann-Whitney, two-sample KS, circular means, running t-intervals, the damage map
           (numpy.histogram2d) and the envelope (numpy.interp); the JSON shape of the issue
  outputs  stats.json equals /stats's json attribute; the CSV tables parse and agree with it;
           h5dump reads /stats; the same seed gives the same bytes, another seed other
           intervals and the same means
  errors   a folder without study.h5, a file that is not HDF5, a truncated one, another
           schema version: exit status 2 and a message naming the file
  report   `cdem report` builds the HTML report and tests/check_report.py accepts it
           (every figure a valid image, every reference an existing file)
  nested   a nested study (several packings per fibre layout): the variance shares against
           scipy.stats.f_oneway and the ANOVA estimators computed here

Each tolerance is stated beside its check."""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np
from scipy import stats

HERE = os.path.dirname(os.path.abspath(__file__))
RAN = ("failed", "max_strain")


def fail(message):
    print("FAIL:", message)
    sys.exit(1)


def run(cmd, expect=0):
    print("$", " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True)
    if expect is not None and p.returncode != expect:
        print(p.stdout)
        print(p.stderr)
        fail(f"exit status {p.returncode}, expected {expect}: {' '.join(cmd)}")
    return p


def close(what, value, reference, rel, abs_tol=0.0):
    """|value - reference| <= rel |reference| + abs_tol; prints the deviation."""
    if reference is None or (isinstance(reference, float) and math.isnan(reference)):
        if value is not None:
            fail(f"{what}: {value}, expected null/NaN")
        return
    if value is None:
        fail(f"{what}: null, expected {reference}")
    dev = abs(value - reference)
    print(f"  {what:60s} {value:.10g} vs {reference:.10g} (deviation {dev:.2e})")
    if dev > rel * abs(reference) + abs_tol:
        fail(f"{what}: {value!r}, reference {reference!r} (tolerance {rel} relative)")


def texts(d):
    return [x.decode() if isinstance(x, bytes) else str(x) for x in d[()]]


def prepared(cdem, toml, work):
    """The study run and its statistics computed once per WORK_DIR (ctest parts share it)."""
    folder = os.path.join(work, "study")
    if not os.path.exists(os.path.join(folder, "study.h5")):
        run([cdem, "study", toml, "-o", folder, "-q", "--check-state"])
    run([cdem, "stats", folder])
    return folder


def table(f, case, variant):
    t = f["cells"][case][variant]["realisations"]
    status = texts(t["status"])
    ran = np.array([s in RAN for s in status])
    return t, ran


def check_values(cdem, toml, work):
    folder = prepared(cdem, toml, work)
    out = json.loads(run([cdem, "stats", folder, "--json"]).stdout)
    # the shape the issue gives
    for key in ("cases", "comparisons"):
        if key not in out:
            fail(f"no '{key}' in the JSON")
    with h5py.File(os.path.join(folder, "study.h5"), "r") as f:
        for cell in out["cases"]:
            case, variant = cell["case"], cell["variant"]
            print(f"{case}/{variant}")
            for key in ("case", "variant", "n", "quantities"):
                if key not in cell:
                    fail(f"{case}/{variant}: no '{key}'")
            t, ran = table(f, case, variant)
            if cell["n"] != int(ran.sum()):
                fail(f"n = {cell['n']}, {int(ran.sum())} realisations ran")
            for name, q in cell["quantities"].items():
                for key in ("mean", "std", "cov", "median", "ci95", "weibull"):
                    if key not in q:
                        fail(f"{case}/{variant} {name}: no '{key}'")
                if name not in t:
                    fail(f"quantity {name} is not a column of the realisations table")
            for name in ("initiation_load", "peak_load", "first_matrix_failure_load"):
                q = cell["quantities"][name]
                x = t[name][()][ran]
                x = x[np.isfinite(x)]
                # the summary: NumPy's estimators; sums in another order (numpy is pairwise)
                close(f"{name} mean", q["mean"], float(np.mean(x)), 1e-13)
                close(f"{name} std", q["std"], float(np.std(x, ddof=1)), 1e-12)
                close(f"{name} median", q["median"], float(np.median(x)), 1e-15)
                close(f"{name} q05", q["q05"], float(np.quantile(x, 0.05)), 1e-15)
                close(f"{name} q95", q["q95"], float(np.quantile(x, 0.95)), 1e-15)
                close(f"{name} skewness", q["skewness"], float(stats.skew(x, bias=False)), 1e-10)
                # the bootstrap interval holds the mean
                lo, hi = q["ci95"]
                if not lo <= q["mean"] <= hi:
                    fail(f"{name}: the mean {q['mean']} is outside its interval {q['ci95']}")
                # Weibull MLE: SciPy's optimiser stops at a relative 1e-4 or so of the optimum
                m, _, scale = stats.weibull_min.fit(x, floc=0)
                close(f"{name} Weibull modulus", q["weibull"]["modulus"], m, 1e-3)
                close(f"{name} Weibull scale", q["weibull"]["scale"], scale, 1e-4)
                lo, hi = q["weibull"]["modulus_ci95"]
                if not lo < q["weibull"]["modulus"] < hi:
                    fail(f"{name}: modulus outside its interval")
            # outcomes: Wilson (SciPy's binomtest), counts from the table
            first = [m for m, r in zip(texts(t["first_mechanism"]), ran) if r]
            o = cell["outcomes"]
            k = first.count("interface_onset")
            if o["interface_onset"] != k or o["matrix_failure"] != first.count("matrix_failure"):
                fail(f"outcome counts {o}, table {first}")
            ci = stats.binomtest(k, len(first)).proportion_ci(0.95, method="wilson")
            close("interface first Wilson low", o["interface_first"]["ci95"][0], ci.low, 1e-12,
                  1e-15)
            close("interface first Wilson high", o["interface_first"]["ci95"][1], ci.high, 1e-12)
            # circular: scipy.stats.circmean on the doubled (axial) angles
            a = t["main_crack_orientation"][()][ran]
            a = a[np.isfinite(a)]
            c = cell["angles"]["main_crack_orientation"]
            ref = stats.circmean(a, high=90.0, low=-90.0)
            diff = (c["mean_direction"] - ref + 90.0) % 180.0 - 90.0
            close("orientation mean direction (mod 180)", diff, 0.0, 0.0, 1e-9)
            r = stats.circstd(a, high=90.0, low=-90.0)
            close("orientation circular std", c["circular_std"], r, 1e-9)
            # running mean and t-interval (scipy.stats.t.interval) at the last point; the t
            # quantiles of Boost and SciPy agree to ~1e-10 relative for 5 degrees of freedom
            g = f["stats"]["cells"][case][variant]["convergence"]["initiation_load"]
            x = t["initiation_load"][()][ran]
            x = x[np.isfinite(x)]
            lo, hi = stats.t.interval(0.95, len(x) - 1, loc=np.mean(x),
                                      scale=np.std(x, ddof=1) / math.sqrt(len(x)))
            close("convergence low, all realisations", float(g["low"][-1]), lo, 1e-9)
            close("convergence high, all realisations", float(g["high"][-1]), hi, 1e-9)
            if int(g["n"][-1]) != len(x):
                fail(f"convergence ends at n = {int(g['n'][-1])}, {len(x)} values")
            # damage map: numpy.histogram2d of the failed disks, per realisation
            m = f["stats"]["cells"][case][variant]["damage_map"]
            xs, ys = m["x_nodes"][()], m["y_nodes"][()]
            p = m["probability"][()]
            fd = f["cells"][case][variant]["failed_disks"]
            xy, off = fd["xy"][()], fd["offsets"][()]
            hits = np.zeros_like(p)
            used = 0
            for r in np.flatnonzero(ran):
                pts = xy[off[r]:off[r + 1]]
                h, _, _ = np.histogram2d(pts[:, 1], pts[:, 0], bins=[ys, xs])
                hits += h > 0
                used += 1
            # histogram2d puts a point on an inner edge in the upper cell, as the map does
            # (its last edge closed); a point exactly on an edge is improbable with real data
            close("damage map largest difference", float(np.max(np.abs(p - hits / used))), 0.0,
                  0.0, 1e-12)
            # envelope at its grid: median of numpy.interp of the curves covering the point
            e = f["stats"]["cells"][case][variant]["envelope"]
            cu = f["cells"][case][variant]["curves"]
            d, load, coff = cu["displacement"][()], cu["load"][()], cu["offsets"][()]
            grid = e["displacement"][()]
            for gi in (len(grid) // 4, len(grid) // 2):
                vals = []
                for r in np.flatnonzero(ran):
                    dx, ly = d[coff[r]:coff[r + 1]], load[coff[r]:coff[r + 1]]
                    if dx.size and dx[0] <= grid[gi] <= dx[-1]:
                        vals.append(np.interp(grid[gi], dx, ly))
                if int(e["count"][gi]) != len(vals):
                    fail(f"envelope count {int(e['count'][gi])} at point {gi}, {len(vals)} here")
                if vals:
                    close(f"envelope median at point {gi}", float(e["median"][gi]),
                          float(np.median(vals)), 1e-12)
    # comparisons against SciPy
    cells = {(c["case"], c["variant"]) for c in out["cases"]}
    if len(cells) >= 2 and not out["comparisons"]:
        fail("two cells and no comparison")
    with h5py.File(os.path.join(folder, "study.h5"), "r") as f:
        for c in out["comparisons"]:
            a, b = c["a"], c["b"]
            ta, ra = table(f, a["case"], a["variant"])
            tb, rb = table(f, b["case"], b["variant"])
            q = c["quantity"]
            print(f"{q}: {a['case']}/{a['variant']} vs {b['case']}/{b['variant']}")
            if q == "first_mechanism":
                fa = [m for m, r in zip(texts(ta["first_mechanism"]), ra) if r]
                fb = [m for m, r in zip(texts(tb["first_mechanism"]), rb) if r]
                tab = [[fa.count("interface_onset"), fa.count("matrix_failure")],
                       [fb.count("interface_onset"), fb.count("matrix_failure")]]
                _, p = stats.fisher_exact(tab)
                close("Fisher p", c["fisher"]["p"], p, 1e-9)
                continue
            xa = ta[q][()][ra]
            xb = tb[q][()][rb]
            xa, xb = xa[np.isfinite(xa)], xb[np.isfinite(xb)]
            if len(xa) < 2 or len(xb) < 2:
                continue
            # SciPy's defaults: exact p-values for small samples without ties
            mw = stats.mannwhitneyu(xa, xb, alternative="two-sided")
            close("Mann-Whitney U", c["mann_whitney"]["U"], float(mw.statistic), 0.0)
            close("Mann-Whitney p", c["mann_whitney"]["p"], float(mw.pvalue), 1e-9)
            mwa = stats.mannwhitneyu(xa, xb, alternative="two-sided", method="asymptotic")
            close("Mann-Whitney p, asymptotic", c["mann_whitney"]["p_asymptotic"],
                  float(mwa.pvalue), 1e-9)
            ks = stats.ks_2samp(xa, xb)
            close("KS D", c["ks"]["D"], float(ks.statistic), 1e-15)
            close("KS p", c["ks"]["p"], float(ks.pvalue), 1e-9, 1e-15)
            # two variants of a case on the same packings: paired by realisation
            if a["case"] == b["case"]:
                if c.get("wilcoxon") is None:
                    fail("variants on the same packings and no paired test")
                both = ra & rb
                pa, pb = ta[q][()][both], tb[q][()][both]
                keep = np.isfinite(pa) & np.isfinite(pb)
                w = stats.wilcoxon(pa[keep], pb[keep])
                close("Wilcoxon W", c["wilcoxon"]["W"], float(w.statistic), 0.0)
                close("Wilcoxon p", c["wilcoxon"]["p"], float(w.pvalue), 1e-12)
    print("values: the statistics agree with SciPy/NumPy")


def check_outputs(cdem, toml, work):
    folder = prepared(cdem, toml, work)
    stats_json = os.path.join(folder, "stats", "stats.json")
    text = open(stats_json).read()
    with h5py.File(os.path.join(folder, "study.h5"), "r") as f:
        attr = f["stats"].attrs["json"]
        attr = attr.decode() if isinstance(attr, bytes) else attr
        if attr != text:
            fail("/stats's json attribute differs from stats/stats.json")
        # the study's own data survive the rewrite
        for name in ("provenance", "cells"):
            if name not in f:
                fail(f"/{name} lost when /stats was written")
    data = json.loads(text)
    with open(os.path.join(folder, "stats", "quantities.csv")) as fh:
        rows = list(csv.DictReader(fh))
    expected = sum(len(c["quantities"]) for c in data["cases"])
    if len(rows) != expected:
        fail(f"quantities.csv has {len(rows)} rows, the JSON {expected} quantities")
    by = {(c["case"], c["variant"]): c for c in data["cases"]}
    for r in rows:
        q = by[(r["case"], r["variant"])]["quantities"][r["quantity"]]
        if q["mean"] is not None and float(r["mean"]) != q["mean"]:
            fail(f"quantities.csv mean {r['mean']} != JSON {q['mean']} ({r['quantity']})")
    for name in ("quantities.csv", "outcomes.csv", "comparisons.csv", "convergence.csv"):
        with open(os.path.join(folder, "stats", name)) as fh:
            table_rows = list(csv.reader(fh))
        if len(table_rows) < 2:
            fail(f"{name} is empty")
        for k, r in enumerate(table_rows):
            if len(r) != len(table_rows[0]):
                fail(f"{name} row {k}: {len(r)} fields, the header {len(table_rows[0])}")
    if shutil.which("h5dump"):
        run(["h5dump", "-H", "-g", "/stats", os.path.join(folder, "study.h5")])
    # the same seed gives the same bytes; another seed other intervals, the same means
    run([cdem, "stats", folder])
    if open(stats_json).read() != text:
        fail("a second `cdem stats` with the same seed wrote other numbers")
    run([cdem, "stats", folder, "--seed", "2"])
    other = json.loads(open(stats_json).read())
    c0, c1 = data["cases"][0]["quantities"], other["cases"][0]["quantities"]
    if c0["peak_load"]["mean"] != c1["peak_load"]["mean"]:
        fail("another bootstrap seed changed a mean")
    if c0["peak_load"]["ci95"] == c1["peak_load"]["ci95"]:
        fail("another bootstrap seed gave the same interval")
    run([cdem, "stats", folder])  # back to the default seed for the other parts
    print("outputs: JSON, HDF5 and CSV agree; the seed decides the bootstrap")


def check_errors(cdem, toml, work):
    folder = prepared(cdem, toml, work)
    bad = os.path.join(work, "bad")
    shutil.rmtree(bad, ignore_errors=True)
    os.makedirs(bad)

    def expect_error(path, words):
        p = run([cdem, "stats", path], expect=2)
        message = p.stderr.strip()
        print("   ", message)
        for w in words:
            if w not in message:
                fail(f"the message for {path} does not say '{w}': {message}")

    expect_error(bad, [bad, "no study.h5"])
    with open(os.path.join(bad, "study.h5"), "w") as fh:
        fh.write("not HDF5 at all\n")
    expect_error(bad, [os.path.join(bad, "study.h5"), "not an HDF5 file"])
    good = os.path.join(folder, "study.h5")
    data = open(good, "rb").read()
    with open(os.path.join(bad, "study.h5"), "wb") as fh:
        fh.write(data[: len(data) // 3])
    expect_error(bad, [os.path.join(bad, "study.h5")])
    shutil.copy(good, os.path.join(bad, "study.h5"))
    with h5py.File(os.path.join(bad, "study.h5"), "r+") as f:
        f.attrs["cdem_schema_version"] = np.int64(99)
    expect_error(bad, [os.path.join(bad, "study.h5"), "schema version 99"])
    with h5py.File(os.path.join(bad, "study.h5"), "r+") as f:
        f.attrs["cdem_schema_version"] = np.int64(1)
        f.attrs["cdem_schema"] = "cdem.run"
    expect_error(bad, [os.path.join(bad, "study.h5"), "not a study file"])
    print("errors: each bad file named, with what is wrong, exit status 2")


def check_report(cdem, toml, work):
    folder = prepared(cdem, toml, work)
    report = os.path.join(work, "report")
    shutil.rmtree(report, ignore_errors=True)
    p = run([cdem, "report", folder, "-o", report, "-q"])
    print(p.stdout[-2000:])
    run([sys.executable, os.path.join(HERE, "check_report.py"), report])
    print("report: built and checked")


def check_nested(cdem, toml, work):
    folder = prepared(cdem, toml, work)
    out = json.loads(run([cdem, "stats", folder, "--json"]).stdout)
    with h5py.File(os.path.join(folder, "study.h5"), "r") as f:
        for cell in out["cases"]:
            t, ran = table(f, cell["case"], cell["variant"])
            if not cell["variance"]:
                fail(f"{cell['case']}/{cell['variant']}: a nested study and no variance shares")
            layout = t["fibre_seed"][()][ran]
            for name, v in cell["variance"].items():
                x = t[name][()][ran]
                keep = np.isfinite(x)
                groups = [x[keep & (layout == g)] for g in np.unique(layout[keep])]
                groups = [g for g in groups if g.size]
                print(f"{name}: {len(groups)} layouts, sizes {[g.size for g in groups]}")
                if v["layouts"] != len(groups):
                    fail(f"{name}: {v['layouts']} layouts, the table has {len(groups)}")
                ref = stats.f_oneway(*groups)
                close(f"{name} F", v["F"], float(ref.statistic), 1e-10)
                close(f"{name} p", v["p"], float(ref.pvalue), 1e-9)
                n = sum(g.size for g in groups)
                k = len(groups)
                grand = np.concatenate(groups).mean()
                msb = sum(g.size * (g.mean() - grand) ** 2 for g in groups) / (k - 1)
                msw = sum(((g - g.mean()) ** 2).sum() for g in groups) / (n - k)
                n0 = (n - sum(g.size ** 2 for g in groups) / n) / (k - 1)
                between = max(0.0, (msb - msw) / n0)
                close(f"{name} packing variance", v["packing_variance"], msw, 1e-10)
                close(f"{name} layout variance", v["layout_variance"], between, 1e-10,
                      1e-12 * msw)
                close(f"{name} layout share", v["share_layout"], between / (between + msw),
                      1e-10, 1e-12)
    print("nested: the variance shares agree with the one-way ANOVA")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("cdem")
    ap.add_argument("study")
    ap.add_argument("work")
    ap.add_argument("part", choices=["values", "outputs", "errors", "report", "nested"])
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    {"values": check_values, "outputs": check_outputs, "errors": check_errors,
     "report": check_report, "nested": check_nested}[a.part](a.cdem, a.study, a.work)


if __name__ == "__main__":
    main()
