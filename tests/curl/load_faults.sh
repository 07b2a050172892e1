#!/usr/bin/env bash
# The load mode's checks shown to fail: against tests/curl/faulty.py, which plants one kind of
# fault in each scenario, the load mode must exit 1 and count exactly the failures planted
# (a size, a media-type, a content, a status and a content failure), and against a port where
# nothing listens, count every request as a transport failure.
#
#   bash tests/curl/load_faults.sh [PORT]      (default 18095; PORT+1 must be free too)
set -uo pipefail
cd "$(dirname "$0")/../.."
PORT=${1:-18095}
python3 tests/curl/faulty.py "$PORT" &
faulty=$!
trap 'kill "$faulty" 2> /dev/null' EXIT
for _ in $(seq 1 50); do curl -fs "http://127.0.0.1:$PORT/v1/vehicles" > /dev/null 2>&1 && break; sleep 0.1; done
pass=0
fail=0
expect() { # NAME OUTPUT RC LINE
  if [ "$3" = 1 ] && grep -qxF "$4" <<< "$2"; then pass=$((pass + 1)); else
    fail=$((fail + 1)); printf 'FAIL %s: exit %s, no line "%s" in\n%s\n' "$1" "$3" "$4" "$2" >&2; fi
}
# 200 requests: slots of 20 give 40 catalogue (20 of them the list, which passes), 60 cached
# trajectories, 40 uncached, 40 equilibria and 20 batches.
out=$(bash tests/curl/load.sh "http://127.0.0.1:$PORT" 200 8 2> /dev/null)
expect "planted faults" "$out" "$?" "20 passed, 180 failed"
if grep -qx 'errors: status 40 media-type 60 size 20 content 60' <<< "$out"; then pass=$((pass + 1)); else
  fail=$((fail + 1)); printf 'FAIL errors by kind: %s\n' "$(grep '^errors:' <<< "$out")" >&2; fi
# Paced, and with the rows written: the same verdicts.
out=$(bash tests/curl/load.sh "http://127.0.0.1:$PORT" 40 4 --rate 400 --out "target/load-faults.csv" 2> /dev/null)
expect "planted faults, paced" "$out" "$?" "4 passed, 36 failed"
if [ "$(awk -F, 'NR > 1 && $10 != "" { n[$10]++ } END { print n["size"] + 0, n["media-type"] + 0, n["content"] + 0, n["status"] + 0 }' target/load-faults.csv)" = "4 12 12 8" ]; then
  pass=$((pass + 1))
else
  fail=$((fail + 1)); echo "FAIL the CSV rows' error kinds" >&2
fi
# Nothing listening once the catalogue is read: every transfer a transport failure.
kill "$faulty"; wait "$faulty" 2> /dev/null
python3 - "$PORT" <<'PY' &
import http.server, json, sys
class H(http.server.BaseHTTPRequestHandler):
    def do_GET(self):
        body = json.dumps({"count": 1, "vehicles": [{"id": "geo-metro-1996"}]}).encode()
        self.send_response(200); self.send_header("content-length", str(len(body))); self.end_headers(); self.wfile.write(body)
        raise SystemExit  # one answer, then nothing listens
    def log_message(self, *a): pass
http.server.HTTPServer(("127.0.0.1", int(sys.argv[1])), H).handle_request()
PY
faulty=$!
sleep 0.5
out=$(bash tests/curl/load.sh "http://127.0.0.1:$PORT" 20 4 2> /dev/null)
expect "nothing listening" "$out" "$?" "0 passed, 20 failed"
if grep -q '^errors: transport 20$' <<< "$out"; then pass=$((pass + 1)); else fail=$((fail + 1)); echo "FAIL transport: $out" >&2; fi
echo "load mode's fault checks: $pass passed, $fail failed"
[ "$fail" -eq 0 ]
