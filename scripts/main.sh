#!/usr/bin/env bash
# The main job: install what is needed, build cdem (release), verify it, run the quick study
# (configs/studies/quick.toml), compute its statistics and build its HTML report.
# Usage: scripts/main.sh [OUTPUT_DIR]   (default: out)
# Re-running resumes the study where it stopped (only missing realisations run).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-out}

scripts/setup-debian.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"

mkdir -p "$out"
# Every verification case at CI size but plate_hole_crack, which holds at full size only
# (`cdem validate plate_hole_crack --full`: 10 plates of 10^4 disks, 4 minutes; README).
build/release/app/cdem validate cantilever two_disk_energy packing volume_average calibration \
  cell_size ddzm_bond energy_balance bending_crack fibre_competition kirsch
build/release/app/cdem study configs/studies/quick.toml -o "$out/quick"
build/release/app/cdem stats "$out/quick"
build/release/app/cdem report "$out/quick" -o "$out/quick/report" -q
echo "main: the quick study is in $out/quick/: study.h5 (every realisation's table, curves, events,"
echo "      crack paths, and /stats; h5py or h5dump), records/ (one failure-run file per"
echo "      realisation, with an .xdmf for ParaView), stats/ (stats.json and CSV tables)"
echo "main: the report: $(realpath "$out/quick/report/index.html")"
