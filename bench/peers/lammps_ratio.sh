#!/usr/bin/env bash
# Peer yardstick (bench/README.md, "Peer yardstick: LAMMPS"): the time per bond-step of cdem's full
# explicit step (BM_Step/<disks>, cohesive Euler–Bernoulli beams) over that of LAMMPS on the same
# lattice with harmonic central bonds, both measured in the same run, interleaved.
#
#   bench/peers/lammps_ratio.sh [--disks N] [--steps S] [--repeats K] [--csv FILE]
#
# --disks   disks of the square triangular lattice (n columns, n rows: n² - floor(n/2) disks); the
#           nearest such lattice is used and both counts are printed. Default 40000 (-> 39 900).
# --steps   LAMMPS steps per timed run; default: a loop of about 4 s at 10 ns/bond-step.
# --repeats rounds of (LAMMPS, cdem), interleaved; medians over them. Default 5.
# --csv     where the per-round figures go; default bench/results/<machine>-peers.csv when no
#           option was given (the reference run), build/bench/<machine>-peers.csv otherwise.
#
# LAMMPS comes from Debian (scripts/setup-debian.sh --peers); it is not part of cdem. The last
# line printed is "ratio X": cdem ns/bond-step ÷ LAMMPS ns/bond-step, two decimals.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$root"
py=/usr/bin/python3

disks=40000
steps=""
repeats=5
csv=""
reference=1
usage() { sed -n '6,14p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while [ $# -gt 0 ]; do
  case "$1" in
    --disks) disks="${2:?}"; reference=0; shift 2 ;;
    --steps) steps="${2:?}"; reference=0; shift 2 ;;
    --repeats) repeats="${2:?}"; reference=0; shift 2 ;;
    --csv) csv="${2:?}"; shift 2 ;;
    -h|--help) usage ;;
    *) echo "lammps_ratio: unknown argument $1" >&2; usage ;;
  esac
done
for v in "$disks" "$repeats" ${steps:+"$steps"}; do
  [[ "$v" =~ ^[1-9][0-9]*$ ]] || { echo "lammps_ratio: not a positive integer: $v" >&2; exit 2; }
done

lmp=""
for name in lmp lmp_serial lmp_stable; do
  if command -v "$name" > /dev/null; then lmp="$(command -v "$name")"; break; fi
done
if [ -z "$lmp" ]; then
  echo "lammps_ratio: LAMMPS is not installed (no lmp, lmp_serial or lmp_stable on PATH);" \
       "install Debian's lammps package with: scripts/setup-debian.sh --peers" >&2
  exit 3
fi

machine="$("$root/bench/machine_name.sh")"
if [ -z "$csv" ]; then
  if [ "$reference" = 1 ]; then csv="bench/results/${machine}-peers.csv"; else csv="build/bench/${machine}-peers.csv"; fi
fi

# The square lattice nearest to the requested size, and its exact counts.
read -r side lattice_disks < <("$py" - "$disks" <<'EOF'
import sys
want = int(sys.argv[1])
count = lambda n: (n + 1) // 2 * n + n // 2 * (n - 1)
n = min(range(2, 4 * int(want ** 0.5) + 4), key=lambda n: (abs(count(n) - want), n))
print(n, count(n))
EOF
)

# cdem's benchmark, built if needed (the bench preset: release flags). Ninja does nothing when it
# is up to date.
if [ ! -f build/bench/build.ninja ]; then
  cmake --preset bench > /dev/null
fi
nice -n 19 cmake --build build/bench -j "${CDEM_BENCH_JOBS:-1}" --target cdem_bench > /dev/null
bench=build/bench/bench/cdem_bench

work="$(mktemp -d "${TMPDIR:-/tmp}/cdem-peers.XXXXXX")"
trap 'rm -rf "$work"' EXIT
read -r _ lattice_disks_lmp _ lattice_bonds_lmp < <("$py" bench/peers/lattice_data.py "$side" "$work/lattice.data")
if [ "$lattice_disks_lmp" != "$lattice_disks" ]; then
  echo "lammps_ratio: the LAMMPS lattice has $lattice_disks_lmp disks, cdem's $lattice_disks" >&2
  exit 1
fi
if [ -z "$steps" ]; then
  # About 4 s of LAMMPS loop at 10 ns per bond-step (about what this VM gives), in hundreds of
  # steps, so that the loop stays above 2 s on a faster or quieter machine.
  steps=$(( (4000000000 / (10 * lattice_bonds_lmp) + 99) / 100 * 100 ))
  [ "$steps" -ge 200 ] || steps=200
fi

# The LAMMPS input: cdem's lattice (lattice_data.py) in lj units, bond length 1, mass 1.
# boundary s s p: free, shrink-wrapped edges in x and y as cdem's specimen has (z is periodic, as
# LAMMPS requires in 2D). No pair forces: pair_style zero with a cutoff below the bond length keeps
# the neighbour list empty, as cdem's bonded step has no contacts. special_bonds 0 1 1: only 1-2
# neighbours are excluded, the 1-3 and 1-4 lists LAMMPS would otherwise keep are not built.
# Random velocities (temperature 1e-4, momentum and spin removed) load every bond. 200 warm-up
# steps, then the timed run; thermo 0 prints only at the start and end of each run.
cat > "$work/in.lattice" <<'EOF'
units           lj
dimension       2
boundary        s s p
atom_style      bond
read_data       ${data}
special_bonds   lj/coul 0.0 1.0 1.0
pair_style      zero 0.5
pair_coeff      * *
bond_style      harmonic
bond_coeff      1 50.0 1.0
neighbor        0.3 bin
neigh_modify    every 1 delay 0 check yes
comm_modify     cutoff 2.0
velocity        all create 1.0e-4 20243 dist uniform mom yes rot yes
fix             1 all nve
fix             2 all enforce2d
timestep        0.005
thermo          0
run             200
run             ${steps}
EOF

# CPU busy share (all CPUs, percent) over a window, from /proc/stat.
cpu_ticks() { awk '/^cpu / { print $2 + $3 + $4 + $5 + $6 + $7 + $8 + $9, $5 + $6 }' /proc/stat; }
busy_since() {
  local t1 i1
  read -r t1 i1 < <(cpu_ticks)
  awk -v t=$((t1 - $1)) -v i=$((i1 - $2)) 'BEGIN { printf "%.0f", t ? 100 * (t - i) / t : 0 }'
}
read -r t0 i0 < <(cpu_ticks)
sleep 2
idle_busy="$(busy_since "$t0" "$i0")"
read -r load1 _ < /proc/loadavg
lmp_version="$("$lmp" -h 2>/dev/null | sed -n '2p' | sed -E 's/^Large-scale Atomic\/Molecular Massively Parallel Simulator - //')"
echo "peers: machine ${machine}, $(nproc) CPUs ${idle_busy}% busy over 2 s before the run, load average ${load1}"
echo "peers: lattice ${side}x${side}: ${lattice_disks} disks, ${lattice_bonds_lmp} bonds (cdem and LAMMPS alike)"
echo "peers: LAMMPS ${lmp} (${lmp_version}), ${steps} timed steps; cdem BM_Step/${lattice_disks}; ${repeats} rounds"

# BM_BeamForces (clear + beam loop) exists for the registered lattices only; run it with the step
# when it does, for the split between the bond loop and the rest of the step.
filter="^BM_Step/${lattice_disks}/"
case "$side" in 100|200|400) filter="${filter}|^BM_BeamForces/columns:${side}/rows:${side}/" ;; esac

mkdir -p "$(dirname "$csv")"
rows="$work/rows.csv"
echo "round,code,benchmark,disks,bonds,steps,seconds,ns_per_bond_step,ns_per_bond_step_bond_loop,cpu_share_pct,cpus_busy_pct,load1" > "$rows"
for ((k = 1; k <= repeats; ++k)); do
  read -r t0 i0 < <(cpu_ticks)
  OMP_NUM_THREADS=1 "$lmp" -in "$work/in.lattice" -var data "$work/lattice.data" -var steps "$steps" \
    -log none -nocite -screen "$work/lammps.out" > /dev/null
  busy="$(busy_since "$t0" "$i0")"
  read -r load1 _ < /proc/loadavg
  # The last run's "Loop time of X on 1 procs for S steps with N atoms" and its Bond row.
  "$py" - "$work/lammps.out" "$k" "$steps" "$lattice_disks" "$lattice_bonds_lmp" "$busy" "$load1" >> "$rows" <<'EOF'
import re
import sys
path, k, steps, disks, bonds, busy, load = sys.argv[1:]
text = open(path).read()
loops = re.findall(r"Loop time of (\S+) on 1 procs for (\d+) steps with (\d+) atoms", text)
if not loops or loops[-1][1] != steps or loops[-1][2] != disks:
    sys.exit(f"lammps_ratio: no timed loop of {steps} steps with {disks} atoms in LAMMPS's output")
bond = re.findall(r"^Bond\s*\|\s*\S+\s*\|\s*(\S+)", text, re.M)
share = re.findall(r"^(\S+)% CPU use with", text, re.M)
seconds = float(loops[-1][0])
if seconds < 2.0:
    print(f"lammps_ratio: warning: LAMMPS's loop took {seconds:.2f} s, under 2 s; "
          "give more --steps", file=sys.stderr)
per = 1e9 / (int(steps) * int(bonds))
print(f"{k},lammps,bond_style harmonic,{disks},{bonds},{steps},{seconds:.6g},{seconds * per:.4f},"
      f"{float(bond[-1]) * per:.4f},{float(share[-1]):.1f},{busy},{load}")
EOF
  read -r t0 i0 < <(cpu_ticks)
  CDEM_BENCH_STEP_DISKS="$lattice_disks" "$bench" --benchmark_filter="$filter" \
    --benchmark_format=csv --benchmark_min_time=2 > "$work/cdem.csv" 2> "$work/cdem.err"
  busy="$(busy_since "$t0" "$i0")"
  read -r load1 _ < /proc/loadavg
  "$py" - "$work/cdem.csv" "$k" "$busy" "$load1" >> "$rows" <<'EOF'
import csv
import sys
path, k, busy, load = sys.argv[1:]
lines = open(path).read().splitlines()
start = next(i for i, l in enumerate(lines) if l.startswith("name,"))
got = {r["name"].split("/")[0]: r for r in csv.DictReader(lines[start:])}
if "BM_Step" not in got or got["BM_Step"]["error_occurred"] == "true":
    sys.exit("lammps_ratio: BM_Step did not run: " + (got.get("BM_Step") or {}).get("error_message", ""))
s = got["BM_Step"]
loop = got.get("BM_BeamForces")
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[s["time_unit"]]
seconds = float(s["real_time"]) * scale * int(s["iterations"])
print(f"{k},cdem,{s['name']},{float(s['disks']):.0f},{float(s['bonds']):.0f},{s['iterations']},"
      f"{seconds:.6g},{float(s['ns_per_bond_step']):.4f},"
      f"{float(loop['ns_per_bond_step']) if loop else float('nan'):.4f},"
      f"{100 * float(s['cpu_time']) / float(s['real_time']):.1f},{busy},{load}")
EOF
  tail -n 2 "$rows" | awk -F, '{ printf "peers: round %s %-6s %8.2f ns/bond-step  (CPU %s%% of wall time; all CPUs %s%% busy)\n", $1, $2, $8, $10, $11 }'
done
cp "$rows" "$csv"
echo "peers: wrote ${csv}"

"$py" - "$csv" <<'EOF'
import csv
import statistics
import sys
rows = list(csv.DictReader(open(sys.argv[1])))
def med(code, key):
    return statistics.median(float(r[key]) for r in rows if r["code"] == code)
def spread(code, key):
    v = [float(r[key]) for r in rows if r["code"] == code]
    return min(v), max(v)
print()
print(f"{'':<34} {'median':>8} {'min':>8} {'max':>8}  ns/bond-step")
for code, label in (("cdem", "cdem beam step (BM_Step)"), ("lammps", "LAMMPS harmonic-bond step")):
    lo, hi = spread(code, "ns_per_bond_step")
    print(f"{label:<34} {med(code, 'ns_per_bond_step'):>8.2f} {lo:>8.2f} {hi:>8.2f}")
for code, label in (("cdem", "  cdem bond loop (BM_BeamForces)"), ("lammps", "  LAMMPS Bond section")):
    v = [float(r["ns_per_bond_step_bond_loop"]) for r in rows if r["code"] == code]
    if all(x == x for x in v):
        print(f"{label:<34} {statistics.median(v):>8.2f} {min(v):>8.2f} {max(v):>8.2f}")
busy = [int(r["cpus_busy_pct"]) for r in rows]
share = [float(r["cpu_share_pct"]) for r in rows]
print(f"(medians over {len(rows) // 2} interleaved rounds, wall time; all CPUs {min(busy)}-{max(busy)}% "
      f"busy during the rounds, the benchmark being one CPU's worth; the timed process had the CPU "
      f"{min(share):.0f}-{max(share):.0f}% of its wall time)")
ratios = [float(c["ns_per_bond_step"]) / float(l["ns_per_bond_step"])
          for c, l in zip((r for r in rows if r["code"] == "cdem"), (r for r in rows if r["code"] == "lammps"))]
print(f"per-round ratios: {' '.join(f'{x:.2f}' for x in ratios)}; target <= 1.5")
print(f"ratio {med('cdem', 'ns_per_bond_step') / med('lammps', 'ns_per_bond_step'):.2f}")
EOF
