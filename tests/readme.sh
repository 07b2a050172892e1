#!/usr/bin/env bash
# Runs every line of the `sh` examples in README.md and docs/ against BASE_URL (the examples use
# http://127.0.0.1:8080) and checks that each succeeds: so that no example can rot.
set -uo pipefail
BASE=${1:?usage: readme.sh BASE_URL}
cd "$(dirname "$0")/.."
pass=0
fail=0
while IFS= read -r line; do
  cmd=${line//http:\/\/127.0.0.1:8080/$BASE}
  out=$(bash -c "set -o pipefail; $cmd" 2>&1)
  rc=$?
  # 23: curl could not write because `head` had what it wanted and closed the pipe; 141: a
  # command between them (grep) got SIGPIPE for the same reason (a long /metrics, after the
  # generated requests of schemathesis).
  if { [ "$rc" -eq 0 ] || [ "$rc" -eq 23 ] || [ "$rc" -eq 141 ]; } && [ -n "$out" ]; then
    pass=$((pass + 1))
  else
    fail=$((fail + 1))
    printf 'FAIL README example: %s\n%s\n' "$line" "$(printf '%s' "$out" | head -c 300)" >&2
  fi
done < <(awk '/^```sh$/ {on = 1; next} /^```$/ {on = 0} on {print}' README.md docs/api.md docs/guide.md docs/operations.md)
echo "README and docs examples: $pass passed, $fail failed"
[ "$fail" -eq 0 ] && [ "$pass" -gt 0 ]
