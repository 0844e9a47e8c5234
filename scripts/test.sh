#!/usr/bin/env bash
# The test command: install what is needed, build cdem with its tests and run them all, twice:
# optimised (release preset) and under AddressSanitizer + UndefinedBehaviorSanitizer (debug
# preset). Usage: scripts/test.sh [--release-only] [--full] [extra ctest arguments]
# --full adds the full-size checks (label full_size: plate_hole_crack on 10 plates of 10^4 disks,
# 3 to 17 minutes depending on the machine) to the optimised pass.
set -euo pipefail
cd "$(dirname "$0")/.."

presets=(release debug)
release_tests=release
while [ $# -gt 0 ]; do
  case "$1" in
    --release-only) presets=(release); shift ;;
    --full) release_tests=full; shift ;;
    *) break ;;
  esac
done

scripts/setup-debian.sh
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
