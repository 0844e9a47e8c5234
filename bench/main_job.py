#!/usr/bin/python3
"""Times the README's main job, scripts/main.sh (or --quick), as a whole and by part, and adds a
row to bench/results/<machine>-main-job.csv.

Usage: bench/main_job.py [--quick] [--output DIR] [--csv FILE]

Runs `scripts/main.sh [--quick] DIR` (default DIR: a fresh folder under /tmp) and measures its
wall time; from the study folder it writes it reads the study's own wall time (the line
`cdem study` prints), the realisations per cell and their run times (study.h5, column run_time:
the wall time of each realisation, packing included when it was built, not when it was shared),
so that the row says where the time went. The build is part of main.sh: run it once before
timing (a fresh build takes minutes and is not the job's)."""
import argparse
import csv
import datetime
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def machine():
    return subprocess.run([os.path.join(HERE, "machine_name.sh")], capture_output=True,
                          text=True, check=True).stdout.strip()


def cells_of(study_h5):
    """Per cell: realisations, the sum and the largest of their run times [s]."""
    out = {}
    with h5py.File(study_h5, "r") as f:
        for case in f["cells"]:
            for variant in f["cells"][case]:
                t = f["cells"][case][variant]["realisations"]
                run_time = t["run_time"][()]
                out[f"{case}/{variant}"] = (len(run_time), float(np.nansum(run_time)),
                                            float(np.nanmax(run_time)))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="the smoke study (main.sh --quick)")
    ap.add_argument("--output", help="where main.sh writes (default: a fresh folder in /tmp)")
    ap.add_argument("--csv", help="the results file (default bench/results/<machine>-main-job.csv)")
    a = ap.parse_args()
    out = a.output or tempfile.mkdtemp(prefix="cdem-main-job-")
    study = "quick" if a.quick else "main"
    if os.path.exists(os.path.join(out, study)):
        shutil.rmtree(os.path.join(out, study))  # a resumed study would time nothing
    command = [os.path.join(ROOT, "scripts", "main.sh")] + (["--quick"] if a.quick else []) + [out]
    start = time.monotonic()
    p = subprocess.run(command, capture_output=True, text=True)
    wall = time.monotonic() - start
    if p.returncode != 0:
        print(p.stdout[-3000:], p.stderr[-3000:], sep="\n")
        sys.exit(f"main_job: {' '.join(command)} ended with status {p.returncode}")
    m = re.search(r"run now in ([0-9.]+) s", p.stdout)
    study_wall = float(m.group(1)) if m else float("nan")
    cells = cells_of(os.path.join(out, study, "study.h5"))
    realisations = sum(n for n, _, _ in cells.values())
    busy = sum(s for _, s, _ in cells.values())
    breakdown = "; ".join(f"{k} {n} in {s:.0f} s (longest {mx:.0f} s)"
                          for k, (n, s, mx) in sorted(cells.items()))
    row = {"date": datetime.date.today().isoformat(), "job": study, "cores": os.cpu_count(),
           "wall_s": f"{wall:.1f}", "study_wall_s": f"{study_wall:.1f}",
           "other_s": f"{wall - study_wall:.1f}", "realisations": realisations,
           "realisation_seconds": f"{busy:.0f}", "cells": breakdown}
    path = a.csv or os.path.join(HERE, "results", f"{machine()}-main-job.csv")
    new = not os.path.exists(path)
    with open(path, "a", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(row))
        if new:
            w.writeheader()
        w.writerow(row)
    print(f"main job ({study}): {wall:.0f} s in all, the study {study_wall:.0f} s, "
          f"{realisations} realisations ({busy:.0f} s of realisation run time); {path}")


if __name__ == "__main__":
    main()
