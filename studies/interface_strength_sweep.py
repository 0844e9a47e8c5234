#!/usr/bin/python3
"""The single fibre's switch from matrix failure to debonding as the interface weakens
(MODEL.md section 7, issue "Fracture"): runs `cdem run` on the single-fibre case for a range of
interface strengths sigma_c (the same packing seed for all: only sigma_c changes), and records
which mechanism came first and the loads of the first matrix failure and the first interface
damage. Writes a CSV table and a figure of both loads against sigma_c; the switch is where the
two curves cross.

Usage: studies/interface_strength_sweep.py [--cdem build/release/app/cdem]
           [--config configs/cases/single_fibre.toml] [--disks 2500] [--strengths 50e6,...]
           [--jobs 2] [--seed 1] -o OUT_DIR
The fibre radius is scaled with sqrt(disks / 10^4) so that V_f stays that of the case."""
import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys

DEFAULT_STRENGTHS = [100e6, 150e6, 200e6, 250e6, 300e6, 350e6, 400e6, 450e6, 600e6]
# Below ~100 MPa the DDZM law cannot take up G_c = 30 J/m² before D = 0.99 on bonds of 5 um
# disks (cdem says so and names the bond), so the sweep starts there.


def run_one(cdem, config, disks, fibre_radius, strength, seed, out_dir):
    out = os.path.join(out_dir, f"sigma_c_{strength / 1e6:g}MPa.h5")
    command = [cdem, "run", config, "-o", out, "--json", "--seed", str(seed),
               "--set", f"packing.disks={disks}", "--set", f"fibres.radius={fibre_radius}",
               "--set", f"interface.strength={strength}"]
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        return {"interface_strength": strength, "status": "error",
                "message": done.stderr.strip().splitlines()[-1] if done.stderr else ""}
    result = json.loads(done.stdout.strip().splitlines()[-1])
    result["interface_strength"] = strength
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cdem", default="build/release/app/cdem")
    parser.add_argument("--config", default="configs/cases/single_fibre.toml")
    parser.add_argument("--disks", type=int, default=2500)
    parser.add_argument("--case-disks", type=int, default=10000,
                        help="disks of the case the fibre radius is given for")
    parser.add_argument("--case-fibre-radius", type=float, default=44.0,
                        help="fibres.radius of the case [mean radii]")
    parser.add_argument("--strengths", default=",".join(f"{s:g}" for s in DEFAULT_STRENGTHS),
                        help="comma-separated interface strengths [Pa]")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("-o", "--output", required=True, help="output folder")
    args = parser.parse_args()
    strengths = [float(s) for s in args.strengths.split(",")]
    os.makedirs(args.output, exist_ok=True)
    radius = args.case_fibre_radius * math.sqrt(args.disks / args.case_disks)
    os.environ["OMP_NUM_THREADS"] = "1"  # one core per run; the runs are the parallelism
    rows = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=args.jobs) as pool:
        futures = [pool.submit(run_one, args.cdem, args.config, args.disks, radius, s, args.seed,
                               args.output) for s in strengths]
        for k, future in enumerate(concurrent.futures.as_completed(futures), 1):
            row = future.result()
            rows.append(row)
            print(f"[{k}/{len(strengths)}] sigma_c = {row['interface_strength'] / 1e6:g} MPa: "
                  f"{row.get('first_mechanism', row['status'])}", file=sys.stderr)
    rows.sort(key=lambda r: r["interface_strength"])
    columns = ["interface_strength", "status", "first_mechanism", "first_matrix_failure_load",
               "first_interface_onset_load", "first_interface_break_load", "peak_load",
               "failed_disks", "broken_interface_bonds", "main_dissipation", "seconds"]
    table = os.path.join(args.output, "interface_strength_sweep.csv")
    with open(table, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns, extrasaction="ignore")
        writer.writeheader()
        for row in rows:
            writer.writerow({c: row.get(c, "") for c in columns})
    switch = None
    for a, b in zip(rows, rows[1:]):
        if a.get("first_mechanism") == "interface_onset" and b.get("first_mechanism") == "matrix_failure":
            switch = (a["interface_strength"], b["interface_strength"])
    summary = {"disks": args.disks, "seed": args.seed, "switch_between_Pa": switch,
               "rows": len(rows)}
    with open(os.path.join(args.output, "interface_strength_sweep.json"), "w") as f:
        json.dump(summary, f, indent=1)
    plot(rows, os.path.join(args.output, "interface_strength_sweep.png"), switch)
    print(json.dumps(summary))


def plot(rows, path, switch):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    s = [r["interface_strength"] / 1e6 for r in rows]
    def load(r, key):
        v = r.get(key)
        return float("nan") if v is None else v / 1e3
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(s, [load(r, "first_matrix_failure_load") for r in rows], "o-", label="first matrix failure")
    ax.plot(s, [load(r, "first_interface_onset_load") for r in rows], "s-", label="first interface damage")
    ax.plot(s, [load(r, "first_interface_break_load") for r in rows], "^--", label="first interface break")
    if switch:
        ax.axvspan(switch[0] / 1e6, switch[1] / 1e6, color="0.85", label="first mechanism switches")
    ax.set_xlabel("interface strength $\\sigma_c$ [MPa]")
    ax.set_ylabel("load [kN]")
    ax.set_title("Single fibre: which fails first")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=130)


if __name__ == "__main__":
    main()
