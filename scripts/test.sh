#!/usr/bin/env bash
# The test command: install what is needed, build cdem with its tests under AddressSanitizer +
# UndefinedBehaviorSanitizer (debug preset, -O1, state checks on) and run the whole suite
# (ctest: unit, study, stats and lint labels), then fuzz the config parser for a bounded time
# (scripts/fuzz.sh: clang, libFuzzer; 30 s per target, 60 s in all).
#
#   scripts/test.sh [--optimised | --both] [--full] [--fuzz-seconds S] [extra ctest arguments]
#
# The suite runs once, in the stricter build: results are the same bytes in both builds (the
# committed state hashes of tests/test_determinism pass in each), and two passes would not fit
# CI's 45 minutes on 2 cores.
# --optimised: the suite on the release preset instead (5x faster; no sanitizers, no fuzzing).
# --both: the release pass, then the sanitizer pass and the fuzzing.
# --full: adds the full-size checks (label full_size: plate_hole_crack on 10 plates of 10^4
#   disks, 3 to 17 minutes optimised) to the release pass (implies --optimised unless --both).
# --fuzz-seconds S: fuzz each target for S seconds (default 30; 0: no fuzzing).
set -euo pipefail
cd "$(dirname "$0")/.."

presets=(debug)
release_tests=release
fuzz_seconds=30
while [ $# -gt 0 ]; do
  case "$1" in
    --optimised|--release-only) presets=(release); fuzz_seconds=0; shift ;;
    --both) presets=(release debug); shift ;;
    --full)
      release_tests=full
      [ "${presets[*]}" = debug ] && { presets=(release); fuzz_seconds=0; }
      shift ;;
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
