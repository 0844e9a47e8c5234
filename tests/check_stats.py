#!/usr/bin/python3
"""Checks of `cdem stats` and `cdem report` through the command line (ctest runs each part).

Usage: tests/check_stats.py CDEM STUDY.toml WORK_DIR PART
PART:
  values   the statistics of a small study against SciPy/NumPy computed here from the study's
           own table: summaries, Weibull MLE, the proportions' Wilson intervals, Fisher's and
           McNemar's exact tests, Mann-Whitney, two-sample KS, Wilcoxon, circular means,
           running t-intervals, the damage map (numpy.histogram2d), the envelope
           (numpy.interp), the two-factor view (scipy.stats.kruskal), the intervals at another
           --level; the derived columns against the table's own
  outputs  stats.json equals /stats's json attribute; the CSV tables parse and agree with it;
           h5dump reads /stats; the same seed gives the same bytes, another seed other
           intervals and the same means
  errors   a folder without study.h5, a file that is not HDF5, a truncated one, another
           schema version: exit status 2 and a message naming the file
  report   `cdem report` builds the HTML report and tests/check_report.py accepts it (every
           figure a valid image, every reference an existing file, the summary's numbers
           stats.json's, the glossary complete); data/stats.json is the study's byte for
           byte; bad folders are exit status 2 naming the file; the sections of stats.json keys
           to come (cross_check, precision) appear exactly when the key is set
  report_grid  the same report check on a grid of arrangements × interfaces (the two-factor
           summary and plot)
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
import types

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
    # the shape the README documents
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
                for key in ("mean", "std", "cov", "median", "ci", "weibull"):
                    if key not in q:
                        fail(f"{case}/{variant} {name}: no '{key}'")
                if name not in t:
                    fail(f"quantity {name} is not a column of the realisations table")
            # the derived columns of each realisation, from the table's own columns
            x = t["initiation_stress"][()][ran]
            y = t["initiation_load"][()][ran] / t["nominal_area"][()][ran]
            close("initiation stress = load / nominal area (largest deviation)",
                  float(np.nanmax(np.abs(x - y) / np.abs(y))), 0.0, 0.0, 1e-15)
            fe, ie = t["fracture_energy"][()][ran], t["interface_energy"][()][ran]
            part = t["energy_partition"][()][ran]
            close("energy partition = interface / (interface + fracture) (largest deviation)",
                  float(np.nanmax(np.abs(part - ie / (ie + fe)))), 0.0, 0.0, 1e-15)
            for name in ("energy_partition", "debonded_fraction_at_end",
                         "main_crack_interface_fraction", "initiation_angle"):
                q = cell["quantities"][name]
                x = t[name][()][ran]
                x = x[np.isfinite(x)]
                close(f"{name} mean", q["mean"], float(np.mean(x)), 1e-13)
                close(f"{name} median", q["median"], float(np.median(x)), 1e-15)
                if q["weibull"] is not None:
                    fail(f"{name} is not strength-like and has a Weibull fit")
                if len(x) >= 3 and len(set(x)) > 1:
                    lo, hi = q["ci"]
                    if not lo <= q["mean"] <= hi:
                        fail(f"{name}: the mean is outside its interval {q['ci']}")
            for name in ("initiation_stress", "initiation_load", "peak_load",
                         "first_matrix_failure_load"):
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
                lo, hi = q["ci"]
                if not lo <= q["mean"] <= hi:
                    fail(f"{name}: the mean {q['mean']} is outside its interval {q['ci']}")
                # Weibull MLE: SciPy's optimiser stops at a relative 1e-4 or so of the optimum
                m, _, scale = stats.weibull_min.fit(x, floc=0)
                close(f"{name} Weibull modulus", q["weibull"]["modulus"], m, 1e-3)
                close(f"{name} Weibull scale", q["weibull"]["scale"], scale, 1e-4)
                lo, hi = q["weibull"]["modulus_ci"]
                if not lo < q["weibull"]["modulus"] < hi:
                    fail(f"{name}: modulus outside its interval")
            # outcomes: counts from the table
            first = [m for m, r in zip(texts(t["first_mechanism"]), ran) if r]
            o = cell["outcomes"]
            k = first.count("interface_onset")
            if o["interface_onset"] != k or o["matrix_failure"] != first.count("matrix_failure"):
                fail(f"outcome counts {o}, table {first}")
            # every proportion: its events counted here from the glossary's definition, Wilson
            # (SciPy's binomtest)
            for name, g in out["glossary"]["proportions"].items():
                events = proportion_events(t, ran, g)
                p = cell["proportions"][name]
                if (p["k"], p["n"]) != (sum(events), len(events)):
                    fail(f"{name}: {p['k']}/{p['n']}, the table has {sum(events)}/{len(events)}")
                if not events:
                    continue
                ci = stats.binomtest(sum(events), len(events)).proportion_ci(0.95,
                                                                             method="wilson")
                close(f"{name} Wilson low", p["ci"][0], ci.low, 1e-12, 1e-15)
                close(f"{name} Wilson high", p["ci"][1], ci.high, 1e-12)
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
            g = f["stats"]["cells"][case][variant]["convergence"]["initiation_stress"]
            x = t["initiation_stress"][()][ran]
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
            # envelope at its grid: median of numpy.interp of the curves covering the point, the
            # load the mean of the two edges' reactions
            e = f["stats"]["cells"][case][variant]["envelope"]
            cu = f["cells"][case][variant]["curves"]
            d, coff = cu["displacement"][()], cu["offsets"][()]
            load = 0.5 * (cu["load"][()] + cu["support_load"][()])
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
                if np.all(pa[keep] == pb[keep]):
                    continue  # SciPy refuses all-zero differences; cdem says p = 1
                w = stats.wilcoxon(pa[keep], pb[keep])
                close("Wilcoxon W", c["wilcoxon"]["W"], float(w.statistic), 0.0)
                close("Wilcoxon p", c["wilcoxon"]["p"], float(w.pvalue), 1e-12)
        # proportions: Fisher's exact test, and McNemar's (binomtest of the discordant pairs)
        # for variants on the same packings
        for c in out["proportion_comparisons"]:
            a, b = c["a"], c["b"]
            ta, ra = table(f, a["case"], a["variant"])
            tb, rb = table(f, b["case"], b["variant"])
            g = out["glossary"]["proportions"][c["proportion"]]
            print(f"{c['proportion']}: {a['case']}/{a['variant']} vs {b['case']}/{b['variant']}")
            ea, eb = proportion_events(ta, ra, g), proportion_events(tb, rb, g)
            tab = [[sum(ea), len(ea) - sum(ea)], [sum(eb), len(eb) - sum(eb)]]
            if min(len(ea), len(eb)) > 0:
                _, p = stats.fisher_exact(tab)
                close("Fisher p", c["fisher"]["p"], p, 1e-9)
            if a["case"] == b["case"]:
                if c["paired"] is None:
                    fail("variants on the same packings and no paired test")
                both = ra & rb
                pa = row_events(ta, g)[both]
                pb = row_events(tb, g)[both]
                keep = (pa >= 0) & (pb >= 0)
                only_a = int(np.sum((pa == 1) & (pb == 0) & keep))
                only_b = int(np.sum((pa == 0) & (pb == 1) & keep))
                if (c["paired"]["only_a"], c["paired"]["only_b"]) != (only_a, only_b):
                    fail(f"discordant pairs {c['paired']}, the tables {only_a}, {only_b}")
                ref = 1.0 if only_a + only_b == 0 else \
                    stats.binomtest(only_a, only_a + only_b, 0.5).pvalue
                close("McNemar p", c["paired"]["mcnemar_p"], float(ref), 1e-12)
        check_two_factor(out, f)
        check_cross_check(out, f)
    check_level(cdem, folder, out)
    print("values: the statistics agree with SciPy/NumPy")


def row_events(t, g):
    """Per realisation: 1 with the event of proportion g, 0 without, -1 without a value."""
    if "equals" in g:
        return np.array([1 if v == g["equals"] else 0 for v in texts(t[g["column"]])])
    x = t[g["column"]][()]
    return np.where(np.isfinite(x), (x >= g["at_least"]).astype(int), -1)


def proportion_events(t, ran, g):
    e = row_events(t, g)[ran]
    return [int(v) for v in e if v >= 0]


def check_two_factor(out, f):
    """The grid's mechanism switches and the interactions against scipy.stats.kruskal."""
    tf = out["two_factor"]
    grid = [c for c in out["cases"] if not c["cross_check_of"]]
    cases = sorted({c["case"] for c in grid})
    variants = sorted({c["variant"] for c in grid})
    if len(cases) < 2 or len(variants) < 2:
        if tf is not None:
            fail("a two-factor view without a grid of cases and variants")
        return
    if tf is None:
        fail("a grid of cases and variants and no two-factor view")
    level = out["study"]["level"]
    for m in tf["mechanism"]:
        fa, fb = m["interface_first_a"], m["interface_first_b"]
        expected = ((fa > 0.5) != (fb > 0.5)) and m["p"] < 1 - level
        if m["switches"] != expected:
            fail(f"{m}: switches should be {expected}")
    for every in tf["switches_in_every_case"]:
        holds = all(m["switches"] for m in tf["mechanism"]
                    if (m["variant_a"], m["variant_b"]) == (every["variant_a"], every["variant_b"]))
        if every["holds"] != holds:
            fail(f"{every}: holds should be {holds}")
    for it in tf["interactions"]:
        groups = []
        for c in it["cases"]:
            ta, ra = table(f, c["case"], it["variant_a"])
            tb, rb = table(f, c["case"], it["variant_b"])
            both = ra & rb
            d = ta[it["quantity"]][()][both] - tb[it["quantity"]][()][both]
            d = d[np.isfinite(d)]
            if len(d) != c["n"]:
                fail(f"interaction {it['quantity']} {c['case']}: {c['n']} pairs, {len(d)} here")
            if len(d):
                groups.append(d)
        if len(groups) < 2 or len(set(np.concatenate(groups))) < 2:
            continue
        ref = stats.kruskal(*groups)
        print(f"interaction {it['quantity']}")
        close("  Kruskal-Wallis H", it["kruskal"]["H"], float(ref.statistic), 1e-12, 1e-14)
        close("  Kruskal-Wallis p", it["kruskal"]["p"], float(ref.pvalue), 1e-9, 1e-15)


def check_cross_check(out, f):
    """Each companion against its parent, pair by pair: the ratios and differences with their
    t-intervals (scipy.stats.t.interval), the agreements with Wilson's (binomtest)."""
    companions = [c for c in out["cases"] if c["cross_check_of"]]
    if not companions:
        if out["cross_check"] is not None:
            fail("a cross-check section without companion cells")
        return
    cells = {(x["case"], x["companion"]): x for x in out["cross_check"]["cells"]}
    for c in companions:
        x = cells[(c["case"], c["variant"])]
        if x["variant"] != c["cross_check_of"]:
            fail(f"{c['case']}/{c['variant']}: parent {x['variant']}, the cell says "
                 f"{c['cross_check_of']}")
        tp, rp = table(f, c["case"], x["variant"])
        tc, rc = table(f, c["case"], c["variant"])
        n = len(rc)
        rows = np.flatnonzero(rp[:n] & rc &
                              (tp["packing_seed"][()][:n] == tc["packing_seed"][()]))
        if x["pairs"] != len(rows):
            fail(f"{c['case']}/{c['variant']}: {x['pairs']} pairs, the tables {len(rows)}")
        print(f"cross-check {c['case']}/{c['variant']}: {len(rows)} pairs")
        for name, q in x["quantities"].items():
            a, b = tp[name][()][rows], tc[name][()][rows]
            keep = np.isfinite(a) & np.isfinite(b)
            if q["relation"] == "ratio":
                keep &= a != 0
                r = b[keep] / a[keep]
            else:
                r = b[keep] - a[keep]
            if q["n"] != len(r):
                fail(f"{name}: {q['n']} pairs, {len(r)} here")
            if len(r) == 0:
                continue
            close(f"  {name} {q['relation']} mean", q["mean"], float(np.mean(r)), 1e-13, 1e-15)
            if len(r) >= 2 and np.std(r) > 0:
                lo, hi = stats.t.interval(0.95, len(r) - 1, loc=np.mean(r),
                                          scale=np.std(r, ddof=1) / math.sqrt(len(r)))
                # the t quantiles of Boost and SciPy agree to ~1e-10 relative: of the half-width
                close(f"  {name} interval low", q["ci"][0], lo, 0.0, 1e-9 * (hi - lo))
                close(f"  {name} interval high", q["ci"][1], hi, 0.0, 1e-9 * (hi - lo))
        for column, a in x["agreements"].items():
            same = [u == v for u, v in zip(np.array(texts(tp[column]))[rows],
                                           np.array(texts(tc[column]))[rows])]
            if (a["agree"], a["n"]) != (sum(same), len(same)):
                fail(f"{column}: agrees {a['agree']}/{a['n']}, the tables {sum(same)}/{len(same)}")
            if same:
                ci = stats.binomtest(sum(same), len(same)).proportion_ci(0.95, method="wilson")
                close(f"  {column} agreement Wilson high", a["ci"][1], ci.high, 1e-12)
    # the companions stay out of the comparisons between cells
    for c in out["comparisons"] + out["proportion_comparisons"]:
        for side in ("a", "b"):
            v = c[side]["variant"]
            if any(v == k["variant"] and k["cross_check_of"] for k in companions):
                fail(f"a companion cell in a comparison: {c[side]}")


def check_level(cdem, folder, out95):
    """--level 0.9: every interval at 90 %, the Weibull ones too (the log-scale half-widths of
    the modulus interval scale with the normal quantile), and the JSON names no level."""
    out90 = json.loads(run([cdem, "stats", folder, "--json", "--level", "0.9"]).stdout)
    if out90["study"]["level"] != 0.9:
        fail(f"level {out90['study']['level']}, asked 0.9")
    if "ci95" in json.dumps(out90):
        fail("a key names a 95 % interval at level 0.9")
    ratio = stats.norm.ppf(0.95) / stats.norm.ppf(0.975)
    for c90, c95 in zip(out90["cases"], out95["cases"]):
        w90 = c90["quantities"]["initiation_stress"]["weibull"]
        w95 = c95["quantities"]["initiation_stress"]["weibull"]
        if w90 is None:
            continue
        m = w95["modulus"]
        close("Weibull modulus interval at 90 % / at 95 % (log scale)",
              math.log(w90["modulus_ci"][1] / m) / math.log(w95["modulus_ci"][1] / m), ratio,
              1e-9)
        p90 = c90["proportions"]["interface_first"]
        if p90["n"]:
            ci = stats.binomtest(p90["k"], p90["n"]).proportion_ci(0.9, method="wilson")
            close("interface first Wilson high at 90 %", p90["ci"][1], ci.high, 1e-12)
    run([cdem, "stats", folder])  # back to the default level for the other parts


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
    for name in ("quantities.csv", "proportions.csv", "comparisons.csv",
                 "proportion_comparisons.csv", "convergence.csv"):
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
    # the largest cell (a companion of three realisations has few distinct resamples)
    k = max(range(len(data["cases"])), key=lambda i: data["cases"][i]["n"])
    c0, c1 = data["cases"][k]["quantities"], other["cases"][k]["quantities"]
    if c0["peak_load"]["mean"] != c1["peak_load"]["mean"]:
        fail("another bootstrap seed changed a mean")
    if c0["peak_load"]["ci"] == c1["peak_load"]["ci"]:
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


def build_and_check_report(cdem, folder, report):
    """`cdem report` into REPORT, tests/check_report.py on it, and its copy of stats.json the
    study's byte for byte (the summary's cited numbers point into it)."""
    shutil.rmtree(report, ignore_errors=True)
    p = run([cdem, "report", folder, "-o", report, "-q"])
    print(p.stdout[-2000:])
    run([sys.executable, os.path.join(HERE, "check_report.py"), report])
    with open(os.path.join(folder, "stats", "stats.json"), "rb") as a, \
            open(os.path.join(report, "data", "stats.json"), "rb") as b:
        if a.read() != b.read():
            fail(f"{report}/data/stats.json differs from {folder}/stats/stats.json")


def check_report_errors(folder, work):
    """The report script on bad folders: exit status 2, the message naming the file."""
    script = os.path.join(os.path.dirname(HERE), "studies", "report.py")
    empty = os.path.join(work, "report_empty")
    shutil.rmtree(empty, ignore_errors=True)
    os.makedirs(empty)
    unstated = os.path.join(work, "report_no_stats")
    shutil.rmtree(unstated, ignore_errors=True)
    os.makedirs(unstated)
    shutil.copyfile(os.path.join(folder, "study.h5"), os.path.join(unstated, "study.h5"))
    with h5py.File(os.path.join(unstated, "study.h5"), "r+") as f:
        del f["stats"]
    for bad, words in ((empty, "does not exist"), (unstated, "no /stats group")):
        p = run([sys.executable, script, bad, "-o", os.path.join(bad, "report")], expect=2)
        named = os.path.join(bad, "study.h5")
        if named not in p.stderr or words not in p.stderr:
            fail(f"report of {bad}: {p.stderr!r} does not name {named} ({words!r})")


def check_optional_sections():
    """The sections of the stats.json keys a study may not have (a cross-check, a precision
    target): omitted when absent or null. (The report of tests/data/study_stats.toml, part
    report_grid, has both, and check_report.py checks them there.)"""
    sys.path.insert(0, os.path.join(os.path.dirname(HERE), "studies"))
    import report
    for key, section in (("cross_check", report.section_cross_check),
                         ("precision", report.section_precision)):
        for doc in ({}, {key: None}):
            ctx = types.SimpleNamespace(doc=doc, show=lambda names: None)
            if section(ctx) != "":
                fail(f"stats.json {doc}: the {key} section is not empty")


def check_report(cdem, toml, work):
    folder = prepared(cdem, toml, work)
    build_and_check_report(cdem, folder, os.path.join(work, "report"))
    check_report_errors(folder, work)
    check_optional_sections()
    print("report: built and checked; bad folders refused; optional sections")


def check_report_grid(cdem, toml, work):
    folder = prepared(cdem, toml, work)
    with open(os.path.join(folder, "stats", "stats.json"), encoding="utf-8") as f:
        if not json.load(f).get("two_factor"):
            fail(f"{toml} does not make a grid of cases × variants: no two-factor view to check")
    build_and_check_report(cdem, folder, os.path.join(work, "report"))
    print("report_grid: the report of a grid built and checked (two-factor summary and plot)")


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
    ap.add_argument("part", choices=["values", "outputs", "errors", "report", "report_grid",
                                     "nested"])
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    {"values": check_values, "outputs": check_outputs, "errors": check_errors,
     "report": check_report, "report_grid": check_report_grid,
     "nested": check_nested}[a.part](a.cdem, a.study, a.work)


if __name__ == "__main__":
    main()
