#!/usr/bin/env bash
# Fuzzes the config parser: builds the `fuzz` preset (clang, libFuzzer, ASan, UBSan) and runs each
# target of tests/fuzz for SECONDS (default 60), one at a time, on a copy of the committed corpus
# in build/fuzz (new inputs stay there; the committed corpus is never modified).
#
#   scripts/fuzz.sh [SECONDS]
#
# Exits non-zero on any crash, timeout, leak or out-of-memory, printing the reproducer's path
# (re-run it with build/fuzz/tests/fuzz/TARGET FILE).
set -euo pipefail

seconds=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"

scripts/setup-debian.sh --fuzz
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"

out=build/fuzz/run
mkdir -p "$out"
status=0
for target in fuzz_config fuzz_config_overrides; do
  corpus_dirs=(tests/fuzz/corpus/config)
  [ "$target" = fuzz_config_overrides ] && corpus_dirs+=(tests/fuzz/corpus/overrides)
  work=$out/$target
  # The working corpus: what earlier runs found plus the committed inputs, copied.
  mkdir -p "$work/corpus" "$work/artifacts"
  for d in "${corpus_dirs[@]}"; do
    cp -r "$d"/. "$work/corpus/"
  done
  log=$work/fuzz.log
  echo "fuzz: $target for ${seconds} s (log: $log)"
  set +e
  # From the repository root: relative paths given by --set (matrix.file=configs/...) are taken
  # from the working directory.
  "build/fuzz/tests/fuzz/$target" "$work/corpus" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -dict=tests/fuzz/toml.dict -artifact_prefix="$work/artifacts/" -print_final_stats=1 \
    >"$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  echo "fuzz: $target: ${execs:-?} executions, exit status $rc"
  if [ "$rc" -ne 0 ]; then
    status=1
    tail -n 60 "$log"
    grep -h "Test unit written to" "$log" | sed 's/^.*Test unit written to /fuzz: reproducer: /' || true
  fi
done
exit "$status"
