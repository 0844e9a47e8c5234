#!/usr/bin/python3
"""Study-level wall time of each failure solver (issue 8, "Study level"): a study file run
straight through by `cdem study --json` on a fresh folder, once per solver, with every case's
`loading.solver` set to it ("dynamic", the explicit solver, or "quasi-static"). --realisations
runs the first N realisations of each cell instead of the file's count (the realisation ids, and
so the seeds and results, are those of the full study): the wall time of the full study is then
extrapolated linearly from the subset and marked so in the CSV. Rows go to
bench/results/<machine>-study-solvers.csv, replacing any earlier row of the same study, solver
and realisation count.

Usage: bench/study_solvers.py [--study configs/studies/quick.toml] [--solver dynamic]
       [--solver quasi-static] [--realisations N] [--threads 2] [--cdem build/release/app/cdem]"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import tempfile
import tomllib

FIELDS = ["study", "solver", "cells", "realisations_per_cell", "realisations_run", "threads",
          "wall_seconds", "seconds_per_realisation", "failed", "full_study_realisations",
          "full_study_seconds", "extrapolated"]


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise TypeError(f"study files hold no {type(v).__name__} values")


def study_text(study, solver, realisations, folder):
    """The study as TOML again, with config paths made absolute (the copy lives elsewhere), the
    solver appended to every case's `set`, and the realisation count replaced if asked."""
    lines = ["[study]"]
    head = dict(study["study"])
    if realisations:
        head["realisations"] = realisations
    lines += [f"{k} = {toml_value(v)}" for k, v in head.items()]
    for kind in ("case", "variant"):
        for table in study.get(kind, []):
            table = dict(table)
            if kind == "case":
                table["config"] = os.path.normpath(os.path.join(folder, table["config"]))
                table["set"] = list(table.get("set", [])) + [f"loading.solver={solver}"]
            lines.append(f"\n[[{kind}]]")
            lines += [f"{k} = {toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


def machine_name():
    here = os.path.dirname(os.path.abspath(__file__))
    return subprocess.run(["bash", os.path.join(here, "machine_name.sh")], capture_output=True,
                          text=True, check=True).stdout.strip()


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", default="configs/studies/quick.toml")
    ap.add_argument("--solver", action="append", choices=["dynamic", "quasi-static"])
    ap.add_argument("--realisations", type=int, default=0)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--cdem", default="build/release/app/cdem")
    ap.add_argument("--machine", default=None)
    args = ap.parse_args()
    with open(args.study, "rb") as f:
        study = tomllib.load(f)
    cells = len(study.get("case", [])) * max(1, len(study.get("variant", [])))
    full = study["study"]["realisations"]
    per_cell = args.realisations or full
    name = os.path.splitext(os.path.basename(args.study))[0]
    rows = []
    for solver in args.solver or ["dynamic", "quasi-static"]:
        work = tempfile.mkdtemp(prefix=f"cdem_{name}_{solver}_")
        try:
            path = os.path.join(work, "study.toml")
            with open(path, "w") as f:
                f.write(study_text(study, solver, args.realisations,
                                   os.path.dirname(os.path.abspath(args.study))))
            p = subprocess.run([args.cdem, "study", path, "-o", os.path.join(work, "out"),
                                "--threads", str(args.threads), "--json", "--quiet"],
                               capture_output=True, text=True)
            if p.returncode not in (0, 1):
                raise SystemExit(f"cdem study failed ({p.returncode}): {p.stderr[-2000:]}")
            out = json.loads(p.stdout)
        finally:
            shutil.rmtree(work)
        ran = out["ran"]
        per = out["seconds"] / max(ran, 1)
        row = {"study": name, "solver": solver, "cells": cells, "realisations_per_cell": per_cell,
               "realisations_run": ran, "threads": args.threads,
               "wall_seconds": round(out["seconds"], 2),
               "seconds_per_realisation": round(per, 3), "failed": out.get("failed", 0),
               "full_study_realisations": cells * full,
               "full_study_seconds": round(out["seconds"] * full / per_cell, 1),
               "extrapolated": int(per_cell != full)}
        print(f"{name}, {solver}: {ran} realisations in {out['seconds']:.1f} s on "
              f"{args.threads} threads; the full study ({cells * full}): "
              f"{row['full_study_seconds']:.0f} s" + (" (extrapolated)" if per_cell != full
                                                       else ""), flush=True)
        rows.append(row)
    csv_path = os.path.join("bench", "results",
                            f"{args.machine or machine_name()}-study-solvers.csv")
    kept = []
    if os.path.exists(csv_path):
        with open(csv_path, newline="") as f:
            new = {(r["study"], r["solver"], str(r["realisations_per_cell"])) for r in rows}
            kept = [r for r in csv.DictReader(f)
                    if (r["study"], r["solver"], r["realisations_per_cell"]) not in new]
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(kept + rows)
    print(f"written {csv_path}")


if __name__ == "__main__":
    main()
