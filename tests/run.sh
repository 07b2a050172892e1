#!/usr/bin/env bash
# The test command: every test of the project, or one tier of them by name.
#
#   bash tests/run.sh            # everything (README.md's test command, and CI's)
#   bash tests/run.sh TIER ...   # those tiers alone, in the order given
#
# Tiers (tests/README.md says what each holds):
#   quick     the import graph, cargo test (unit, property, integration through app(), the
#             OpenAPI drift test, doc tests, the graceful-shutdown test), the crate's docs, and
#             against the release binary the curl suite and every example of README.md and docs/
#   contract  the OpenAPI linters, Schemathesis, hostile clients, a full disk and exhausted
#             descriptors, the memory budget
#   load      the curl load mode (unpaced, ramped, timed) and its checks on planted faults
#   fleet     the development tables' error figures, intervals and constants (tests/fleet/)
#   clients   the generated Python and TypeScript clients, clients that send all before they read
#   python    the Python package: its wheel, an offline install, its answers the service's, Dask
#   browser   the dashboard in headless Chromium with axe-core
#   sumo      the SUMO export in a real SUMO run
#   deploy    the Kubernetes manifests, and three replicas behind nginx
#   soak      60 s of mixed load with faults
#   spark     the Python package on PySpark's mapInArrow (not in "all": run it when asked)
#   rolling   ten minutes of mixed load through nginx across rolling restarts of two replicas
#             (not in "all": run it when asked)
#
# Every server a tier starts binds a free port of its own, so two checkouts can test at once.
# Needs curl, jq, nginx, npm, python3-venv, chromium and chromium-driver: tests/setup.sh
# installs them (as root or with passwordless sudo) or stops with the command to run.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=tests/setup.sh
source tests/setup.sh

ALL=(quick contract load fleet clients python browser sumo deploy soak)
KNOWN=" ${ALL[*]} spark rolling "
tiers=("$@")
[ "${#tiers[@]}" -gt 0 ] || tiers=("${ALL[@]}")
for t in "${tiers[@]}"; do
  [[ "$KNOWN" == *" $t "* ]] || { echo "unknown tier $t (one of:$KNOWN)"; exit 2; }
done

# N consecutive free ports on 127.0.0.1: the first of them.
free_ports() {
  python3 - "$1" << 'EOF'
import random, socket, sys
n = int(sys.argv[1])
for _ in range(200):
    first = random.randrange(20000, 60000 - n)
    socks = []
    try:
        for p in range(first, first + n):
            s = socket.socket()
            s.bind(("127.0.0.1", p))
            socks.append(s)
        print(first)
        break
    except OSError:
        pass
    finally:
        for s in socks:
            s.close()
else:
    sys.exit("no free ports")
EOF
}

export ACCEL_BIND=${ACCEL_BIND:-127.0.0.1:$(free_ports 1)}
BASE="http://$ACCEL_BIND"
server=

# The release binary, started by the README's run command, once for the tiers that need it.
serve() {
  [ -z "$server" ] || return 0
  cargo build --release --locked
  cargo run --release --locked > target/server.log 2>&1 &
  server=$!
  trap 'kill -TERM "$server" 2> /dev/null || true' EXIT
  # Built above, so `cargo run` only starts it; up to 2 min in case it must build again.
  for _ in $(seq 1 600); do
    curl -fs "$BASE/readyz" > /dev/null 2>&1 && break
    kill -0 "$server" 2> /dev/null || break
    sleep 0.2
  done
  curl -fs "$BASE/readyz" > /dev/null || { echo "the service did not start"; cat target/server.log; exit 1; }
}

tier_quick() {
  # The architecture: imports only go down, no cycle between files (re-exports followed; the
  # checker first shown to fail on planted cycles); the physics crate builds on no HTTP,
  # async or JSON crate.
  python3 tests/arch/imports.py --self-test
  python3 tests/arch/imports.py
  if cargo tree -p accel-model -e normal --prefix none --locked | grep -E '^(axum|hyper|tokio|tower|serde_json|pyo3) '; then
    echo "FAIL the physics crate depends on an HTTP, async, JSON or Python crate"
    exit 1
  fi
  # The Python package is a Python extension: built by maturin (tier python), not linked here.
  cargo test --workspace --exclude accel-profiles-py --locked
  # The physics crate's reference builds without a broken link.
  RUSTDOCFLAGS="-D warnings" cargo doc -p accel-model --no-deps --locked --quiet
  serve
  bash tests/curl/suite.sh "$BASE"
  bash tests/readme.sh "$BASE"
}

tier_contract() {
  # The OpenAPI document through Redocly (recommended) and Spectral (spectral:oas): no error,
  # no warning.
  bash tests/contract/lint.sh
  serve
  # Schemathesis against the served document: every operation and phase, no failure, error
  # or warning.
  bash tests/contract/schemathesis.sh "$BASE"
  # Slow and hostile clients: header, body and idle timeouts, head and body limits, ids.
  python3 tests/reliability/hostile.py "$BASE"
  # Below HTTP, on servers of their own: a 100 000-item batch sent before it is read with
  # TMPDIR on a 2 MiB tmpfs (mounted as root; skipped, saying so, without the right), every
  # answer in order, and refused before its answer starts where no memory can hold it
  # either; 400 idle connections under ulimit -n 256.
  python3 tests/reliability/below_http.py target/release/accel-profiles
  # The memory budget: six near-limit tables, four 100 000-item batches and 32 trajectory
  # clients at once, on a server of its own: peak resident memory under 200 MiB, 503s only
  # as problem+json with Retry-After, every streamed answer logged with its duration and bytes.
  python3 tests/contract/memory.py target/release/accel-profiles "$(free_ports 1)"
}

tier_load() {
  serve
  # The curl load mode (parallel transfers, every answer checked after the run): unpaced with
  # the rows as NDJSON, ramped by rate, for a duration; then its checks shown to fail on
  # planted faults (tests/curl/load_faults.sh, on two ports of its own).
  bash tests/curl/suite.sh "$BASE" load 4000 32 --out target/load.ndjson
  [ "$(jq -s 'length == 4000 and all(.ok)' target/load.ndjson)" = true ] || { echo "FAIL the load mode's NDJSON rows"; exit 1; }
  bash tests/curl/suite.sh "$BASE" load 600 8 --ramp 200,400,800 --out target/load-ramp.csv
  bash tests/curl/suite.sh "$BASE" load 1000 16 --duration 3
  bash tests/curl/load_faults.sh "$(free_ports 2)"
}

tier_fleet() {
  serve
  # Real cars: the development tables through POST /v1/fleet/predictions, both physics; the
  # paper mapping gives the data's baseline, the extended physics its recorded figures; the
  # 80 % intervals' constants and coverage (docs/model.md §11.5); the physics' constants
  # still the cross-validation's choice (§11.4). Electric cars (docs/electric.md) are posted
  # with the published top speed as their limit.
  for table in vehicles/fleet-dev.csv vehicles/ev-dev.csv; do
    python3 tests/fleet/mape.py "$BASE" "$table" --check
    python3 tests/fleet/intervals.py "$BASE" "$table" --check
    python3 tests/fleet/constants_cv.py "$BASE" "$table" --check
  done
}

tier_clients() {
  serve
  # Python: the requests + pandas example, and a client generated from the OpenAPI document.
  bash tests/python.sh "$BASE"
  # TypeScript: a client generated by openapi-typescript, used through openapi-fetch, strict;
  # every JSON operation called (and a planted misuse shown to fail to type-check).
  bash tests/typescript.sh "$BASE"
  # Clients that send all before they read (urllib, requests): a 100 000-item batch and a
  # 150 000-row fleet table, every answer read (requests in the generated client's venv).
  target/venv-python/bin/python tests/contract/clients.py "$BASE"
}

tier_python() {
  serve
  # The Python package (crates/accel-py, docs/scale.md): the wheel built by maturin and
  # installed offline in a fresh venv; predict, trajectory and catalogue equal to the
  # service's answers; 200 000 rows on Dask's two worker processes equal to one process's.
  bash tests/py/run.sh "$BASE"
}

tier_spark() {
  # The Python package on PySpark (Java 17, pyspark from PyPI): 40 000 rows by mapInArrow on
  # local[2], equal to one process's answer.
  bash tests/py/run.sh "$BASE" spark
}

tier_browser() {
  serve
  # The dashboard in headless Chromium (Debian's chromium and chromium-driver; selenium in a
  # venv of its own), at 1 400 and 390 px. A screenshot of every view is kept in
  # target/browser/. axe-core (npm) checks every view for serious or critical violations.
  if [ ! -x target/venv-browser/bin/python ]; then
    python3 -m venv target/venv-browser
    target/venv-browser/bin/pip install --quiet --disable-pip-version-check selenium
  fi
  if [ ! -f target/npm-axe/node_modules/axe-core/axe.min.js ]; then
    mkdir -p target/npm-axe
    (cd target/npm-axe && npm install --silent --no-audit --no-fund --no-save axe-core@4 > /dev/null)
  fi
  SE_OFFLINE=true target/venv-browser/bin/python tests/browser/dashboard.py "$BASE" target/browser target/release/accel-profiles
}

tier_sumo() {
  serve
  # The SUMO export in a real SUMO run (eclipse-sumo from PyPI, in a venv of its own).
  bash tests/sumo/check.sh "$BASE"
}

tier_deploy() {
  # The Kubernetes manifests, validated offline and held to the service's settings.
  bash tests/deploy/run.sh
  cargo build --release --locked
  # Three replicas behind nginx (deploy/nginx/nginx.conf): failover, a shared cache and a
  # rolling restart under load, on four ports of their own.
  python3 tests/deploy/replicas.py target/release/accel-profiles "$(free_ports 4)"
}

tier_rolling() {
  cargo build --release --locked
  # Mixed load through nginx (deploy/nginx/) in front of two replicas, each restarted every
  # 30 s in turn (SIGTERM, exit 0, started again), every answer checked, ten minutes
  # (docs/operations.md has the figures).
  python3 tests/deploy/rolling_soak.py target/release/accel-profiles "$(free_ports 3)" 600
}

tier_soak() {
  # The soak test with faults, 60 s, on its own port (tests/soak.sh 600 for ten minutes).
  bash tests/soak.sh 60 "$(free_ports 1)"
}

for t in "${tiers[@]}"; do
  echo "== tier $t"
  "tier_$t"
done

if [ -n "$server" ]; then
  # Graceful stop: SIGTERM, exit 0.
  kill -TERM "$server"
  wait "$server"
  trap - EXIT
  echo "server stopped cleanly"
fi
