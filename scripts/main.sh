#!/usr/bin/env bash
# The main job: install what is needed, build cdem (release), run the demo and plot its curve.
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
echo "main: results in $out/ (lattice_tension.h5 with .xdmf for ParaView, lattice_tension.png)"
