#!/usr/bin/env bash
# The test command: every test of the project.
#   1. cargo test: unit, property, integration (through app()), OpenAPI drift, doc tests,
#      and the graceful-shutdown test against the real binary;
#   2. the release binary started by the README's run command, and against it the curl
#      suite and its load mode, every curl example of README.md and docs/, the fleet table's error
#      figures (tests/fleet/mape.py), the Python example and the
#      generated Python client, the dashboard's browser test, and the SUMO
#      check (the exported vType in a real SUMO run against the model's trajectory).
# Needs curl, jq, python3-venv, chromium and chromium-driver: tests/setup.sh installs them
# (as root or with passwordless sudo) or stops with the command to run.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=tests/setup.sh
source tests/setup.sh

# The architecture: imports only go down, no cycle between files (re-exports followed; the
# checker first shown to fail on planted cycles); the physics crate builds on no HTTP, async
# or JSON crate.
python3 tests/arch/imports.py --self-test
python3 tests/arch/imports.py
if cargo tree -p accel-model -e normal --prefix none --locked | grep -E '^(axum|hyper|tokio|tower|serde_json) '; then
  echo "FAIL the physics crate depends on an HTTP, async or JSON crate"
  exit 1
fi
# The Kubernetes manifests, validated offline and held to the service's settings.
bash tests/deploy/run.sh
# The OpenAPI document through Redocly (recommended) and Spectral (spectral:oas): no error,
# no warning.
bash tests/contract/lint.sh

cargo test --workspace --locked
# The physics crate's reference builds without a broken link.
RUSTDOCFLAGS="-D warnings" cargo doc -p accel-model --no-deps --locked --quiet

export ACCEL_BIND=${ACCEL_BIND:-127.0.0.1:8080}
BASE="http://$ACCEL_BIND"
cargo build --release --locked
cargo run --release --locked > target/server.log 2>&1 &
server=$!
cleanup() { kill -TERM "$server" 2> /dev/null || true; }
trap cleanup EXIT
# Built above, so `cargo run` only starts it; up to 2 min in case it must build again.
for _ in $(seq 1 600); do
  curl -fs "$BASE/readyz" > /dev/null 2>&1 && break
  kill -0 "$server" 2> /dev/null || break
  sleep 0.2
done
curl -fs "$BASE/readyz" > /dev/null || { echo "the service did not start"; cat target/server.log; exit 1; }

bash tests/curl/suite.sh "$BASE"
# Its load mode (curl's parallel transfers, every answer checked after the run): unpaced with
# the rows as NDJSON, ramped by rate, for a duration; then its checks shown to fail on planted
# faults (tests/curl/load_faults.sh, on ports of its own).
bash tests/curl/suite.sh "$BASE" load 4000 32 --out target/load.ndjson
[ "$(jq -s 'length == 4000 and all(.ok)' target/load.ndjson)" = true ] || { echo "FAIL the load mode's NDJSON rows"; exit 1; }
bash tests/curl/suite.sh "$BASE" load 600 8 --ramp 200,400,800 --out target/load-ramp.csv
bash tests/curl/suite.sh "$BASE" load 1000 16 --duration 3
bash tests/curl/load_faults.sh 18095
# Schemathesis against the served document: every operation and phase, no failure, error or
# warning.
bash tests/contract/schemathesis.sh "$BASE"
# Slow and hostile clients: header, body and idle timeouts, head and body limits, request ids.
python3 tests/reliability/hostile.py "$BASE"
bash tests/readme.sh "$BASE"
# Real cars: the fleet development table through POST /v1/fleet/predictions, both physics;
# the paper mapping must give the data's baseline, the extended physics its recorded figures.
python3 tests/fleet/mape.py "$BASE" vehicles/fleet-dev.csv --check
# The 80 % prediction intervals: the crate's constants the ones the stated method derives, every
# answer's interval columns that rule, and what they cover out of fold (docs/model.md §11.5).
python3 tests/fleet/intervals.py "$BASE" vehicles/fleet-dev.csv --check
# The physics' constants: still the choice of the cross-validation (docs/model.md §11.4).
python3 tests/fleet/constants_cv.py "$BASE" vehicles/fleet-dev.csv --check
# The same three for electric cars (docs/electric.md), posted with the published top speed as
# their limit: the recorded figures, the crate's electric ratios, the constants' choice.
python3 tests/fleet/mape.py "$BASE" vehicles/ev-dev.csv --check
python3 tests/fleet/intervals.py "$BASE" vehicles/ev-dev.csv --check
python3 tests/fleet/constants_cv.py "$BASE" vehicles/ev-dev.csv --check
# Python: the requests + pandas example, and a client generated from the OpenAPI document.
bash tests/python.sh "$BASE"
# Clients that send all before they read (urllib, requests): a 100 000-item batch and a
# 150 000-row fleet table, every answer read.
target/venv-python/bin/python tests/contract/clients.py "$BASE"
# The memory budget: six near-limit tables, four 100 000-item batches and 32 trajectory
# clients at once, on a server of its own: peak resident memory under 200 MiB, 503s only as
# problem+json with Retry-After, every streamed answer logged with its duration and bytes.
python3 tests/contract/memory.py target/release/accel-profiles 8183

# The dashboard in headless Chromium (Debian's chromium and chromium-driver; selenium in a
# venv of its own), at 1 400 and 390 px. A screenshot of every view is kept in target/browser/.
if [ ! -x target/venv-browser/bin/python ]; then
  python3 -m venv target/venv-browser
  target/venv-browser/bin/pip install --quiet --disable-pip-version-check selenium
fi
# axe-core (npm) checks every view for serious or critical accessibility violations.
if [ ! -f target/npm-axe/node_modules/axe-core/axe.min.js ]; then
  mkdir -p target/npm-axe
  (cd target/npm-axe && npm install --silent --no-audit --no-fund --no-save axe-core@4 > /dev/null)
fi
SE_OFFLINE=true target/venv-browser/bin/python tests/browser/dashboard.py "$BASE" target/browser target/release/accel-profiles

# The SUMO export in a real SUMO run (eclipse-sumo from PyPI, in a venv of its own).
bash tests/sumo/check.sh "$BASE"

# Three replicas behind nginx (deploy/nginx/nginx.conf): failover, a shared cache and a
# rolling restart under load, on ports of their own.
python3 tests/deploy/replicas.py target/release/accel-profiles 8280

# The soak test with faults, 60 s, on its own port (tests/soak.sh 600 for ten minutes).
bash tests/soak.sh 60 8181

# Graceful stop: SIGTERM, exit 0.
kill -TERM "$server"
wait "$server"
trap - EXIT
echo "server stopped cleanly"
