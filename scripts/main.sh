#!/usr/bin/env bash
# The main job: install what is needed, build cdem (release), verify it, run the study and build
# its report.
#
#   scripts/main.sh [--quick] [OUTPUT_DIR]     (default OUTPUT_DIR: out)
#
# Without --quick: the full-size study of the fibre arrangements (configs/studies/main.toml: the
# single fibre and the dense and dilute arrays at 10^4 disks, a weak and a strong interface, the
# quasi-static solver, with a paired explicit-solver cross-check) into OUTPUT_DIR/main/.
# --quick: the small smoke study (configs/studies/quick.toml, about a minute) into
# OUTPUT_DIR/quick/. Re-running resumes the study where it stopped (only missing realisations
# run).
set -euo pipefail
cd "$(dirname "$0")/.."

study=main
out=out
for arg in "$@"; do
  case "$arg" in
    --quick) study=quick ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "main.sh: unknown option '$arg' (accepted: --quick, --help)" >&2; exit 2 ;;
    *) out=$arg ;;
  esac
done

scripts/setup-debian.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
cdem=build/release/app/cdem

mkdir -p "$out"
start=$(date +%s)
# Every verification case at its default size (the full-size claims: cdem validate --full).
$cdem validate
$cdem study "configs/studies/$study.toml" -o "$out/$study"
$cdem stats "$out/$study" > "$out/$study.stats.txt"
$cdem report "$out/$study" -o "$out/$study/report" -q
end=$(date +%s)
echo "main: the $study study is in $out/$study/: study.h5 (every realisation's table, curves,"
echo "      events, crack paths, and /stats; h5py or h5dump), records/ (one failure-run file per"
echo "      realisation, with an .xdmf for ParaView), stats/ (stats.json and CSV tables; the"
echo "      terminal tables in $out/$study.stats.txt)"
echo "main: $((end - start)) s from the verification to the report"
echo "main: the report: $(realpath "$out/$study/report/index.html")"
