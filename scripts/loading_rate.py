#!/usr/bin/python3
"""Quasi-static check of the uniaxial tension (MODEL.md §4) against the loading rate: runs
`cdem run` for each specimen and each loading.duration (in elastic transit times) and prints the
reaction mismatch max |R_left + R_right| / |R_right| over the second half of the loading, the step
counts and the wall time, as a Markdown table.

Specimens: "lattice" (the default 40 x 23 triangular lattice), "lattice:COLSxROWS", and
"packing:N" (a random packing of N disks, packed once with `cdem pack` into the work folder and
loaded with specimen.kind = "file", so that the sweep does not repack it).

Example (the table of the loading.duration default):
  scripts/loading_rate.py --cdem build/release/app/cdem \\
      --specimens lattice lattice:60x35 packing:1000 packing:3000 packing:10000 \\
      --durations 10 20 40 60 80
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np


def specimen_settings(spec, cdem, work):
    """--set overrides selecting the specimen `spec` (packing it first if needed)."""
    if spec == "lattice":
        return ["specimen.kind=triangular_lattice"]
    kind, _, arg = spec.partition(":")
    if kind == "lattice":
        columns, rows = arg.split("x")
        return ["specimen.kind=triangular_lattice", f"specimen.columns={columns}",
                f"specimen.rows={rows}"]
    if kind == "packing":
        path = os.path.join(work, f"packing_{arg}.h5")
        if not os.path.exists(path):
            subprocess.run([cdem, "pack", os.devnull, "-o", path, "--set", f"packing.disks={arg}",
                            "--json"], check=True, stdout=subprocess.DEVNULL)
        return ["specimen.kind=file", f"specimen.file={path}"]
    sys.exit(f"unknown specimen '{spec}' (lattice, lattice:COLSxROWS, packing:N)")


def run(cdem, work, sets):
    out = os.path.join(work, "run.h5")
    args = [cdem, "run", os.devnull, "-o", out, "--json", "-q"]
    for s in sets:
        args += ["--set", s]
    start = time.monotonic()
    done = subprocess.run(args, capture_output=True, text=True)
    wall = time.monotonic() - start
    if done.returncode != 0:
        sys.exit(f"{' '.join(args)}\n{done.stderr}")
    result = json.loads(done.stdout.strip().splitlines()[-1])
    result["wall"] = wall
    return result


def loading_end(path):
    """First curve sample from which the strain stays at its final value (record_every apart)."""
    with h5py.File(path, "r") as f:
        step, strain = f["curve"]["step"][()], f["curve"]["strain"][()]
    moving = np.nonzero(np.abs(strain - strain[-1]) > 1e-12 * abs(strain[-1]))[0]
    return int(step[moving[-1] + 1]) if len(moving) and moving[-1] + 1 < len(step) else int(step[-1])


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cdem", default="build/release/app/cdem", help="the cdem binary")
    parser.add_argument("--specimens", nargs="+", default=["lattice", "packing:1000"])
    parser.add_argument("--durations", nargs="+", type=float, default=[10, 20, 30, 40])
    parser.add_argument("--relax", action="store_true",
                        help="also relax (default: loading.relax_duration = 0, since the check "
                             "is over the loading; E_M is then read before equilibrium)")
    parser.add_argument("--set", action="append", default=[], help="extra --set for every run")
    parser.add_argument("--work", help="folder for the packings and the run file (default: a "
                                       "temporary one)")
    args = parser.parse_args()

    work = args.work or tempfile.mkdtemp(prefix="cdem_loading_rate_")
    os.makedirs(work, exist_ok=True)
    print("| specimen | disks | duration [T] | T [s] | loading steps | total steps | "
          "E_est/E_M | mismatch [%] | wall [s] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for spec in args.specimens:
        base = specimen_settings(spec, args.cdem, work) + args.set
        if not args.relax:
            base.append("loading.relax_duration=0")
        for duration in args.durations:
            r = run(args.cdem, work, base + [f"loading.duration={duration}"])
            if "loading_steps" in r:
                steps = r["loading_steps"]
                transit = r["transit_time"]
                ratio = r["youngs_estimate"] / r["youngs_modulus"]
            else:  # a binary that prints no schedule: the loading ends where the strain stops
                steps = loading_end(os.path.join(work, "run.h5"))
                transit = steps * r["time_step"] / duration
                ratio = math.nan
                steps = f"~{steps}"
            print(f"| {spec} | {r['disks']} | {duration:g} | {transit:.3g} | {steps} | "
                  f"{r['steps']} | {ratio:.3f} | {100 * r['reaction_mismatch']:.2f} | "
                  f"{r['wall']:.1f} |", flush=True)


if __name__ == "__main__":
    main()
