#!/usr/bin/python3
"""The HTML report of a study folder: figures and tables of what `cdem stats` computed.

Usage: studies/report.py STUDY_DIR -o REPORT_DIR [--svg] [--dpi N]

Reads STUDY_DIR/study.h5 (the realisations tables, curves, crack paths and the /stats group
that `cdem stats STUDY_DIR` writes), STUDY_DIR/stats/stats.json (or the `json` attribute of
/stats) and, for the example crack patterns and the fibre outlines, a few record files. Writes
REPORT_DIR/index.html (inline CSS, no script, no network: it opens offline), the figures in
REPORT_DIR/figures/ and copies of the stats files in REPORT_DIR/data/; prints the path of
index.html last. The statistics shown are those of stats.json and /stats (this script computes
none of its own); histograms and ECDFs plot the raw values of the realisations tables.

Exit status: 0 the report was written (records that could not be read are skipped, named on
stderr and in the report); 2 bad input (no study.h5, no /stats group, unreadable files)."""
import argparse
import datetime
import html
import json
import math
import os
import re
import shutil
import sys
import time

import numpy as np

RAN = ("failed", "max_strain")  # statuses of realisations that ran (io/layout.hpp)
LOADS = ("initiation_load", "first_matrix_failure_load", "peak_load")
COMPARED = LOADS + ("first_interface_onset_load",)
LABELS = {
    "initiation_load": "crack initiation load",
    "first_matrix_failure_load": "load at the first matrix failure",
    "peak_load": "peak load",
    "first_interface_onset_load": "load at the first interface onset",
}
SIGMA = r"$\langle\sigma_h\rangle_+$"  # positive part of the hydrostatic stress
KN = 1e-3   # N -> kN
UM = 1e6    # m -> µm
MPA = 1e-6  # Pa -> MPa


class InputError(Exception):
    """Bad input: the message names the file; the report exits with status 2."""


# ---------------------------------------------------------------- formatting


def esc(x):
    return html.escape(str(x), quote=True)


def num(x, digits=4):
    """A number of a table or a legend, '—' for null/non-finite."""
    if x is None:
        return "—"
    try:
        x = float(x)
    except (TypeError, ValueError):
        return str(x)
    if not math.isfinite(x):
        return "—"
    return f"{x:.{digits}g}"


def kn(x, digits=1):
    """A load in N written in kN with `digits` decimals."""
    if x is None or not isinstance(x, (int, float)) or not math.isfinite(x):
        return "—"
    return f"{x * KN:.{digits}f}"


def interval(pair, f=num):
    if not pair or pair[0] is None or pair[1] is None:
        return "—"
    return f"[{f(pair[0])}, {f(pair[1])}]"


def frac(x):
    """A proportion with 3 decimals, '—' for null."""
    return "—" if x is None or not math.isfinite(x) else f"{x:.3f}"


def pval(p):
    if p is None or not math.isfinite(p):
        return "—"
    return f"{p:.2g}" if p >= 1e-3 else f"{p:.1e}"


def slug(text):
    return re.sub(r"[^A-Za-z0-9_-]+", "-", text).strip("-") or "cell"


def finite(v):
    v = np.asarray(v, dtype=float)
    return v[np.isfinite(v)]


# ---------------------------------------------------------------- inputs


def texts(dataset):
    return [x.decode("utf-8", "replace") if isinstance(x, bytes) else str(x)
            for x in dataset[()]]


def attr_text(value):
    if isinstance(value, bytes):
        return value.decode("utf-8", "replace")
    if isinstance(value, np.ndarray):
        return ", ".join(attr_text(x) for x in value.ravel())
    return str(value)


class Cell:
    """One case/variant: its stats.json entry, its realisations table and its /stats arrays."""

    def __init__(self, entry):
        self.entry = entry
        self.case = str(entry["case"])
        self.variant = str(entry["variant"])
        self.name = f"{self.case}/{self.variant}"
        self.slug = slug(f"{self.case}_{self.variant}")
        self.table = {}
        self.curves = []          # (displacement, load) per realisation that ran
        self.paths = {}           # row -> main crack path [m]
        self.envelope = None
        self.damage = None
        self.convergence = {}

    def q(self, name):
        return (self.entry.get("quantities") or {}).get(name) or {}

    def column(self, name):
        return self.table.get(name, np.array([]))

    @property
    def ran(self):
        status = self.column("status")
        return np.array([s in RAN for s in status], dtype=bool)

    def values(self, name):
        """The finite values of a numeric column over the realisations that ran."""
        v = self.column(name)
        if v.size == 0 or v.dtype.kind not in "fiu":
            return np.array([])
        return finite(v[self.ran])


def read_study(folder):
    """study.h5, stats.json and the /stats arrays; InputError naming the file on failure."""
    import h5py
    path = os.path.join(folder, "study.h5")
    if not os.path.isfile(path):
        raise InputError(f"{path} does not exist (run `cdem study` / `cdem collect {folder}`)")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"{path} cannot be read as HDF5: {e}") from None
    with f:
        if "stats" not in f:
            raise InputError(f"{path} has no /stats group: run `cdem stats {folder}` first")
        json_path = os.path.join(folder, "stats", "stats.json")
        if os.path.isfile(json_path):
            try:
                with open(json_path, encoding="utf-8") as fj:
                    doc = json.load(fj)
            except (OSError, ValueError) as e:
                raise InputError(f"{json_path} cannot be read: {e}") from None
        elif "json" in f["stats"].attrs:
            json_path = f"{path}:/stats (attribute json)"
            try:
                doc = json.loads(attr_text(f["stats"].attrs["json"]))
            except ValueError as e:
                raise InputError(f"{json_path} is not JSON: {e}") from None
        else:
            raise InputError(f"neither {json_path} nor the json attribute of /stats in {path}:"
                             f" run `cdem stats {folder}` first")
        if not isinstance(doc, dict) or not isinstance(doc.get("cases"), list):
            raise InputError(f"{json_path}: no \"cases\" list (not written by `cdem stats`?)")
        provenance = {}
        if "provenance" in f:
            provenance = {k: attr_text(v) for k, v in f["provenance"].attrs.items()}
        cells = []
        try:
            for entry in doc["cases"]:
                cell = Cell(entry)
                read_cell(f, cell, path)
                cells.append(cell)
        except (KeyError, ValueError, TypeError, OSError) as e:
            raise InputError(f"{path}: {e}") from None
    return {"path": path, "json_path": json_path, "doc": doc, "cells": cells,
            "provenance": provenance}


def read_cell(f, cell, path):
    base = f"cells/{cell.case}/{cell.variant}"
    if base not in f:
        raise InputError(f"{path}: stats.json names the cell {cell.name}, which has no /{base}"
                         f" (stats from another study? re-run `cdem stats`)")
    g = f[base]
    t = g["realisations"]
    names = [attr_text(c) for c in t.attrs["columns"]] if "columns" in t.attrs else list(t)
    for name in names:
        if name not in t:
            continue
        d = t[name]
        cell.table[name] = (np.array(texts(d), dtype=object) if d.dtype.kind in "OSU"
                            else d[()].astype(float))
    rows = len(cell.column("status"))
    ran = cell.ran
    if "curves" in g and "offsets" in g["curves"]:
        off = g["curves/offsets"][()]
        disp, load = g["curves/displacement"][()], g["curves/load"][()]
        for i in range(min(rows, len(off) - 1)):
            if ran[i] and off[i + 1] > off[i]:
                cell.curves.append((disp[off[i]:off[i + 1]], load[off[i]:off[i + 1]]))
    if "main_crack_path" in g and "offsets" in g["main_crack_path"]:
        off = g["main_crack_path/offsets"][()]
        xy = g["main_crack_path/xy"][()]
        for i in range(min(rows, len(off) - 1)):
            cell.paths[i] = xy[off[i]:off[i + 1]]
    s = f"stats/cells/{cell.case}/{cell.variant}"
    if s not in f:
        return
    s = f[s]
    if "envelope" in s:
        cell.envelope = {k: s["envelope"][k][()] for k in s["envelope"]}
    if "damage_map" in s and "probability" in s["damage_map"]:
        d = s["damage_map"]
        cell.damage = {"probability": d["probability"][()],
                       "x_nodes": d["x_nodes"][()], "y_nodes": d["y_nodes"][()],
                       "realisations": d["probability"].attrs.get("realisations")}
    if "convergence" in s:
        for name in s["convergence"]:
            c = s["convergence"][name]
            cell.convergence[name] = {k: c[k][()] for k in c}


class Records:
    """Reads record files; remembers those that could not be read (skipped, reported)."""

    def __init__(self, folder):
        self.folder = folder
        self.failed = {}  # path -> reason

    def path(self, cell, row):
        rec = cell.column("record")
        return os.path.join(self.folder, str(rec[row])) if row < len(rec) else ""

    def inclusions(self, cell, row):
        return self._read(cell, row, lambda f: f["cracks/inclusions"][()])

    def pattern(self, cell, row):
        def read(f):
            names = [attr_text(n) for n in f["frames"].attrs["names"]]
            frames = f["particles/all/position/value"].shape[0]
            stress_frame = next((names.index(n) for n in ("before_initiation", "initiation")
                                 if n in names), max(0, frames - 2))
            final = names.index("final") if "final" in names else frames - 1
            p = f["particles/all"]
            return {"xy": p["position/value"][stress_frame],
                    "radius": p["radius"][()],
                    "species": p["species"][()],
                    "stress": p["stress_hydrostatic_positive/value"][stress_frame],
                    "failed": p["failed/value"][final] > 0.5,
                    "box": p["box/edges"][()],
                    "inclusions": f["cracks/inclusions"][()] if "cracks/inclusions" in f
                    else np.zeros((0, 3)),
                    "frame": names[stress_frame] if stress_frame < len(names) else "?"}
        return self._read(cell, row, read)

    def _read(self, cell, row, what):
        import h5py
        path = self.path(cell, row)
        if path in self.failed:
            return None
        try:
            with h5py.File(path, "r") as f:
                return what(f)
        except (OSError, KeyError, ValueError, IndexError) as e:
            reason = str(e) or type(e).__name__
            self.failed[path] = reason
            print(f"warning: {path}: cannot be read ({reason}); skipped", file=sys.stderr)
            return None


# ---------------------------------------------------------------- figures


class Figures:
    """Saves figures under REPORT_DIR/figures and keeps what the HTML lists."""

    def __init__(self, out, svg, dpi):
        self.dir = os.path.join(out, "figures")
        os.makedirs(self.dir, exist_ok=True)
        self.svg, self.dpi = svg, dpi
        self.saved = []

    def save(self, fig, name):
        import matplotlib.pyplot as plt
        fig.savefig(os.path.join(self.dir, name + ".png"), dpi=self.dpi)
        files = [f"figures/{name}.png"]
        if self.svg:
            fig.savefig(os.path.join(self.dir, name + ".svg"))
            files.append(f"figures/{name}.svg")
        plt.close(fig)
        self.saved.append(files[0])
        return files


def panels(n, width=4.4, height=3.3, layout="tight", **kw):
    """A figure with n axes on a grid of up to 3 columns; unused axes hidden."""
    import matplotlib.pyplot as plt
    cols = max(1, min(3, n))
    rows = max(1, math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False,
                             layout=layout, **kw)
    axes = list(axes.ravel())
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, axes[:n]


def no_data(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes,
            color="0.4", wrap=True)


def weibull_pdf(x, modulus, scale):
    """The two-parameter Weibull density of stats.json's fit (its parameters, not a fit)."""
    z = np.clip(x, 0, None) / scale
    with np.errstate(all="ignore"):
        return np.where(x > 0, modulus / scale * z ** (modulus - 1) * np.exp(-z ** modulus), 0)


def figure_histograms(figs, cells, quantity):
    """Histogram (density, kN) of a load per cell over the realisations that ran, with the
    Weibull density of stats.json (modulus m, scale λ) and the mean's bootstrap interval."""
    fig, axes = panels(len(cells), sharex=True)
    allv = np.concatenate([c.values(quantity) for c in cells] + [np.array([])]) * KN
    lo, hi = (allv.min(), allv.max()) if allv.size else (0.0, 1.0)
    if hi <= lo:
        lo, hi = lo - 0.5 * max(abs(lo) * 0.05, 1), hi + 0.5 * max(abs(hi) * 0.05, 1)
    pad = 0.08 * (hi - lo)
    grid = np.linspace(max(0.0, lo - 3 * pad), hi + 3 * pad, 300)
    for ax, c in zip(axes, cells):
        v = c.values(quantity) * KN
        q = c.q(quantity)
        ax.set_title(f"{c.name} (n = {v.size})", fontsize=10)
        ax.set_xlabel(f"{LABELS[quantity]} [kN]")
        ax.set_ylabel("density [1/kN]")
        if v.size == 0:
            no_data(ax, f"no {LABELS[quantity]}\n(no realisation has one)")
            continue
        bins = int(np.clip(math.ceil(2 * v.size ** (1 / 3)), 3, 30))
        ax.hist(v, bins=np.linspace(lo - pad, hi + pad, bins + 1), density=True, color="C0",
                alpha=0.55, edgecolor="white", label="realisations")
        w = q.get("weibull")
        if w and w.get("modulus") and w.get("scale"):
            m, s = w["modulus"], w["scale"] * KN
            ci = interval(w.get("modulus_ci95"), lambda x: num(x, 3))
            label = (f"Weibull m = {num(m, 3)} {ci}"
                     f"\nλ = {num(s, 4)} kN, KS p = {pval(w.get('p_ks'))}")
            ax.plot(grid, weibull_pdf(grid, m, s), color="C3", lw=1.8, label=label)
        else:
            ax.plot([], [], " ", label="no Weibull fit (n < 3 or a value ≤ 0)")
        ci = q.get("ci95") or [None, None]
        if q.get("mean") is not None:
            ax.axvline(q["mean"] * KN, color="k", lw=1, ls="--",
                       label=f"mean {kn(q['mean'])} kN, CI {interval(ci, kn)}")
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle(f"Distribution of the {LABELS[quantity]} per cell", fontsize=11)
    return figs.save(fig, f"histogram_{quantity}")


def comparison_list(doc, quantity, cells):
    names = {c.name for c in cells}
    out = []
    for comp in doc.get("comparisons") or []:
        if comp.get("quantity") != quantity:
            continue
        a = f"{comp['a']['case']}/{comp['a']['variant']}"
        b = f"{comp['b']['case']}/{comp['b']['variant']}"
        if a in names and b in names:
            out.append((a, b, comp))
    return out


def figure_ecdf(figs, cells, doc, quantity="initiation_load"):
    """ECDFs of a load (raw values, kN) of every cell on one axis, with each comparison's
    Mann–Whitney p and two-sample KS D from stats.json."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.5, 4.8), layout="tight")
    drawn = 0
    for i, c in enumerate(cells):
        v = np.sort(c.values(quantity)) * KN
        if v.size == 0:
            ax.plot([], [], " ", label=f"{c.name}: no values")
            continue
        y = np.arange(1, v.size + 1) / v.size
        ax.step(np.concatenate([[v[0]], v]), np.concatenate([[0], y]), where="post",
                color=f"C{i % 10}", lw=1.6, label=f"{c.name} (n = {v.size})")
        drawn += 1
    lines = []
    for a, b, comp in comparison_list(doc, quantity, cells):
        mw, ks = comp.get("mann_whitney") or {}, comp.get("ks") or {}
        lines.append(f"{a} vs {b}: Mann–Whitney p = {pval(mw.get('p'))}, "
                     f"KS D = {num(ks.get('D'), 3)} (p = {pval(ks.get('p'))})")
    if lines:
        ax.text(0.99, 0.02, "\n".join(lines), transform=ax.transAxes, ha="right", va="bottom",
                fontsize=7, bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9))
    else:
        ax.set_title("no comparison (one cell, or no pair of the same variant)", fontsize=9)
    if not drawn:
        no_data(ax, f"no {LABELS[quantity]} in any cell")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(f"{LABELS[quantity]} [kN]")
    ax.set_ylabel("fraction of realisations ≤ load")
    ax.legend(fontsize=8, loc="upper left")
    ax.grid(alpha=0.3)
    fig.suptitle(f"Empirical distribution functions of the {LABELS[quantity]}", fontsize=11)
    return figs.save(fig, f"ecdf_{quantity}")


def figure_outcomes(figs, cells, doc):
    """Per cell, the fraction of realisations whose first mechanism is interface debonding and
    matrix failure, with Wilson intervals (stats.json); Fisher exact p between cells."""
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(max(6.0, 1.6 * len(cells) + 3), 4.6), layout="tight")
    x = np.arange(len(cells))
    width = 0.38
    kinds = [("interface_first", "interface debonding first", "C1", "interface_onset"),
             ("matrix_first", "matrix failure first", "C0", "matrix_failure")]
    for k, (key, label, colour, count) in enumerate(kinds):
        frac, err_lo, err_hi = [], [], []
        for c in cells:
            o = (c.entry.get("outcomes") or {}).get(key) or {}
            f = o.get("fraction")
            ci = o.get("ci95") or [None, None]
            frac.append(f if f is not None else np.nan)
            err_lo.append(max(0.0, f - ci[0]) if f is not None and ci[0] is not None else 0)
            err_hi.append(max(0.0, ci[1] - f) if f is not None and ci[1] is not None else 0)
        pos = x + (k - 0.5) * width
        ax.bar(pos, frac, width, color=colour, alpha=0.8, label=label,
               yerr=[err_lo, err_hi], capsize=4, error_kw=dict(lw=1, ecolor="k"))
        for p, c, f in zip(pos, cells, frac):
            o = c.entry.get("outcomes") or {}
            text = f"{o.get(count, '?')}/{o.get('n', '?')}"
            ax.text(p, (0 if not np.isfinite(f) else f) + 0.02, text, ha="center",
                    va="bottom", fontsize=7)
    ax.set_xticks(x, [c.name for c in cells], rotation=15 if len(cells) > 3 else 0,
                  fontsize=8)
    ax.set_ylim(0, 1.25)
    ax.set_ylabel("fraction of realisations [-]")
    ax.axhline(1, color="0.8", lw=0.8)
    lines = []
    for a, b, comp in comparison_list(doc, "first_mechanism", cells):
        fi = comp.get("fisher") or {}
        lines.append(f"{a} vs {b}: Fisher p = {pval(fi.get('p'))}")
    if lines:
        ax.text(0.99, 0.98, "\n".join(lines), transform=ax.transAxes, ha="right", va="top",
                fontsize=7, bbox=dict(boxstyle="round", fc="white", ec="0.7", alpha=0.9))
    ax.legend(fontsize=8, loc="upper left")
    level = (doc.get("study") or {}).get("level", 0.95)
    fig.suptitle(f"First mechanism per cell ({num(100 * level, 3)} % Wilson intervals)",
                 fontsize=11)
    return figs.save(fig, "outcomes_first_mechanism")


def figure_convergence(figs, cells, doc, quantity="initiation_load"):
    """Running mean of a load (kN) against the number of realisations, with its t-interval
    (/stats/.../convergence), the ±relative_half_width band around the final mean and the
    realisations stats.json says that half-width needs."""
    fig, axes = panels(len(cells))
    rhw = (doc.get("study") or {}).get("relative_half_width", 0.05) or 0.05
    for ax, c in zip(axes, cells):
        conv = c.convergence.get(quantity)
        ax.set_title(c.name, fontsize=10)
        ax.set_xlabel("realisations [-]")
        ax.set_ylabel(f"running mean of the {LABELS[quantity]} [kN]", fontsize=8)
        if not conv or len(conv.get("n", [])) == 0:
            no_data(ax, "no convergence data\n(no values)")
            continue
        n = np.asarray(conv["n"], dtype=float)
        mean = np.asarray(conv["mean"], dtype=float) * KN
        ax.fill_between(n, np.asarray(conv["low"], float) * KN,
                        np.asarray(conv["high"], float) * KN, color="C0", alpha=0.25,
                        label="t-interval of the mean")
        ax.plot(n, mean, "o-", color="C0", ms=3, lw=1.4, label="running mean")
        final = mean[np.isfinite(mean)][-1] if np.isfinite(mean).any() else np.nan
        need = c.q(quantity).get("realisations_needed")
        if np.isfinite(final):
            ax.axhspan(final * (1 - rhw), final * (1 + rhw), color="C2", alpha=0.12,
                       label=f"±{num(100 * rhw, 3)} % of the final mean")
        ax.plot([], [], " ", label=f"needed for ±{num(100 * rhw, 3)} %: "
                f"{need if need is not None else '—'} (have {int(n[-1])})")
        ax.legend(fontsize=7, loc="best")
        ax.set_xlim(0.5, max(n[-1], 1) + 0.5)
    fig.suptitle(f"Convergence of the mean {LABELS[quantity]}", fontsize=11)
    return figs.save(fig, f"convergence_{quantity}")


def shared_inclusions(records, cell, tolerance=0.02):
    """The fibre layout (x, y, r) [m] if every record of the cell that ran has the same one
    (centres and radii within `tolerance` of the radius), else None."""
    first = None
    for row in np.flatnonzero(cell.ran):
        inc = records.inclusions(cell, row)
        if inc is None:
            continue
        inc = np.asarray(inc, dtype=float).reshape(-1, 3)
        if first is None:
            first = inc
            continue
        if inc.shape != first.shape or inc.size == 0:
            return None
        scale = tolerance * max(first[:, 2].min(), 1e-300)
        if np.abs(inc - first).max() > scale:
            return None
    return first if first is not None and first.size else None


def draw_circles(ax, xyr, **kw):
    from matplotlib.collections import EllipseCollection
    xyr = np.asarray(xyr, dtype=float).reshape(-1, 3)
    d = 2 * xyr[:, 2] * UM
    ax.add_collection(EllipseCollection(d, d, np.zeros_like(d), units="xy",
                                        offsets=xyr[:, :2] * UM,
                                        offset_transform=ax.transData, **kw))


def figure_damage_maps(figs, cells, records):
    """Per cell, the fraction of realisations with a failed disk in each grid cell (/stats
    damage_map); fibre outlines only where every record of the cell has the same layout."""
    fig, axes = panels(len(cells), width=4.2, height=3.9, layout="constrained")
    mesh, notes = None, {}
    for ax, c in zip(axes, cells):
        ax.set_title(c.name, fontsize=10)
        ax.set_xlabel("x [µm]")
        ax.set_ylabel("y [µm]")
        d = c.damage
        if not d or np.asarray(d["probability"]).size == 0:
            no_data(ax, "no damage map")
            continue
        mesh = ax.pcolormesh(d["x_nodes"] * UM, d["y_nodes"] * UM, d["probability"],
                             vmin=0, vmax=1, cmap="magma_r", shading="flat")
        ax.set_aspect("equal")
        inc = shared_inclusions(records, c)
        notes[c.name] = inc is not None
        if inc is not None:
            draw_circles(ax, inc, facecolors="none", edgecolors="C0", linewidths=1.0)
            ax.plot([], [], color="C0", lw=1, label="fibres (same in every record)")
            ax.legend(fontsize=7, loc="upper right")
        ax.set_xlim(d["x_nodes"][0] * UM, d["x_nodes"][-1] * UM)
        ax.set_ylim(d["y_nodes"][0] * UM, d["y_nodes"][-1] * UM)
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, label="fraction of realisations failed", shrink=0.9)
    fig.suptitle("Damage probability: where disks failed, over the realisations", fontsize=11)
    return figs.save(fig, "damage_probability_maps"), notes


def example_rows(cell, quantity="initiation_load"):
    """Rows of the realisations table to show: the one nearest the median of the quantity,
    then the lowest; then every other row that ran (fallbacks when a record is unreadable)."""
    ran = np.flatnonzero(cell.ran)
    v = cell.column(quantity)
    order = []
    if v.size and v.dtype.kind in "fiu":
        ok = [r for r in ran if np.isfinite(v[r])]
        if ok:
            vals = np.array([v[r] for r in ok])
            med = np.sort(vals)[(len(vals) - 1) // 2]
            order.append(("median", ok[int(np.argmin(np.abs(vals - med)))]))
            order.append(("lowest", ok[int(np.argmin(vals))]))
    order += [("other", r) for r in ran]
    return order


def figure_crack_pattern(figs, cell, records, quantity="initiation_load"):
    """One or two realisations of the cell (the median and the lowest initiation load):
    matrix disks coloured by ⟨σ_h⟩₊ (MPa) at the frame before initiation, fibre disks grey,
    disks failed at the final frame black, the main crack path and the initiation point."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize
    chosen, seen = [], set()
    for why, row in example_rows(cell, quantity):
        if row in seen or len(chosen) == 2:
            continue
        seen.add(row)
        if why == "other" and chosen:
            break
        data = records.pattern(cell, row)
        if data is not None:
            chosen.append((why, row, data))
    fig, axes = plt.subplots(1, max(1, len(chosen)), figsize=(5.2 * max(1, len(chosen)), 4.9),
                             squeeze=False, layout="constrained")
    axes = list(axes.ravel())
    if not chosen:
        no_data(axes[0], "no readable record of a realisation that ran")
        axes[0].set_xlabel("x [µm]")
        axes[0].set_ylabel("y [µm]")
        fig.suptitle(f"Crack pattern: {cell.name}", fontsize=11)
        return figs.save(fig, f"crack_pattern_{cell.slug}"), []
    stress = np.concatenate([d["stress"][(d["species"] == 0)] for _, _, d in chosen])
    vmax = np.quantile(stress, 0.99) * MPA if stress.size else 1.0
    norm = Normalize(0, vmax if vmax > 0 else 1.0)
    from matplotlib.collections import EllipseCollection
    shown = []
    coll = None
    for ax, (label, row, d) in zip(axes, chosen):
        xy, diam = d["xy"] * UM, 2 * d["radius"] * UM
        matrix = (d["species"] != 1) & ~d["failed"]
        fibre = (d["species"] == 1) & ~d["failed"]
        failed = d["failed"]
        coll = EllipseCollection(diam[matrix], diam[matrix], np.zeros(matrix.sum()), units="xy",
                                 offsets=xy[matrix], offset_transform=ax.transData,
                                 cmap="viridis", norm=norm, linewidths=0)
        coll.set_array(d["stress"][matrix] * MPA)
        ax.add_collection(coll)
        for mask, colour in ((fibre, "0.72"), (failed, "k")):
            ax.add_collection(EllipseCollection(diam[mask], diam[mask], np.zeros(mask.sum()),
                                                units="xy", offsets=xy[mask],
                                                offset_transform=ax.transData,
                                                facecolors=colour, linewidths=0))
        path = cell.paths.get(row)
        if path is not None and len(path):
            ax.plot(path[:, 0] * UM, path[:, 1] * UM, color="C3", lw=1.6, label="main crack")
        ix, iy = cell.column("initiation_x"), cell.column("initiation_y")
        if ix.size > row and np.isfinite(ix[row]) and np.isfinite(iy[row]):
            ax.plot(ix[row] * UM, iy[row] * UM, marker="*", ms=12, color="C1", mec="k",
                    ls="none", label="initiation")
        box = d["box"] * UM
        ax.set_xlim(0, box[0])
        ax.set_ylim(0, box[1])
        ax.set_aspect("equal")
        ax.set_xlabel("x [µm]")
        ax.set_ylabel("y [µm]")
        load = cell.column(quantity)
        real = cell.column("realisation")
        ident = int(real[row]) if real.size > row and np.isfinite(real[row]) else row
        value = load[row] if load.size > row else math.nan
        if label == "other" or not np.isfinite(value):
            ax.set_title(f"realisation {ident} (no {LABELS[quantity]})", fontsize=9)
        else:
            ax.set_title(f"realisation {ident} ({label} {LABELS[quantity]}, {kn(value)} kN)",
                         fontsize=9)
        shown.append((ident, label, records.path(cell, row), d["frame"]))
    fig.colorbar(coll, ax=axes, label=SIGMA + f" at frame {chosen[0][2]['frame']} [MPa]",
                 shrink=0.85)
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color="C3", lw=1.6, label="main crack"),
               Line2D([], [], marker="*", ms=11, color="C1", mec="k", ls="none",
                      label="initiation"),
               Line2D([], [], marker="o", ms=8, color="0.72", ls="none", label="fibre disks"),
               Line2D([], [], marker="o", ms=8, color="k", ls="none",
                      label="disks failed by the final frame")]
    axes[0].legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncols=2,
                   fontsize=7, frameon=False)
    fig.suptitle(f"Crack pattern: {cell.name}", fontsize=11)
    return figs.save(fig, f"crack_pattern_{cell.slug}"), shown


def thin(x, y, points=400):
    if len(x) <= points:
        return np.column_stack([x, y])
    idx = np.unique(np.linspace(0, len(x) - 1, points).astype(int))
    return np.column_stack([x[idx], y[idx]])


def figure_envelopes(figs, cells, max_curves=300):
    """Load (kN) against displacement (µm) per cell: every realisation's curve as a thin line,
    the median and the 5–95 % band of /stats/.../envelope."""
    from matplotlib.collections import LineCollection
    fig, axes = panels(len(cells), sharex=True, sharey=True)
    for ax, c in zip(axes, cells):
        ax.set_title(c.name, fontsize=10)
        ax.set_xlabel("displacement [µm]")
        ax.set_ylabel("load [kN]")
        curves = c.curves[:max_curves]
        if curves:
            segs = [thin(x * UM, y * KN) for x, y in curves]
            ax.add_collection(LineCollection(segs, colors="0.55", linewidths=0.5, alpha=0.6))
            more = f" ({max_curves} of {len(c.curves)})" if len(c.curves) > max_curves else ""
            ax.plot([], [], color="0.55", lw=0.5, label=f"realisations{more}")
            ax.autoscale_view()
        e = c.envelope
        if e and len(e.get("displacement", [])):
            u = np.asarray(e["displacement"], float) * UM
            ax.fill_between(u, np.asarray(e["low"], float) * KN,
                            np.asarray(e["high"], float) * KN, color="C0", alpha=0.3,
                            label="5–95 % band")
            ax.plot(u, np.asarray(e["median"], float) * KN, color="C0", lw=2, label="median")
        if not curves and not (e and len(e.get("displacement", []))):
            no_data(ax, "no curve")
            continue
        ax.legend(fontsize=7, loc="lower center")
        ax.grid(alpha=0.3)
    fig.suptitle("Load–displacement curves and their envelope", fontsize=11)
    return figs.save(fig, "load_displacement_envelopes")


def figure_rose(figs, cells, quantity, period, stem, title, bin_width=10.0):
    """Rose (polar histogram) of an angle per cell with the mean direction and mean resultant
    length of stats.json's circular statistics. Axial data (period 180°: a crack's orientation,
    θ ≡ θ + 180°) are drawn twice, at θ and θ + 180°; directions (period 360°: the polar angle
    of the initiation site on its inclusion) once. Angles are counter-clockwise from the load
    axis (0°)."""
    import matplotlib.pyplot as plt
    cols = max(1, min(3, len(cells)))
    rows = math.ceil(len(cells) / cols)
    fig = plt.figure(figsize=(3.9 * cols, 3.9 * rows), layout="tight")
    edges = np.radians(np.arange(0, 360 + bin_width, bin_width))
    for i, c in enumerate(cells):
        ax = fig.add_subplot(rows, cols, i + 1, projection="polar")
        v = c.values(quantity)
        a = ((c.entry.get("angles") or {}).get(quantity) or {})
        ax.set_title(f"{c.name}\nmean {num(a.get('mean_direction'), 3)}°, "
                     f"$\\bar{{R}}$ = {num(a.get('resultant_length'), 3)}, n = {v.size}",
                     fontsize=8)
        if v.size == 0:
            ax.set_yticks([])
            ax.text(0, 0, "no angle", ha="center", va="center", color="0.4")
            continue
        if period == 180.0:
            theta = np.radians(np.concatenate([v % 180, v % 180 + 180]))
        else:
            theta = np.radians(v % 360)
        counts, _ = np.histogram(theta, bins=edges)
        ax.bar(edges[:-1], counts, width=np.radians(bin_width), align="edge", color="C0",
               alpha=0.7, edgecolor="white")
        md = a.get("mean_direction")
        if md is not None:
            top = max(counts.max(), 1)
            for t in ((md, md + 180) if period == 180.0 else (md,)):
                ax.plot([np.radians(t)] * 2, [0, top * a.get("resultant_length", 1.0)],
                        color="C3", lw=1.8)
        ax.set_yticklabels([])
        ax.tick_params(labelsize=7)
    fig.suptitle(title, fontsize=11)
    return figs.save(fig, stem)


def figure_tortuosity(figs, cells):
    """Histogram of the main crack's tortuosity (polyline length / end-to-end distance) per
    cell, with its median."""
    fig, axes = panels(len(cells), sharex=True)
    allv = np.concatenate([c.values("main_crack_tortuosity") for c in cells] + [np.array([])])
    allv = allv[np.isfinite(allv)]
    hi = max(float(allv.max()) if allv.size else 2.0, 1.05)
    for ax, c in zip(axes, cells):
        v = c.values("main_crack_tortuosity")
        v = v[np.isfinite(v)]
        ax.set_title(f"{c.name} (n = {v.size})", fontsize=10)
        ax.set_xlabel("main crack tortuosity [-]")
        ax.set_ylabel("realisations")
        if v.size == 0:
            no_data(ax, "no crack")
            continue
        bins = int(np.clip(math.ceil(2 * v.size ** (1 / 3)), 3, 30))
        ax.hist(v, bins=np.linspace(1.0, hi * 1.02, bins + 1), color="C2", alpha=0.6,
                edgecolor="white")
        ax.axvline(float(np.median(v)), color="k", ls="--", lw=1,
                   label=f"median {num(float(np.median(v)), 3)}")
        ax.legend(fontsize=7)
    fig.suptitle("Tortuosity of the main crack per cell (1: straight)", fontsize=11)
    return figs.save(fig, "histogram_main_crack_tortuosity")


# ---------------------------------------------------------------- HTML

CSS = """
body{font-family:Helvetica,Arial,sans-serif;max-width:1250px;margin:1em auto;padding:0 1em;
color:#222;line-height:1.45}
h1{font-size:1.6em;border-bottom:2px solid #446;padding-bottom:.2em}
h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccd}
h3{font-size:1.05em}
table{border-collapse:collapse;margin:.6em 0 1.2em;font-size:.82em}
th,td{border:1px solid #ccd;padding:.2em .45em;text-align:right;vertical-align:top}
th{background:#eef;text-align:center}
td.l,th.l{text-align:left}
tr:nth-child(even) td{background:#f8f8fc}
figure{margin:1em 0}
figure img{max-width:100%;border:1px solid #ddd}
figcaption{font-size:.88em;color:#444;max-width:1000px}
pre{background:#f6f6f6;border:1px solid #ddd;padding:.6em;overflow:auto;font-size:.78em;
max-height:40em}
.warn{background:#fff4e0;border-left:4px solid #e90;padding:.4em .8em}
.note{color:#555;font-size:.9em}
nav a{margin-right:1em}
"""


def table(header, rows, left=1):
    """An HTML table; the first `left` columns left-aligned; every cell escaped."""
    out = ["<table><tr>"]
    out += [f'<th class="l">{esc(h)}</th>' if i < left else f"<th>{esc(h)}</th>"
            for i, h in enumerate(header)]
    out.append("</tr>")
    for r in rows:
        out.append("<tr>" + "".join(f'<td class="l">{esc(x)}</td>' if i < left
                                    else f"<td>{esc(x)}</td>" for i, x in enumerate(r))
                   + "</tr>")
    out.append("</table>")
    return "\n".join(out)


def figure_html(kind, files, title, caption):
    png = files[0]
    links = " ".join(f'<a href="{esc(f)}">{esc(os.path.splitext(f)[1][1:].upper())}</a>'
                     for f in files)
    return (f'<figure class="cdem-figure" data-kind="{esc(kind)}">'
            f'<img src="{esc(png)}" alt="{esc(title)}">'
            f"<figcaption><b>{esc(title)}.</b> {esc(caption)} <span class=\"note\">"
            f"({links})</span></figcaption></figure>")


def statuses_text(entry):
    return ", ".join(f"{k} {v}" for k, v in sorted((entry.get("statuses") or {}).items()))


def quantity_table(cells, name, level, rhw):
    rows = []
    for c in cells:
        q = c.q(name)
        w = q.get("weibull") or {}
        rows.append([c.case, c.variant, q.get("n", "—"), q.get("dropped", "—"),
                     kn(q.get("mean")), kn(q.get("std")),
                     num(100 * q["cov"], 3) if q.get("cov") is not None else "—",
                     kn(q.get("median")), interval(q.get("ci95"), kn),
                     interval(q.get("median_ci95"), kn),
                     f"{kn(q.get('q05'))} – {kn(q.get('q95'))}",
                     num(w.get("modulus"), 3), interval(w.get("modulus_ci95"),
                                                        lambda x: num(x, 3)),
                     kn(w.get("scale")), pval(w.get("p_ks")), q.get("best_fit") or "—",
                     q.get("realisations_needed") if q.get("realisations_needed") is not None
                     else "—"])
    pct = num(100 * level, 3)
    return table(["case", "variant", "n", "NaN", "mean [kN]", "std [kN]", "CoV [%]",
                  "median [kN]", f"mean {pct} % CI [kN]", f"median {pct} % CI [kN]",
                  "q05 – q95 [kN]", "Weibull m", f"m {pct} % CI", "Weibull λ [kN]",
                  "KS p (Weibull)", "best fit (AIC)", f"needed for ±{rhw} %"], rows, left=2)


def build_html(study, out, figures, info):
    doc, cells, prov = study["doc"], study["cells"], study["provenance"]
    s = doc.get("study") or {}
    level = s.get("level", 0.95) or 0.95
    pct = num(100 * level, 3)
    rhw = num(100 * (s.get("relative_half_width") or 0.05), 3)
    name = s.get("name") or prov.get("study_name") or os.path.basename(info["folder"])
    h = [f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         f"<title>cdem study report: {esc(name)}</title><style>{CSS}</style></head><body>",
         f"<h1>cdem study report: {esc(name)}</h1>"]
    h.append(f"<p>Study folder <code>{esc(os.path.abspath(info['folder']))}</code>, hash "
             f"<code>{esc(s.get('hash') or prov.get('study_hash', '—'))}</code>; "
             f"{len(cells)} cell(s) (case/variant), "
             f"{sum(int(c.entry.get('realisations') or 0) for c in cells)} realisations. "
             f"Statistics from <code>{esc(study['json_path'])}</code> "
             f"(level {pct} %, {esc(s.get('resamples', '—'))} bootstrap resamples, seed "
             f"{esc(s.get('seed', '—'))}). Report written {esc(info['written'])}. "
             f"Loads in kN, lengths and displacements in µm, angles in degrees. "
             f"Data: <a href=\"data/stats.json\">stats.json</a>"
             + "".join(f', <a href="data/{esc(f)}">{esc(f)}</a>' for f in info["copied"]
                       if f != "stats.json") + ".</p>")
    if prov.get("study_hash") and s.get("hash") and prov["study_hash"] != s["hash"]:
        h.append(f'<p class="warn">The statistics are of study {esc(s["hash"])}, the study file'
                 f' is {esc(prov["study_hash"])}: re-run <code>cdem stats</code>.</p>')
    if info["failed"]:
        h.append('<p class="warn">Records that could not be read were skipped:</p><ul>'
                 + "".join(f"<li><code>{esc(p)}</code>: {esc(r)}</li>"
                           for p, r in sorted(info["failed"].items())) + "</ul>")
    h.append("<nav>" + " ".join(f'<a href="#{a}">{esc(t)}</a>' for a, t in (
        ("summary", "summary"), ("distributions", "distributions"), ("outcomes", "outcomes"),
        ("convergence", "convergence"), ("maps", "damage maps"), ("patterns", "crack patterns"),
        ("curves", "curves"), ("angles", "angles"), ("comparisons", "comparisons"),
        ("variance", "variance"), ("provenance", "provenance"))) + "</nav>")

    # Summary
    h.append('<h2 id="summary">Cells</h2>')
    h.append("<p>A realisation counts (n) when it ran to its end: status failed (the specimen "
             "broke) or max_strain (the imposed strain was reached); error and time_limit rows "
             "hold no result.</p>")
    h.append(table(["case", "variant", "realisations", "n (ran)", "statuses"],
                   [[c.case, c.variant, c.entry.get("realisations", "—"),
                     c.entry.get("n", "—"), statuses_text(c.entry)] for c in cells], left=2))
    for name_q in COMPARED:
        h.append(f"<h3>{esc(LABELS[name_q]).capitalize()} (<code>{esc(name_q)}</code>)</h3>")
        h.append(quantity_table(cells, name_q, level, rhw))
    h.append(f"<p class=\"note\">CI: {pct} % bootstrap intervals (BCa for the mean, percentile"
             " for the median; — when n &lt; 3). Weibull: two-parameter maximum-likelihood fit "
             "(modulus m, scale λ) with its interval and the Kolmogorov–Smirnov p of the fit; "
             "best fit: the lowest AIC among Weibull, normal and lognormal. “Needed for "
             f"±{rhw} %”: realisations for a confidence interval of the mean within "
             f"±{rhw} % of it.</p>")

    # Distributions
    h.append('<h2 id="distributions">Distributions of the loads</h2>')
    for q in LOADS:
        h.append(figure_html("histogram", figures[f"histogram_{q}"],
                             f"Histogram of the {LABELS[q]}",
                             "One panel per cell: the realisations' values (bars, density per kN,"
                             " the same bins' range in every panel) and the Weibull density of "
                             "the fit in stats.json (red; its modulus m with the interval, and "
                             "scale λ in the legend); the dashed line is the mean with its "
                             "bootstrap interval. A narrow peak is a high modulus: a load that "
                             "varies little between packings."))
    h.append(figure_html("ecdf", figures["ecdf"], "ECDFs of the crack initiation load",
                         "The fraction of realisations of each cell that initiated a crack at or"
                         " below a load. A curve to the right is a stronger arrangement; the "
                         "box gives, for each pair compared by cdem stats, the Mann–Whitney p "
                         "(do the loads differ in location?) and the two-sample "
                         "Kolmogorov–Smirnov distance D (the largest vertical gap)."))

    # Outcomes
    h.append('<h2 id="outcomes">First mechanism</h2>')
    h.append(figure_html("outcomes", figures["outcomes"], "Outcome proportions",
                         "Per cell, the fraction of realisations whose first damage was "
                         "interface debonding (orange) or matrix failure (blue), with "
                         f"{pct} % Wilson intervals as error bars and the counts above the "
                         "bars; the Fisher exact p between cells tests whether the proportion "
                         "of interface-first realisations differs."))
    rows = []
    for c in cells:
        o = c.entry.get("outcomes") or {}
        mf, itf = o.get("matrix_first") or {}, o.get("interface_first") or {}
        rows.append([c.case, c.variant, o.get("n", "—"), o.get("matrix_failure", "—"),
                     o.get("interface_onset", "—"), o.get("none", "—"),
                     frac(mf.get("fraction")), interval(mf.get("ci95"), frac),
                     frac(itf.get("fraction")), interval(itf.get("ci95"), frac)])
    h.append(table(["case", "variant", "n", "matrix failure first", "interface onset first",
                    "none", "matrix-first fraction", f"{pct} % CI", "interface-first fraction",
                    f"{pct} % CI"], rows, left=2))

    # Convergence
    h.append('<h2 id="convergence">Convergence with the number of realisations</h2>')
    h.append(figure_html("convergence", figures["convergence"],
                         "Running mean of the crack initiation load",
                         "The mean of the first k realisations (in the table's order) against k,"
                         " with its t-interval (shaded). When the curve stays inside the green "
                         f"band (±{rhw} % of the final mean) and the interval has narrowed into "
                         "it, more realisations would not move the mean much; the legend gives the "
                         f"realisations cdem stats estimates a ±{rhw} % interval needs."))

    # Damage maps
    h.append('<h2 id="maps">Damage probability maps</h2>')
    shared = [n for n, v in info["fibres_shared"].items() if v]
    h.append(figure_html("damage_map", figures["damage_map"], "Damage probability per cell",
                         "Each grid cell's colour is the fraction of the realisations with at "
                         "least one failed disk in it (pale for none, black for all): where "
                         "cracks run whatever the packing. Fibres are outlined only for cells "
                         "whose records all have the same layout ("
                         + (", ".join(shared) if shared else "none here") + "); other layouts "
                         "vary between realisations, so no single outline belongs to the map."))

    # Crack patterns
    h.append('<h2 id="patterns">Example crack patterns</h2>')
    for c in cells:
        key = f"pattern_{c.slug}"
        shown = info["patterns"].get(c.name) or []
        which = "; ".join(
            f"realisation {i} ("
            + (f"{lab} initiation load" if lab != "other" else "no initiation load")
            + f", {os.path.relpath(p, info['folder'])}, stress at frame {fr})"
            for i, lab, p, fr in shown) or "no readable record"
        h.append(figure_html("crack_pattern", figures[key], f"Crack pattern, {c.name}",
                             "Matrix disks coloured by the positive part of their hydrostatic "
                             "stress ⟨σ_h⟩₊ before initiation, fibre disks grey, disks "
                             "failed "
                             "by the end of the run black, the main crack path red and the "
                             f"initiation point a star. Shown: {which}."))

    # Curves
    h.append('<h2 id="curves">Load–displacement curves</h2>')
    h.append(figure_html("envelope", figures["envelope"], "Load–displacement envelopes",
                         "Each grey line is one realisation's load against the imposed "
                         "displacement; the blue line is the median over the realisations at "
                         "each displacement and the band holds 90 % of them (5–95 %). Curves "
                         "end where their run stopped, so the band narrows to the "
                         "realisations still loaded."))

    # Angles
    h.append('<h2 id="angles">Crack paths</h2>')
    h.append(figure_html("rose", figures["rose"], "Rose of the main crack orientation",
                         "The main crack's mean orientation, counter-clockwise from the load "
                         "axis, as a polar histogram; orientations are axial (θ and θ + 180° "
                         "are the same line), so each is drawn twice. The red line is the mean "
                         "direction, its length R̄ (near 1: the cracks share a direction, "
                         "near 0: they scatter); 90° is a crack across the load (mode I)."))
    h.append(figure_html("rose", figures["rose_initiation"],
                         "Rose of the initiation site on its inclusion",
                         "Where on the fibre (or hole) the main crack started: the polar angle "
                         "of its first failure around the inclusion's centre, from the load "
                         "axis (0° and 180°: the poles on the load axis, where the radial "
                         "interface stress peaks around a stiff fibre; ±90°: the equator, "
                         "where the hoop stress peaks at a hole). The red line is the mean "
                         "direction with length R̄."))
    h.append(figure_html("tortuosity", figures["tortuosity"], "Tortuosity of the main crack",
                         "The main crack's polyline length over its end-to-end distance per "
                         "realisation: 1 for a straight crack, larger for one that deflects "
                         "around fibres or branches."))
    rows = []
    for c in cells:
        for key, a in sorted((c.entry.get("angles") or {}).items()):
            a = a or {}
            rows.append([c.case, c.variant, key, a.get("period", "—"), a.get("n", "—"),
                         num(a.get("mean_direction"), 4), num(a.get("resultant_length"), 3),
                         num(a.get("circular_std"), 3), pval(a.get("rayleigh_p"))])
    h.append(table(["case", "variant", "angle", "period [°]", "n", "mean direction [°]",
                    "R̄", "circular std [°]", "Rayleigh p"], rows, left=3))

    # Comparisons
    h.append('<h2 id="comparisons">Comparisons</h2>')
    comps = doc.get("comparisons") or []
    numeric = [c for c in comps if c.get("quantity") != "first_mechanism"]
    mech = [c for c in comps if c.get("quantity") == "first_mechanism"]
    if not comps:
        h.append("<p>No comparison: the study has a single cell, or no two cells share a "
                 "variant or a case.</p>")
    if numeric:
        h.append("<p>Loads of two cells: Mann–Whitney U with its p, the common-language effect "
                 "size (probability that a realisation of a exceeds one of b) and the "
                 "rank-biserial correlation; the two-sample Kolmogorov–Smirnov D and p; "
                 "Cohen's d (difference of the means over the pooled standard deviation). "
                 "p-values are exact for small samples (SciPy's defaults). Two variants of a "
                 "case run on the same packings are also compared pair by pair: the Wilcoxon "
                 "signed-rank p and the matched-pairs rank-biserial correlation of a − b.</p>")
        rows = []
        for c in numeric:
            mw, ks = c.get("mann_whitney") or {}, c.get("ks") or {}
            wx = c.get("wilcoxon") or {}
            rows.append([c.get("quantity"), f"{c['a']['case']}/{c['a']['variant']}",
                         f"{c['b']['case']}/{c['b']['variant']}", c.get("n_a", "—"),
                         c.get("n_b", "—"), kn(c.get("median_a")), kn(c.get("median_b")),
                         kn(c.get("mean_a")), kn(c.get("mean_b")), num(mw.get("U"), 4),
                         pval(mw.get("p")), num(mw.get("common_language"), 3),
                         num(mw.get("rank_biserial"), 3), num(ks.get("D"), 3),
                         pval(ks.get("p")), num(c.get("cohen_d"), 3),
                         pval(wx.get("p")) if wx else "—",
                         num(wx.get("matched_rank_biserial"), 3) if wx else "—"])
        h.append(table(["quantity", "a", "b", "n a", "n b", "median a [kN]", "median b [kN]",
                        "mean a [kN]", "mean b [kN]", "U", "p (MW)", "common language",
                        "rank-biserial", "KS D", "p (KS)", "Cohen d", "paired p (Wilcoxon)",
                        "paired rank-biserial"], rows, left=3))
    if mech:
        h.append("<p>First mechanism: the interface-first counts of two cells, the odds ratio "
                 "and Fisher's exact p.</p>")
        rows = []
        for c in mech:
            fi = c.get("fisher") or {}
            rows.append([f"{c['a']['case']}/{c['a']['variant']}",
                         f"{c['b']['case']}/{c['b']['variant']}",
                         f"{c.get('interface_first_a', '—')}/{c.get('n_a', '—')}",
                         f"{c.get('interface_first_b', '—')}/{c.get('n_b', '—')}",
                         num(fi.get("odds_ratio"), 3), pval(fi.get("p"))])
        h.append(table(["a", "b", "interface first a", "interface first b", "odds ratio",
                        "Fisher p"], rows, left=2))

    # Variance
    h.append('<h2 id="variance">Variance decomposition</h2>')
    rows = []
    for c in cells:
        for key, v in sorted((c.entry.get("variance") or {}).items()):
            v = v or {}
            unit = KN * KN if key.endswith("_load") else 1.0  # loads in kN², others as given
            lv = v.get("layout_variance")
            pv = v.get("packing_variance")
            rows.append([c.case, c.variant, key, v.get("layouts", "—"), v.get("n", "—"),
                         num(v.get("share_layout"), 3), num(v.get("share_packing"), 3),
                         num(lv * unit, 4) if lv is not None else "—",
                         num(pv * unit, 4) if pv is not None else "—",
                         num(v.get("F"), 3), pval(v.get("p"))])
    if rows:
        h.append("<p>One-way random-effects decomposition of each quantity's variance into the"
                 " part between fibre layouts and the part between packings of one layout "
                 "(shares of the total, the variance components, the F test of a layout "
                 "effect). Variances of loads in kN², of other quantities in SI units "
                 "squared.</p>")
        h.append(table(["case", "variant", "quantity", "layouts", "n", "share layout",
                        "share packing", "layout variance", "packing variance", "F", "p"],
                       rows, left=3))
    else:
        h.append("<p>The study is not nested (one packing per fibre layout, or a single "
                 "layout): no decomposition of the variance between layouts and packings.</p>")

    # Provenance
    h.append('<h2 id="provenance">Provenance</h2>')
    if prov:
        h.append(table(["attribute", "value"],
                       [[k, v if k != "study_definition" else "(below)"]
                        for k, v in sorted(prov.items())]))
        if "study_definition" in prov:
            h.append("<h3>Study definition</h3>")
            h.append(f"<pre>{esc(prov['study_definition'])}</pre>")
    else:
        h.append(f"<p>{esc(study['path'])} has no /provenance attributes.</p>")
    h.append(f'<p class="note">Generated by <code>studies/report.py</code> in '
             f"{info['seconds']:.1f} s.</p></body></html>\n")
    path = os.path.join(out, "index.html")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(h))
    return path


# ---------------------------------------------------------------- main


def make_report(folder, out, svg=False, dpi=110):
    start = time.monotonic()
    study = read_study(folder)
    cells = study["cells"]
    if not cells:
        raise InputError(f"{study['json_path']}: no cell in \"cases\"")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({"font.size": 9, "axes.titlesize": 10, "savefig.facecolor": "white"})
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise InputError(f"{out}: cannot create the report folder: {e}") from None
    figs = Figures(out, svg, dpi)
    records = Records(folder)
    figures, info = {}, {"folder": folder, "patterns": {}}
    for q in LOADS:
        figures[f"histogram_{q}"] = figure_histograms(figs, cells, q)
    figures["ecdf"] = figure_ecdf(figs, cells, study["doc"])
    figures["outcomes"] = figure_outcomes(figs, cells, study["doc"])
    figures["convergence"] = figure_convergence(figs, cells, study["doc"])
    figures["damage_map"], info["fibres_shared"] = figure_damage_maps(figs, cells, records)
    for c in cells:
        figures[f"pattern_{c.slug}"], info["patterns"][c.name] = figure_crack_pattern(
            figs, c, records)
    figures["envelope"] = figure_envelopes(figs, cells)
    figures["rose"] = figure_rose(
        figs, cells, "main_crack_orientation", 180.0, "rose_main_crack_orientation",
        "Main crack orientation (degrees from the load axis; axial data)")
    figures["rose_initiation"] = figure_rose(
        figs, cells, "initiation_polar_angle", 360.0, "rose_initiation_polar_angle",
        "Polar angle of the initiation site on its inclusion (degrees from the load axis)")
    figures["tortuosity"] = figure_tortuosity(figs, cells)
    data = os.path.join(out, "data")
    os.makedirs(data, exist_ok=True)
    with open(os.path.join(data, "stats.json"), "w", encoding="utf-8") as f:
        json.dump(study["doc"], f, indent=1)
    info["copied"] = ["stats.json"]
    for name in ("quantities.csv", "comparisons.csv", "outcomes.csv", "convergence.csv"):
        src = os.path.join(folder, "stats", name)
        if os.path.isfile(src):
            shutil.copyfile(src, os.path.join(data, name))
            info["copied"].append(name)
    info["failed"] = records.failed
    info["written"] = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    info["seconds"] = time.monotonic() - start
    return build_html(study, out, figures, info)


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Writes the HTML report of a study folder (after `cdem stats STUDY_DIR`): "
                    "REPORT_DIR/index.html, REPORT_DIR/figures/*.png and REPORT_DIR/data/. "
                    "Prints the path of index.html last. Exit status 2 on bad input.")
    parser.add_argument("study_dir", metavar="STUDY_DIR",
                        help="study folder holding study.h5 (with its /stats group), stats/ and "
                             "records/")
    parser.add_argument("-o", "--output", metavar="REPORT_DIR", required=True,
                        help="folder to write the report into (created if needed)")
    parser.add_argument("--svg", action="store_true",
                        help="also write each figure as SVG (slower, larger)")
    parser.add_argument("--dpi", type=int, default=110, help="PNG resolution (default 110)")
    args = parser.parse_args(argv)
    try:
        path = make_report(args.study_dir, args.output, svg=args.svg, dpi=args.dpi)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    print(os.path.abspath(path))
    return 0


if __name__ == "__main__":
    sys.exit(main())
