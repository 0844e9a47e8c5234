#!/usr/bin/python3
"""Runs shipped cases (configs/cases/NAME.toml) to failure for a set of packing seeds, one
`cdem run --json` each (OMP_NUM_THREADS=1; --jobs runs side by side), and tabulates what each
realisation reports (MODEL.md section 9) with its run time: OUT/cases.csv and OUT/cases.json,
plus OUT/NAME_seedS.h5 (+ .xdmf) and the crack picture OUT/NAME_seedS.png of each run.
A run that fails is a row with its status and message, never the end of the table.

Usage: studies/run_cases.py -o OUT [--cases plate_with_hole,single_fibre,...] [--seeds 1-5]
           [--set key=value ...] [--jobs 2] [--cdem build/release/app/cdem]"""
import argparse
import concurrent.futures
import csv
import json
import os
import subprocess
import sys
import time

CASES = ["plate_with_hole", "three_point_bending", "indentation", "single_fibre", "dense_array",
         "dilute_array"]
COLUMNS = ["case", "seed", "status", "disks", "bonds", "steps", "seconds", "ns_per_bond_step",
           "peak_load", "displacement_at_peak", "first_mechanism", "first_matrix_failure_load",
           "first_interface_onset_load", "first_interface_break_load", "main_dissipation",
           "failed_disks", "broken_matrix_bonds", "broken_interface_bonds", "fracture_energy",
           "interface_energy", "debonded_fraction_at_peak", "energy_balance_error", "cracks",
           "main_crack_disks", "main_crack_length", "main_crack_tortuosity", "main_crack_angle",
           "initiation_x", "initiation_y", "initiation_load", "initiation_on", "initiation_angle",
           "initiation_distance", "message"]


def seeds_of(text):
    out = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            out.extend(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def run(cdem, case, seed, overrides, out_dir):
    stem = os.path.join(out_dir, f"{case}_seed{seed}")
    command = [cdem, "run", os.path.join("configs", "cases", case + ".toml"), "-o", stem + ".h5",
               "--png", stem + ".png", "--json", "--seed", str(seed)]
    for o in overrides:
        command += ["--set", o]
    start = time.monotonic()
    done = subprocess.run(command, capture_output=True, text=True)
    row = {"case": case, "seed": seed}
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        row.update(status="error", message=lines[-1] if lines else f"exit {done.returncode}",
                   seconds=time.monotonic() - start)
        return row
    row.update(json.loads(done.stdout.strip().splitlines()[-1]))
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("--cases", default=",".join(CASES))
    parser.add_argument("--seeds", default="1")
    parser.add_argument("--set", action="append", default=[], dest="overrides")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--cdem", default="build/release/app/cdem")
    args = parser.parse_args()
    os.makedirs(args.output, exist_ok=True)
    os.environ["OMP_NUM_THREADS"] = "1"
    todo = [(c, s) for c in args.cases.split(",") for s in seeds_of(args.seeds)]
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = {pool.submit(run, args.cdem, c, s, args.overrides, args.output): (c, s)
                   for c, s in todo}
        for k, future in enumerate(concurrent.futures.as_completed(futures), 1):
            row = future.result()
            rows.append(row)
            print(f"[{k}/{len(todo)}] {row['case']} seed {row['seed']}: {row['status']} "
                  f"({row.get('seconds', 0):.0f} s)", file=sys.stderr, flush=True)
    rows.sort(key=lambda r: (CASES.index(r["case"]) if r["case"] in CASES else 99, r["seed"]))
    with open(os.path.join(args.output, "cases.csv"), "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({c: row.get(c, "") for c in COLUMNS})
    with open(os.path.join(args.output, "cases.json"), "w") as f:
        json.dump(rows, f, indent=1)
    failed = [r for r in rows if r["status"] in ("error", "unstable")]
    print(f"{len(rows)} runs, {len(failed)} errors or unstable; table in "
          f"{os.path.join(args.output, 'cases.csv')}")


if __name__ == "__main__":
    main()
