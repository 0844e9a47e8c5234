#!/usr/bin/env bash
# The small demos: the lattice tension and its curve, the default packing and its picture, a
# plate with a hole loaded to failure and its crack pattern.
# Usage: scripts/demo.sh [OUTPUT_DIR]   (default: out/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/demo}

scripts/setup-debian.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"

mkdir -p "$out"
build/release/app/cdem run configs/demo/lattice_tension.toml -o "$out/lattice_tension.h5"
/usr/bin/python3 scripts/plot_run.py "$out/lattice_tension.h5" -o "$out/lattice_tension.png"
build/release/app/cdem pack configs/packing/default.toml -o "$out/packing.h5"
/usr/bin/python3 scripts/plot_packing.py "$out/packing.h5" -o "$out/packing.png"
# A plate with a hole loaded to failure (2500 disks: a minute), and its crack pattern.
build/release/app/cdem run configs/cases/plate_with_hole.toml -o "$out/plate_with_hole.h5" \
  --png "$out/plate_with_hole.png" --set packing.disks=2500 -q
echo "demo: results in $out/: lattice_tension.h5 and packing.h5 (each with an .xdmf for ParaView),"
echo "      lattice_tension.png (load-displacement curve), packing.png (the default packing),"
echo "      plate_with_hole.h5 and plate_with_hole.png (a plate loaded to failure, its crack pattern)"
