#!/usr/bin/env bash
# The main job: install what is needed, build cdem (release), verify it, run the demo tension
# and the default packing, and draw both.
# Usage: scripts/main.sh [OUTPUT_DIR]   (default: out/demo)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out/demo}

scripts/setup-debian.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"

mkdir -p "$out"
build/release/app/cdem validate
build/release/app/cdem run configs/demo/lattice_tension.toml -o "$out/lattice_tension.h5"
/usr/bin/python3 scripts/plot_run.py "$out/lattice_tension.h5" -o "$out/lattice_tension.png"
build/release/app/cdem pack configs/packing/default.toml -o "$out/packing.h5"
/usr/bin/python3 scripts/plot_packing.py "$out/packing.h5" -o "$out/packing.png"
echo "main: results in $out/: lattice_tension.h5 and packing.h5 (each with an .xdmf for ParaView),"
echo "      lattice_tension.png (load-displacement curve), packing.png (the default packing)"
