#!/usr/bin/python3
"""Measures how often a seeded claim of `cdem validate` holds at a given specimen size, over many
seeds, and derives the count a check of n seeds can require (core/verification.cpp).

  plate_hole_crack: per seed, configs/cases/plate_with_hole.toml at --disks to failure; the
    main crack starts within 2 mean diameters of the hole edge and 20 deg of 90 deg from the
    load (initiation), and runs within 20 deg of 90 deg (path).
  quasi_static_agreement: per seed, the quasi-static and the explicit run of the same specimen
    (the plate at --disks, and with --fibre-disks the single fibre, its radius scaled to keep
    V_f); same site: their first matrix failures within one mean diameter; beside it the ratio
    of the mean first-failure loads.

Per size it prints the successes x of M seeds, the one-sided 95 % Clopper-Pearson lower bound
p_L of the rate, and for each n of --checks the required count k(n): the largest k that n seeds
reach with probability >= 0.95 when the rate is p_L (a check at k(n) fails by chance in under
5 % of seed sets if the rate is what was measured), with the chance that it passes at the
--against rate (a broken claim). One row per run goes to
bench/results/<machine>-validate-rates-<case>-<disks>[-slow<explicit slowdown>].csv.

Usage: bench/validate_rates.py CASE --disks 2500,5000 [--seeds 1-20] [--fibre-disks 600]
           [--explicit-slowdown 1] [--checks 4,6,8,10] [--against 0.2] [--jobs 2]
           [--cdem build/release/app/cdem]"""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import tomllib

import h5py
import numpy as np
from scipy import stats

CASES = ("plate_hole_crack", "quasi_static_agreement")


def seeds_of(text):
    out = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        out.extend(range(int(a), int(b or a) + 1))
    return out


def run(cdem, config, seed, sets, path):
    command = [cdem, "run", config, "-o", path, "--seed", str(seed), "--json", "-q"]
    for s in sets:
        command += ["--set", s]
    done = subprocess.run(command, capture_output=True, text=True, check=True)
    report = json.loads(done.stdout.strip().splitlines()[-1])
    with h5py.File(path) as f:
        diameter = 2.0 * float(np.mean(f["particles/all/radius"][()]))
        kind, x, y = (f["events/" + c][()] for c in ("kind", "x", "y"))
    first = np.flatnonzero(kind == 0)  # FailureEvent::Kind::matrix_failure
    site = (x[first[0]], y[first[0]]) if first.size else (math.nan, math.nan)
    return report, diameter, site


def plate_row(cdem, disks, seed, work):
    report, diameter, _ = run(cdem, "configs/cases/plate_with_hole.toml", seed,
                              [f"packing.disks={disks}"], os.path.join(work, f"p{disks}-{seed}.h5"))
    distance = report["initiation_distance"] / diameter
    angle, crack = report["initiation_angle"], report["main_crack_angle"]
    return {"disks": disks, "seed": seed, "status": report["status"],
            "initiation_on": report["initiation_on"], "initiation_angle": angle,
            "initiation_distance_diameters": distance, "main_crack_angle": crack,
            "initiation": int(report["initiation_on"] == "hole" and distance <= 2.0 and
                              abs(angle - 90.0) <= 20.0),
            "path": int(abs(crack - 90.0) <= 20.0)}


def agreement_row(cdem, case, disks, seed, slowdown, work):
    config = f"configs/cases/{case}.toml"
    sets = [f"packing.disks={disks}"]
    if case == "single_fibre":  # the fibre radius scaled to keep V_f, as validate does
        sets.append(f"fibres.radius={44.0 * math.sqrt(disks / 10000.0)!r}")
    stem = os.path.join(work, f"{case}{disks}-{seed}")
    q, diameter, qs = run(cdem, config, seed, sets + ["loading.solver=quasi-static"], stem + "q.h5")
    with open(config, "rb") as f:
        duration = tomllib.load(f)["loading"]["duration"] * slowdown
    e, _, es = run(cdem, config, seed, sets + [f"loading.duration={duration!r}"], stem + "e.h5")
    apart = math.hypot(qs[0] - es[0], qs[1] - es[1]) / diameter
    return {"case": case, "disks": disks, "seed": seed, "explicit_slowdown": slowdown,
            "qs_first_failure_load": q["first_matrix_failure_load"],
            "explicit_first_failure_load": e["first_matrix_failure_load"],
            "apart_diameters": apart, "same_site": int(apart <= 1.0)}


def required_count(n, p_low, level=0.95):
    """The largest k with P(X >= k) >= level for X ~ Binomial(n, p_low)."""
    k = 0
    while k < n and stats.binom.sf(k, n, p_low) >= level:  # sf(k) = P(X >= k + 1)
        k += 1
    return k


def summarise(label, flags, checks, against):
    m, x = len(flags), int(sum(flags))
    p_low = stats.beta.ppf(0.05, x, m - x + 1) if x > 0 else 0.0
    print(f"{label}: {x} of {m} seeds (rate {x / m:.2f}; one-sided 95 % lower bound "
          f"{p_low:.3f})")
    for n in checks:
        k = required_count(n, p_low)
        power = stats.binom.sf(k - 1, n, against) if k > 0 else 1.0
        print(f"  n = {n}: require {k} of {n}; passes at rate {against} with probability "
              f"{power:.3f}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", choices=CASES)
    parser.add_argument("--disks", required=True)
    parser.add_argument("--fibre-disks", type=int, default=0)
    parser.add_argument("--seeds", default="1-20")
    parser.add_argument("--explicit-slowdown", type=float, default=1.0)
    parser.add_argument("--checks", default="4,6,8,10")
    parser.add_argument("--against", type=float, default=0.2)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--cdem", default="build/release/app/cdem")
    args = parser.parse_args()
    os.chdir(os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    machine = subprocess.run(["bench/machine_name.sh"], capture_output=True, text=True,
                             check=True).stdout.strip()
    os.environ["OMP_NUM_THREADS"] = "1"  # nproc (in the machine's name) reads it too
    seeds, sizes = seeds_of(args.seeds), [int(d) for d in args.disks.split(",")]
    checks = [int(n) for n in args.checks.split(",")]
    with tempfile.TemporaryDirectory() as work, \
            concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        if args.case == "plate_hole_crack":
            jobs = [pool.submit(plate_row, args.cdem, d, s, work) for d in sizes for s in seeds]
        else:
            todo = [("plate_with_hole", d) for d in sizes]
            if args.fibre_disks:
                todo.append(("single_fibre", args.fibre_disks))
            jobs = [pool.submit(agreement_row, args.cdem, c, d, s, args.explicit_slowdown, work)
                    for c, d in todo for s in seeds]
        rows = [j.result() for j in jobs]
    slower = f"-slow{args.explicit_slowdown:g}" if args.explicit_slowdown != 1.0 else ""
    out = (f"bench/results/{machine}-validate-rates-{args.case}-{args.disks.replace(',', '_')}"
           f"{slower}.csv")
    with open(out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    groups = sorted({(r.get("case", "plate_with_hole"), r["disks"]) for r in rows})
    for case, disks in groups:
        mine = [r for r in rows if r.get("case", "plate_with_hole") == case and r["disks"] == disks]
        if args.case == "plate_hole_crack":
            for claim in ("initiation", "path"):
                summarise(f"{case} at {disks} disks, {claim}", [r[claim] for r in mine], checks,
                          args.against)
        else:
            ratio = (np.mean([r["qs_first_failure_load"] for r in mine]) /
                     np.mean([r["explicit_first_failure_load"] for r in mine]))
            print(f"{case} at {disks} disks: mean first-failure load, quasi-static over "
                  f"explicit {ratio:.4f}")
            summarise(f"{case} at {disks} disks, same site", [r["same_site"] for r in mine],
                      checks, args.against)
    print(f"written {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
