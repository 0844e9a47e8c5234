#!/usr/bin/env bash
# The test command: install what is needed, build cdem with its tests and run them all, twice:
# optimised (release preset) and under AddressSanitizer + UndefinedBehaviorSanitizer (debug
# preset). Usage: scripts/test.sh [--release-only] [extra ctest arguments]
set -euo pipefail
cd "$(dirname "$0")/.."

presets=(release debug)
if [ "${1:-}" = "--release-only" ]; then
  presets=(release)
  shift
fi

scripts/setup-debian.sh
for preset in "${presets[@]}"; do
  echo "== $preset: build"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$(nproc)"
  echo "== $preset: tests"
  ctest --preset "$preset" "$@"
done
