#!/usr/bin/env bash
# Load benchmark on loopback, side by side in one run: the service against nginx serving the
# exact bytes of the same answers as static files (the bound for those bytes).
#
#   bash benches/load.sh [SECONDS_PER_RUN]      (default 8)
#   ACCEL_BIN=/path/to/accel-profiles bash benches/load.sh 5   (another build, not rebuilt)
#
# Builds the release binary, starts it on 127.0.0.1:18080, installs wrk, nginx, curl and jq
# (Debian) if missing, starts nginx on 127.0.0.1:18081, runs wrk at 16 and 64 connections,
# and prints requests/s, p50 and p99 latency, errors, the ratio to the static bound, and the
# service's peak memory (VmHWM from /proc). Every loop is bounded by wrk's duration.
set -euo pipefail
cd "$(dirname "$0")/.."
DUR=${1:-8}
PORT=18080
NGINX_PORT=18081
BASE="http://127.0.0.1:$PORT"
WORK=$(mktemp -d)
export DEBIAN_FRONTEND=noninteractive

missing=()
command -v wrk > /dev/null || missing+=(wrk)
command -v nginx > /dev/null || [ -x /usr/sbin/nginx ] || missing+=(nginx)
command -v curl > /dev/null || missing+=(curl)
command -v jq > /dev/null || missing+=(jq)
if [ "${#missing[@]}" -gt 0 ]; then
  apt-get update -qq && apt-get install -y -qq "${missing[@]}" > /dev/null
fi
NGINX=$(command -v nginx || echo /usr/sbin/nginx)

# ACCEL_BIN=path runs that binary instead (to compare two builds side by side in one sitting).
# shellcheck source=benches/service.sh
source benches/service.sh
start_service "$PORT" "$WORK/service.log"
cleanup() {
  kill -TERM "$svc" 2> /dev/null || true
  [ -f "$WORK/nginx.pid" ] && kill "$(cat "$WORK/nginx.pid")" 2> /dev/null || true
  rm -rf "$WORK"
}
trap cleanup EXIT

TRAJ='{"vehicle":{"id":"dodge-intrepid-1995"},"road":{"grade":{"kind":"constant","grade_percent":0}},"simulation":{"dt_s":0.1,"until":{"equilibrium":{}}}}'
EQ='{"vehicle":{"id":"dodge-intrepid-1995"}}'
mkdir -p "$WORK/www"
curl -fs "$BASE/v1/trajectories" -H 'content-type: application/json' -d "$TRAJ" -o "$WORK/www/trajectory.json"
curl -fs "$BASE/v1/equilibrium" -H 'content-type: application/json' -d "$EQ" -o "$WORK/www/equilibrium.json"
ARROW=0
if curl -fs "$BASE/v1/trajectories" -H 'content-type: application/json' -H 'accept: application/vnd.apache.arrow.stream' -d "$TRAJ" -o "$WORK/www/trajectory.arrow" &&
  [ "$(head -c 4 "$WORK/www/trajectory.arrow" | od -An -tx1 | tr -d ' ')" = ffffffff ]; then
  ARROW=1
fi
ETAG=$(curl -fs -D - -o /dev/null "$BASE/v1/vehicles/dodge-intrepid-1995/trajectory" | grep -i '^etag' | cut -d' ' -f2 | tr -d '\r')
TRAJ_BYTES=$(wc -c < "$WORK/www/trajectory.json")
ARROW_BYTES=$( [ "$ARROW" = 1 ] && wc -c < "$WORK/www/trajectory.arrow" || echo 0)
EQ_BYTES=$(wc -c < "$WORK/www/equilibrium.json")

cat > "$WORK/nginx.conf" <<NGINX
worker_processes auto;
pid $WORK/nginx.pid;
error_log $WORK/nginx-error.log;
events { worker_connections 1024; }
http {
  access_log off;
  default_type application/json;
  sendfile on;
  keepalive_requests 1000000;
  client_body_temp_path $WORK/tmp; proxy_temp_path $WORK/tmp; fastcgi_temp_path $WORK/tmp;
  uwsgi_temp_path $WORK/tmp; scgi_temp_path $WORK/tmp;
  server { listen 127.0.0.1:$NGINX_PORT; root $WORK/www; }
}
NGINX
mkdir -p "$WORK/tmp"
chmod -R a+rX "$WORK" # nginx's workers run as another user
"$NGINX" -c "$WORK/nginx.conf" -e "$WORK/nginx-error.log"
for _ in $(seq 1 50); do curl -fs "http://127.0.0.1:$NGINX_PORT/equilibrium.json" > /dev/null 2>&1 && break; sleep 0.1; done

lua_post() { # FILE BODY
  printf 'wrk.method = "POST"\nwrk.headers["Content-Type"] = "application/json"\nwrk.body = %s\n' "$(printf '%s' "$2" | jq -Rs .)" > "$1"
}
lua_post "$WORK/post_same.lua" "$TRAJ"
lua_post "$WORK/post_eq.lua" "$EQ"
# Every request different (the mass varies with a per-thread counter): no cache hit.
cat > "$WORK/post_vary.lua" <<'LUA'
local counter = 0
local tid = 0
setup = function(thread) thread:set("tid", tid); tid = tid + 1 end
request = function()
  counter = counter + 1
  local mass = 1500 + (tid * 1000003 + counter) % 900000 / 1000
  local body = string.format('{"vehicle":{"id":"dodge-intrepid-1995","mass_kg":%.3f},"simulation":{"dt_s":0.1,"until":{"equilibrium":{}}}}', mass)
  return wrk.format("POST", "/v1/trajectories", {["Content-Type"] = "application/json"}, body)
end
LUA
# Equilibrium of varied mass: no cache hit, the single-request baseline for /v1/batch.
cat > "$WORK/post_eq_vary.lua" <<'LUA'
local counter = 0
local tid = 0
setup = function(thread) thread:set("tid", tid); tid = tid + 1 end
request = function()
  counter = counter + 1
  local mass = 1500 + (tid * 1000003 + counter) % 900000 / 1000
  local body = string.format('{"vehicle":{"id":"dodge-intrepid-1995","mass_kg":%.3f}}', mass)
  return wrk.format("POST", "/v1/equilibrium", {["Content-Type"] = "application/json"}, body)
end
LUA
# The same varied runs answered as Arrow IPC.
sed 's|{\["Content-Type"\] = "application/json"}|{["Content-Type"] = "application/json", ["Accept"] = "application/vnd.apache.arrow.stream"}|' "$WORK/post_vary.lua" > "$WORK/post_vary_arrow.lua"
printf 'wrk.headers["If-None-Match"] = %s\n' "$(printf '%s' "$ETAG" | jq -Rs .)" > "$WORK/get_inm.lua"

# The machine's CPU time and the part of it the hypervisor gave to other guests (steal), from
# /proc/stat: a run with much stolen time ran on less than its two cores.
ticks() { awk '/^cpu / { print $9, $2 + $3 + $4 + $5 + $6 + $7 + $8 + $9 }' /proc/stat; }
stolen() { # TICKS_BEFORE: the percentage stolen since
  local before=$1
  awk -v b="$before" '/^cpu / { split(b, t, " "); s = $9 - t[1]; a = $2 + $3 + $4 + $5 + $6 + $7 + $8 + $9 - t[2]
    printf "%.0f %%", (a > 0 ? 100 * s / a : 0) }' /proc/stat
}

# The non-2xx check: a 304 is the expected answer to If-None-Match.
run() { # NAME CONNECTIONS URL [LUA]
  local name=$1 c=$2 url=$3 lua=${4:-}
  local out t0
  t0=$(ticks)
  out=$(wrk -t2 -c"$c" -d"${DUR}s" --latency ${lua:+-s "$lua"} "$url" 2>&1)
  local rps p50 p99 errors non2xx
  rps=$(awk '/^Requests\/sec/ {print $2}' <<< "$out")
  p50=$(awk '$1 == "50%" {print $2}' <<< "$out")
  p99=$(awk '$1 == "99%" {print $2}' <<< "$out")
  errors=$(awk '/Socket errors/ {gsub(",", ""); print $4 + $6 + $8 + $10}' <<< "$out")
  non2xx=$(awk '/Non-2xx/ {print $5}' <<< "$out")
  case "$name" in *if-none-match*) non2xx=0 ;; esac
  echo "$name|$c|$rps|$p50|$p99|$(( ${errors:-0} + ${non2xx:-0} ))|$(stolen "$t0")" >> "$WORK/results"
}

: > "$WORK/results"
for c in 16 64; do
  run "static trajectory ($TRAJ_BYTES B)" "$c" "http://127.0.0.1:$NGINX_PORT/trajectory.json"
  run "POST trajectory, same (cached)" "$c" "$BASE/v1/trajectories" "$WORK/post_same.lua"
  run "POST trajectory, varied (uncached)" "$c" "$BASE/v1/trajectories" "$WORK/post_vary.lua"
  if [ "$ARROW" = 1 ]; then
    run "static trajectory, Arrow ($ARROW_BYTES B)" "$c" "http://127.0.0.1:$NGINX_PORT/trajectory.arrow"
    run "POST trajectory, varied, Arrow (uncached)" "$c" "$BASE/v1/trajectories" "$WORK/post_vary_arrow.lua"
    # The next runs' bound is the JSON trajectory's again.
    run "static trajectory ($TRAJ_BYTES B)" "$c" "http://127.0.0.1:$NGINX_PORT/trajectory.json"
  fi
  run "GET trajectory" "$c" "$BASE/v1/vehicles/dodge-intrepid-1995/trajectory"
  run "GET trajectory, if-none-match (304)" "$c" "$BASE/v1/vehicles/dodge-intrepid-1995/trajectory" "$WORK/get_inm.lua"
  run "static equilibrium ($EQ_BYTES B)" "$c" "http://127.0.0.1:$NGINX_PORT/equilibrium.json"
  run "POST equilibrium" "$c" "$BASE/v1/equilibrium" "$WORK/post_eq.lua"
  run "POST equilibrium, varied (uncached)" "$c" "$BASE/v1/equilibrium" "$WORK/post_eq_vary.lua"
done

# /v1/batch (when the build has it): N equilibrium items of varied mass as NDJSON, one
# request; items/s against the single requests of varied mass above (64 connections).
batch() { # N RUNS: the median of RUNS timed batches (a 10 000-item batch lasts ~0.15 s,
  # so one run of it is at the mercy of the shared machine: 44 000-90 000 items/s seen in a row)
  python3 benches/batch_items.py "$1" > "$WORK/batch-$1.ndjson"
  # Timed by curl itself, from its connect to the answer's last byte: neither curl's start
  # nor the count of the answer's lines (wrk's rates above leave out its own work the same
  # way); the answer is written to a file and its lines counted after.
  local t lines runs="" t0
  t0=$(ticks)
  for _ in $(seq 1 "$2"); do
    t=$(curl -fs -o "$WORK/batch-answer" -w '%{time_total}' "$BASE/v1/batch" \
      -H 'content-type: application/x-ndjson' --data-binary @"$WORK/batch-$1.ndjson")
    runs+="$(awk -v n="$1" -v t="$t" 'BEGIN { printf "%.0f", n / t }') "
  done
  lines=$(grep -c '"status":200' "$WORK/batch-answer")
  # items|answered 200 (the last run)|median items/s|every run|stolen
  printf '%s\n' $runs | sort -n | awk -v n="$1" -v ok="$lines" -v all="$runs" -v st="$(stolen "$t0")" \
    '{ v[NR] = $1 } END { printf "%d|%d|%d|%s|%s\n", n, ok, v[int((NR + 1) / 2)], all, st }' >> "$WORK/batch"
}
: > "$WORK/batch"
if [ "$(curl -s -o /dev/null -w '%{http_code}' "$BASE/v1/batch" -H 'content-type: application/json' -d '{"requests":[]}')" = 200 ]; then
  batch 10000 5
  batch 100000 3
fi

served=$(curl -fs "$BASE/metrics" | awk '/^http_requests_total/ {s += $2} END {printf "%d", s}')
peak=$(awk '/VmHWM/ {printf "%.1f MB", $2 / 1024}' "/proc/$svc/status")
echo
echo "accel-profiles load benchmark, $(date -u +%Y-%m-%d), $(nproc) cores, wrk -t2, ${DUR} s per run"
echo
printf '| %-40s | %5s | %10s | %9s | %9s | %6s | %14s | %7s |\n' run conns "req/s" p50 p99 errors "ratio to bound" stolen
printf '|%s|%s|%s|%s|%s|%s|%s|%s|\n' "$(printf -- '-%.0s' {1..42})" "-------" "------------" "-----------" "-----------" "--------" "----------------" "---------"
while IFS='|' read -r name c rps p50 p99 err st; do
  case "$name" in
    static\ trajectory*) bound=$rps; ratio="(bound)" ;;
    static\ equilibrium*) bound=$rps; ratio="(bound)" ;;
    *) ratio=$(awk -v a="$rps" -v b="$bound" 'BEGIN { printf "%.0f %%", 100 * a / b }') ;;
  esac
  printf '| %-40s | %5s | %10s | %9s | %9s | %6s | %14s | %7s |\n' "$name" "$c" "$rps" "$p50" "$p99" "$err" "$ratio" "$st"
done < "$WORK/results"
if [ -s "$WORK/batch" ]; then
  single=$(awk -F'|' '$1 ~ /POST equilibrium, varied/ && $2 == 64 {print $3}' "$WORK/results")
  echo
  echo "| batch (NDJSON, equilibrium, varied mass) | items | answered 200 | items/s (median) | ratio to single requests at 64 | every run | stolen |"
  echo "|---|---|---|---|---|---|---|"
  while IFS='|' read -r n ok ips all st; do
    echo "| /v1/batch | $n | $ok | $ips | $(awk -v a="$ips" -v b="$single" 'BEGIN { printf "%.1f×", a / b }') | $all| $st |"
  done < "$WORK/batch"
fi
echo
echo "requests served by the service: $served; its peak memory (VmHWM): $peak"
