#!/usr/bin/python3
"""The HTML report of a study folder: what `cdem stats` computed, answered, plotted and tabulated.

Usage: studies/report.py STUDY_DIR -o REPORT_DIR [--svg] [--dpi N]

Reads STUDY_DIR/study.h5 (the realisations tables, curves, crack paths, each cell's resolved
config and the /stats group that `cdem stats STUDY_DIR` writes), STUDY_DIR/stats/stats.json (or
the `json` attribute of /stats) and, for the example crack patterns and the fibre outlines, a
few record files. Writes REPORT_DIR/index.html (inline CSS, no script, no network: it opens
offline), the figures in REPORT_DIR/figures/ and copies of the stats files in REPORT_DIR/data/;
prints the path of index.html last.

The page opens with a summary that answers the study's question in sentences generated from
stats.json's numbers (each number a <span class="num" data-json="/json/pointer"> into
data/stats.json, with the scale and format it is shown with, so that tests/check_report.py can
check it), then the figures of the debonding–matrix competition, the strength distributions,
crack patterns, damage maps, curves, crack paths and convergence, the tables, and a glossary
built from stats.json's `glossary` (labels, units and definitions are read there, never guessed
from names). The statistics shown are those of stats.json and /stats: this script computes none
of its own; the box, strip and histogram plots draw the raw values of the realisations tables.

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
# The strength-like stresses whose distributions are drawn, and the quantities and proportions
# the summary speaks of (names of stats.json's glossary).
STRESSES = ("initiation_stress", "first_matrix_failure_stress", "peak_stress")
COMPETITION = ("energy_partition", "debonded_fraction_at_peak", "debonded_fraction_at_end")
CRACK_AND_FIBRES = ("main_crack_interface_fraction", "main_crack_fibres", "debonded_fibres")
PROPORTIONS = ("interface_first", "debonding_dissipates_most", "initiation_near_equator")
SUMMARY_COMPARED = ("initiation_stress", "interface_first", "energy_partition",
                    "main_crack_interface_fraction")
# Tables of the statistics: the strength-like quantities (stresses, then the loads they come
# from), then the competition and crack-path quantities.
TABLED = ("initiation_stress", "first_matrix_failure_stress", "first_interface_onset_stress",
          "peak_stress", "initiation_load", "first_matrix_failure_load",
          "first_interface_onset_load", "peak_load", "displacement_at_peak", "fracture_energy",
          "interface_energy") + COMPETITION + ("damaged_interface_fraction",) + \
    CRACK_AND_FIBRES + ("largest_debonded_arc", "main_crack_angle", "main_crack_tortuosity",
                        "initiation_angle", "initiation_distance")
CIRCULAR = ("main_crack_orientation", "initiation_polar_angle")  # signed angles
SIGMA = r"$\langle\sigma_h\rangle_+$"  # positive part of the hydrostatic stress
UM = 1e6    # m -> µm (positions in the maps and patterns)
MPA = 1e-6  # Pa -> MPa
KN = 1e-3   # N -> kN
# The colours of `cdem run --png` (io/picture.hpp, CrackPictureStyle), so that a crack pattern
# reads the same in both; damaged interface bonds (0 < D < 1, softening), which the PNG does not
# draw, in a pale tint of the debond colour.
PICTURE = {"fibre_disk": "#b2b6c2", "failed_disk": "#000000", "crack": "#c80000",
           "debond": "#ff00ff", "damaged": "#ffa8ff", "fibre_outline": "#3c3c3c",
           "crack_path": "#ff8c00"}
BOND_MATRIX, BOND_FIBRE, BOND_INTERFACE = 0, 1, 2  # /bonds/family (io/layout.hpp)


class InputError(Exception):
    """Bad input: the message names the file; the report exits with status 2."""


# ---------------------------------------------------------------- formatting


def esc(x):
    return html.escape(str(x), quote=True)


def is_number(x):
    return isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x)


def shown_format(x):
    """The format of a shown value: one decimal from 100 up, else three significant digits."""
    return ".1f" if abs(x) >= 100 else ".3g"


def num(x, fmt=None):
    """A number of a table or a legend, '—' for null/non-finite."""
    if not is_number(x):
        return "—" if x is None or isinstance(x, (int, float)) else str(x)
    return format(x, fmt or shown_format(x))


def p_format(p, alpha=0.05):
    """Two significant digits (an exponent below 0.001), more when two would round p across
    the significance level alpha (0.0496 is not written 0.05)."""
    if p < 1e-3:
        return ".1e"
    for digits in (2, 3, 4, 6):
        fmt = f".{digits}g"
        if (float(format(p, fmt)) < alpha) == (p < alpha):
            return fmt
    return ".10g"


def pval(p, alpha=0.05):
    return format(p, p_format(p, alpha)) if is_number(p) else "—"


def interval(pair, f=num):
    if not pair or not is_number(pair[0]) or not is_number(pair[1]):
        return "—"
    return f"[{f(pair[0])}, {f(pair[1])}]"


def frac(x):
    """A proportion with 2 decimals, '—' for null."""
    return num(x, ".2f")


def slug(text):
    return re.sub(r"[^A-Za-z0-9_-]+", "-", text).strip("-") or "cell"


def finite(v):
    v = np.asarray(v, dtype=float)
    return v[np.isfinite(v)]


def pointer(*parts):
    """A JSON pointer (RFC 6901) to a value of stats.json."""
    return "".join("/" + str(p).replace("~", "~0").replace("/", "~1") for p in parts)


# ---------------------------------------------------------------- what the numbers mean


class Glossary:
    """stats.json's `glossary`: each quantity's label, unit, display unit and scale and
    definition, each proportion's label and definition. A name the glossary lacks (a
    stats.json from before it) is shown under its column name, in SI units."""

    def __init__(self, doc):
        g = doc.get("glossary") or {}
        self.quantities = g.get("quantities") or {}
        self.proportions = g.get("proportions") or {}

    def entry(self, name):
        return self.quantities.get(name) or self.proportions.get(name) or {}

    def label(self, name):
        return self.entry(name).get("label") or name.replace("_", " ")

    def unit(self, name):
        """The display unit ('' for a fraction or a count); 'um' is written µm."""
        e = self.quantities.get(name) or {}
        unit = e.get("display_unit", e.get("unit", "")) or ""
        return {"um": "µm", "1": "", "m2": "m²", "deg": "°"}.get(unit, unit)

    def scale(self, name):
        s = (self.quantities.get(name) or {}).get("display_scale")
        return float(s) if is_number(s) else 1.0

    def axis(self, name):
        unit = self.unit(name)
        return f"{self.label(name)} [{unit}]" if unit else f"{self.label(name)} [-]"

    def definition(self, name):
        return self.entry(name).get("definition") or ""

    def known(self, name):
        return name in self.quantities or name in self.proportions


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
    """One case/variant: its stats.json entry (and index in "cases"), its realisations table,
    its curves and crack paths, its /stats arrays and the thickness of its config."""

    def __init__(self, entry, index):
        self.entry = entry
        self.index = index
        self.case = str(entry["case"])
        self.variant = str(entry["variant"])
        self.name = f"{self.case}/{self.variant}"
        self.slug = slug(f"{self.case}_{self.variant}")
        self.table = {}
        self.curves = []          # (displacement, mean of the two edges' loads) per realisation
        self.paths = {}           # row -> main crack path [m]
        self.envelope = None
        self.damage = None
        self.convergence = {}
        self.thickness = None     # specimen.thickness of the cell's resolved config [m]

    def q(self, name):
        return (self.entry.get("quantities") or {}).get(name) or {}

    def p(self, name):
        return (self.entry.get("proportions") or {}).get(name) or {}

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


def load_json(path, f, folder):
    """stats.json from STUDY_DIR/stats, else the json attribute of /stats; (doc, its path)."""
    json_path = os.path.join(folder, "stats", "stats.json")
    if os.path.isfile(json_path):
        try:
            with open(json_path, encoding="utf-8") as fj:
                return json.load(fj), json_path
        except (OSError, ValueError) as e:
            raise InputError(f"{json_path} cannot be read: {e}") from None
    if "json" in f["stats"].attrs:
        where = f"{path}:/stats (attribute json)"
        try:
            return json.loads(attr_text(f["stats"].attrs["json"])), where
        except ValueError as e:
            raise InputError(f"{where} is not JSON: {e}") from None
    raise InputError(f"neither {json_path} nor the json attribute of /stats in {path}:"
                     f" run `cdem stats {folder}` first")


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
        doc, json_path = load_json(path, f, folder)
        if not isinstance(doc, dict) or not isinstance(doc.get("cases"), list):
            raise InputError(f"{json_path}: no \"cases\" list (not written by `cdem stats`?)")
        provenance = {}
        if "provenance" in f:
            provenance = {k: attr_text(v) for k, v in f["provenance"].attrs.items()}
        cells = []
        try:
            for index, entry in enumerate(doc["cases"]):
                cell = Cell(entry, index)
                read_cell(f, cell, path)
                cells.append(cell)
        except (KeyError, ValueError, TypeError, OSError) as e:
            raise InputError(f"{path}: {e}") from None
    return {"path": path, "json_path": json_path, "doc": doc, "cells": cells,
            "provenance": provenance}


def config_thickness(group):
    """specimen.thickness [m] of a cell's resolved config (the `config` attribute, TOML), or
    None when it cannot be read."""
    import tomllib
    if "config" not in group.attrs:
        return None
    try:
        config = tomllib.loads(attr_text(group.attrs["config"]))
    except tomllib.TOMLDecodeError:
        return None
    t = (config.get("specimen") or {}).get("thickness")
    return float(t) if is_number(t) else None


def mean_of_edges(curves, start, end):
    """A realisation's load: the mean of the loaded edge's and the supports' reactions (in an
    explicit run they differ by the specimen's inertia, a stress wave crossing it; their mean is
    the material's response, what cdem stats' envelope uses); the load alone without them."""
    load = curves["load"][start:end]
    if "support_load" in curves:
        return 0.5 * (load + curves["support_load"][start:end])
    return load


def read_cell(f, cell, path):
    base = f"cells/{cell.case}/{cell.variant}"
    if base not in f:
        raise InputError(f"{path}: stats.json names the cell {cell.name}, which has no /{base}"
                         f" (stats from another study? re-run `cdem stats`)")
    g = f[base]
    cell.thickness = config_thickness(g)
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
        c = {k: g["curves"][k][()] for k in ("displacement", "load", "support_load", "offsets")
             if k in g["curves"]}
        off = c["offsets"]
        for i in range(min(rows, len(off) - 1)):
            if ran[i] and off[i + 1] > off[i]:
                cell.curves.append((c["displacement"][off[i]:off[i + 1]],
                                    mean_of_edges(c, off[i], off[i + 1])))
    if "main_crack_path" in g and "offsets" in g["main_crack_path"]:
        off = g["main_crack_path/offsets"][()]
        xy = g["main_crack_path/xy"][()]
        for i in range(min(rows, len(off) - 1)):
            cell.paths[i] = xy[off[i]:off[i + 1]]
    read_cell_arrays(f, cell)


def read_cell_arrays(f, cell):
    """The cell's /stats arrays: envelope, damage map, convergence."""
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


def final_bonds(f):
    """The bonds at the final frame: pairs [bond, 2], family, state (1 broken), damage D."""
    b = f["bonds"]
    state, damage = b["state"][()], b["damage"][()] if "damage" in b else None
    if "frames/bond_state" in f and f["frames/bond_state"].shape[0] > 0:
        state = f["frames/bond_state"][-1]
    if "frames/bond_damage" in f and f["frames/bond_damage"].shape[0] > 0:
        damage = f["frames/bond_damage"][-1]
    if damage is None:
        damage = np.zeros(len(state))
    return {"pairs": b["pairs"][()], "family": b["family"][()], "state": state,
            "damage": damage}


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
                    "bonds": final_bonds(f) if "bonds" in f else None,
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


class Context:
    """What every figure and section reads: the stats document, the cells, the glossary, the
    level, and where each cell goes on an axis across cells (cases along x, variants beside
    each other in their own colour)."""

    def __init__(self, study):
        self.study = study
        self.doc = study["doc"]
        # a cross-check's companion cells are shown in their own section only
        self.cells = [c for c in study["cells"] if not c.entry.get("cross_check_of")]
        self.companions = [c for c in study["cells"] if c.entry.get("cross_check_of")]
        self.gloss = Glossary(self.doc)
        s = self.doc.get("study") or {}
        self.level = s.get("level") if is_number(s.get("level")) else 0.95
        # the significance level the tests are read at (0.05, not 1 - 0.95 = 0.050000000000000044,
        # so that p = 0.0499 is not written 0.05 beside "significant")
        self.alpha = round(1.0 - self.level, 12)
        self.pct = num(100 * self.level, ".3g")
        self.cases = list(dict.fromkeys(c.case for c in self.cells))
        self.variants = list(dict.fromkeys(c.variant for c in self.cells))
        self.two_factor = self.doc.get("two_factor") or None
        self.cite = Cite(self.doc, self.alpha)
        self.shown = {}  # the quantities and proportions the page shows, in order

    def show(self, names):
        for n in names:
            self.shown.setdefault(n)

    def by_name(self, case, variant):
        return next((c for c in self.cells if c.case == case and c.variant == variant), None)

    def position(self, cell, width=0.62):
        """x of a cell on an axis across cells: its case's index, offset by its variant."""
        k, nv = self.variants.index(cell.variant), len(self.variants)
        offset = 0.0 if nv == 1 else (k / (nv - 1) - 0.5) * width * (nv - 1) / nv
        return self.cases.index(cell.case) + offset

    def colour(self, cell):
        return f"C{self.variants.index(cell.variant) % 10}"


# ---------------------------------------------------------------- figures


class Figures:
    """Saves figures under REPORT_DIR/figures and keeps what the HTML lists. The bounding box
    is the figure's drawn content, so legends placed below the axes are kept."""

    def __init__(self, out, svg, dpi):
        self.dir = os.path.join(out, "figures")
        os.makedirs(self.dir, exist_ok=True)
        self.svg, self.dpi = svg, dpi
        self.saved = []

    def save(self, fig, name):
        import matplotlib.pyplot as plt
        kw = {"bbox_inches": "tight", "pad_inches": 0.06}
        fig.savefig(os.path.join(self.dir, name + ".png"), dpi=self.dpi, **kw)
        files = [f"figures/{name}.png"]
        if self.svg:
            fig.savefig(os.path.join(self.dir, name + ".svg"), **kw)
            files.append(f"figures/{name}.svg")
        plt.close(fig)
        self.saved.append(files[0])
        return files


def panels(n, width=3.7, height=3.0, cols=3, **kw):
    """A figure with n axes on a grid of up to `cols` columns; unused axes hidden."""
    import matplotlib.pyplot as plt
    cols = max(1, min(cols, n))
    rows = max(1, math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(width * cols, height * rows), squeeze=False,
                             layout="constrained", **kw)
    axes = list(axes.ravel())
    for ax in axes[n:]:
        ax.set_visible(False)
    return fig, axes[:n]


def cell_panels(ctx, width=3.5, height=2.8, **kw):
    """One axes per cell, in cell order: cases in columns and variants in rows when the cells
    form that grid (up to 3 cases), else up to 3 columns in cell order."""
    import matplotlib.pyplot as plt
    nc, nv = len(ctx.cases), len(ctx.variants)
    if nv > 1 and nc <= 3 and len(ctx.cells) == nc * nv:
        fig, grid = plt.subplots(nv, nc, figsize=(width * nc, height * nv), squeeze=False,
                                 layout="constrained", **kw)
        return fig, [grid[ctx.variants.index(c.variant)][ctx.cases.index(c.case)]
                     for c in ctx.cells]
    return panels(len(ctx.cells), width, height, **kw)


def legend_below(fig, handles, cols=3):
    """A legend under the figure's axes, where it covers no data."""
    if handles:
        fig.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0),
                   ncols=min(cols, len(handles)), fontsize=8, frameon=False)


def no_data(ax, text):
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.4",
            wrap=True, bbox=dict(boxstyle="round", fc="white", ec="none", alpha=0.9), zorder=6)


def counts_axis(ax):
    """A y axis of counts: integer ticks."""
    from matplotlib.ticker import MaxNLocator
    ax.yaxis.set_major_locator(MaxNLocator(integer=True))


def cells_axis(ax, ctx):
    """The x axis across cells: a tick per case; variants beside each other."""
    ax.set_xticks(range(len(ctx.cases)), [c.replace("_", " ") for c in ctx.cases])
    ax.set_xlim(-0.6, len(ctx.cases) - 0.4)
    ax.grid(axis="y", alpha=0.3)


def variant_handles(ctx, marker="o"):
    from matplotlib.lines import Line2D
    if len(ctx.variants) < 2:
        return []
    return [Line2D([], [], color=f"C{k % 10}", marker=marker, ls="none", label=f"{v} interface"
                   if len(ctx.variants) == 2 else v) for k, v in enumerate(ctx.variants)]


def weibull_pdf(x, modulus, scale):
    """The two-parameter Weibull density of stats.json's fit (its parameters, not a fit)."""
    z = np.clip(x, 0, None) / scale
    with np.errstate(all="ignore"):
        return np.where(x > 0, modulus / scale * z ** (modulus - 1) * np.exp(-z ** modulus), 0)


def shared_range(ctx, name):
    """The range of a quantity's raw values over every cell (display units), padded."""
    allv = np.concatenate([c.values(name) for c in ctx.cells] + [np.array([])])
    allv = allv * ctx.gloss.scale(name)
    lo, hi = (float(allv.min()), float(allv.max())) if allv.size else (0.0, 1.0)
    if hi <= lo:
        lo, hi = lo - 0.5 * max(abs(lo) * 0.05, 1), hi + 0.5 * max(abs(hi) * 0.05, 1)
    pad = 0.08 * (hi - lo)
    return lo - pad, hi + pad


def shared_bins(ctx, name, lo, hi):
    """Bin edges over [lo, hi], the same in every panel, as wide as a typical cell needs for
    about 2 n^(1/3) bins across its own values (Rice's rule), so that a cell whose values are
    narrow next to the others' still shows its shape."""
    widths = []
    for c in ctx.cells:
        v = c.values(name) * ctx.gloss.scale(name)
        if v.size > 1 and v.max() > v.min():
            widths.append((v.max() - v.min()) / math.ceil(2 * v.size ** (1 / 3)))
    count = int(np.clip((hi - lo) / np.median(widths), 5, 60)) if widths else 5
    return np.linspace(lo, hi, count + 1)


def figure_histograms(figs, ctx, name):
    """Histogram (density, display units) of a quantity per cell over the realisations that
    ran, with the Weibull density of stats.json's fit and its mean with the interval."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    g = ctx.gloss
    scale = g.scale(name)
    fig, axes = cell_panels(ctx, sharex=True)
    lo, hi = shared_range(ctx, name)
    edges = shared_bins(ctx, name, lo, hi)
    grid = np.linspace(max(0.0, lo - (hi - lo) * 0.2), hi + (hi - lo) * 0.2, 300)
    for ax, c in zip(axes, ctx.cells):
        v = c.values(name) * scale
        q = c.q(name)
        w = q.get("weibull") or {}
        ax.set_title(f"{c.name} (n = {v.size})\nmean {scaled(q.get('mean'), scale)} "
                     f"{scaled_interval(q.get('ci'), scale)}, Weibull m = "
                     f"{num(w.get('modulus'), '.3g')}", fontsize=8)
        ax.set_xlabel(g.axis(name))
        ax.set_ylabel(f"density [1/{g.unit(name) or '-'}]")
        if v.size == 0:
            no_data(ax, f"no {g.label(name)}\n(no realisation has one)")
            continue
        ax.hist(v, bins=edges, density=True, color="C0", alpha=0.55, edgecolor="white")
        if is_number(w.get("modulus")) and is_number(w.get("scale")):
            ax.plot(grid, weibull_pdf(grid, w["modulus"], w["scale"] * scale), color="C3",
                    lw=1.6)
        if is_number(q.get("mean")):
            ax.axvline(q["mean"] * scale, color="k", lw=1, ls="--")
    legend_below(fig, [Patch(color="C0", alpha=0.55, label="realisations"),
                       Line2D([], [], color="C3", lw=1.6, label="Weibull density (stats.json)"),
                       Line2D([], [], color="k", ls="--", lw=1, label="mean")])
    fig.suptitle(f"Distribution of the {g.label(name)} per cell", fontsize=10)
    return figs.save(fig, f"histogram_{name}")


def figure_ecdf(figs, ctx, name="initiation_stress"):
    """ECDFs of a quantity (raw values, display units) of every cell on one axis."""
    import matplotlib.pyplot as plt
    g = ctx.gloss
    fig, ax = plt.subplots(figsize=(6.4, 3.8), layout="constrained")
    styles = ["-", "--", ":", "-."]
    handles = []
    for c in ctx.cells:
        v = np.sort(c.values(name)) * g.scale(name)
        if v.size == 0:
            handles.append(ax.plot([], [], " ", label=f"{c.name}: no values")[0])
            continue
        y = np.arange(1, v.size + 1) / v.size
        ls = styles[ctx.cases.index(c.case) % len(styles)]
        handles.append(ax.step(np.concatenate([[v[0]], v]), np.concatenate([[0], y]),
                               where="post", color=ctx.colour(c), ls=ls, lw=1.6,
                               label=f"{c.name} (n = {v.size})")[0])
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(g.axis(name))
    ax.set_ylabel("fraction of realisations ≤ x")
    ax.grid(alpha=0.3)
    legend_below(fig, handles, cols=2)
    fig.suptitle(f"Empirical distribution functions of the {g.label(name)}", fontsize=10)
    return figs.save(fig, f"ecdf_{name}")


def spread(n, width):
    """Deterministic horizontal offsets for n points of a strip plot (golden-ratio sequence)."""
    return ((np.arange(n) * 0.6180339887498949) % 1.0 - 0.5) * width


def strip_axes(ax, ctx, name):
    """Per cell: the box of the raw values (quartiles, whiskers to 1.5 IQR), the values as
    points, and stats.json's mean with its interval (black diamond and bar) beside them."""
    scale = ctx.gloss.scale(name)
    w = 0.5 / max(1, len(ctx.variants))
    for c in ctx.cells:
        x, v = ctx.position(c), c.values(name) * scale
        if v.size:
            ax.boxplot([v], positions=[x], widths=w, showfliers=False, patch_artist=True,
                       boxprops=dict(facecolor="none", edgecolor=ctx.colour(c)),
                       medianprops=dict(color=ctx.colour(c)), whiskerprops=dict(color="0.5"),
                       capprops=dict(color="0.5"), manage_ticks=False)
            ax.plot(x + spread(v.size, 0.7 * w), v, "o", ms=3, color=ctx.colour(c), alpha=0.6)
        q = c.q(name)
        mean, ci = q.get("mean"), q.get("ci") or [None, None]
        if is_number(mean):
            err = [[mean - ci[0]], [ci[1] - mean]] if all(map(is_number, ci)) else None
            ax.errorbar([x + 0.62 * w], [mean * scale], yerr=None if err is None else
                        np.array(err) * scale, fmt="D", color="k", ms=4, capsize=3, lw=1)
    cells_axis(ax, ctx)
    ax.set_ylabel(ctx.gloss.axis(name), fontsize=8)


def figure_strips(figs, ctx, names, stem, title):
    """Box and strip plots of quantities across cells, one panel per quantity."""
    from matplotlib.lines import Line2D
    fig, axes = panels(len(names), width=3.5, height=3.0, cols=3)
    for ax, name in zip(axes, names):
        ax.set_title(ctx.gloss.label(name), fontsize=9)
        if not any(c.values(name).size for c in ctx.cells):
            no_data(ax, "no values in any cell")
        strip_axes(ax, ctx, name)
    legend_below(fig, variant_handles(ctx) + [
        Line2D([], [], color="k", marker="D", ms=4, ls="-", lw=1,
               label=f"mean and its {ctx.pct} % interval (stats.json)")], cols=3)
    fig.suptitle(title, fontsize=10)
    return figs.save(fig, stem)


def proportion_axes(ax, ctx, name):
    """Per cell the proportion (k/n) with its Wilson interval, on the axis across cells."""
    for c in ctx.cells:
        p = c.p(name)
        x, f, ci = ctx.position(c), p.get("fraction"), p.get("ci") or [None, None]
        if not is_number(f):
            ax.text(x, 0.02, "n = 0", ha="center", fontsize=7, color="0.4")
            continue
        err = [[max(0.0, f - ci[0])], [max(0.0, ci[1] - f)]] if all(map(is_number, ci)) \
            else None
        ax.errorbar([x], [f], yerr=err, fmt="o", color=ctx.colour(c), ms=5, capsize=4, lw=1.2)
        top = ci[1] if is_number(ci[1]) else f
        ax.text(x, min(top, 1.0) + 0.03, f"{p.get('k', '?')}/{p.get('n', '?')}", ha="center",
                va="bottom", fontsize=7)
    ax.axhline(0.5, color="0.6", lw=0.8, ls=":")
    ax.set_ylim(-0.04, 1.14)
    cells_axis(ax, ctx)
    ax.set_ylabel("fraction of realisations [-]", fontsize=8)


def figure_proportions(figs, ctx, names=PROPORTIONS):
    """The proportions of realisations (stats.json's k/n and Wilson intervals) across cells."""
    fig, axes = panels(len(names), width=3.5, height=3.0, cols=3)
    for ax, name in zip(axes, names):
        ax.set_title(ctx.gloss.label(name), fontsize=9)
        proportion_axes(ax, ctx, name)
    legend_below(fig, variant_handles(ctx))
    fig.suptitle(f"Proportions of realisations with {ctx.pct} % Wilson intervals", fontsize=10)
    return figs.save(fig, "proportions")


def equator_threshold(ctx):
    t = (ctx.gloss.proportions.get("initiation_near_equator") or {}).get("at_least")
    return float(t) if is_number(t) else 45.0


def figure_initiation_angle(figs, ctx, name="initiation_angle", bin_width=10.0):
    """Per cell, the histogram of the folded initiation angle (0° the pole on the load axis,
    90° the equator) with the near-equator proportion of stats.json."""
    fig, axes = cell_panels(ctx, sharex=True, sharey=True)
    edges = np.arange(0.0, 90.0 + bin_width, bin_width)
    threshold = equator_threshold(ctx)
    for ax, c in zip(axes, ctx.cells):
        v = c.values(name)
        p = c.p("initiation_near_equator")
        near = (f"near the equator {p['k']}/{p['n']} {interval(p.get('ci'), frac)}"
                if p.get("n") else "no site on a fibre")
        ax.set_title(f"{c.name} (n = {v.size})\n{near}", fontsize=8)
        counts_axis(ax)
        if v.size:
            ax.hist(np.clip(v, 0, 90), bins=edges, color=ctx.colour(c), alpha=0.6,
                    edgecolor="white")
        else:
            no_data(ax, "no initiation site on a fibre")
        ax.axvline(threshold, color="k", ls=":", lw=1)
        ax.set_xticks([0, 15, 30, 45, 60, 75, 90],
                      ["0\npole", "15", "30", "45", "60", "75", "90\nequator"])
        ax.set_xlim(0, 90)
        ax.set_xlabel(ctx.gloss.axis(name), fontsize=8)
        ax.set_ylabel("realisations")
    fig.suptitle("Where the main crack starts on its fibre (folded polar angle; dotted: "
                 f"{num(threshold, '.3g')}°)", fontsize=10)
    return figs.save(fig, "histogram_initiation_angle")


def two_factor_axes(ax, ctx, tf, name, proportion):
    """Interaction plot: a line per variant across the cases of the grid, the mean (or the
    proportion) with its interval."""
    cases, variants = tf.get("cases") or [], tf.get("variants") or []
    scale = 1.0 if proportion else ctx.gloss.scale(name)
    for k, variant in enumerate(variants):
        xs, ys, lo, hi = [], [], [], []
        for i, case in enumerate(cases):
            c = ctx.by_name(case, variant)
            e = (c.p(name) if proportion else c.q(name)) if c else {}
            y = e.get("fraction" if proportion else "mean")
            ci = e.get("ci") or [None, None]
            if not is_number(y):
                continue
            xs.append(i + (k - (len(variants) - 1) / 2) * 0.06)
            ys.append(y * scale)
            lo.append((y - ci[0]) * scale if is_number(ci[0]) else 0.0)
            hi.append((ci[1] - y) * scale if is_number(ci[1]) else 0.0)
        ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o-", color=f"C{k % 10}", ms=5, capsize=4,
                    lw=1.4, label=variant)
    ax.set_xticks(range(len(cases)), [c.replace("_", " ") for c in cases])
    ax.set_xlim(-0.4, len(cases) - 0.6)
    ax.grid(alpha=0.3)
    if proportion:
        ax.set_ylim(-0.04, 1.04)
        ax.axhline(0.5, color="0.6", lw=0.8, ls=":")
        ax.set_ylabel("fraction of realisations [-]", fontsize=8)
    else:
        ax.set_ylabel(ctx.gloss.axis(name), fontsize=8)
    ax.set_title(ctx.gloss.label(name), fontsize=9)


def figure_two_factor(figs, ctx):
    """Arrangement × interface: the mean initiation stress, the interface-first proportion and
    the mean energy partition per arrangement, one line per interface variant."""
    from matplotlib.lines import Line2D
    tf = ctx.two_factor
    shown = [("initiation_stress", False), ("interface_first", True),
             ("energy_partition", False)]
    fig, axes = panels(len(shown), width=3.5, height=3.0, cols=3)
    for ax, (name, proportion) in zip(axes, shown):
        two_factor_axes(ax, ctx, tf, name, proportion)
    legend_below(fig, [Line2D([], [], color=f"C{k % 10}", marker="o", label=f"{v} interface")
                       for k, v in enumerate(tf.get("variants") or [])])
    fig.suptitle(f"Two factors: arrangement × interface (means and proportions with {ctx.pct} %"
                 " intervals)", fontsize=10)
    return figs.save(fig, "two_factor")


def convergence_window(n, mean, low, high, rhw):
    """The y-range of a convergence panel: the final interval widened by its width on both
    sides, and the ±rhw band; the wide intervals of the first realisations are clipped."""
    ok = np.isfinite(low) & np.isfinite(high)
    if not ok.any():
        ok = np.isfinite(mean)
        if not ok.any():
            return None
        m = mean[ok][-1]
        return m - abs(m) * 2 * rhw - 1e-12, m + abs(m) * 2 * rhw + 1e-12
    lo, hi, m = low[ok][-1], high[ok][-1], mean[ok][-1]
    width = max(hi - lo, abs(m) * rhw, 1e-12)
    return min(lo - width, m * (1 - 1.5 * rhw)), max(hi + width, m * (1 + 1.5 * rhw))


def figure_convergence(figs, ctx, name="initiation_stress", first=3):
    """Running mean of a quantity against the number of realisations from n = `first`, with its
    t-interval (/stats/.../convergence), the ±relative_half_width band around the final mean
    and the realisations stats.json says that half-width needs; y clipped around the final
    interval."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    rhw = (ctx.doc.get("study") or {}).get("relative_half_width") or 0.05
    scale = ctx.gloss.scale(name)
    fig, axes = cell_panels(ctx)
    for ax, c in zip(axes, ctx.cells):
        conv = c.convergence.get(name) or {}
        n = np.asarray(conv.get("n", []), dtype=float)
        keep = n >= first
        need = c.q(name).get("realisations_needed")
        ax.set_title(f"{c.name}: needed {need if need is not None else '—'}, have "
                     f"{int(n[-1]) if n.size else 0}", fontsize=8)
        ax.set_xlabel("realisations [-]")
        ax.set_ylabel(ctx.gloss.axis(name), fontsize=8)
        if not keep.any():
            no_data(ax, f"fewer than {first} values")
            continue
        n = n[keep]
        mean, low, high = (np.asarray(conv[k], float)[keep] * scale
                           for k in ("mean", "low", "high"))
        window = convergence_window(n, mean, low, high, rhw)
        if window is None:
            no_data(ax, "no finite running mean")
            continue
        ax.fill_between(n, low, high, color="C0", alpha=0.25)
        ax.plot(n, mean, "o-", color="C0", ms=3, lw=1.4)
        final = mean[np.isfinite(mean)][-1]
        ax.axhspan(final * (1 - rhw), final * (1 + rhw), color="C2", alpha=0.15)
        ax.set_ylim(*window)
        ax.set_xlim(first - 0.5, n[-1] + 0.5)
        ax.grid(alpha=0.3)
    legend_below(fig, [Line2D([], [], color="C0", marker="o", ms=3, label="running mean"),
                       Patch(color="C0", alpha=0.25, label=f"its {ctx.pct} % t-interval"),
                       Patch(color="C2", alpha=0.15,
                             label=f"±{num(100 * rhw, '.3g')} % of the final mean")])
    fig.suptitle(f"Convergence of the mean {ctx.gloss.label(name)} (from n = {first})",
                 fontsize=10)
    return figs.save(fig, f"convergence_{name}")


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


def figure_damage_maps(figs, ctx, records):
    """Per cell, the fraction of realisations with a failed disk in each grid cell (/stats
    damage_map); fibre outlines only where every record of the cell has the same layout."""
    from matplotlib.lines import Line2D
    fig, axes = cell_panels(ctx, width=3.3, height=3.1)
    mesh, notes = None, {}
    for ax, c in zip(axes, ctx.cells):
        ax.set_title(c.name, fontsize=9)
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
        ax.set_xlim(d["x_nodes"][0] * UM, d["x_nodes"][-1] * UM)
        ax.set_ylim(d["y_nodes"][0] * UM, d["y_nodes"][-1] * UM)
    if mesh is not None:
        fig.colorbar(mesh, ax=axes, label="fraction of realisations failed", shrink=0.9)
    if any(notes.values()):
        legend_below(fig, [Line2D([], [], color="C0", lw=1,
                                  label="fibres (the same in every record of the cell)")])
    fig.suptitle("Damage probability: where disks failed, over the realisations", fontsize=10)
    return figs.save(fig, "damage_probability_maps"), notes


def example_rows(cell, quantity="initiation_stress"):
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


def chosen_patterns(cell, records, quantity):
    """Up to two (why, row, record data): the median and the lowest of the quantity."""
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
    return chosen


def bond_segments(d, mask):
    """Segments [bond, 2, 2] (µm) of the bonds selected by mask."""
    pairs = np.asarray(d["bonds"]["pairs"])[mask]
    xy = d["xy"] * UM
    return np.stack([xy[pairs[:, 0]], xy[pairs[:, 1]]], axis=1) if len(pairs) else \
        np.zeros((0, 2, 2))


def draw_bonds(ax, d, width):
    """Broken matrix (and fibre) bonds, damaged interface bonds (0 < D < 1) and broken
    interface bonds, in the colours of `cdem run --png`; counts by kind."""
    from matplotlib.collections import LineCollection
    b = d.get("bonds")
    if b is None:
        return {}
    family, state = np.asarray(b["family"]), np.asarray(b["state"])
    damage = np.asarray(b["damage"], dtype=float)
    interface = family == BOND_INTERFACE
    kinds = {"crack": (~interface) & (state == 1),
             "damaged": interface & (state == 0) & (damage > 0),
             "debond": interface & (state == 1)}
    for kind, lw in (("crack", width), ("damaged", 0.6 * width), ("debond", width)):
        segs = bond_segments(d, kinds[kind])
        if len(segs):
            ax.add_collection(LineCollection(segs, colors=PICTURE[kind], linewidths=lw,
                                             capstyle="round", zorder=3))
    return {k: int(m.sum()) for k, m in kinds.items()}


def draw_disks(ax, d, norm):
    """Matrix disks coloured by ⟨σ_h⟩₊ (MPa), fibre disks grey, failed disks black."""
    from matplotlib.collections import EllipseCollection
    xy, diam = d["xy"] * UM, 2 * d["radius"] * UM
    failed = d["failed"]
    matrix = (d["species"] != 1) & ~failed
    fibre = (d["species"] == 1) & ~failed
    coll = EllipseCollection(diam[matrix], diam[matrix], np.zeros(matrix.sum()), units="xy",
                             offsets=xy[matrix], offset_transform=ax.transData,
                             cmap="viridis", norm=norm, linewidths=0)
    coll.set_array(d["stress"][matrix] * MPA)
    ax.add_collection(coll)
    for mask, colour in ((fibre, PICTURE["fibre_disk"]), (failed, PICTURE["failed_disk"])):
        ax.add_collection(EllipseCollection(diam[mask], diam[mask], np.zeros(mask.sum()),
                                            units="xy", offsets=xy[mask],
                                            offset_transform=ax.transData,
                                            facecolors=colour, linewidths=0))
    if len(d["inclusions"]):
        draw_circles(ax, d["inclusions"], facecolors="none",
                     edgecolors=PICTURE["fibre_outline"], linewidths=0.7)
    return coll


def pattern_legend(fig):
    from matplotlib.lines import Line2D
    h = [Line2D([], [], color=PICTURE["crack_path"], lw=1.6, label="main crack path"),
         Line2D([], [], marker="*", ms=11, color="white", mec="k", ls="none",
                label="main crack origin"),
         Line2D([], [], color=PICTURE["crack"], lw=2.5, label="broken matrix bonds"),
         Line2D([], [], color=PICTURE["debond"], lw=2.5,
                label="debonded (broken interface bonds)"),
         Line2D([], [], color=PICTURE["damaged"], lw=1.5,
                label="damaged interface bonds (0 < D < 1)"),
         Line2D([], [], marker="o", ms=7, color="k", ls="none", label="failed disks"),
         Line2D([], [], marker="o", ms=7, color=PICTURE["fibre_disk"], ls="none",
                label="fibre disks")]
    legend_below(fig, h, cols=3)


def pattern_title(ctx, cell, row, label, quantity):
    g = ctx.gloss
    v = cell.column(quantity)
    real = cell.column("realisation")
    ident = int(real[row]) if real.size > row and np.isfinite(real[row]) else row
    value = v[row] if v.size > row else math.nan
    if label == "other" or not np.isfinite(value):
        return ident, f"realisation {ident} (no {g.label(quantity)})"
    return ident, (f"realisation {ident}: {label} {g.label(quantity)},"
                   f" {num(value * g.scale(quantity))} {g.unit(quantity)}")


def figure_crack_pattern(figs, ctx, cell, records, quantity="initiation_stress"):
    """One or two realisations of the cell (the median and the lowest initiation stress):
    matrix disks coloured by ⟨σ_h⟩₊ (MPa) at the frame before initiation, fibre disks grey,
    disks failed at the final frame black, broken matrix bonds, damaged and broken interface
    bonds at the final frame, the main crack path and its origin."""
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize
    chosen = chosen_patterns(cell, records, quantity)
    fig, axes = plt.subplots(1, max(1, len(chosen)), figsize=(4.0 * max(1, len(chosen)), 4.1),
                             squeeze=False, layout="constrained")
    axes = list(axes.ravel())
    fig.suptitle(f"Crack pattern: {cell.name}", fontsize=10)
    if not chosen:
        no_data(axes[0], "no readable record of a realisation that ran")
        return figs.save(fig, f"crack_pattern_{cell.slug}"), []
    stress = np.concatenate([d["stress"][(d["species"] == 0)] for _, _, d in chosen])
    vmax = np.quantile(stress, 0.99) * MPA if stress.size else 1.0
    norm = Normalize(0, vmax if vmax > 0 else 1.0)
    shown, coll = [], None
    for ax, (label, row, d) in zip(axes, chosen):
        box = d["box"] * UM
        coll = draw_disks(ax, d, norm)
        # bonds about 0.6 of a mean disk radius wide, as in `cdem run --png`
        width = float(np.clip(0.6 * np.mean(d["radius"]) * UM * 3.2 * 72 / box[0], 0.5, 3.0))
        counts = draw_bonds(ax, d, width)
        path = cell.paths.get(row)
        if path is not None and len(path):
            ax.plot(path[:, 0] * UM, path[:, 1] * UM, color=PICTURE["crack_path"],
                    lw=max(1.0, 0.5 * width), zorder=4)
        ix, iy = cell.column("initiation_x"), cell.column("initiation_y")
        if ix.size > row and np.isfinite(ix[row]) and np.isfinite(iy[row]):
            ax.plot(ix[row] * UM, iy[row] * UM, marker="*", ms=12, color="white", mec="k",
                    ls="none", zorder=5)
        ax.set_xlim(0, box[0])
        ax.set_ylim(0, box[1])
        ax.set_aspect("equal")
        ax.set_xlabel("x [µm]")
        ax.set_ylabel("y [µm]")
        ident, title = pattern_title(ctx, cell, row, label, quantity)
        ax.set_title(title, fontsize=8)
        shown.append((ident, label, records.path(cell, row), d["frame"], counts))
    fig.colorbar(coll, ax=axes, label=SIGMA + f" at frame {chosen[0][2]['frame']} [MPa]",
                 shrink=0.85)
    pattern_legend(fig)
    return figs.save(fig, f"crack_pattern_{cell.slug}"), shown


def thin(x, y, points=400):
    if len(x) <= points:
        return np.column_stack([x, y])
    idx = np.unique(np.linspace(0, len(x) - 1, points).astype(int))
    return np.column_stack([x[idx], y[idx]])


def mean_area(cell):
    """The mean nominal area [m²] of the cell's realisations and their largest relative
    deviation from it; (None, 0) without areas."""
    a = cell.values("nominal_area")
    a = a[a > 0]
    if a.size == 0:
        return None, 0.0
    m = float(a.mean())
    return m, float(np.abs(a - m).max() / m)


def figure_envelopes(figs, ctx, max_curves=300):
    """Load (kN; the mean of the two edges' reactions) against displacement (µm) per cell:
    every realisation's curve as a thin line, the median and the 5–95 % band of /stats/.../
    envelope; a nominal-stress axis (MPa) by the cell's mean nominal area. Returns the files
    and the largest deviation of a realisation's area from its cell's mean."""
    from matplotlib.collections import LineCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    fig, axes = cell_panels(ctx, sharex=True, sharey=True)
    deviation = 0.0
    for ax, c in zip(axes, ctx.cells):
        ax.set_title(c.name, fontsize=9)
        ax.set_xlabel("displacement [µm]")
        ax.set_ylabel("load [kN]")
        curves = c.curves[:max_curves]
        if curves:
            segs = [thin(x * UM, y * KN) for x, y in curves]
            ax.add_collection(LineCollection(segs, colors="0.55", linewidths=0.5, alpha=0.6))
            ax.autoscale_view()
        e = c.envelope
        if e and len(e.get("displacement", [])):
            u = np.asarray(e["displacement"], float) * UM
            ax.fill_between(u, np.asarray(e["low"], float) * KN,
                            np.asarray(e["high"], float) * KN, color="C0", alpha=0.3)
            ax.plot(u, np.asarray(e["median"], float) * KN, color="C0", lw=2)
        if not curves and not (e and len(e.get("displacement", []))):
            no_data(ax, "no curve")
            continue
        area, dev = mean_area(c)
        deviation = max(deviation, dev)
        if area:
            sec = ax.secondary_yaxis("right", functions=(lambda y, a=area: y / KN / a * MPA,
                                                         lambda s, a=area: s / MPA * a * KN))
            sec.set_ylabel("nominal stress [MPa]", fontsize=8)
        ax.grid(alpha=0.3)
    legend_below(fig, [Line2D([], [], color="0.55", lw=0.6, label="realisations"),
                       Line2D([], [], color="C0", lw=2, label="median (stats envelope)"),
                       Patch(color="C0", alpha=0.3, label="5–95 % band")])
    fig.suptitle("Load–displacement curves (mean of the two edges' reactions) and their "
                 "envelope", fontsize=10)
    return figs.save(fig, "load_displacement_envelopes"), deviation


def figure_rose(figs, ctx, name="main_crack_orientation", bin_width=10.0):
    """Rose (polar histogram) of the main crack's orientation per cell, axial data (θ ≡ θ +
    180°, drawn at both), with the mean direction and mean resultant length of stats.json's
    circular statistics; angles counter-clockwise from the load axis (0°)."""
    import matplotlib.pyplot as plt
    cols = max(1, min(3, len(ctx.cells)))
    rows = math.ceil(len(ctx.cells) / cols)
    fig = plt.figure(figsize=(3.0 * cols, 3.1 * rows), layout="constrained")
    edges = np.radians(np.arange(0, 360 + bin_width, bin_width))
    for i, c in enumerate(ctx.cells):
        ax = fig.add_subplot(rows, cols, i + 1, projection="polar")
        v = c.values(name)
        a = ((c.entry.get("angles") or {}).get(name) or {})
        ax.set_title(f"{c.name}\nmean {num(a.get('mean_direction'), '.3g')}°, "
                     f"$\\bar{{R}}$ = {num(a.get('resultant_length'), '.2f')}, n = {v.size}",
                     fontsize=8)
        if v.size == 0:
            ax.set_yticks([])
            ax.text(0, 0, "no angle", ha="center", va="center", color="0.4")
            continue
        theta = np.radians(np.concatenate([v % 180, v % 180 + 180]))
        counts, _ = np.histogram(theta, bins=edges)
        ax.bar(edges[:-1], counts, width=np.radians(bin_width), align="edge",
               color=ctx.colour(c), alpha=0.7, edgecolor="white")
        md = a.get("mean_direction")
        if is_number(md):
            top = max(counts.max(), 1) * (a.get("resultant_length") or 1.0)
            for t in (md, md + 180):
                ax.plot([np.radians(t)] * 2, [0, top], color="k", lw=1.8)
        ax.set_yticklabels([])
        ax.tick_params(labelsize=7)
    fig.suptitle("Main crack orientation (degrees from the load axis; axial data)",
                 fontsize=10)
    return figs.save(fig, "rose_main_crack_orientation")


def figure_tortuosity(figs, ctx, name="main_crack_tortuosity"):
    """Histogram of the main crack's tortuosity per cell, with its median in the title."""
    fig, axes = cell_panels(ctx, sharex=True)
    allv = np.concatenate([c.values(name) for c in ctx.cells] + [np.array([])])
    hi = max(float(allv.max()) if allv.size else 2.0, 1.05)
    for ax, c in zip(axes, ctx.cells):
        v = c.values(name)
        med = c.q(name).get("median")
        ax.set_title(f"{c.name} (n = {v.size}), median {num(med, '.3g')}", fontsize=8)
        ax.set_xlabel(ctx.gloss.axis(name))
        ax.set_ylabel("realisations")
        counts_axis(ax)
        if v.size == 0:
            no_data(ax, "no crack")
            continue
        ax.hist(v, bins=np.linspace(1.0, hi * 1.02, 16), color=ctx.colour(c), alpha=0.6,
                edgecolor="white")
        if is_number(med):
            ax.axvline(med, color="k", ls="--", lw=1)
    fig.suptitle("Tortuosity of the main crack per cell (1: straight; dashed: median)",
                 fontsize=10)
    return figs.save(fig, "histogram_main_crack_tortuosity")


# ---------------------------------------------------------------- numbers cited in the text


class Cite:
    """Writes a number of stats.json into the page as <span class="num"> with the JSON pointer
    it comes from, the scale and the format it is shown with: the text is
    format(value × scale, format), '—' for null. Every name cited is remembered for the
    glossary."""

    def __init__(self, doc, alpha):
        self.doc, self.alpha = doc, alpha

    def value(self, parts):
        v = self.doc
        for p in parts:
            if isinstance(v, list) and isinstance(p, int) and 0 <= p < len(v):
                v = v[p]
            elif isinstance(v, dict) and p in v:
                v = v[p]
            else:
                return None
        return v

    def __call__(self, parts, scale=1.0, fmt=None):
        v = self.value(parts)
        where = esc(pointer(*parts))
        if not is_number(v):
            return f'<span class="num" data-json="{where}">—</span>'
        x = v * scale if scale != 1.0 else v
        fmt = fmt or ("d" if isinstance(x, int) else shown_format(x))
        scaled = f' data-scale="{scale!r}"' if scale != 1.0 else ""
        return (f'<span class="num" data-json="{where}"{scaled} data-format="{fmt}">'
                f"{esc(format(x, fmt))}</span>")

    def flag(self, parts, yes, no):
        """A boolean of stats.json as one of two texts (<span class="flag" data-json>)."""
        v = self.value(parts)
        text = "—" if not isinstance(v, bool) else (yes if v else no)
        return (f'<span class="flag" data-json="{esc(pointer(*parts))}" data-true="{esc(yes)}"'
                f' data-false="{esc(no)}">{esc(text)}</span>')

    def p(self, parts):
        """A p-value, with the digits that keep it on its side of the significance level."""
        v = self.value(parts)
        return self(parts, fmt=p_format(v, self.alpha) if is_number(v) else None)


def value_format(ctx, name, x):
    """The format of a quantity's value in sentences: fractions with two decimals (two
    significant digits below 0.1: 0.068, 0.0012), else one decimal from 100 up and three
    significant digits below, as fixed decimals (an interval written with its mean's format
    keeps its trailing zeros: [1.38, 2.00])."""
    if (ctx.gloss.quantities.get(name) or {}).get("unit") == "1":
        if is_number(x) and 0 < abs(x) < 0.1:
            return f".{min(6, 1 - math.floor(math.log10(abs(x))))}f"
        return ".2f"
    if not is_number(x) or x == 0:
        return ".2f"
    if abs(x) >= 100:
        return ".1f"
    return f".{min(6, max(0, 2 - math.floor(math.log10(abs(x)))))}f"


def term(ctx, name, text=None):
    """A link to the glossary's entry of a quantity or proportion."""
    ctx.show([name])
    return f'<a class="term" href="#glossary-{esc(name)}">{esc(text or ctx.gloss.label(name))}</a>'


def pretty(name):
    return name.replace("_", " ")


def cell_title(ctx, cell):
    """'dense array, weak interface'; the arrangement alone in a study without variants."""
    if len(ctx.variants) == 1 and cell.variant == "default":
        return pretty(cell.case)
    return f"{pretty(cell.case)}, {cell.variant} interface"


def mean_text(ctx, cell, name):
    """'X unit [lo, hi]' of a quantity's mean and interval ('(n = k)' after it when fewer
    realisations than the cell's have a value), or None when none has one."""
    q = cell.q(name)
    if not q or not q.get("n"):
        return None
    s, u = ctx.gloss.scale(name), ctx.gloss.unit(name)
    base = ("cases", cell.index, "quantities", name)
    fmt = value_format(ctx, name, q["mean"] * s if is_number(q.get("mean")) else None)
    cite = ctx.cite
    unit = "" if not u else ("°" if u == "°" else " " + esc(u))
    n = f" (n = {cite(base + ('n',))})" if q.get("n") != cell.entry.get("n") else ""
    if not all(map(is_number, q.get("ci") or [None, None])):
        return (f"{cite(base + ('mean',), s, fmt)}{unit} (n = {cite(base + ('n',))}: no "
                "interval below 3 values)")
    return (f"{cite(base + ('mean',), s, fmt)}{unit} [{cite(base + ('ci', 0), s, fmt)}, "
            f"{cite(base + ('ci', 1), s, fmt)}]{n}")


def proportion_text(ctx, cell, name):
    """'k/n (f [lo, hi])' of a proportion with its Wilson interval, or None when n = 0."""
    p = cell.p(name)
    if not p or not p.get("n"):
        return None
    base = ("cases", cell.index, "proportions", name)
    cite = ctx.cite
    return (f"{cite(base + ('k',))}/{cite(base + ('n',))} ({cite(base + ('fraction',), fmt='.2f')}"
            f" [{cite(base + ('ci', 0), fmt='.2f')}, {cite(base + ('ci', 1), fmt='.2f')}])")


def majority(p):
    """'most' when the proportion's interval lies above one half, 'few' below, else None."""
    lo, hi = (p.get("ci") or [None, None])[:2]
    if is_number(lo) and lo > 0.5:
        return "most"
    if is_number(hi) and hi < 0.5:
        return "few"
    return None


def first_mechanism_verdict(p):
    return {"most": "debonding is the first mechanism in most realisations",
            "few": "matrix failure is the first mechanism in most realisations",
            None: "neither comes first in a clear majority"}[majority(p)]


def mechanism_sentences(ctx, cell):
    """Initiation, the first mechanism and what dissipates most."""
    out = []
    init = mean_text(ctx, cell, "initiation_stress")
    out.append(f"{term(ctx, 'initiation_stress', 'Initiation')} at {init} (nominal stress)."
               if init else f"No realisation has a {term(ctx, 'initiation_stress')}.")
    first = proportion_text(ctx, cell, "interface_first")
    if first:
        out.append(f"{term(ctx, 'interface_first', 'Interface damage first')} in {first}: "
                   f"{first_mechanism_verdict(cell.p('interface_first'))}.")
    part = mean_text(ctx, cell, "energy_partition")
    most = proportion_text(ctx, cell, "debonding_dissipates_most")
    if part:
        most = f"; {term(ctx, 'debonding_dissipates_most')} in {most}" if most else ""
        out.append(f"The interfaces take {part} of the work of fracture "
                   f"({term(ctx, 'energy_partition', 'energy partition')}){most}.")
    return out


def path_sentences(ctx, cell):
    """The debonded fraction, the main crack along the interfaces and where it starts."""
    out = []
    end = mean_text(ctx, cell, "debonded_fraction_at_end")
    if end:
        out.append(f"At the end {end} of the interface bonds are broken "
                   f"({term(ctx, 'debonded_fraction_at_end', 'debonded fraction')}).")
    along = mean_text(ctx, cell, "main_crack_interface_fraction")
    linked = mean_text(ctx, cell, "main_crack_fibres")
    parts = ([f"{along} of its length "
              f"{term(ctx, 'main_crack_interface_fraction', 'along interfaces')}"] if along
             else []) + \
        ([f"{term(ctx, 'main_crack_fibres', 'links')} {linked} fibres"] if linked else [])
    if parts:
        out.append("The main crack runs " + " and ".join(parts) + ".")
    near = proportion_text(ctx, cell, "initiation_near_equator")
    angle = mean_text(ctx, cell, "initiation_angle")
    if near:
        angle = (f"; mean {term(ctx, 'initiation_angle', 'initiation angle')} {angle}"
                 if angle else "")
        out.append(f"It {term(ctx, 'initiation_near_equator', 'starts near the equator')} "
                   f"(≥ {num(equator_threshold(ctx), '.3g')}°) in {near}{angle}.")
    return out


def cell_summary(ctx, cell):
    """The sentences of one cell: initiation, first mechanism, dissipation, crack path."""
    return " ".join(mechanism_sentences(ctx, cell) + path_sentences(ctx, cell))


def in_short(ctx):
    """The first lines of the summary: where each mechanism comes first, and dissipates most."""
    groups = {"most": [], "few": [], None: []}
    dissipation = {"most": [], "few": [], None: []}
    for c in ctx.cells:
        if c.p("interface_first").get("n"):
            groups[majority(c.p("interface_first"))].append(cell_title(ctx, c))
        if c.p("debonding_dissipates_most").get("n"):
            dissipation[majority(c.p("debonding_dissipates_most"))].append(cell_title(ctx, c))
    names = lambda xs: ", ".join(f"<b>{esc(x)}</b>" for x in xs) or "none"  # noqa: E731
    items = [f"Interface damage first in most realisations: {names(groups['most'])}; matrix "
             f"failure first in most: {names(groups['few'])}; no clear majority: "
             f"{names(groups[None])} (by the Wilson interval of the "
             f"{term(ctx, 'interface_first', 'interface-first')} proportion against one half).",
             f"Debonding dissipates most of the work of fracture in most realisations: "
             f"{names(dissipation['most'])}; the matrix in most: {names(dissipation['few'])};"
             f" no clear majority: {names(dissipation[None])} (the "
             f"{term(ctx, 'debonding_dissipates_most')} proportion)."]
    return items


# ---------------------------------------------------------------- comparisons in sentences


def side_names(comp):
    """How a pair's two sides differ: the arrangements (one interface) or the interfaces; and
    what they share ('' for the only variant of a study without variants)."""
    a, b = comp["a"], comp["b"]
    if a["variant"] == b["variant"]:
        within = "" if a["variant"] == "default" else f"{a['variant']} interface"
        return pretty(a["case"]), pretty(b["case"]), within
    return f"{a['variant']}", f"{b['variant']}", pretty(a["case"])


def verdict(ctx, p, direction, a_name, more="higher", less="lower"):
    if not is_number(p):
        return "not tested (too few values)"
    if p >= ctx.alpha:
        return "no significant difference"
    return f"{more if direction > 0 else less} for {esc(a_name)}"


def quantity_difference(ctx, i, comp):
    """A compared quantity of two cells: the means, the verdict and its test and effect size."""
    name, cite = comp["quantity"], ctx.cite
    s, u = ctx.gloss.scale(name), ctx.gloss.unit(name)
    base = ("comparisons", i)
    x = comp.get("mean_a")
    fmt = value_format(ctx, name, x * s if is_number(x) else None)
    means = (f"{cite(base + ('mean_a',), s, fmt)} vs {cite(base + ('mean_b',), s, fmt)}"
             f"{' ' + esc(u) if u else ''}")
    wx, mw = comp.get("wilcoxon") or {}, comp.get("mann_whitney") or {}
    a_name = side_names(comp)[0]
    mean_difference = (comp.get("mean_a") or 0) - (comp.get("mean_b") or 0)
    if is_number(wx.get("p")):
        d = wx.get("median_difference")
        direction = d if is_number(d) and d != 0 else mean_difference
        r = cite(base + ("wilcoxon", "matched_rank_biserial"), fmt=".2f")
        test = (f"paired Wilcoxon p = {cite.p(base + ('wilcoxon', 'p'))}, matched "
                f"rank-biserial r = {r}")
        p = wx["p"]
    elif is_number(mw.get("p")):
        direction = mean_difference
        test = (f"Mann–Whitney p = {cite.p(base + ('mann_whitney', 'p'))}, "
                f"Cohen's d = {cite(base + ('cohen_d',), fmt='.2f')}")
        p = mw["p"]
    else:
        return f"{term(ctx, name)} {means}: not tested (too few values)"
    return f"{term(ctx, name)} {means}: {verdict(ctx, p, direction, a_name)} ({test})"


def proportion_difference(ctx, i, comp):
    """A proportion of two cells: k/n of each, the verdict, Fisher's or McNemar's p."""
    name, cite = comp["proportion"], ctx.cite
    base = ("proportion_comparisons", i)
    counts = (f"{cite(base + ('k_a',))}/{cite(base + ('n_a',))} vs "
              f"{cite(base + ('k_b',))}/{cite(base + ('n_b',))}")
    paired = comp.get("paired") or {}
    if is_number(paired.get("mcnemar_p")):
        p = paired["mcnemar_p"]
        test = (f"McNemar p = {cite.p(base + ('paired', 'mcnemar_p'))}, "
                f"{cite(base + ('paired', 'only_a'))} vs {cite(base + ('paired', 'only_b'))}"
                " discordant pairs")
    else:
        p = (comp.get("fisher") or {}).get("p")
        test = (f"Fisher p = {cite.p(base + ('fisher', 'p'))}"
                f", difference {cite(base + ('difference',), fmt='+.2f')}")
    d = comp.get("difference")
    v = verdict(ctx, p, d if is_number(d) else 0, side_names(comp)[0], "more often",
                "less often")
    return f"{term(ctx, name)} {counts}: {v} ({test})"


def comparison_pairs(doc):
    """Per pair of cells compared (in stats.json's order): the indices of its comparisons of
    the summary's quantities and proportions."""
    pairs = {}
    for key, kind in (("comparisons", "quantity"), ("proportion_comparisons", "proportion")):
        for i, comp in enumerate(doc.get(key) or []):
            if comp.get(kind) not in SUMMARY_COMPARED:
                continue
            a, b = comp.get("a") or {}, comp.get("b") or {}
            k = (a.get("case"), a.get("variant"), b.get("case"), b.get("variant"))
            pairs.setdefault(k, {})[comp[kind]] = (key, i, comp)
    return pairs


def pair_sentence(ctx, found):
    a_name, b_name, within = side_names(next(iter(found.values()))[2])
    parts = []
    for name in SUMMARY_COMPARED:
        if name in found:
            key, i, comp = found[name]
            parts.append(quantity_difference(ctx, i, comp) if key == "comparisons"
                         else proportion_difference(ctx, i, comp))
    within = f" ({esc(within)})" if within else ""
    return f"<b>{esc(a_name)} vs {esc(b_name)}</b>{within}: " + "; ".join(parts) + "."


def differences(ctx):
    """The list items of the comparisons: arrangements first (one interface), then
    interfaces (one arrangement)."""
    pairs = comparison_pairs(ctx.doc)
    arrangements = [f for k, f in pairs.items() if k[1] == k[3]]
    interfaces = [f for k, f in pairs.items() if k[0] == k[2]]
    return ([pair_sentence(ctx, f) for f in arrangements],
            [pair_sentence(ctx, f) for f in interfaces])


def switch_items(ctx, tf):
    """Per pair of variants: does it switch the first mechanism in every arrangement, and in
    which."""
    cite, items = ctx.cite, []
    mechanism = tf.get("mechanism") or []
    for j, e in enumerate(tf.get("switches_in_every_case") or []):
        va, vb = e.get("variant_a"), e.get("variant_b")
        per_case = []
        for i, m in enumerate(mechanism):
            if m.get("variant_a") != va or m.get("variant_b") != vb:
                continue
            base = ("two_factor", "mechanism", i)
            per_case.append(
                f"{esc(pretty(m.get('case', '?')))}: interface first "
                f"{cite(base + ('interface_first_a',), fmt='.2f')} → "
                f"{cite(base + ('interface_first_b',), fmt='.2f')}, "
                f"{'McNemar' if m.get('test') == 'mcnemar' else 'Fisher'} p = "
                f"{cite.p(base + ('p',))}: "
                + cite.flag(base + ("switches",), "switches", "does not switch"))
        verb = cite.flag(("two_factor", "switches_in_every_case", j, "holds"), "switches",
                         "does not switch")
        items.append(f"<b>{esc(va)} → {esc(vb)} interface {verb} the first mechanism in every "
                     "arrangement</b>: " + "; ".join(per_case) + ".")
    return items


def median_differences(ctx, base, it):
    """'case x unit, ...': an interaction's median paired difference per arrangement."""
    name = it.get("quantity")
    s, u = ctx.gloss.scale(name), ctx.gloss.unit(name)
    out = []
    for k, c in enumerate(it.get("cases") or []):
        d = c.get("median_difference")
        fmt = value_format(ctx, name, d * s if is_number(d) else None)
        out.append(f"{esc(pretty(c.get('case', '?')))} "
                   f"{ctx.cite(base + ('cases', k, 'median_difference'), s, fmt)}"
                   f"{' ' + esc(u) if u else ''}")
    return ", ".join(out)


def interaction_items(ctx, tf):
    """The significant interactions (Kruskal–Wallis across arrangements of the paired
    differences), and the summary quantities without one."""
    cite = ctx.cite
    inter = tf.get("interactions") or []
    if not inter:
        return ["No interaction test: the variants did not run on the same packings, so there "
                "are no per-realisation differences to compare across arrangements."]
    significant, others = [], []
    names = {it.get("quantity") for it in inter}
    for i, it in enumerate(inter):
        p = (it.get("kruskal") or {}).get("p")
        name = it.get("quantity")
        if name.endswith("_load") and name[:-len("_load")] + "_stress" in names:
            continue  # the load is the stress times the nominal area: said once, as a stress
        base = ("two_factor", "interactions", i)
        ptext = cite.p(base + ("kruskal", "p"))
        if is_number(p) and p < ctx.alpha:
            medians = median_differences(ctx, base, it)
            significant.append(
                f"{term(ctx, name)} (Kruskal–Wallis p = {ptext}, H = "
                f"{cite(base + ('kruskal', 'H'), fmt='.3g')}; median {esc(it.get('variant_a'))}"
                f" − {esc(it.get('variant_b'))} per arrangement: {medians})")
        elif name in SUMMARY_COMPARED:
            others.append(f"{term(ctx, name)} (p = {ptext})")
    out = []
    if significant:
        out.append("The interface's effect differs significantly between the arrangements "
                   f"(p &lt; {num(ctx.alpha, '.3g')}) for: " + "; ".join(significant) + ".")
    else:
        out.append(f"No interaction is significant at p &lt; {num(ctx.alpha, '.3g')}: the "
                   "interface's effect is alike across arrangements for every compared "
                   "quantity.")
    if others:
        out.append("No significant interaction for " + ", ".join(others) + ".")
    return out


def summary_section(ctx):
    """The answers first: per cell, the comparisons, the two-factor verdict."""
    h = ['<section id="summary"><h2>Summary: what the study finds</h2>']
    h.append(f"<p>Values are means over the realisations that ran, in brackets their {ctx.pct} %"
             f" bootstrap interval; proportions are k/n realisations with the fraction and its "
             f"{ctx.pct} % Wilson interval. A difference is called significant when its test's "
             f"p is below {num(ctx.alpha, '.3g')} (one minus the level of cdem stats); the "
             "effect size stands beside it. Every number is stats.json's; the linked terms are "
             'defined in the <a href="#glossary">glossary</a>.</p>')
    h.append("<ul>" + "".join(f"<li>{x}</li>" for x in in_short(ctx)) + "</ul>")
    h.append("<h3>Per arrangement and interface</h3><ul>")
    for c in ctx.cells:
        h.append(f'<li data-cell="{esc(c.name)}"><b>{esc(cell_title(ctx, c))}</b> '
                 f"({esc(c.entry.get('n', 0))} of "
                 f"{esc(c.entry.get('realisations', 0))} realisations ran). "
                 f"{cell_summary(ctx, c)}</li>")
    h.append("</ul>")
    arrangements, interfaces = differences(ctx)
    for title, items in (("Between arrangements (one interface)", arrangements),
                         ("Between interfaces (one arrangement)", interfaces)):
        if items:
            h.append(f"<h3>{title}</h3><ul>" + "".join(f"<li>{x}</li>" for x in items)
                     + "</ul>")
    if not arrangements and not interfaces:
        h.append("<p>No comparison: the study has a single cell, or no two cells share an "
                 "interface variant or an arrangement.</p>")
    tf = ctx.two_factor
    if tf:
        h.append("<h3>Two factors: arrangement × interface</h3>")
        h.append("<p>A pair of interface variants switches the first mechanism in an "
                 "arrangement when the majority first mechanism differs between them and the "
                 "test of the interface-first proportions (McNemar's on paired realisations, "
                 f"else Fisher's) gives p &lt; {num(ctx.alpha, '.3g')}.</p><ul>"
                 + "".join(f"<li>{x}</li>" for x in switch_items(ctx, tf)
                           + interaction_items(ctx, tf)) + "</ul>")
    h.append("</section>")
    return "\n".join(h)


# ---------------------------------------------------------------- glossary

ALWAYS_DEFINED = ("initiation_stress", "nominal_area", "main_crack_length", "energy_partition",
                  "interface_first")
METHODS = (
    ("CI of a mean", "BCa bootstrap interval at the study's level (— when n < 3)."),
    ("CI of a median", "Percentile bootstrap interval."),
    ("Wilson interval", "The score interval of a proportion k/n; stays inside [0, 1] and is "
     "honest for small n and for k = 0 or k = n."),
    ("Weibull fit", "Two-parameter maximum likelihood (modulus m, scale λ) with profile "
     "intervals; KS and Anderson–Darling p-values by parametric bootstrap."),
    ("Mann–Whitney U", "Rank test of two cells' values (exact p for small samples); effect "
     "sizes: Cohen's d (difference of the means over the pooled standard deviation) and the "
     "common-language P(a > b)."),
    ("Wilcoxon signed-rank", "The paired test of two interface variants run on the same "
     "packings, realisation by realisation; effect size: the matched-pairs rank-biserial r."),
    ("Fisher / McNemar", "Exact tests of two proportions; McNemar's on paired realisations "
     "(only the discordant pairs count)."),
    ("Kruskal–Wallis", "Rank test across arrangements of the per-realisation differences "
     "between two interface variants: an interaction of arrangement and interface."),
    ("Realisations needed", "For a ±relative_half_width interval of the mean (± "
     "proportion_half_width for a proportion) at the values observed."),
)


def glossary_section(ctx):
    """Every quantity and proportion the page shows (ctx.shown), with stats.json's label,
    unit and definition; the statistical methods after."""
    g = ctx.gloss
    names = list(dict.fromkeys(list(ALWAYS_DEFINED) + list(ctx.shown)))
    ordered = [n for n in g.quantities if n in names] + \
        [n for n in g.proportions if n in names] + [n for n in names if not g.known(n)]
    h = ['<section id="glossary"><h2>Glossary</h2>',
         f"<p>{thickness_text(ctx)} Definitions from stats.json's glossary "
         "(<code>studies/quantities.cpp</code>); each entry gives the column of the "
         "realisations table (or the proportion's name) and the unit shown.</p><dl>"]
    for n in ordered:
        unit = g.unit(n) if n in g.quantities else ""
        kind = ' <span class="note">(proportion)</span>' if n in g.proportions else ""
        h.append(f'<dt id="glossary-{esc(n)}" data-term="{esc(n)}">{esc(g.label(n))}'
                 f"{' [' + esc(unit) + ']' if unit else ''} <code>{esc(n)}</code>{kind}</dt>"
                 f"<dd>{esc(g.definition(n) or 'No definition in stats.json.')}</dd>")
    h.append("</dl><h3>Methods</h3><dl>")
    h += [f"<dt>{esc(t)}</dt><dd>{esc(d)}</dd>" for t, d in METHODS]
    h.append("</dl></section>")
    return "\n".join(h)


def thickness_text(ctx):
    """The specimen's thickness, from each cell's resolved config (specimen.thickness)."""
    values = {c.thickness for c in ctx.cells}
    if len(values) == 1 and None not in values:
        t = values.pop()
        return (f"The specimens are two-dimensional: every load, energy and nominal area is per "
                f"the thickness <code>specimen.thickness</code> = {num(t, '.6g')} m (each "
                "cell's resolved config in study.h5), and a nominal stress is the load over the"
                " nominal area (the loaded section times that thickness).")
    listed = ", ".join(f"{esc(c.name)} {num(c.thickness, '.6g') if c.thickness else '?'} m"
                       for c in ctx.cells)
    return ("The specimens are two-dimensional: every load, energy and nominal area is per the "
            f"thickness <code>specimen.thickness</code> of its cell's config ({listed}); a "
            "nominal stress is the load over the nominal area.")


# ---------------------------------------------------------------- HTML parts

CSS = """
body{font-family:Helvetica,Arial,sans-serif;max-width:1250px;margin:1em auto;padding:0 1em;
color:#222;line-height:1.45}
h1{font-size:1.5em;border-bottom:2px solid #446;padding-bottom:.2em}
h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccd}
h3{font-size:1.05em}
.scroll{overflow-x:auto;max-width:100%;margin:.6em 0 1.2em}
table{border-collapse:collapse;font-size:.82em}
th,td{border:1px solid #ccd;padding:.2em .45em;text-align:right;vertical-align:top;
white-space:nowrap}
th{background:#eef;text-align:center}
td.l,th.l{text-align:left}
tr:nth-child(even) td{background:#f8f8fc}
figure{margin:1.2em 0}
figure img{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-size:.88em;color:#444;max-width:60em}
pre{background:#f6f6f6;border:1px solid #ddd;padding:.6em;overflow:auto;font-size:.78em;
max-height:40em}
.warn{background:#fff4e0;border-left:4px solid #e90;padding:.4em .8em}
.note{color:#555;font-size:.9em}
nav{display:flex;flex-wrap:wrap;gap:.2em 1em}
#summary li{margin-bottom:.45em}
a.term{color:inherit;text-decoration:underline dotted}
dt{font-weight:bold;margin-top:.5em}
dd{margin-left:1.5em}
details summary{cursor:pointer;font-weight:bold;margin:.6em 0}
"""


def table(ctx, header, rows, left=1, quantities=()):
    """An HTML table in a box that scrolls sideways; the first `left` columns left-aligned;
    every cell escaped; `quantities` named for the glossary."""
    ctx.show(quantities)
    attr = f' data-quantities="{esc(" ".join(quantities))}"' if quantities else ""
    out = [f'<div class="scroll"><table{attr}><tr>']
    out += [f'<th class="l">{esc(h)}</th>' if i < left else f"<th>{esc(h)}</th>"
            for i, h in enumerate(header)]
    out.append("</tr>")
    for r in rows:
        out.append("<tr>" + "".join(f'<td class="l">{esc(x)}</td>' if i < left
                                    else f"<td>{esc(x)}</td>" for i, x in enumerate(r))
                   + "</tr>")
    out.append("</table></div>")
    return "\n".join(out)


def definitions(ctx, names):
    """The short definitions of quantities beside a figure or table."""
    return " ".join(f"<i>{esc(ctx.gloss.label(n))}</i>: {esc(ctx.gloss.definition(n))}"
                    for n in names if ctx.gloss.definition(n))


def figure_html(ctx, kind, files, title, caption, quantities=()):
    """A figure with its caption (HTML) and the definitions of the quantities it shows."""
    ctx.show(quantities)
    png = files[0]
    links = " ".join(f'<a href="{esc(f)}">{esc(os.path.splitext(f)[1][1:].upper())}</a>'
                     for f in files)
    attr = f' data-quantities="{esc(" ".join(quantities))}"' if quantities else ""
    defs = definitions(ctx, quantities)
    return (f'<figure class="cdem-figure" data-kind="{esc(kind)}"{attr}>'
            f'<img src="{esc(png)}" alt="{esc(title)}">'
            f"<figcaption><b>{esc(title)}.</b> {caption}"
            + (f" {defs}" if defs else "")
            + f' <span class="note">({links})</span></figcaption></figure>')


# ---------------------------------------------------------------- sections


def competition_section(ctx, fig):
    g = ctx.gloss
    h = ['<section id="competition"><h2>Debonding against matrix failure</h2>']
    h.append(figure_html(
        ctx, "proportions", fig["proportions"], "Proportions of realisations",
        f"Per cell (arrangement on the axis, interface variant by colour) the fraction of "
        f"realisations with the event, its {ctx.pct} % Wilson interval and the count k/n; the "
        "dotted line is one half.", PROPORTIONS))
    h.append(figure_html(
        ctx, "competition", fig["competition"], "Energy partition and debonded fractions",
        "Per cell the realisations' values (points), their quartiles (box; whiskers to 1.5 "
        f"times the interquartile range) and stats.json's mean with its {ctx.pct} % interval "
        "(black).", COMPETITION))
    h.append(figure_html(
        ctx, "crack_path_fibres", fig["crack_path_fibres"], "The main crack and the fibres",
        "How much of the main crack runs along interfaces, how many fibres it links and how "
        "many fibres debonded; drawn as the figure above.", CRACK_AND_FIBRES))
    h.append(figure_html(
        ctx, "initiation_angle", fig["initiation_angle"],
        "Where the main crack starts on its fibre",
        f"Histogram of the {esc(g.label('initiation_angle'))} per cell, in 10° bins: 0° at the "
        "pole on the load axis, where a stiff fibre's radial interface stress peaks, 90° at "
        "the equator, where the matrix hoop stress peaks; the title gives the near-equator "
        f"count with its Wilson interval.", ("initiation_angle", "initiation_near_equator")))
    if "two_factor" in fig:
        h.append(figure_html(
            ctx, "two_factor", fig["two_factor"], "Arrangement × interface",
            "An interaction plot: the arrangements along x, a line per interface variant; "
            "parallel lines mean the interface acts alike in every arrangement. The "
            "Kruskal–Wallis tests of the interactions are in the summary and the tables.",
            ("initiation_stress", "interface_first", "energy_partition")))
    h.append("</section>")
    return "\n".join(h)


def strengths_section(ctx, fig):
    h = ['<section id="strengths"><h2>Distributions of the stresses</h2>']
    for name in STRESSES:
        h.append(figure_html(
            ctx, "histogram", fig[f"histogram_{name}"],
            f"Histogram of the {esc(ctx.gloss.label(name))}",
            "One panel per cell: the realisations' values (bars, density; the same bins in "
            "every panel), the Weibull density of the fit in stats.json (red) and the mean "
            "(dashed); the title gives the mean with its interval and the Weibull modulus m "
            "(a high m: a stress that varies little between packings).", (name,)))
    h.append(figure_html(
        ctx, "ecdf", fig["ecdf"], "ECDFs of the crack initiation stress",
        "The fraction of realisations of each cell whose crack initiated at or below a stress "
        "(colour: interface variant, line style: arrangement); a curve to the right is a "
        "stronger cell. The tests between cells (Mann–Whitney, two-sample Kolmogorov–Smirnov) "
        'are in the summary and the <a href="#tables">comparison table</a>.',
        ("initiation_stress",)))
    h.append("</section>")
    return "\n".join(h)


def patterns_section(ctx, fig, info):
    h = ['<section id="patterns"><h2>Example crack patterns</h2>']
    for c in ctx.cells:
        shown = info["patterns"].get(c.name) or []
        which = "; ".join(
            f"realisation {i} ({'no' if lab == 'other' else lab} initiation stress, "
            f"{esc(os.path.relpath(p, info['folder']))}, stress at frame {esc(fr)}; "
            f"{k.get('crack', 0)} broken matrix, {k.get('debond', 0)} broken and "
            f"{k.get('damaged', 0)} damaged interface bonds)"
            for i, lab, p, fr, k in shown) or "no readable record"
        h.append(figure_html(
            ctx, "crack_pattern", fig[f"pattern_{c.slug}"], f"Crack pattern, {esc(c.name)}",
            "Matrix disks coloured by the positive part of their hydrostatic stress ⟨σ_h⟩₊ "
            "before initiation, fibre disks grey with their outline; at the final frame, failed"
            " disks black, broken matrix bonds red, debonded (broken) interface bonds magenta"
            " and damaged interface bonds (softening, 0 &lt; D &lt; 1) pale pink — the colours "
            "of <code>cdem run --png</code>; the main crack path orange and its origin a "
            f"star. Shown: {which}.", ("initiation_stress",)))
    h.append("</section>")
    return "\n".join(h)


def maps_section(ctx, fig, info):
    shared = [n for n, v in info["fibres_shared"].items() if v]
    return ('<section id="maps"><h2>Damage probability maps</h2>'
            + figure_html(ctx, "damage_map", fig["damage_map"], "Damage probability per cell",
                          "Each grid cell's colour is the fraction of the realisations with at "
                          "least one failed disk in it (pale for none, black for all): where "
                          "cracks run whatever the packing. Fibres are outlined only for cells "
                          "whose records all have the same layout ("
                          + esc(", ".join(shared) if shared else "none here") + "); other "
                          "layouts vary between realisations.") + "</section>")


def curves_section(ctx, fig, info):
    return ('<section id="curves"><h2>Load–displacement curves</h2>'
            + figure_html(ctx, "envelope", fig["envelope"], "Load–displacement envelopes",
                          "Each grey line is one realisation's load — the mean of the loaded "
                          "edge's and the supports' reactions, which differ in an explicit run "
                          "by the specimen's inertia — against the imposed displacement; the "
                          "blue line is cdem stats' median at each displacement and the band "
                          "holds 90 % of the realisations (5–95 %). Curves end where their run "
                          "stopped. Right axis: the nominal stress, the load over the mean "
                          "nominal area of the cell's realisations (each realisation's own area"
                          f" is within {num(100 * info['area_deviation'], '.2g')} % of it).",
                          ("nominal_area",)) + "</section>")


def paths_section(ctx, fig):
    h = ['<section id="paths"><h2>Crack paths</h2>']
    h.append(figure_html(
        ctx, "rose", fig["rose"], "Rose of the main crack orientation",
        "The main crack's mean orientation, counter-clockwise from the load axis, as a polar "
        "histogram; orientations are axial (θ and θ + 180° are the same line), so each is drawn"
        " twice. The black line is the mean direction, its length R̄ (near 1: the cracks share"
        " a direction, near 0: they scatter); 90° is a crack across the load (mode I).",
        ("main_crack_orientation",)))
    h.append(figure_html(
        ctx, "tortuosity", fig["tortuosity"], "Tortuosity of the main crack",
        "Histogram per cell of the main crack's path length over its end-to-end distance.",
        ("main_crack_tortuosity",)))
    rows = []
    for c in ctx.cells:
        a = (c.entry.get("angles") or {}).get("main_crack_orientation") or {}
        rows.append([c.case, c.variant, a.get("n", "—"), num(a.get("mean_direction"), ".4g"),
                     num(a.get("resultant_length"), ".3f"), num(a.get("circular_std"), ".3g"),
                     pval(a.get("rayleigh_p"), ctx.alpha)])
    h.append("<p>Circular statistics of the main crack orientation (axial, period 180°): mean"
             " direction, mean resultant length R̄, circular standard deviation and the "
             "Rayleigh test of uniformity.</p>")
    h.append(table(ctx, ["case", "variant", "n", "mean direction [°]", "R̄",
                         "circular std [°]", "Rayleigh p"], rows, left=2,
                   quantities=("main_crack_orientation",)))
    h.append("</section>")
    return "\n".join(h)


def convergence_section(ctx, fig):
    rhw = num(100 * ((ctx.doc.get("study") or {}).get("relative_half_width") or 0.05), ".3g")
    return ('<section id="convergence"><h2>Convergence with the number of realisations</h2>'
            + figure_html(ctx, "convergence", fig["convergence"],
                          "Running mean of the crack initiation stress",
                          "The mean of the first k realisations (in the table's order) against"
                          " k from k = 3, with its t-interval (shaded), and the band of "
                          f"±{rhw} % around the final mean (green). The y-range is the final "
                          "interval widened by its width on both sides, so the wide intervals "
                          "of the first realisations are clipped. The title gives the "
                          f"realisations cdem stats estimates a ±{rhw} % interval needs.",
                          ("initiation_stress",)) + "</section>")


# ---------------------------------------------------------------- tables


def scaled(x, s, fmt=None):
    return num(x * s, fmt) if is_number(x) else "—"


def scaled_interval(pair, s):
    pair = pair or [None, None]
    return interval([x * s if is_number(x) else None for x in pair])


def tabled(ctx):
    """The quantities of TABLED some cell has, then the other ones of stats.json but the
    signed angles (their statistics are circular: the crack paths' table)."""
    present = [n for n in TABLED if any(c.q(n) for c in ctx.cells)]
    others = dict.fromkeys(n for c in ctx.cells for n in c.entry.get("quantities") or {})
    return present + [n for n in others if n not in present and n not in CIRCULAR and
                      not (ctx.gloss.quantities.get(n) or {}).get("bookkeeping")]


def means_table(ctx):
    """Means with their intervals: a row per quantity, a column per cell."""
    names = tabled(ctx)
    rows = []
    for n in names:
        s = ctx.gloss.scale(n)
        rows.append([ctx.gloss.label(n), ctx.gloss.unit(n) or "-"]
                    + [f"{scaled(c.q(n).get('mean'), s)} {scaled_interval(c.q(n).get('ci'), s)}"
                       for c in ctx.cells])
    return table(ctx, ["quantity", "unit"] + [c.name for c in ctx.cells], rows, left=2,
                 quantities=names)


def quantity_table(ctx, name, rhw):
    g, s = ctx.gloss, ctx.gloss.scale(name)
    fitted = any(c.q(name).get("weibull") for c in ctx.cells)
    u = g.unit(name) or "-"
    rows = []
    for c in ctx.cells:
        q = c.q(name)
        w = q.get("weibull") or {}
        row = [c.case, c.variant, q.get("n", "—"), q.get("dropped", "—"),
               scaled(q.get("mean"), s), scaled(q.get("std"), s),
               num(100 * q["cov"], ".3g") if is_number(q.get("cov")) else "—",
               scaled(q.get("median"), s), scaled_interval(q.get("ci"), s),
               scaled_interval(q.get("median_ci"), s),
               f"{scaled(q.get('q05'), s)} – {scaled(q.get('q95'), s)}"]
        if fitted:
            row += [num(w.get("modulus"), ".3g"), interval(w.get("modulus_ci"),
                                                          lambda x: num(x, ".3g")),
                    scaled(w.get("scale"), s), pval(w.get("p_ks"), ctx.alpha),
                    q.get("best_fit") or "—"]
        row.append(q.get("realisations_needed") if q.get("realisations_needed") is not None
                   else "—")
        rows.append(row)
    pct = ctx.pct
    header = ["case", "variant", "n", "NaN", f"mean [{u}]", f"std [{u}]", "CoV [%]",
              f"median [{u}]", f"mean {pct} % CI", f"median {pct} % CI", "q05 – q95"]
    if fitted:
        header += ["Weibull m", f"m {pct} % CI", f"Weibull λ [{u}]", "KS p (Weibull)",
                   "best fit (AIC)"]
    return table(ctx, header + [f"needed for ±{rhw} %"], rows, left=2, quantities=(name,))


def quantity_section(ctx, name, rhw):
    return (f"<h4>{esc(ctx.gloss.label(name))} (<code>{esc(name)}</code>)</h4>"
            f"<p class=\"note\">{esc(ctx.gloss.definition(name))}</p>"
            f"{quantity_table(ctx, name, rhw)}")


def proportions_table(ctx):
    rows = []
    for c in ctx.cells:
        row = [c.case, c.variant]
        for n in PROPORTIONS:
            p = c.p(n)
            row += [f"{p.get('k', '—')}/{p.get('n', '—')}",
                    f"{frac(p.get('fraction'))} {interval(p.get('ci'), frac)}",
                    p.get("realisations_needed") if p.get("realisations_needed") is not None
                    else "—"]
        o = c.entry.get("outcomes") or {}
        row += [o.get(k, "—") for k in ("matrix_failure", "interface_onset", "none")]
        rows.append(row)
    header = ["case", "variant"]
    for n in PROPORTIONS:
        label = ctx.gloss.label(n)
        header += [f"{label}: k/n", f"fraction, Wilson {ctx.pct} % CI", "needed"]
    header += ["first: matrix failure", "first: interface damage", "first: none"]
    return table(ctx, header, rows, left=2, quantities=PROPORTIONS)


def comparisons_table(ctx):
    rows, names = [], []
    for c in ctx.doc.get("comparisons") or []:
        n = c.get("quantity")
        names.append(n)
        s = ctx.gloss.scale(n)
        mw, ks, wx = c.get("mann_whitney") or {}, c.get("ks") or {}, c.get("wilcoxon") or {}
        rows.append([ctx.gloss.label(n), f"{c['a']['case']}/{c['a']['variant']}",
                     f"{c['b']['case']}/{c['b']['variant']}", ctx.gloss.unit(n) or "-",
                     c.get("n_a", "—"), c.get("n_b", "—"), scaled(c.get("mean_a"), s),
                     scaled(c.get("mean_b"), s), scaled(c.get("median_a"), s),
                     scaled(c.get("median_b"), s), pval(mw.get("p"), ctx.alpha),
                     num(mw.get("common_language"), ".2f"), num(mw.get("rank_biserial"), ".2f"),
                     num(ks.get("D"), ".2f"), pval(ks.get("p"), ctx.alpha),
                     num(c.get("cohen_d"), ".2f"),
                     pval(wx.get("p"), ctx.alpha), num(wx.get("matched_rank_biserial"), ".2f")])
    return table(ctx, ["quantity", "a", "b", "unit", "n a", "n b", "mean a", "mean b",
                       "median a", "median b", "p (Mann–Whitney)", "P(a > b)", "rank-biserial",
                       "KS D", "p (KS)", "Cohen d", "paired p (Wilcoxon)", "matched r"],
                 rows, left=3, quantities=tuple(dict.fromkeys(names)))


def proportion_comparisons_table(ctx):
    rows, names = [], []
    for c in ctx.doc.get("proportion_comparisons") or []:
        names.append(c.get("proportion"))
        fi, pa = c.get("fisher") or {}, c.get("paired") or {}
        rows.append([ctx.gloss.label(c.get("proportion")), f"{c['a']['case']}/{c['a']['variant']}",
                     f"{c['b']['case']}/{c['b']['variant']}", f"{c.get('k_a')}/{c.get('n_a')}",
                     f"{c.get('k_b')}/{c.get('n_b')}", num(c.get("difference"), "+.2f"),
                     num(fi.get("odds_ratio"), ".3g"), pval(fi.get("p"), ctx.alpha),
                     f"{pa.get('only_a')} / {pa.get('only_b')}" if pa else "—",
                     pval(pa.get("mcnemar_p"), ctx.alpha)])
    return table(ctx, ["proportion", "a", "b", "k/n a", "k/n b", "difference", "odds ratio",
                       "Fisher p", "discordant a / b", "McNemar p"], rows, left=3,
                 quantities=tuple(dict.fromkeys(names)))


def two_factor_tables(ctx):
    tf = ctx.two_factor
    rows = [[m.get("case"), m.get("variant_a"), m.get("variant_b"),
             frac(m.get("interface_first_a")), frac(m.get("interface_first_b")), m.get("test"),
             pval(m.get("p"), ctx.alpha), "yes" if m.get("switches") else "no"]
            for m in tf.get("mechanism") or []]
    h = [table(ctx, ["case", "variant a", "variant b", "interface first a",
                     "interface first b", "test", "p", "switches"], rows, left=3,
               quantities=("interface_first",))]
    rows, names = [], []
    cases = tf.get("cases") or []
    for it in tf.get("interactions") or []:
        n = it.get("quantity")
        names.append(n)
        s = ctx.gloss.scale(n)
        k = it.get("kruskal") or {}
        per_case = {c.get("case"): c for c in it.get("cases") or []}
        rows.append([ctx.gloss.label(n), f"{it.get('variant_a')} − {it.get('variant_b')}",
                     ctx.gloss.unit(n) or "-", num(k.get("H"), ".3g"),
                     pval(k.get("p"), ctx.alpha)]
                    + [f"{scaled(per_case.get(c, {}).get('median_difference'), s)} "
                       f"(n {per_case.get(c, {}).get('n', 0)})" for c in cases])
    if rows:
        h.append("<p>Interactions: per quantity, the median of the paired differences between "
                 "the two interface variants in each arrangement, and the Kruskal–Wallis test "
                 "of whether those differences differ between the arrangements.</p>")
        h.append(table(ctx, ["quantity", "paired difference", "unit", "Kruskal–Wallis H", "p"]
                       + [f"median, {c}" for c in cases], rows, left=3,
                       quantities=tuple(names)))
    return "\n".join(h)


def variance_table(ctx):
    rows, names = [], []
    for c in ctx.cells:
        for key, v in sorted((c.entry.get("variance") or {}).items()):
            v, s = v or {}, ctx.gloss.scale(key) ** 2
            names.append(key)
            rows.append([c.case, c.variant, ctx.gloss.label(key), v.get("layouts", "—"),
                         v.get("n", "—"), num(v.get("share_layout"), ".3f"),
                         num(v.get("share_packing"), ".3f"),
                         scaled(v.get("layout_variance"), s, ".4g"),
                         scaled(v.get("packing_variance"), s, ".4g"), num(v.get("F"), ".3g"),
                         pval(v.get("p"), ctx.alpha)])
    if not rows:
        return ("<p>The study is not nested (one packing per fibre layout, or a single "
                "layout): no decomposition of the variance between layouts and packings.</p>")
    return ("<p>One-way random-effects decomposition of each quantity's variance into the part "
            "between fibre layouts and the part between packings of one layout (shares of the "
            "total, the components in the display unit squared, the F test of a layout "
            "effect).</p>"
            + table(ctx, ["case", "variant", "quantity", "layouts", "n", "share layout",
                          "share packing", "layout variance", "packing variance", "F", "p"],
                    rows, left=3, quantities=tuple(dict.fromkeys(names))))


def tables_section(ctx):
    rhw = num(100 * ((ctx.doc.get("study") or {}).get("relative_half_width") or 0.05), ".3g")
    h = ['<section id="tables"><h2>Tables</h2>',
         "<p>A realisation counts (n) when it ran to its end: status failed (the specimen broke)"
         " or max_strain (the imposed strain was reached); error and time_limit rows hold no "
         "result.</p>",
         table(ctx, ["case", "variant", "realisations", "n (ran)", "statuses"],
               [[c.case, c.variant, c.entry.get("realisations", "—"), c.entry.get("n", "—"),
                 ", ".join(f"{k} {v}" for k, v in sorted((c.entry.get("statuses") or {})
                                                         .items()))] for c in ctx.cells],
               left=2),
         f"<h3>Means with their {ctx.pct} % intervals</h3>", means_table(ctx),
         "<h3>Proportions and first mechanism</h3>", proportions_table(ctx)]
    h.append("<h3>Each quantity</h3><p class=\"note\">CI: bootstrap intervals (BCa for the "
             "mean, percentile for the median; — when n &lt; 3). Weibull: two-parameter maximum"
             "-likelihood fit with its interval and the KS p of the fit; best fit: the lowest AIC"
             f" among Weibull, normal and lognormal. “Needed for ±{rhw} %”: realisations for "
             f"an interval of the mean within ±{rhw} % of it.</p>")
    names = tabled(ctx)
    first, rest = names[:1], names[1:]
    h += [quantity_section(ctx, n, rhw) for n in first]
    if rest:
        h.append(f"<details><summary>The other {len(rest)} quantities, a table each</summary>"
                 + "".join(quantity_section(ctx, n, rhw) for n in rest) + "</details>")
    for key, title, what in (("comparisons", "Comparisons of the quantities", comparisons_table),
                             ("proportion_comparisons", "Comparisons of the proportions",
                              proportion_comparisons_table)):
        if ctx.doc.get(key):
            h.append(f"<h3>{title}</h3><details><summary>{len(ctx.doc[key])} comparisons "
                     "(cells differing in the arrangement or in the interface)</summary>"
                     f"{what(ctx)}</details>")
    if ctx.two_factor:
        h.append("<h3>Two factors</h3>" + two_factor_tables(ctx))
    h.append("<h3>Variance decomposition</h3>" + variance_table(ctx))
    h.append("</section>")
    return "\n".join(h)


# ---------------------------------------------------------------- sections of keys to come
# Two stats.json keys that `cdem stats` does not write yet: `cross_check` (a paired
# explicit-vs-quasi-static solver check per cell) and `precision` (which quantities reached a
# precision target, with how many realisations). Each section is omitted while its key is
# absent or null; when present, its value is shown as generic tables (generic_html) until a
# rendering of its own replaces the body of these two functions.


CROSS_CHECK_SHOWN = ("initiation_stress", "peak_stress")  # the scatter's panels


def figure_cross_check(figs, ctx):
    """Each pair of the cross-check: the check's value against the quasi-static reference's,
    per shown quantity, every cell in its colour and marker, the 1:1 line and a ±5 % band."""
    g = ctx.gloss
    cells = ctx.doc["cross_check"]["cells"]
    fig, axes = panels(len(CROSS_CHECK_SHOWN), width=3.9, height=3.6, cols=2)
    markers = "osD^v<>"
    handles = []
    for ax, name in zip(axes, CROSS_CHECK_SHOWN):
        s = g.scale(name)
        lo, hi = math.inf, -math.inf
        for k, x in enumerate(cells):
            q = (x.get("quantities") or {}).get(name) or {}
            ref = [v * s for v in q.get("reference") or [] if is_number(v)]
            chk = [v * s for v in q.get("check") or [] if is_number(v)]
            if not ref:
                continue
            cell = ctx.by_name(x["case"], x["variant"])
            colour = ctx.colour(cell) if cell else f"C{k % 10}"
            marker = markers[ctx.cases.index(x["case"]) % len(markers)] \
                if x["case"] in ctx.cases else "o"
            h = ax.scatter(ref, chk, color=colour, marker=marker, s=28, zorder=3,
                           label=f"{x['case']}/{x['variant']} (n = {len(ref)})")
            if ax is axes[0]:
                handles.append(h)
            lo, hi = min(lo, *ref, *chk), max(hi, *ref, *chk)
        if lo > hi:
            no_data(ax, "no pairs")
            continue
        pad = 0.08 * (hi - lo or abs(hi) or 1.0)
        line = np.array([lo - pad, hi + pad])
        ax.plot(line, line, color="black", lw=1, zorder=2)
        ax.fill_between(line, 0.95 * line, 1.05 * line, color="grey", alpha=0.2, lw=0, zorder=1)
        ax.set_xlim(line), ax.set_ylim(line)
        ax.set_aspect("equal")
        ax.set_xlabel(f"{g.label(name)}, quasi-static [{g.unit(name)}]")
        ax.set_ylabel(f"explicit [{g.unit(name)}]")
        ax.grid(alpha=0.3)
    legend_below(fig, handles, cols=2)
    return figs.save(fig, "cross_check_pairs")


def cross_check_row(ctx, i, x, label):
    """One row of the cross-check table: ratios with their interval, agreements k/n."""
    base = ["cross_check", "cells", i] if i is not None else ["cross_check", "pooled"]
    q = x.get("quantities") or {}
    a = x.get("agreements") or {}

    def relation(name):
        entry = q.get(name) or {}
        if not is_number(entry.get("mean")):
            return "—"
        return (f"{num(entry['mean'], '.3f')} {interval(entry.get('ci'), lambda v: num(v, '.3f'))}")

    def agreed(column):
        entry = a.get(column) or {}
        if not entry.get("n"):
            return "—"
        return f"{entry['agree']}/{entry['n']} {interval(entry.get('ci'), lambda v: num(v, '.2f'))}"

    sites = [v for v in x.get("site_distance") or [] if is_number(v)]
    return [label, str(x.get("pairs", 0)), relation("initiation_stress"),
            relation("peak_stress"), agreed("first_mechanism"), agreed("main_dissipation"),
            relation("debonded_fraction_at_end"), relation("energy_partition"),
            num(float(np.median(sites)) * UM, ".3g") if sites else "—"]


def section_cross_check(ctx, fig=None):
    """The solver cross-check (stats.json `cross_check`); '' when absent or null."""
    cc = ctx.doc.get("cross_check")
    if not cc or not cc.get("cells"):
        return ""
    cells = cc["cells"]
    first = cells[0]
    pooled = cc.get("pooled") or {}
    ctx.show(["initiation_stress", "peak_stress", "debonded_fraction_at_end", "energy_partition"])
    ratio = ((pooled.get("quantities") or {}).get("initiation_stress") or {})
    mech = ((pooled.get("agreements") or {}).get("first_mechanism") or {})
    h = ['<section id="cross_check"><h2>Solver cross-check: explicit against quasi-static</h2>']
    h.append(
        f"<p>The first realisations of every cell ran again on the same packing and fibre layout "
        f"with the <code>{esc(first.get('companion_solver'))}</code> solver, loaded over "
        f"{num(first.get('companion_duration'), 'g')} elastic transit times, against the "
        f"<code>{esc(first.get('solver'))}</code> solver of the study (no inertia, no loading "
        f"rate). Over all {esc(pooled.get('pairs', 0))} pairs the explicit crack initiation "
        f"stress is {ctx.cite(['cross_check', 'pooled', 'quantities', 'initiation_stress', 'mean'], fmt='.3f')} "
        f"times the quasi-static one ({ctx.pct} % t-interval "
        f"{ctx.cite(['cross_check', 'pooled', 'quantities', 'initiation_stress', 'ci', 0], fmt='.3f')}–"
        f"{ctx.cite(['cross_check', 'pooled', 'quantities', 'initiation_stress', 'ci', 1], fmt='.3f')}), "
        f"and the first mechanism is the same in "
        f"{ctx.cite(['cross_check', 'pooled', 'agreements', 'first_mechanism', 'agree'])} of "
        f"{ctx.cite(['cross_check', 'pooled', 'agreements', 'first_mechanism', 'n'])}. "
        "An explicit run that is still ringing when it first fails reads a larger load than the "
        "quasi-static limit: a ratio above one at a finite loading rate is expected, and shrinks "
        "as the explicit loading slows.</p>")
    if fig and fig.get("cross_check"):
        h.append(figure_html(
            ctx, "cross_check", fig["cross_check"], "Explicit against quasi-static, pair by pair",
            "Each point is one realisation run with both solvers (same packing and fibre layout); "
            "the line is equality, the band ±5 %.", CROSS_CHECK_SHOWN))
    header = ["cell", "pairs", "initiation stress ratio", "peak stress ratio",
              "same first mechanism", "same main dissipation", "debonded fraction at end, "
              "difference", "energy partition, difference", "site distance, median [µm]"]
    rows = [cross_check_row(ctx, i, x, f"{x['case']}/{x['variant']}") for i, x in
            enumerate(cells)]
    rows.append(cross_check_row(ctx, None, pooled, "all pairs"))
    h.append(table(ctx, header, rows, quantities=("initiation_stress", "peak_stress",
                                                  "debonded_fraction_at_end",
                                                  "energy_partition")))
    h.append(f'<p class="note">Ratios are explicit / quasi-static, differences explicit − '
             f'quasi-static, each the mean over the pairs with its {ctx.pct} % t-interval; '
             f'agreements with their Wilson interval.</p></section>')
    return "\n".join(h)


def section_precision(ctx):
    """The precision reached (stats.json `precision`); '' when absent or null."""
    pr = ctx.doc.get("precision")
    if not pr:
        return ""
    h = ['<section id="precision"><h2>Precision reached</h2>']
    h.append(
        f"<p>The study sized itself: each cell ran {esc(pr.get('first_round'))} realisations, "
        f"then rounds of {esc(pr.get('round'))} until every target below was met or "
        f"{esc(pr.get('max_realisations'))} realisations had run. Targets: the {ctx.pct} % "
        f"interval of a mean within ±{num(100 * pr.get('relative_half_width', 0), 'g')} % of the "
        f"mean, of a proportion within ±{num(pr.get('proportion_half_width'), 'g')}.</p>")
    header = ["cell", "realisations", "rounds", "stopped"]
    names = pr.get("quantities") or []
    header += [f"{n}: estimate ± half-width (target)" for n in names]
    rows = []
    for c in pr.get("cells") or []:
        row = [f"{c['case']}/{c['variant']}", str(c.get("realisations")), str(c.get("rounds")),
               str(c.get("stopped")).replace("_", " ")]
        for q in c.get("quantities") or []:
            column = q["quantity"].split("=")[0]
            scale = 1.0 if "=" in q["quantity"] else ctx.gloss.scale(column)
            unit = "" if "=" in q["quantity"] else ctx.gloss.unit(column)
            mark = "reached" if q.get("reached") else "not reached"
            row.append(f"{num(scale * q['estimate'], '.3g') if is_number(q.get('estimate')) else '—'}"
                       f" ± {num(scale * q['half_width'], '.2g') if is_number(q.get('half_width')) else '—'}"
                       f" ({num(scale * q['target'], '.2g') if is_number(q.get('target')) else '—'}"
                       f"{(' ' + unit) if unit else ''}; {mark}; n = {q.get('n')})")
        rows.append(row)
    ctx.show([n.split("=")[0] for n in names if "=" not in n])
    h.append(table(ctx, header, rows))
    h.append("<p class=\"note\">The tables above give, for every quantity, the realisations a "
             f"±{num(100 * (ctx.doc.get('study') or {}).get('relative_half_width', 0.05), 'g')} % "
             "interval of its mean would need at its observed scatter (column <i>needed</i>).</p>"
             "</section>")
    return "\n".join(h)


def optional_section(ctx, key, title, intro):
    value = ctx.doc.get(key)
    if value is None:
        return ""
    return (f'<section id="{key}"><h2>{esc(title)}</h2><p>{esc(intro)}</p>'
            f"{generic_html(ctx, value)}</section>")


def generic_html(ctx, value):
    """A list of objects as a table (a column per key), an object of objects as a table (a
    row per key), anything else as JSON."""
    def cell(v):
        return num(v) if isinstance(v, float) else (json.dumps(v) if isinstance(v, (dict, list))
                                                    else str(v))
    if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
        keys = list(dict.fromkeys(k for v in value for k in v))
        return table(ctx, keys, [[cell(v.get(k, "—")) for k in keys] for v in value])
    if isinstance(value, dict) and value and all(isinstance(v, dict) for v in value.values()):
        keys = list(dict.fromkeys(k for v in value.values() for k in v))
        return table(ctx, [""] + keys, [[name] + [cell(v.get(k, "—")) for k in keys]
                                        for name, v in value.items()])
    return f"<pre>{esc(json.dumps(value, indent=1))}</pre>"


# ---------------------------------------------------------------- the page


def provenance_section(study):
    prov = study["provenance"]
    h = ['<section id="provenance"><h2>Provenance</h2>']
    if prov:
        rows = [[k, v if k != "study_definition" else "(below)"] for k, v in sorted(prov.items())]
        h.append('<div class="scroll"><table>' + "".join(
            f'<tr><td class="l">{esc(k)}</td><td class="l">{esc(v)}</td></tr>' for k, v in rows)
            + "</table></div>")
        if "study_definition" in prov:
            h.append(f"<h3>Study definition</h3><pre>{esc(prov['study_definition'])}</pre>")
    else:
        h.append(f"<p>{esc(study['path'])} has no /provenance attributes.</p>")
    h.append("</section>")
    return "\n".join(h)


def header_html(ctx, info):
    study, s = ctx.study, ctx.doc.get("study") or {}
    prov = study["provenance"]
    name = s.get("name") or prov.get("study_name") or os.path.basename(info["folder"])
    h = [f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         f"<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         f"<title>cdem study report: {esc(name)}</title><style>{CSS}</style></head><body>",
         f"<h1>cdem study report: {esc(name)}</h1>",
         "<p>How the crack initiation stress, the crack path and the competition between "
         "fibre–matrix interface debonding and matrix failure vary across random packings, "
         "between the fibre arrangements and between the interface variants.</p>",
         f"<p>Study folder <code>{esc(os.path.abspath(info['folder']))}</code>, hash "
         f"<code>{esc(s.get('hash') or prov.get('study_hash', '—'))}</code>; "
         f"{len(ctx.cells)} cell(s) (arrangement/interface variant), "
         f"{sum(int(c.entry.get('realisations') or 0) for c in ctx.cells)} realisations. "
         f"Statistics from <code>{esc(study['json_path'])}</code> (level {ctx.pct} %, "
         f"{esc(s.get('resamples', '—'))} bootstrap resamples, seed {esc(s.get('seed', '—'))})."
         f" Report written {esc(info['written'])}. Stresses in MPa, loads in kN, lengths in µm,"
         f" angles in degrees. {thickness_text(ctx)} Data: "
         + ", ".join(f'<a href="data/{esc(f)}">{esc(f)}</a>' for f in info["copied"]) + ".</p>"]
    if prov.get("study_hash") and s.get("hash") and prov["study_hash"] != s["hash"]:
        h.append(f'<p class="warn">The statistics are of study {esc(s["hash"])}, the study file'
                 f' is {esc(prov["study_hash"])}: re-run <code>cdem stats</code>.</p>')
    if info["failed"]:
        h.append('<p class="warn">Records that could not be read were skipped:</p><ul>'
                 + "".join(f"<li><code>{esc(p)}</code>: {esc(r)}</li>"
                           for p, r in sorted(info["failed"].items())) + "</ul>")
    return h


def build_html(ctx, out, fig, info):
    body = [summary_section(ctx), competition_section(ctx, fig), strengths_section(ctx, fig),
            patterns_section(ctx, fig, info), maps_section(ctx, fig, info),
            curves_section(ctx, fig, info), paths_section(ctx, fig), convergence_section(ctx, fig),
            section_cross_check(ctx, fig), section_precision(ctx), tables_section(ctx)]
    body.append(glossary_section(ctx))  # last: it lists what the sections above showed
    body.append(provenance_section(ctx.study))
    text = "\n".join(b for b in body if b)
    ids = re.findall(r'<section id="([^"]+)"><h2>([^<]+)</h2>', text)
    h = header_html(ctx, info)
    h.append("<nav>" + " ".join(f'<a href="#{a}">{t.split(":")[0].lower()}</a>'
                                for a, t in ids) + "</nav>")
    h.append(text)
    h.append(f'<p class="note">Generated by <code>studies/report.py</code> in '
             f"{info['seconds']:.1f} s.</p></body></html>\n")
    path = os.path.join(out, "index.html")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(h))
    return path


# ---------------------------------------------------------------- main


def make_figures(ctx, figs, records, info):
    fig = {}
    fig["proportions"] = figure_proportions(figs, ctx)
    fig["competition"] = figure_strips(figs, ctx, COMPETITION, "competition_fractions",
                                       "Energy partition and debonded fractions per cell")
    fig["crack_path_fibres"] = figure_strips(figs, ctx, CRACK_AND_FIBRES, "crack_path_fibres",
                                             "The main crack and the fibres per cell")
    fig["initiation_angle"] = figure_initiation_angle(figs, ctx)
    if ctx.two_factor:
        fig["two_factor"] = figure_two_factor(figs, ctx)
    for name in STRESSES:
        fig[f"histogram_{name}"] = figure_histograms(figs, ctx, name)
    fig["ecdf"] = figure_ecdf(figs, ctx)
    for c in ctx.cells:
        fig[f"pattern_{c.slug}"], info["patterns"][c.name] = figure_crack_pattern(
            figs, ctx, c, records)
    fig["damage_map"], info["fibres_shared"] = figure_damage_maps(figs, ctx, records)
    fig["envelope"], info["area_deviation"] = figure_envelopes(figs, ctx)
    fig["rose"] = figure_rose(figs, ctx)
    fig["tortuosity"] = figure_tortuosity(figs, ctx)
    fig["convergence"] = figure_convergence(figs, ctx)
    if (ctx.doc.get("cross_check") or {}).get("cells"):
        fig["cross_check"] = figure_cross_check(figs, ctx)
    return fig


def copy_data(study, folder, out):
    """stats.json byte for byte (the summary's numbers point into it) and the CSV tables."""
    data = os.path.join(out, "data")
    os.makedirs(data, exist_ok=True)
    target = os.path.join(data, "stats.json")
    if os.path.isfile(study["json_path"]):
        shutil.copyfile(study["json_path"], target)
    else:
        with open(target, "w", encoding="utf-8") as f:
            json.dump(study["doc"], f, indent=1)
    copied = ["stats.json"]
    for name in ("quantities.csv", "proportions.csv", "comparisons.csv",
                 "proportion_comparisons.csv", "convergence.csv"):
        src = os.path.join(folder, "stats", name)
        if os.path.isfile(src):
            shutil.copyfile(src, os.path.join(data, name))
            copied.append(name)
    return copied


def make_report(folder, out, svg=False, dpi=110):
    start = time.monotonic()
    study = read_study(folder)
    if not [c for c in study["cells"] if not c.entry.get("cross_check_of")]:
        raise InputError(f"{study['json_path']}: no cell in \"cases\"")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({"font.size": 10, "axes.titlesize": 9.5, "axes.labelsize": 9.5,
                         "xtick.labelsize": 9, "ytick.labelsize": 9, "savefig.facecolor": "white"})
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise InputError(f"{out}: cannot create the report folder: {e}") from None
    ctx = Context(study)
    records = Records(folder)
    info = {"folder": folder, "patterns": {}}
    fig = make_figures(ctx, Figures(out, svg, dpi), records, info)
    info["copied"] = copy_data(study, folder, out)
    info["failed"] = records.failed
    info["written"] = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    info["seconds"] = time.monotonic() - start
    return build_html(ctx, out, fig, info)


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
