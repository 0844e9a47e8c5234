#!/usr/bin/env bash
# Prints the name under which benchmark results of this machine are kept (bench/results/NAME*.csv):
# the CPU model and the number of CPUs, lower case, e.g. amd-epyc-2cpu; CDEM_BENCH_MACHINE
# chooses another name (sanitised the same way). Used by scripts/bench.sh and
# bench/peers/lammps_ratio.sh.
set -euo pipefail
sanitise() {
  tr '[:upper:]' '[:lower:]' |
    sed -E 's/\((r|tm)\)//g; s/(^|[^a-z0-9])(cpu|processor)([^a-z0-9]|$)/\1\3/g' |
    sed -E 's/[^a-z0-9]+/-/g; s/^-+//; s/-+$//' | cut -c1-48 | sed -E 's/-+$//'
}
if [ -n "${CDEM_BENCH_MACHINE:-}" ]; then
  printf '%s' "$CDEM_BENCH_MACHINE" | sanitise
  echo
else
  # x86 kernels name the CPU in "model name"; some ARM kernels do not, hence the fallback.
  model="$(grep -m1 -i '^model name' /proc/cpuinfo | cut -d: -f2- || true)"
  [ -n "$model" ] || model="$(uname -m)"
  echo "$(printf '%s' "$model" | sanitise)-$(nproc)cpu"
fi
