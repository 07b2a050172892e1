#!/usr/bin/env bash
# Builds side by side on this shared machine: each answers the same batches in turn, round
# after round, and the server's own CPU time per item (utime + stime from /proc/<pid>/stat) is
# reported with the rate and the answer's md5; then, per build, the least and the median CPU
# per item over the rounds. The same build run twice moved 19–25 µs per item from round to
# round here: compare the least (what a round undisturbed by the machine's other work costs)
# and the medians, over many rounds.
#
#   bash benches/ab.sh BINARY BINARY [BINARY ...]
#   ROUNDS=15 ITEMS=20000 bash benches/ab.sh ...     (default 9 rounds of 100 000 items)
#
# The items are benches/load.sh's: POST /v1/equilibrium of varied mass, as NDJSON.
set -euo pipefail
[ "$#" -ge 2 ] || { echo "usage: bash benches/ab.sh BINARY BINARY [BINARY ...]" >&2; exit 2; }
BINS=("$@")
ROUNDS=${ROUNDS:-9}
N=${ITEMS:-100000}
PORT=18095 # the first build's; the next ones' follow
command -v curl > /dev/null || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq curl > /dev/null; }
WORK=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  rm -rf "$WORK"
}
trap cleanup EXIT
python3 "$(dirname "$0")/batch_items.py" "$N" > "$WORK/batch.ndjson"
for i in "${!BINS[@]}"; do
  RUST_LOG=warn "${BINS[$i]}" --bind "127.0.0.1:$((PORT + i))" > "$WORK/$i.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 1 100); do curl -fs "http://127.0.0.1:$((PORT + i))/readyz" > /dev/null 2>&1 && break; sleep 0.1; done
done
tck=$(getconf CLK_TCK)
cpu() { awk '{print $14 + $15}' "/proc/$1/stat"; }
for r in $(seq 1 "$ROUNDS"); do
  # Each round in another order, so that no build always follows the same one.
  for k in "${!BINS[@]}"; do
    i=$(((k + r) % ${#BINS[@]}))
    pid=${pids[$i]}
    c0=$(cpu "$pid")
    t=$(curl -fs -o "$WORK/answer" -w '%{time_total}' "http://127.0.0.1:$((PORT + i))/v1/batch" \
      -H 'content-type: application/x-ndjson' --data-binary @"$WORK/batch.ndjson")
    c1=$(cpu "$pid")
    sum=$(md5sum < "$WORK/answer" | cut -c1-8)
    awk -v r="$r" -v who="$i" -v n="$N" -v t="$t" -v c="$((c1 - c0))" -v k="$tck" -v m="$sum" \
      'BEGIN { printf "round %d build %d: %.0f items/s, %.1f µs of server CPU per item, md5 %s\n", r, who, n / t, c / k * 1e6 / n, m }' |
      tee -a "$WORK/rounds"
  done
done
echo
med() { sort -n | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
for i in "${!BINS[@]}"; do
  mine=$(awk -v who="$i" '$4 == who ":" { print $5, $7 }' "$WORK/rounds")
  least=$(cut -d' ' -f2 <<< "$mine" | sort -n | head -1)
  echo "build $i (${BINS[$i]}): CPU per item least $least µs, median $(cut -d' ' -f2 <<< "$mine" | med) µs; items/s median $(cut -d' ' -f1 <<< "$mine" | med)"
done
