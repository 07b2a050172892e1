#!/usr/bin/env bash
# Property-based API testing with schemathesis (PyPI) against a running service's
# /openapi.json: every check except positive_data_acceptance (the API refuses some
# schema-valid bodies on purpose: cross-field rules such as "a catalogue id or all six
# parameters" and "a speed the vehicle can reach" are not JSON Schema). Not part of
# tests/run.sh (about a minute).
#
#   bash tests/schemathesis.sh [BASE_URL] [MAX_EXAMPLES]
set -euo pipefail
cd "$(dirname "$0")/.."
BASE=${1:-http://127.0.0.1:8080}
if [ ! -x target/venv-schemathesis/bin/schemathesis ]; then
  python3 -m venv target/venv-schemathesis
  target/venv-schemathesis/bin/pip install --quiet --disable-pip-version-check schemathesis
fi
# Run from target/, so that the tool's cache (.schemathesis/) never lands in the checkout.
mkdir -p target/schemathesis
cd target/schemathesis
../venv-schemathesis/bin/schemathesis run "$BASE/openapi.json" \
  --checks all --exclude-checks positive_data_acceptance --max-examples "${2:-200}" --workers 2
