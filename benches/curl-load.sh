#!/usr/bin/env bash
# The curl suite's load mode against wrk on the same request mix, side by side in one sitting.
#
#   bash benches/curl-load.sh [N] [CONNECTIONS] [ROUNDS]     (defaults 20000, 32, 3)
#   ACCEL_BIN=/path/to/accel-profiles bash benches/curl-load.sh   (another build, not rebuilt)
#
# Starts the release binary on 127.0.0.1:18090, then alternates ROUNDS times: wrk (-t2, the
# same connections, 8 s) replaying the mix's requests as tests/curl/load.sh writes them
# (--requests), and `tests/curl/load.sh BASE load N CONNECTIONS`, which checks every answer.
# Once, the load mode as it was before curl's parallel transfers (a bash, a curl and a jq per
# request; commit 4d3b1a7's tests/curl/suite.sh, from git), at 2000 requests and 16 in
# parallel. Prints each run's requests/s and the medians' ratio. Installs wrk if missing.
set -euo pipefail
cd "$(dirname "$0")/.."
N=${1:-20000}
C=${2:-32}
ROUNDS=${3:-3}
PORT=18090
BASE="http://127.0.0.1:$PORT"
WORK=$(mktemp -d)
command -v wrk > /dev/null || { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq wrk > /dev/null; }
# shellcheck source=benches/service.sh
source benches/service.sh
start_service "$PORT" "$WORK/service.log"
trap 'kill -TERM "$svc" 2> /dev/null || true; rm -rf "$WORK"' EXIT

# wrk replays the mix in order, each thread from its own place; 400 000 requests with masses of
# their own (SEED 0: 1500–1540 kg), more than 8 s of wrk sends, so none is answered from the cache.
SEED=0 bash tests/curl/load.sh "$BASE" 400000 --requests "$WORK/mix.tsv" > /dev/null
cat > "$WORK/mix.lua" <<'LUA'
local reqs, n, tid, counter = {}, 0, 0, 0
setup = function(thread) thread:set("tid", tid); tid = tid + 1 end
init = function(args)
  for line in io.lines(args[1]) do
    local method, path, ctype, body = line:match("^([^\t]*)\t([^\t]*)\t([^\t]*)\t(.*)$")
    local headers = {}
    if ctype ~= "" then headers["Content-Type"] = ctype end
    body = body:gsub("\\n", "\n")
    n = n + 1
    reqs[n] = wrk.format(method, path, headers, body ~= "" and body or nil)
  end
  counter = tid * 200000
end
request = function()
  counter = counter % n + 1
  return reqs[counter]
end
LUA
wrk_run() {
  local out
  out=$(wrk -t2 -c"$C" -d8s -s "$WORK/mix.lua" "$BASE" -- "$WORK/mix.tsv" 2>&1)
  awk '/^Requests\/sec/ { r = $2 } /Non-2xx/ { e = $5 } END { printf "%s %d\n", r, e }' <<< "$out"
}
curl_run() { # the seed far from wrk's masses: every uncached request is a miss
  SEED=$(( 5000 + $1 * 100 )) bash tests/curl/load.sh "$BASE" "$N" "$C" > "$WORK/curl.out" 2>&1 || { cat "$WORK/curl.out"; exit 1; }
  awk '/^throughput/ { r = $2 } / passed, / { p = $1; f = $3 } END { printf "%s %d %d\n", r, p, f }' "$WORK/curl.out"
}
: > "$WORK/runs"
for r in $(seq 1 "$ROUNDS"); do
  read -r w we <<< "$(wrk_run)"
  read -r c cp cf <<< "$(curl_run "$r")"
  echo "round $r: wrk $w req/s ($we non-2xx), curl load mode $c req/s ($cp checked and passed, $cf failed)"
  echo "$w $c" >> "$WORK/runs"
done
old=
if git show 4d3b1a7:tests/curl/suite.sh > "$WORK/old-suite.sh" 2> /dev/null; then
  old=$(bash "$WORK/old-suite.sh" "$BASE" load 2000 16 2>&1 | awk '/^throughput/ { print $2 }')
fi
awk -v old="$old" '{ w[NR] = $1; c[NR] = $2 } END {
  n = asort_n(w); asort_n(c); m = int((NR + 1) / 2)
  printf "median of %d rounds: wrk %.0f req/s, curl load mode %.0f req/s: %.1f %% of wrk", NR, w[m], c[m], 100 * c[m] / w[m]
  if (old != "") printf "; the load mode before (xargs, a process per request, 2000 × 16): %s req/s", old
  printf "\n"
}
function asort_n(a,   i, j, t) { for (i = 2; i <= NR; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t } return NR }' "$WORK/runs"
