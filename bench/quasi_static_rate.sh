#!/usr/bin/env bash
# How far the explicit failure runs' initiation load sits from the quasi-static one as the
# explicit loading slows down: per seed, one quasi-static run and explicit runs at each
# loading.duration, all of the same realisation (`cdem run --seed`), two at a time.
#   bench/quasi_static_rate.sh [--case plate_with_hole] [--seeds 1,4,5,6] [--durations 40,80]
# Writes bench/results/<machine>-quasi-static-rate.csv (one row per run: the first matrix
# failure's load and the peak load, and the quasi-static run's over this one's) and prints the
# ratio of the mean first-failure loads per duration as its last lines. An explicit run of 10^4 disks at the cases' 40
# transit times takes 30-60 s of one core; the time grows with the duration.
set -euo pipefail
cd "$(dirname "$0")/.."
case_name=plate_with_hole seeds=1,4,5,6 durations=40,80
while [ $# -gt 0 ]; do
  case "$1" in
    --case) case_name="$2"; shift 2 ;;
    --seeds) seeds="$2"; shift 2 ;;
    --durations) durations="$2"; shift 2 ;;
    -h|--help) sed -n '2,9p' "$0"; exit 0 ;;
    *) echo "quasi_static_rate.sh: unknown option '$1' (accepted: --case, --seeds, --durations)" >&2; exit 2 ;;
  esac
done
config="configs/cases/${case_name}.toml"
[ -f "$config" ] || { echo "quasi_static_rate.sh: no case file $config" >&2; exit 2; }
cdem=build/release/app/cdem
[ -x "$cdem" ] || { cmake --preset release >/dev/null && cmake --build --preset release --target cdem; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
jobs=()
for seed in ${seeds//,/ }; do
  jobs+=("$seed quasi-static 0")
  for d in ${durations//,/ }; do jobs+=("$seed dynamic $d"); done
done
run_one() {
  local seed=$1 solver=$2 duration=$3
  local sets=(--set "loading.solver=$solver")
  [ "$duration" = 0 ] || sets+=(--set "loading.duration=$duration")
  "$cdem" run "$config" --seed "$seed" "${sets[@]}" -q --json -o "$work/$seed-$solver-$duration.h5" \
    > "$work/$seed-$solver-$duration.json"
}
export -f run_one
export cdem config work
printf '%s\n' "${jobs[@]}" | xargs -P 2 -L 1 bash -c 'run_one $0 $1 $2'
value() { grep -o "\"$2\": [-0-9.e+]*" "$1" | head -1 | sed 's/.*: //'; }
machine="$(bench/machine_name.sh)"
out="bench/results/${machine}-quasi-static-rate.csv"
{
  echo "case,seed,solver,duration_transit_times,first_failure_load_N,peak_load_N,quasi_static_over_this_first_failure"
  for seed in ${seeds//,/ }; do
    q="$work/$seed-quasi-static-0.json"
    qf=$(value "$q" first_matrix_failure_load)
    echo "$case_name,$seed,quasi-static,,$qf,$(value "$q" peak_load),1"
    for d in ${durations//,/ }; do
      e="$work/$seed-dynamic-$d.json"
      ef=$(value "$e" first_matrix_failure_load)
      echo "$case_name,$seed,explicit,$d,$ef,$(value "$e" peak_load),$(awk -v a="$qf" -v b="$ef" 'BEGIN{printf "%.6f", a/b}')"
    done
  done
} > "$out"
cat "$out"
echo "written $out"
for d in ${durations//,/ }; do
  awk -F, -v d="$d" '$3=="quasi-static" {q+=$5} $3=="explicit" && $4==d {e+=$5; n++}
    END {printf "duration %s: quasi-static over explicit mean first-failure load %.4f (n = %d)\n", d, q/e, n}' "$out"
done
