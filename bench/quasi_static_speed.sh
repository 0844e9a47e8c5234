#!/usr/bin/env bash
# Whole failure runs of configs/cases/single_fibre.toml (10^4 disks): the quasi-static solver
# with each linear-solver strategy and the explicit run on the same realisations
# (bench/quasi_static_speed.cpp), into bench/results/<machine>-quasi-static.csv.
#   bench/quasi_static_speed.sh [--seeds N] [--repeats N] [--no-explicit]
#       [--solvers ldlt_update,ldlt,llt,stale_ldlt,cg] [--orderings amd,nested_dissection]
#       [--output FILE]   (a subset measured apart from the reference CSV)
# The explicit runs take about a minute each at 10^4 disks; ldlt_update 1-4 s, ldlt and llt
# about 18 s, stale_ldlt 24 s (bench/README.md).
set -euo pipefail
cd "$(dirname "$0")/.."
explicit=--explicit
args=()
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --no-explicit) explicit=; shift ;;
    --output) out="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
cmake --preset bench >/dev/null
cmake --build --preset bench --target cdem_quasi_static_speed
machine="$(bench/machine_name.sh)"
out="${out:-bench/results/${machine}-quasi-static.csv}"
build/bench/bench/cdem_quasi_static_speed ${explicit} "${args[@]}" | tee "$out"
echo "written $out"
