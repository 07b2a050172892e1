#!/usr/bin/env bash
# The curl suite's load mode: curl's own parallel transfers, every answer checked in bulk after
# the run.
#
#   tests/curl/load.sh BASE_URL [N [P]] [options]     (also: tests/curl/suite.sh BASE load N P …)
#
#   N                  requests (default 2000), in the mix below
#   P                  connections (default 16): one curl with --parallel --parallel-max P, or,
#                      paced, P curls of one connection each
#   --duration S       repeat N-request rounds until S seconds have passed (paced: each stage
#                      runs S seconds at its rate)
#   --rate R           R requests/s in all, spread over the P connections
#   --ramp R1,R2,...   stages at those rates, one after the other (N split between them)
#   --mix NAME         mixed (default: every scenario below by its weight), or one scenario
#   --out FILE         every request as a row: FILE.ndjson or FILE.csv
#   --requests FILE    only write the mix's N requests as TSV (method, path, content type,
#                      body with \n for a newline) for another tool, and exit
#
# Each transfer's status, media type and size come from curl's --write-out; each body is kept
# until the run ends and then checked in bulk (jq once per scenario, md5sum once): status 200,
# the scenario's media type, size_download equal to the file and to Content-Length, the
# content (what the scenario computed, for the request it was: the vehicle, the mass, every
# batch item), and for the repeatable scenarios the same bytes as a reference answer fetched
# before the run. Prints one line per scenario and stage, errors by kind, and
# "N passed, N failed"; exits 1 when any check fails. Needs bash, curl (7.84 or later), jq,
# awk, md5sum.
set -uo pipefail

BASE=${1:?usage: load.sh BASE_URL [N [P]] [--duration S] [--rate R | --ramp R1,R2,...] [--mix NAME] [--out FILE] [--requests FILE]}
BASE=${BASE%/}
shift
N=2000
P=16
[ $# -gt 0 ] && [[ $1 != --* ]] && { N=$1; shift; }
[ $# -gt 0 ] && [[ $1 != --* ]] && { P=$1; shift; }
DURATION=
RATES=
MIX=mixed
OUT=
REQUESTS=
while [ $# -gt 0 ]; do
  case "$1" in
    --duration) DURATION=${2:?--duration S}; shift 2 ;;
    --rate) RATES=${2:?--rate R}; shift 2 ;;
    --ramp) RATES=${2:?--ramp R1,R2,...}; shift 2 ;;
    --mix) MIX=${2:?--mix NAME}; shift 2 ;;
    --out) OUT=${2:?--out FILE}; shift 2 ;;
    --requests) REQUESTS=${2:?--requests FILE}; shift 2 ;;
    *) echo "load.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
whole() { [[ $2 =~ ^[1-9][0-9]*$ ]] || { echo "load.sh: $1 must be a whole number > 0, not '$2'" >&2; exit 2; }; }
whole N "$N"
whole P "$P"
[ -z "$DURATION" ] || whole --duration "$DURATION"
for r in ${RATES//,/ }; do whole "rate" "$r"; done
case "$OUT" in '' | *.ndjson | *.csv) ;; *) echo "load.sh: --out FILE must end in .ndjson or .csv" >&2; exit 2 ;; esac

# The mix: scenario, weight in 20, media type, minimum body size. A request's index i picks its
# scenario (slot i % 20) and its variant (below, in requests()).
SCENARIOS='catalogue 4 application/json 100
trajectory-cached 6 application/json 1000
trajectory-uncached 4 application/json 1000
equilibrium 4 application/json 100
batch 2 application/x-ndjson 100'
if [ "$MIX" != mixed ]; then
  SCENARIOS=$(awk -v m="$MIX" '$1 == m { $2 = 20; print }' <<< "$SCENARIOS")
  [ -n "$SCENARIOS" ] || { echo "load.sh: --mix is mixed, catalogue, trajectory-cached, trajectory-uncached, equilibrium or batch, not '$MIX'" >&2; exit 2; }
fi

TMP=$(mktemp -d)
# A run's own masses (1500 + SEED + i/10000 kg), so that no answer of an earlier run is in the cache.
SEED=${SEED:-$(( RANDOM % 10000 ))}
trap '[ -n "${KEEP:-}" ] || rm -rf "$TMP"' EXIT

# The catalogue's ids, for the variants.
if ! curl -fsS "$BASE/v1/vehicles" -o "$TMP/vehicles.json" || ! jq -r '.vehicles[].id' "$TMP/vehicles.json" > "$TMP/ids" || [ ! -s "$TMP/ids" ]; then
  echo "load.sh: no catalogue at $BASE/v1/vehicles" >&2
  echo "0 passed, 1 failed"
  exit 1
fi

# requests FROM COUNT: TSV rows of index, scenario, key, method, path, content type, body (\n
# for a newline). The key names what the answer must be about (an id, a mass); repeatable
# requests have the same scenario and key, and so the same bytes.
requests() {
  awk -v OFS="\t" -v seed="$SEED" -v from="$1" -v count="$2" -v scen="$SCENARIOS" -v idfile="$TMP/ids" '
    BEGIN {
      while ((getline id < idfile) > 0) ids[nid++] = id
      ns = split(scen, rows, "\n"); slot = 0
      for (s = 1; s <= ns; s++) { split(rows[s], f, " "); for (w = 0; w < f[2]; w++) pick[slot++] = f[1] }
      q = "\""
      for (i = from; i < from + count; i++) {
        sc = pick[i % 20]; id = ids[int(i / 20) % nid]
        if (sc == "catalogue") {
          if (i % 2) print i, sc, id, "GET", "/v1/vehicles/" id, "", ""
          else print i, sc, "_list", "GET", "/v1/vehicles", "", ""
        } else if (sc == "trajectory-cached") {
          print i, sc, id, "GET", "/v1/vehicles/" id "/trajectory?until_time_s=20", "", ""
        } else if (sc == "trajectory-uncached") {
          # A mass of its own for every request: never answered from the cache.
          mass = sprintf("%.4f", 1500 + seed / 100 + i / 10000)
          print i, sc, mass, "POST", "/v1/trajectories", "application/json", \
            "{" q "vehicle" q ":{" q "id" q ":" q "dodge-intrepid-1995" q "," q "mass_kg" q ":" mass "}," q "simulation" q ":{" q "until" q ":{" q "time_s" q ":20}}}"
        } else if (sc == "equilibrium") {
          g = (int(i / 20) % 3) * 2
          print i, sc, id "@" g, "POST", "/v1/equilibrium", "application/json", \
            "{" q "vehicle" q ":{" q "id" q ":" q id q "}," q "road" q ":{" q "grade" q ":{" q "kind" q ":" q "constant" q "," q "grade_percent" q ":" g "}}}"
        } else if (sc == "batch") {
          body = ""
          for (k = 0; k < 8; k++) {
            mass = sprintf("%.4f", 900 + seed / 100 + i / 10000 + k)
            body = body "{" q "id" q ":" q "m" mass q "," q "url" q ":" q "/v1/equilibrium" q "," q "body" q ":{" q "vehicle" q ":{" q "id" q ":" q "geo-metro-1996" q "," q "mass_kg" q ":" mass "}}}\\n"
          }
          print i, sc, sprintf("%.4f", 900 + seed / 100 + i / 10000), "POST", "/v1/batch", "application/x-ndjson", body
        }
      }
    }'
}

if [ -n "$REQUESTS" ]; then
  requests 0 "$N" | cut -f4- > "$REQUESTS"
  echo "wrote $N requests to $REQUESTS"
  exit 0
fi

# config DIR: a curl config of the requests on stdin, each transfer's body to DIR/i.scenario.key
# and one line of its figures on stdout.
WRITE_OUT='%{filename_effective}\t%{http_code}\t%{content_type}\t%{size_download}\t%header{content-length}\t%{time_total}\t%{time_starttransfer}\t%{num_connects}\t%{exitcode}\t%{errormsg}\n'
config() {
  WRITE_OUT=$WRITE_OUT awk -F'\t' -v dir="$1" -v base="$BASE" '
    function quoted(s) { gsub(/\\/, "\\\\", s); gsub(/"/, "\\\"", s); gsub(/\\\\n/, "\\n", s); return "\"" s "\"" }
    {
      if (NR > 1) print "next"
      print "url = " quoted(base $5)
      print "output = " quoted(dir "/" $1 "." $2 "." $3)
      print "write-out = \"" ENVIRON["WRITE_OUT"] "\""
      print "silent"
      if ($4 != "GET") { print "request = " $4; print "header = " quoted("content-type: " $6); print "data-binary = " quoted($7) }
    }'
}

# The reference answers: each repeatable request fetched once before the run.
mkdir -p "$TMP/ref"
requests 0 "$(( N < 20 * 39 ? N : 20 * 39 ))" | awk -F'\t' '$2 != "trajectory-uncached" && $2 != "batch" && !seen[$2 "." $3]++' |
  config "$TMP/ref" | curl -K - > /dev/null 2>&1
(cd "$TMP/ref" && find . -type f -printf '%f\n' | xargs -r md5sum) | awk '{ sub(/^[0-9]+\./, "", $2); print $2, $1 }' > "$TMP/ref.md5"

# run STAGE FROM COUNT RATE: the transfers, RATE 0 for as fast as P connections go.
run() {
  local stage=$1 from=$2 count=$3 rate=$4 dir="$TMP/s$1"
  mkdir -p "$dir"
  requests "$from" "$count" > "$dir.tsv"
  local t0 t1
  t0=$(date +%s.%N)
  if [ "$rate" = 0 ]; then
    config "$dir" < "$dir.tsv" | curl --parallel --parallel-immediate --parallel-max "$P" -K - > "$dir.wo" 2> "$dir.err"
  else
    # curl's --rate paces serial transfers only (it has no effect with --parallel): P curls of
    # one connection each, at R/P per second (per minute in the argument, for its resolution).
    local k per=$(( rate * 60 / P ))
    [ "$per" -gt 0 ] || per=1
    [ "$per" -le 60000 ] || echo "load.sh: $rate req/s over $P connections is over curl's 1000/s a connection; those run unpaced" >&2
    for k in $(seq 0 $(( P - 1 ))); do
      awk -F'\t' -v k="$k" -v p="$P" 'NR % p == k' "$dir.tsv" | config "$dir" | curl --rate "$per/m" -K - > "$dir.wo.$k" 2> "$dir.err.$k" &
    done
    wait
    cat "$dir".wo.* > "$dir.wo"
  fi
  t1=$(date +%s.%N)
  check "$stage" "$dir"
  echo "$stage $count $rate $t0 $t1 $(date +%s.%N)" >> "$TMP/stages"
  [ -n "$OUT" ] || rm -rf "$dir"
}

# check STAGE DIR: every planned request's verdict, in bulk, as rows of stage, index, scenario,
# key, status, bytes, time_total, ttfb, connects, error kind (empty when it passed) and detail.
check() {
  local stage=$1 dir=$2
  # The content: one jq per scenario over all its bodies, a verdict per JSON value with the file
  # it came from. A body jq cannot read stops that jq: the bodies after it get no verdict, and a
  # body without one fails.
  while read -r sc _; do
    local expr
    case "$sc" in
      catalogue) expr='if $k == "_list" then .count == (.vehicles | length) and .count > 0 else .id == $k end' ;;
      trajectory-cached) expr='(.t_s | length) == 201 and .summary.stop_reason == "time" and .vehicle.id == $k' ;;
      # Eq 29 at rest: R_r = 9.8066·M·(C_r/1000)·c3, with the Intrepid's C_r 1.25 and c3 4.575.
      trajectory-uncached) expr='(.t_s | length) == 201 and .summary.stop_reason == "time" and .vehicle.id == "dodge-intrepid-1995" and (.rolling_resistance_n[0] - 9.8066 * ($k | tonumber) * 1.25 / 1000 * 4.575 | fabs) < 1e-9' ;;
      equilibrium) expr='.equilibrium_speed_kmh > 0 and .vehicle.id == ($k | split("@")[0]) and .grade_percent == ($k | split("@")[1] | tonumber)' ;;
      # Item j of a batch is its mass + j kg: the items' offsets, as bits, must make 255.
      batch) expr='if .status == 200 and .body.equilibrium_speed_kmh > 0 then pow(2; (.id | ltrimstr("m") | tonumber) - ($k | tonumber) | round) else 0 end' ;;
    esac
    find "$dir" -type f -name "*.$sc.*" -print0 | xargs -0 -r jq -nr '
      inputs as $v | (input_filename | split("/")[-1] | split(".")) as $p | ($p[2:] | join(".")) as $k
      | [$p[0], (try ($v | '"$expr"') catch false | if type == "number" then . elif . == true then 1 else 0 end)] | @tsv' 2> /dev/null
  done <<< "$SCENARIOS" | awk '{ n[$1]++; ok[$1] += $2 } END { for (i in n) print i, n[i], ok[i] }' > "$dir.content"
  # The bytes: size on disk, and the md5 of each repeatable scenario's body.
  find "$dir" -type f -printf '%f %s\n' > "$dir.sizes"
  (cd "$dir" && find . -type f ! -name '*.trajectory-uncached.*' ! -name '*.batch.*' -printf '%f\n' | xargs -r md5sum) > "$dir.md5"
  awk -F'\t' -v stage="$stage" -v scen="$SCENARIOS" -v sizes="$dir.sizes" -v md5s="$dir.md5" -v refs="$TMP/ref.md5" -v content="$dir.content" -v wo="$dir.wo" '
    BEGIN {
      ns = split(scen, rows, "\n")
      for (s = 1; s <= ns; s++) { split(rows[s], f, " "); type[f[1]] = f[3]; least[f[1]] = f[4] }
      while ((getline l < sizes) > 0) { split(l, a, " "); split(a[1], b, "."); disk[b[1]] = a[2] }
      while ((getline l < refs) > 0) { split(l, a, " "); ref[a[1]] = a[2] }
      while ((getline l < md5s) > 0) { split(l, a, " "); split(a[2], b, "."); sum[b[1]] = a[1] }
      while ((getline l < content) > 0) { split(l, a, " "); lines[a[1]] = a[2]; good[a[1]] = a[3] }
      while ((getline l < wo) > 0) {
        split(l, w, "\t"); nf = split(w[1], path, "/"); i = path[nf]; sub(/\..*/, "", i); seen[i] = l
      }
      FS = "\t"
    }
    {
      i = $1; sc = $2; key = $3; err = ""; detail = ""
      if (!(i in seen)) { print stage, i, sc, key, "", "", "", "", "", "missing", "no transfer reported"; next }
      split(seen[i], w, "\t")
      status = w[2]; ct = w[3]; bytes = w[4]; clen = w[5]
      if (w[9] != 0) { err = "transport"; detail = "curl " w[9] ": " w[10] }
      else if (status != 200) { err = "status"; detail = "status " status }
      else if (index(ct, type[sc]) != 1) { err = "media-type"; detail = "content type " ct }
      else if (bytes != disk[i] || (clen != "" && clen != bytes) || bytes < least[sc]) {
        err = "size"; detail = "size " bytes ", on disk " disk[i] ", content-length " clen
      }
      else if (!(i in lines) || (sc == "batch" ? lines[i] != 8 || good[i] != 255 : lines[i] != 1 || good[i] != 1)) {
        err = "content"; detail = (i in lines ? lines[i] " values, verdict " good[i] : "no verdict")
      }
      else if ((sc "." key) in ref && sum[i] != ref[sc "." key]) { err = "content"; detail = "not the reference bytes" }
      print stage, i, sc, key, status, bytes, w[6], w[7], w[8], err, detail
    }' OFS='\t' "$dir.tsv" >> "$TMP/rows"
}

# The stages: one as fast as it goes, or one per rate; with --duration, rounds until it is up.
: > "$TMP/rows"
: > "$TMP/stages"
next_index=0
stage=0
if [ -z "$RATES" ]; then
  # With --duration, after the first N the next round is sized by the rate seen so far to fill
  # the time left, so the load is one long run rather than bursts between the checks.
  end=$(( $(date +%s) + ${DURATION:-0} ))
  count=$N
  while :; do
    run "$stage" "$next_index" "$count" 0
    next_index=$(( next_index + count ))
    stage=$(( stage + 1 ))
    left=$(( end - $(date +%s) ))
    [ -n "$DURATION" ] && [ "$left" -gt 0 ] || break
    count=$(awk -v n="$N" -v left="$left" '{ secs += $5 - $4; done += $2 } END { c = int(done / secs * left); print (c > n ? c : n) }' "$TMP/stages")
  done
else
  set -f
  rates=(${RATES//,/ })
  set +f
  for rate in "${rates[@]}"; do
    if [ -n "$DURATION" ]; then count=$(( rate * DURATION )); else count=$(( N / ${#rates[@]} )); fi
    [ "$count" -gt 0 ] || count=1
    run "$stage" "$next_index" "$count" "$rate"
    next_index=$(( next_index + count ))
    stage=$(( stage + 1 ))
  done
fi

# The report: a line per scenario and stage (latencies sorted by sort, streamed), the errors by
# kind, the first failures.
awk -F'\t' '{ print $1 "\t" $3 "\t" ($7 == "" ? 0 : $7) "\t" ($10 == "" ? 1 : 0) "\t" $9; print $1 "\t~all\t" ($7 == "" ? 0 : $7) "\t" ($10 == "" ? 1 : 0) "\t" $9 }' "$TMP/rows" |
  sort -t"$(printf '\t')" -k1,1n -k2,2 -k3,3g |
  awk -F'\t' -v stages="$TMP/stages" '
    BEGIN { while ((getline l < stages) > 0) { split(l, a, " "); rate[a[1]] = a[3]; wall[a[1]] = a[5] - a[4] } }
    function pct(q,   k) { k = int(n * q + 0.999999); if (k < 1) k = 1; if (k > n) k = n; return t[k] * 1000 }
    function flush() {
      if (n == 0) return
      label = "stage " st (rate[st] > 0 ? " at " rate[st] " req/s" : " unpaced") (sc == "~all" ? ", " conn " connections" : " " sc)
      printf "%-44s %6d requests %6d ok %8.1f req/s  p50 %7.2f ms  p90 %7.2f ms  p99 %7.2f ms  max %7.2f ms\n", \
        (sc == "~all" ? "" : "  ") label, n, ok, n / wall[st], pct(0.5), pct(0.9), pct(0.99), pct(1)
      n = 0; ok = 0; conn = 0
    }
    $1 != st || $2 != sc { flush(); st = $1; sc = $2 }
    { t[++n] = $3; ok += $4; conn += $5 }
    END { flush() }'
awk -F'\t' -v stages="$TMP/stages" '
  BEGIN { while ((getline l < stages) > 0) { split(l, a, " "); total += a[2]; secs += a[5] - a[4]; checks += a[6] - a[5] } }
  $10 != "" { errs[$10]++; nerr++; if (nerr <= 10) printf "FAIL stage %s request %s %s %s: %s: %s\n", $1, $2, $3, $4, $10, $11 > "/dev/stderr" }
  END {
    printf "throughput %.1f requests/s over %.2f s (%d requests; their checks after, %.2f s)\n", total / secs, secs, total, checks
    printf "errors:"; if (nerr == 0) printf " none"
    split("transport status media-type size content missing", kinds, " ")
    for (k = 1; k <= 6; k++) if (kinds[k] in errs) printf " %s %d", kinds[k], errs[kinds[k]]
    printf "\n"
  }' "$TMP/rows"

if [ -n "$OUT" ]; then
  case "$OUT" in
    *.csv)
      { echo "stage,index,scenario,key,status,bytes,time_total_s,ttfb_s,connects,error,detail"
        awk -F'\t' '{ gsub(/"/, "\"\"", $11); printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s,\"%s\"\n", $1, $2, $3, $4, $5, $6, $7, $8, $9, $10, $11 }' "$TMP/rows"; } > "$OUT" ;;
    *.ndjson)
      jq -cR 'split("\t") | {stage: (.[0] | tonumber), index: (.[1] | tonumber), scenario: .[2], key: .[3],
        status: (.[4] | tonumber? // null), bytes: (.[5] | tonumber? // null), time_total_s: (.[6] | tonumber? // null),
        ttfb_s: (.[7] | tonumber? // null), connects: (.[8] | tonumber? // null), ok: (.[9] == ""), error: .[9], detail: .[10]}' "$TMP/rows" > "$OUT" ;;
  esac
  echo "rows in $OUT"
fi

pass=$(awk -F'\t' '$10 == ""' "$TMP/rows" | wc -l)
fail=$(awk -F'\t' '$10 != ""' "$TMP/rows" | wc -l)
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -gt 0 ]
