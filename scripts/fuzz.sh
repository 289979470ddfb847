#!/usr/bin/env bash
# Runs every libFuzzer target of a CW_FUZZ build for SECONDS each (make fuzz FUZZ_SECONDS=N), JOBS at a
# time (default 2, one per core).
#   scripts/fuzz.sh BUILD_DIR SECONDS [JOBS]
# Each target starts from a working corpus seeded with its regression inputs and the shipped and shared
# files, with a 10 s limit per input and 2 GiB of memory. Any crash, sanitizer report, timeout or
# out-of-memory fails the run; the input that caused it is left in BUILD_DIR/fuzz/crashes/ (add it to
# tests/fuzz/regressions/TARGET/ once fixed, so that `make test` replays it).
set -euo pipefail
build=${1:?usage: fuzz.sh BUILD_DIR SECONDS [JOBS]}
seconds=${2:?usage: fuzz.sh BUILD_DIR SECONDS [JOBS]}
jobs=${3:-2}
list="$build/fuzz_targets.txt"
[[ -f $list ]] || { echo "fuzz.sh: $list is missing: configure with -DCW_FUZZ=ON" >&2; exit 2; }
mkdir -p "$build/fuzz/crashes"

# One target: fuzz it, then report its executions or its failure. Returns non-zero on a failure.
fuzz_one() {
  local name=$1 binary=$2 seeds="" d
  shift 2
  for d in "$@"; do
    if [[ -e $d ]]; then seeds="$seeds $d"; else echo "   $name: seed folder $d is absent, skipped"; fi
  done
  local corpus="$build/fuzz/corpus/$name" log="$build/fuzz/$name.log"
  mkdir -p "$corpus"
  # shellcheck disable=SC2086  # seeds is a list of folders
  if "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=1048576 \
       -print_final_stats=1 -artifact_prefix="$build/fuzz/crashes/$name-" "$corpus" $seeds >"$log" 2>&1; then
    local runs
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
    echo "   $name: $runs executions in $seconds s, no crash, no timeout, no leak"
  else
    echo "   $name: FAILED; the last lines of $log:" >&2
    tail -n 40 "$log" >&2
    return 1
  fi
}

echo "fuzz: every target for $seconds s, $jobs at a time"
status=0
running=0
while read -r name binary seeds; do
  # shellcheck disable=SC2086
  fuzz_one "$name" "$binary" $seeds &
  running=$((running + 1))
  if ((running >= jobs)); then
    wait -n || status=1
    running=$((running - 1))
  fi
done <"$list"
while ((running > 0)); do
  wait -n || status=1
  running=$((running - 1))
done
exit $status
