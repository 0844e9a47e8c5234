#!/usr/bin/env bash
# The test command: install what is needed, build cdem with its tests and run them all, twice —
# optimised (release preset) and under AddressSanitizer + UndefinedBehaviorSanitizer (debug
# preset, -O1) — then fuzz the config parser for a bounded time (scripts/fuzz.sh: clang,
# libFuzzer, 60 s per target).
#
#   scripts/test.sh [--release-only] [--full] [--fuzz-seconds S] [extra ctest arguments]
#
# --release-only: the optimised pass alone (no sanitizers, no fuzzing).
# --full: adds the full-size checks (label full_size: plate_hole_crack on 10 plates of 10^4
#   disks, 3 to 17 minutes depending on the machine) to the optimised pass.
# --fuzz-seconds S: fuzz each target for S seconds (default 60; 0: no fuzzing).
# Static analysis (cppcheck, label lint) runs in the optimised pass: it reads the sources, which
# the sanitizers do not change.
set -euo pipefail
cd "$(dirname "$0")/.."

presets=(release debug)
release_tests=release
fuzz_seconds=60
while [ $# -gt 0 ]; do
  case "$1" in
    --release-only) presets=(release); fuzz_seconds=0; shift ;;
    --full) release_tests=full; shift ;;
    --fuzz-seconds) fuzz_seconds=$2; shift 2 ;;
    *) break ;;
  esac
done

if [ "$fuzz_seconds" -gt 0 ]; then
  scripts/setup-debian.sh --fuzz
else
  scripts/setup-debian.sh
fi
for preset in "${presets[@]}"; do
  echo "== $preset: build"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$(nproc)"
  echo "== $preset: tests"
  if [ "$preset" = release ]; then
    ctest --preset "$release_tests" "$@"
  else
    ctest --preset "$preset" "$@"
  fi
done
if [ "$fuzz_seconds" -gt 0 ]; then
  echo "== fuzz: ${fuzz_seconds} s per target"
  scripts/fuzz.sh "$fuzz_seconds"
fi
