#!/usr/bin/env bash
# Two builds side by side on this shared machine: each answers the same batches in turn, and
# the server's own CPU time per item (utime + stime from /proc/<pid>/stat) is reported with
# the rate (steadier than the rate alone when the machine is busy) and the answer's md5.
#
#   bash benches/ab.sh OLD_BINARY NEW_BINARY [ROUNDS] [ITEMS]    (default 5 rounds, 100 000)
#
# The items are benches/load.sh's: POST /v1/equilibrium of varied mass, as NDJSON.
set -euo pipefail
OLD=$1
NEW=$2
ROUNDS=${3:-5}
N=${4:-100000}
PORT=18095 # the old build's; the new one's is the next
command -v curl > /dev/null || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq curl > /dev/null; }
WORK=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  rm -rf "$WORK"
}
trap cleanup EXIT
python3 - "$N" > "$WORK/batch.ndjson" <<'PY'
import sys
n = int(sys.argv[1])
for i in range(n):
    print('{"id":"%d","url":"/v1/equilibrium","body":{"vehicle":{"id":"dodge-intrepid-1995","mass_kg":%.4f}}}' % (i, 1500 + 900 * i / n))
PY
port=$PORT
for bin in "$OLD" "$NEW"; do
  RUST_LOG=warn "$bin" --bind "127.0.0.1:$port" > "$WORK/$port.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 1 100); do curl -fs "http://127.0.0.1:$port/readyz" > /dev/null 2>&1 && break; sleep 0.1; done
  port=$((port + 1))
done
tck=$(getconf CLK_TCK)
cpu() { awk '{print $14 + $15}' "/proc/$1/stat"; }
for r in $(seq 1 "$ROUNDS"); do
  for i in 0 1; do
    pid=${pids[$i]}
    c0=$(cpu "$pid")
    t0=$(date +%s.%N)
    sum=$(curl -fs "http://127.0.0.1:$((PORT + i))/v1/batch" -H 'content-type: application/x-ndjson' \
      --data-binary @"$WORK/batch.ndjson" | md5sum | cut -c1-8)
    t1=$(date +%s.%N)
    c1=$(cpu "$pid")
    awk -v r="$r" -v who="$([ "$i" = 0 ] && echo old || echo new)" -v n="$N" -v a="$t0" -v b="$t1" \
      -v c="$((c1 - c0))" -v t="$tck" -v m="$sum" \
      'BEGIN { printf "round %d %s: %.0f items/s, %.1f µs of server CPU per item, md5 %s\n", r, who, n / (b - a), c / t * 1e6 / n, m }'
  done
done
