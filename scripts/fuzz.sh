#!/usr/bin/env bash
# Runs every libFuzzer target of a CW_FUZZ build for SECONDS each (make fuzz FUZZ_SECONDS=N).
#   scripts/fuzz.sh BUILD_DIR SECONDS
# Each target starts from a working corpus seeded with its regression inputs and the shipped and shared
# files, with a 10 s limit per input and 2 GiB of memory. Any crash, sanitizer report, timeout or
# out-of-memory stops with a failure; the input that caused it is left in BUILD_DIR/fuzz/crashes/ (add it
# to tests/fuzz/regressions/TARGET/ once fixed, so that `make test` replays it).
set -euo pipefail
build=${1:?usage: fuzz.sh BUILD_DIR SECONDS}
seconds=${2:?usage: fuzz.sh BUILD_DIR SECONDS}
list="$build/fuzz_targets.txt"
[[ -f $list ]] || { echo "fuzz.sh: $list is missing: configure with -DCW_FUZZ=ON" >&2; exit 2; }
mkdir -p "$build/fuzz/crashes"
status=0
while read -r name binary all_seeds; do
  corpus="$build/fuzz/corpus/$name"
  mkdir -p "$corpus"
  seeds=""
  for d in $all_seeds; do
    if [[ -e $d ]]; then seeds="$seeds $d"; else echo "   $name: seed folder $d is absent, skipped"; fi
  done
  echo "== fuzz $name: ${seconds} s"
  # shellcheck disable=SC2086  # seeds is a list of folders
  if "$binary" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=1048576 \
       -print_final_stats=1 -artifact_prefix="$build/fuzz/crashes/$name-" "$corpus" $seeds \
       >"$build/fuzz/$name.log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$build/fuzz/$name.log" | grep -o '[0-9]*$' || echo "?")
    echo "   $name: $runs executions, no crash"
  else
    echo "   $name: FAILED (the last lines of $build/fuzz/$name.log follow)" >&2
    tail -n 40 "$build/fuzz/$name.log" >&2
    status=1
  fi
done <"$list"
exit $status
