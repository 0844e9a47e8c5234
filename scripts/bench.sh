#!/usr/bin/env bash
# Builds and runs the core's benchmark suite (bench/README.md): the medians of five repetitions of
# the time-step benchmarks go to bench/results/<machine>.csv, one run of the packing benchmark
# (BM_Packing) to bench/results/<machine>-packing.csv, <machine> being the CPU model and the
# number of CPUs, e.g. amd-epyc-2cpu. Extra arguments go to a single cdem_bench run (e.g.
# --benchmark_filter=FullStep) and send its CSV to build/bench/<machine>.csv instead;
# CDEM_BENCH_MACHINE overrides the machine name, CDEM_BENCH_JOBS the build parallelism.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"

scripts/setup-debian.sh
cmake --preset bench
# Only the benchmark and what it links: the app and the I/O library are not needed here.
cmake --build build/bench -j "${CDEM_BENCH_JOBS:-2}" --target cdem_bench

machine="$("$root/bench/machine_name.sh")"


# Other processes share the caches and, on virtual machines, often the physical core: a busy
# machine makes every number larger. Say so rather than let it pass unnoticed. The load average
# lags by a minute, so the CPUs' busy share over the last two seconds is what decides the warning.
cpu_ticks() { awk '/^cpu / { print $2 + $3 + $4 + $5 + $6 + $7 + $8 + $9, $5 + $6 }' /proc/stat; }
read -r total0 idle0 < <(cpu_ticks)
sleep 2
read -r total1 idle1 < <(cpu_ticks)
busy="$(awk -v t=$((total1 - total0)) -v i=$((idle1 - idle0)) 'BEGIN { printf "%.0f", t ? 100 * (t - i) / t : 0 }')"
read -r load1 _ < /proc/loadavg
echo "bench: machine ${machine}, CPUs ${busy}% busy, load average ${load1} before the run"
if [ "$busy" -gt 10 ]; then
  echo "bench: warning: the machine is busy; timings will be pessimistic" >&2
fi

# run_bench <csv> <cdem_bench arguments...>: the CSV replaces <csv> only when benchmarks ran.
# Benchmark context (CPU, caches, load) goes to stderr, the CSV to stdout.
tmp=""
trap 'rm -f "$tmp"' EXIT
run_bench() {
  local out="$1"
  shift
  mkdir -p "$(dirname "$out")"
  tmp="$(mktemp "${out}.XXXXXX")"
  build/bench/bench/cdem_bench --benchmark_format=csv "$@" > "$tmp"
  if [ "$(wc -l < "$tmp")" -lt 2 ]; then
    echo "bench: no benchmark ran; ${out} left as it was" >&2
    exit 1
  fi
  mv "$tmp" "$out"
  tmp=""
  echo "bench: wrote ${out}"
  outputs+=("$out")
}

# Google Benchmark's CSV reporter takes its columns from the first benchmark and aborts on a
# counter it has not seen, so benchmarks with different counters (the time step's and the
# packing's) cannot share a CSV: they run as two groups, into two files.
step_flags=(--benchmark_repetitions=5 --benchmark_report_aggregates_only=true
            --benchmark_min_time=0.5)
outputs=()
if [ $# -eq 0 ]; then
  run_bench "bench/results/${machine}.csv" --benchmark_filter=-BM_Packing "${step_flags[@]}"
  # One packing per size (the benchmark fixes one iteration): the 40 000-disk one alone takes
  # about 40 s, and the run-to-run spread is small next to the growth with N that it measures.
  run_bench "bench/results/${machine}-packing.csv" --benchmark_filter=BM_Packing
else
  # A run with extra arguments (a filter, other repetitions) is not the reference set of
  # numbers: it goes to the build directory and leaves the committed results alone. Its filter
  # must not select BM_Packing together with the other benchmarks (see above).
  run_bench "build/bench/${machine}.csv" "${step_flags[@]}" "$@"
fi

python3 - "${outputs[@]}" <<'EOF'
import csv
import sys


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def step_table(rows):
    groups = {}
    for r in rows:
        name = r["name"]
        for agg in ("median", "cv"):
            if name.endswith("_" + agg):
                groups.setdefault(name[: -len(agg) - 1], {})[agg] = r
    print(f"{'benchmark':<14} {'lattice':>9} {'disks':>7} {'bonds':>7} {'time/step':>12} "
          f"{'ns/bond-step':>12} {'ns/disk-step':>12} {'cv':>6}")
    for name, aggs in groups.items():
        med = aggs.get("median")
        if med is None:
            continue
        parts = name.split("/")
        dims = {k: v for k, v in (p.split(":") for p in parts[1:] if ":" in p)}
        if not dims and len(parts) > 1 and parts[1].isdigit():
            # BM_Step/<disks>: the square lattice of that many disks (n² - floor(n/2))
            side = next((n for n in range(2, int(parts[1])) if n * n - n // 2 == int(parts[1])), "?")
            dims = {"columns": side, "rows": side}
        lattice = f"{dims.get('columns', '?')}x{dims.get('rows', '?')}"
        cv = aggs.get("cv")
        # The counters' cv: Google Benchmark 1.7 scales the time columns of _cv rows like times.
        cv_text = f"{100 * float(cv['ns_per_bond_step']):.1f}%" if cv else "-"
        print(f"{parts[0]:<14} {lattice:>9} {float(med['disks']):>7.0f} {float(med['bonds']):>7.0f} "
              f"{float(med['real_time']):>9.0f} {med['time_unit']:<2} "
              f"{float(med['ns_per_bond_step']):>12.1f} {float(med['ns_per_disk_step']):>12.1f} "
              f"{cv_text:>6}")
    print("(medians over the repetitions, wall-clock time; cv: coefficient of variation over them)")


def packing_table(rows):
    # Single runs (no aggregates), or the medians when repetitions were asked for.
    medians = [r for r in rows if r["name"].endswith("_median")]
    rows = medians or [r for r in rows if not r["name"].rsplit("_", 1)[-1] in ("mean", "stddev", "cv")]
    print(f"{'disks':>7} {'time':>9} {'collisions/disk':>15} {'compacity':>9} {'us/disk':>8} "
          f"{'ns/(N log2 N)':>13} {'vs first':>8}")
    first = None
    for r in rows:
        n = float(r["disks"])
        norm = float(r["ns_per_n_log2_n"])
        first = first or norm
        print(f"{n:>7.0f} {float(r['real_time']):>7.2f} {r['time_unit']:<1} "
              f"{float(r['collisions_per_disk']):>15.1f} {float(r['compacity']):>9.4f} "
              f"{float(r['us_per_disk']):>8.1f} {norm:>13.1f} {norm / first:>8.2f}")
    print("(wall-clock time; ns/(N log2 N) stays flat when the generator is N log N)")


for path in sys.argv[1:]:
    rows = read(path)
    if not rows:
        continue
    print(f"\n{path}:")
    if "bonds" in rows[0]:
        step_table(rows)
    elif "collisions_per_disk" in rows[0]:
        packing_table(rows)
EOF
