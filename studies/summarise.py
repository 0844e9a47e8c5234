#!/usr/bin/python3
"""Prints a summary table of a study folder's study.h5 (what `cdem stats` will do properly, with
confidence intervals and fits): per cell (case/variant) the realisations by status, the first
mechanism, and mean ± standard deviation of the peak load, the load at the first matrix failure
and the main crack's angle over the realisations that ran. Also writes STUDY_DIR/summary.csv.

Usage: studies/summarise.py STUDY_DIR"""
import collections
import csv
import math
import os
import sys

import h5py
import numpy as np

QUANTITIES = [("peak_load", 1e-3, "kN"), ("first_matrix_failure_load", 1e-3, "kN"),
              ("first_interface_onset_load", 1e-3, "kN"), ("main_crack_angle", 1.0, "deg")]


def texts(d):
    return [x.decode() if isinstance(x, bytes) else str(x) for x in d[()]]


def mean_std(v):
    v = v[np.isfinite(v)]
    if v.size == 0:
        return math.nan, math.nan, 0
    return float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else math.nan, int(v.size)


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    folder = sys.argv[1]
    path = os.path.join(folder, "study.h5")
    if not os.path.exists(path):
        sys.exit(f"error: {path} does not exist (run `cdem study` or `cdem collect {folder}`)")
    rows = []
    with h5py.File(path, "r") as f:
        name = f["provenance"].attrs["study_name"]
        print(f"study '{name}' ({path}, hash {f['provenance'].attrs['study_hash']})")
        for case in f["cells"]:
            for variant in f["cells"][case]:
                t = f["cells"][case][variant]["realisations"]
                status = texts(t["status"])
                ran = np.array([s in ("failed", "max_strain") for s in status])
                first = collections.Counter(
                    m for m, r in zip(texts(t["first_mechanism"]), ran) if r) \
                    if "first_mechanism" in t else collections.Counter()
                row = {"case": case, "variant": variant, "n": len(status),
                       "statuses": " ".join(f"{k}:{v}" for k, v in
                                            sorted(collections.Counter(status).items())),
                       "matrix_first": first.get("matrix_failure", 0),
                       "interface_first": first.get("interface_onset", 0)}
                for q, scale, unit in QUANTITIES:
                    m, s, n = mean_std(t[q][()][ran] * scale) if q in t else (math.nan,) * 2 + (0,)
                    row[f"{q}_mean_{unit}"], row[f"{q}_std_{unit}"], row[f"{q}_n"] = m, s, n
                rows.append(row)
    print(f"{'cell':30} {'n':>3}  {'first: matrix/interface':>24}  {'peak load kN':>16}  "
          f"{'1st matrix failure kN':>22}  {'main crack deg':>15}  status")
    for r in rows:
        cell = f"{r['case']}/{r['variant']}"
        print(f"{cell:30} {r['n']:>3}  {r['matrix_first']:>12}/{r['interface_first']:<11}  "
              f"{r['peak_load_mean_kN']:>8.1f} ± {r['peak_load_std_kN']:<5.1f}  "
              f"{r['first_matrix_failure_load_mean_kN']:>14.1f} ± "
              f"{r['first_matrix_failure_load_std_kN']:<5.1f}  "
              f"{r['main_crack_angle_mean_deg']:>7.1f} ± {r['main_crack_angle_std_deg']:<5.1f}  "
              f"{r['statuses']}")
    out = os.path.join(folder, "summary.csv")
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"written: {out}")


if __name__ == "__main__":
    main()
