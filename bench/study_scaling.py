#!/usr/bin/python3
"""The study runner's whole-run figures (issue 6): the quick study straight through with 1 and
with 2 threads (fresh folders, `cdem study --json`), its wall time, realisations per minute, the
parallel efficiency rate(2) / (2 rate(1)), and the runner's overhead: the wall time not spent
inside realisations, (wall × threads_used − Σ run time) / (wall × threads_used), which covers
process start, the folder checks, writing the records (fsync included) and the merge. Each
thread count runs --repeat times; the medians go to bench/results/<machine>-study.csv.

Usage: bench/study_scaling.py [--study configs/studies/quick.toml] [--repeat 1]
       [--cdem build/release/app/cdem] [--machine NAME]"""
import argparse
import csv
import json
import os
import re
import shutil
import statistics
import subprocess
import tempfile


def machine_name():
    model = "unknown"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.lower().startswith("model name"):
                model = line.split(":", 1)[1]
                break
    model = re.sub(r"\((r|tm)\)", "", model.lower())
    model = re.sub(r"(^|[^a-z0-9])(cpu|processor)([^a-z0-9]|$)", r"\1\3", model)
    model = re.sub(r"[^a-z0-9]+", "-", model).strip("-")[:48].rstrip("-")
    return f"{model}-{os.cpu_count()}cpu"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--study", default="configs/studies/quick.toml")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--cdem", default="build/release/app/cdem")
    ap.add_argument("--machine", default=machine_name())
    args = ap.parse_args()
    rows = []
    for threads in (1, 2):
        runs = []
        for k in range(args.repeat):
            folder = tempfile.mkdtemp(prefix=f"cdem_study_{threads}t_")
            p = subprocess.run([args.cdem, "study", args.study, "-o", folder, "--threads",
                                str(threads), "--json", "--quiet"],
                               capture_output=True, text=True, check=True,
                               env=dict(os.environ, OMP_NUM_THREADS="1"))
            out = json.loads(p.stdout)
            shutil.rmtree(folder)
            busy = out["busy_seconds"]
            used = min(threads, out["ran"])
            overhead = (out["seconds"] * used - busy) / (out["seconds"] * used)
            runs.append((out["seconds"], out["ran"], busy, overhead))
            print(f"threads {threads} run {k + 1}: {out['ran']} realisations in "
                  f"{out['seconds']:.1f} s, busy {busy:.1f} s, overhead {100 * overhead:.2f} %",
                  flush=True)
        wall = statistics.median(r[0] for r in runs)
        ran = runs[0][1]
        rows.append({"threads": threads, "realisations": ran, "wall_seconds": round(wall, 2),
                     "per_minute": round(60 * ran / wall, 3),
                     "busy_seconds": round(statistics.median(r[2] for r in runs), 2),
                     "runner_overhead": round(statistics.median(r[3] for r in runs), 5)})
    efficiency = rows[1]["per_minute"] / (2 * rows[0]["per_minute"])
    for r in rows:
        r["efficiency_vs_1_thread"] = round(r["per_minute"] / (r["threads"] *
                                                               rows[0]["per_minute"]), 4)
    path = os.path.join("bench", "results", f"{args.machine}-study.csv")
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print(f"parallel efficiency 1 -> 2 threads: {100 * efficiency:.1f} %; written {path}")


if __name__ == "__main__":
    main()
