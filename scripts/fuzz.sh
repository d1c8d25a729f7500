#!/usr/bin/env bash
# Runs every reader's fuzz target for a bounded time (default 10 s each) and
# prints one line per target: `fuzz <target>: ok, <runs> runs in <s> s` or
# `fuzz <target>: CRASH ...`. Exit non-zero if any target crashed.
# usage: scripts/fuzz.sh [seconds-per-target] [target...]
set -uo pipefail
cd "$(dirname "$0")/.."
secs=${1:-10}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(cargo fuzz list --fuzz-dir wasm-core/fuzz)
fi
# Stable Rust, release build as shipped (-O: no debug assertions), no
# sanitizer: libFuzzer's coverage guidance and Rust's own
# panics/bounds checks (a panic is a crash).
cargo fuzz build -O --fuzz-dir wasm-core/fuzz -s none >/dev/null 2>&1 || cargo fuzz build -O --fuzz-dir wasm-core/fuzz -s none || exit 1
failed=0
for t in "${targets[@]}"; do
  mkdir -p "wasm-core/fuzz/corpus/$t"
  log=$(mktemp)
  cargo fuzz run -O --fuzz-dir wasm-core/fuzz -s none "$t" "wasm-core/fuzz/corpus/$t" "wasm-core/fuzz/seeds/$t" -- \
    -max_total_time="$secs" -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=65536 -print_final_stats=1 >"$log" 2>&1
  rc=$?
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
  if [ $rc -eq 0 ]; then
    echo "fuzz $t: ok, ${runs:-?} runs in ${secs} s"
  else
    failed=1
    echo "fuzz $t: CRASH (exit $rc), after ${runs:-?} runs; artifact:"
    grep -E 'Test unit written to|panicked at|ERROR: libFuzzer' "$log" | head -5
  fi
  rm -f "$log"
done
exit $failed
