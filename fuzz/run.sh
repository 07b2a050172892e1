#!/usr/bin/env bash
# Each fuzz target for SECONDS (default 60), from the committed seeds; stops at the first
# finding (the crashing input is left in fuzz/artifacts/).
#   bash fuzz/run.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
command -v cargo-fuzz > /dev/null || cargo install cargo-fuzz --locked --quiet
export RUSTC_BOOTSTRAP=1 # cargo-fuzz passes -Z flags; there is one stable toolchain here
cargo fuzz build -O
for target in json_body query_string model_run fleet_csv batch endpoints; do
  corpus=target/fuzz-corpus/$target
  mkdir -p "$corpus"
  echo "fuzz: $target for $seconds s"
  # The filter never fails the pipeline; a finding (cargo fuzz's non-zero status) does. (It
  # once read PIPESTATUS after `|| true`, which is true's: findings did not stop CI.)
  status=0
  cargo fuzz run -O "$target" "$corpus" fuzz/seeds/$target -- \
    -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1 2>&1 |
    { grep -E '^(#[0-9]+.*(DONE|pulse)|stat::number_of_executed_units|stat::peak_rss_mb|==[0-9]+==|SUMMARY|thread .* panicked|Done)' || true; } ||
    status=$?
  if [ "$status" -ne 0 ]; then
    echo "fuzz: $target found a failing input (fuzz/artifacts/$target/)"
    exit 1
  fi
done
