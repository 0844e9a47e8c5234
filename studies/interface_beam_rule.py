#!/usr/bin/python3
"""The fibre-matrix interface beam rule (interface.beam: series or harmonic) measured on the
shipped fibre cases, over `cdem pack --json` and `cdem run --json`.

elastic: the static macro modulus E_M and Poisson ratio of the dilute and dense arrays at several
fibre radii under both rules, against the 2D Hashin-Shtrikman bounds of the two phases'
plane-stress moduli, both the nominal ones (the material files' targets) and the ones the same
packing gives with every disk of one phase (which removes the packing's own scatter, about 1 %).
Each (case, radius, seed) is packed once (packing.seed = fibres.seed = seed) and every run
reads that packing file, so the rules see the same disks and bonds.

failure: the single fibre and the two arrays loaded to failure with the quasi-static solver, a
weak (150 MPa) and a strong (450 MPa) interface under both rules: first mechanism, broken
interface bonds, debonded fraction at peak, interface and fracture energy.

Writes OUT/interface_beam_elastic.csv and OUT/interface_beam_failure.csv (one row per run) and
prints the mean (std) per cell, the tables of README.md.

Usage: studies/interface_beam_rule.py [-o studies/results] [--part elastic,failure]
           [--seeds 1-5] [--radii 6,10,15] [--failure-seeds 1-4] [--jobs 2]
           [--cdem build/release/app/cdem] [--tables]
--tables prints the tables of the CSVs already in OUT without running anything."""
import argparse
import concurrent.futures
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile

RULES = ["series", "harmonic"]
ARRAYS = ["dilute_array", "dense_array"]
FAILURE_CASES = ["single_fibre", "dilute_array", "dense_array"]
STRENGTHS = [150e6, 450e6]
ALUMINA = "configs/materials/alumina.toml"
ALUMINIUM = "configs/materials/aluminium.toml"
# The phases' macro targets (configs/calibration/*.toml): alumina matrix, aluminium fibres.
MATRIX = (370e9, 0.22)
FIBRE = (70e9, 0.33)


def seeds_of(text):
    out = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        out.extend(range(int(a), int(b or a) + 1))
    return out


def plane_moduli(youngs, poisson):
    """2D bulk (area) and shear moduli of a plane-stress phase."""
    return youngs / (2.0 * (1.0 - poisson)), youngs / (2.0 * (1.0 + poisson))


def hashin_shtrikman_2d(stiff, soft, soft_fraction):
    """The 2D HS bounds on (E, nu) of an isotropic two-phase composite, each phase (E, nu),
    `stiff` stiffer in both bulk and shear. Returns (lower E, upper E, lower nu, upper nu) with E
    and nu of each bound from its bounds on K and G (E = 4KG/(K + G) grows with both)."""
    k1, g1 = plane_moduli(*stiff)
    k2, g2 = plane_moduli(*soft)
    f2 = soft_fraction
    f1 = 1.0 - f2

    def bound(ka, ga, kb, gb, fb):
        fa = 1.0 - fb
        k = ka + fb / (1.0 / (kb - ka) + fa / (ka + ga))
        g = ga + fb / (1.0 / (gb - ga) + fa * (ka + 2.0 * ga) / (2.0 * ga * (ka + ga)))
        return 4.0 * k * g / (k + g), (k - g) / (k + g)

    upper, nu_upper = bound(k1, g1, k2, g2, f2)
    lower, nu_lower = bound(k2, g2, k1, g1, f1)
    return lower, upper, nu_lower, nu_upper


def cdem_json(command):
    done = subprocess.run(command, capture_output=True, text=True)
    if done.returncode != 0:
        lines = done.stderr.strip().splitlines()
        raise RuntimeError(f"{' '.join(command)}: {lines[-1] if lines else done.returncode}")
    return json.loads(done.stdout.strip().splitlines()[-1])


def pack(cdem, case, seed, overrides, folder, tag):
    path = os.path.join(folder, f"{tag}_packing.h5")
    command = [cdem, "pack", f"configs/cases/{case}.toml", "-o", path, "--json", "--seed",
               str(seed), "--set", f"fibres.seed={seed}"]
    for o in overrides:
        command += ["--set", o]
    return path, cdem_json(command)


def run(cdem, case, packing, overrides, folder, tag):
    command = [cdem, "run", f"configs/cases/{case}.toml", "-o",
               os.path.join(folder, f"{tag}.h5"), "--json", "-q", "--set",
               "specimen.kind=file", "--set", f"specimen.file={packing}"]
    for o in overrides:
        command += ["--set", o]
    return cdem_json(command)


ELASTIC = ["loading.protocol=elastic", "loading.solver=static"]


def elastic_cell(cdem, case, radius, seed, folder):
    """One packing: both rules, then all matrix and all fibre on the same disks."""
    tag = f"{case}_r{radius:g}_s{seed}"
    packing, quality = pack(cdem, case, seed, [f"fibres.radius={radius:g}"], folder, tag)
    f = quality["fibre_fraction"]
    row = {"case": case, "fibre_radius": radius, "seed": seed, "disks": quality["n_particles"],
           "fibres": quality["n_fibres"], "fibre_fraction": f,
           "fibre_fraction_circles": quality["fibre_fraction_circles"]}
    for rule in RULES:
        r = run(cdem, case, packing, ELASTIC + [f"interface.beam={rule}"], folder, f"{tag}_{rule}")
        row[f"E_{rule}"] = r["youngs_modulus"]
        row[f"nu_{rule}"] = r["poisson_ratio"]
    one_phase = {"matrix": [f"fibre.file={ALUMINA}"], "fibre": [f"matrix.file={ALUMINIUM}"]}
    phases = {}
    for phase, override in one_phase.items():
        r = run(cdem, case, packing, ELASTIC + override, folder, f"{tag}_{phase}")
        phases[phase] = (r["youngs_modulus"], r["poisson_ratio"])
        row[f"E_all_{phase}"], row[f"nu_all_{phase}"] = phases[phase]
    for name, (stiff, soft) in {"nominal": (MATRIX, FIBRE),
                                "packing": (phases["matrix"], phases["fibre"])}.items():
        lower, upper, nu_lower, nu_upper = hashin_shtrikman_2d(stiff, soft, f)
        row[f"hs_lower_{name}"], row[f"hs_upper_{name}"] = lower, upper
        for rule in RULES:
            row[f"above_upper_{name}_{rule}"] = row[f"E_{rule}"] / upper - 1.0
    return row


FAILURE_KEYS = ["status", "peak_load", "first_mechanism", "first_matrix_failure_load",
                "first_interface_onset_load", "first_interface_break_load", "main_dissipation",
                "failed_disks", "broken_matrix_bonds", "broken_interface_bonds",
                "debonded_fraction_at_peak", "interface_energy", "fracture_energy",
                "energy_balance_error", "seconds"]


def failure_cell(cdem, case, seed, folder):
    packing, quality = pack(cdem, case, seed, [], folder, f"{case}_s{seed}")
    rows = []
    for strength in STRENGTHS:
        for rule in RULES:
            overrides = ["loading.solver=quasi-static", f"interface.strength={strength:g}",
                         f"interface.beam={rule}"]
            r = run(cdem, case, packing, overrides, folder,
                    f"{case}_s{seed}_{strength:g}_{rule}")
            row = {"case": case, "seed": seed, "interface_strength": strength, "rule": rule,
                   "fibre_fraction": quality["fibre_fraction"]}
            row.update({k: r.get(k) for k in FAILURE_KEYS})
            rows.append(row)
    return rows


def write_csv(path, rows):
    columns = list(rows[0].keys())
    with open(path, "w", newline="") as out:
        writer = csv.DictWriter(out, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow(row)


def read_csv(path):
    def value(text):
        try:
            return float(text)
        except ValueError:
            return text if text else None
    with open(path, newline="") as f:
        return [{k: value(v) for k, v in row.items()} for row in csv.DictReader(f)]


def mean_std(values, scale=1.0, digits=3):
    values = [v * scale for v in values if v is not None]
    if not values:
        return "-"
    m = statistics.fmean(values)
    s = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{m:.{digits}g} ({s:.{digits - 1}g})" if abs(m) >= 1e-3 or m == 0 else f"{m:.3g}"


def pct(values):
    values = [100.0 * v for v in values]
    m = statistics.fmean(values)
    s = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{m:+.2f} ({s:.2f})"


def print_elastic(rows):
    print("| case | r_f [R] | V_f | E_M series [GPa] | E_M harmonic [GPa] | HS bounds [GPa] "
          "| series - HS upper | harmonic - HS upper | same packing: series | harmonic |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for case in ARRAYS:
        for radius in sorted({r["fibre_radius"] for r in rows}):
            cell = [r for r in rows if r["case"] == case and r["fibre_radius"] == radius]
            if not cell:
                continue
            col = lambda k: [r[k] for r in cell]
            bounds = (f"{statistics.fmean(col('hs_lower_nominal')) / 1e9:.1f}-"
                      f"{statistics.fmean(col('hs_upper_nominal')) / 1e9:.1f}")
            print(f"| {case} | {radius:g} | {statistics.fmean(col('fibre_fraction')):.3f} "
                  f"| {mean_std(col('E_series'), 1e-9, 4)} | {mean_std(col('E_harmonic'), 1e-9, 4)} "
                  f"| {bounds} | {pct(col('above_upper_nominal_series'))} % "
                  f"| {pct(col('above_upper_nominal_harmonic'))} % "
                  f"| {pct(col('above_upper_packing_series'))} % "
                  f"| {pct(col('above_upper_packing_harmonic'))} % |")


def print_failure(rows):
    print("| case | sigma_c [MPa] | rule | interface onset first | broken interface bonds "
          "| debonded at peak [%] | interface energy [mJ] | fracture energy [mJ] | peak load [kN] |")
    print("|---|---|---|---|---|---|---|---|---|")
    for case in FAILURE_CASES:
        for strength in STRENGTHS:
            for rule in RULES:
                cell = [r for r in rows if r["case"] == case and
                        r["interface_strength"] == strength and r["rule"] == rule]
                if not cell:
                    continue
                col = lambda k: [r[k] for r in cell]
                first = sum(r["first_mechanism"] == "interface_onset" for r in cell)
                print(f"| {case} | {strength / 1e6:g} | {rule} | {first}/{len(cell)} "
                      f"| {mean_std(col('broken_interface_bonds'))} "
                      f"| {mean_std(col('debonded_fraction_at_peak'), 100.0)} "
                      f"| {mean_std(col('interface_energy'), 1e3)} "
                      f"| {mean_std(col('fracture_energy'), 1e3)} "
                      f"| {mean_std(col('peak_load'), 1e-3)} |")


def in_parallel(jobs, function, tasks):
    results = []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(function, *t) for t in tasks]
        for k, future in enumerate(concurrent.futures.as_completed(futures), 1):
            results.append(future.result())
            print(f"[{k}/{len(tasks)}]", file=sys.stderr, flush=True)
    return results


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("-o", "--output", default="studies/results")
    parser.add_argument("--part", default="elastic,failure")
    parser.add_argument("--seeds", default="1-5")
    parser.add_argument("--radii", default="6,10,15")
    parser.add_argument("--failure-seeds", default="1-4")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--cdem", default="build/release/app/cdem")
    parser.add_argument("--tables", action="store_true",
                        help="print the tables of the CSVs already in OUT, run nothing")
    args = parser.parse_args()
    if args.tables:
        print_elastic(read_csv(os.path.join(args.output, "interface_beam_elastic.csv")))
        print_failure(read_csv(os.path.join(args.output, "interface_beam_failure.csv")))
        return
    os.makedirs(args.output, exist_ok=True)
    os.environ["OMP_NUM_THREADS"] = "1"
    parts = args.part.split(",")
    with tempfile.TemporaryDirectory() as folder:
        if "elastic" in parts:
            tasks = [(args.cdem, c, float(r), s, folder) for c in ARRAYS
                     for r in args.radii.split(",") for s in seeds_of(args.seeds)]
            rows = in_parallel(args.jobs, elastic_cell, tasks)
            rows.sort(key=lambda r: (r["case"], r["fibre_radius"], r["seed"]))
            write_csv(os.path.join(args.output, "interface_beam_elastic.csv"), rows)
            print_elastic(rows)
        if "failure" in parts:
            tasks = [(args.cdem, c, s, folder) for c in FAILURE_CASES
                     for s in seeds_of(args.failure_seeds)]
            rows = [r for cell in in_parallel(args.jobs, failure_cell, tasks) for r in cell]
            rows.sort(key=lambda r: (r["case"], r["interface_strength"], r["rule"], r["seed"]))
            write_csv(os.path.join(args.output, "interface_beam_failure.csv"), rows)
            print_failure(rows)


if __name__ == "__main__":
    main()
