#!/usr/bin/env bash
# Property-based testing of the API against its own document (schemathesis, PyPI): every
# operation, every phase (examples, coverage, fuzzing, stateful), every check but
# positive_data_acceptance. That one is left out on purpose: some schema-valid requests are
# refused by rules between the fields and the physics that JSON Schema cannot state (a
# vehicle too weak to climb the grade, a target speed out of its reach, a run longer than the
# step limit); the rules it can state are in the document (src/http/document.rs).
# The NDJSON and CSV bodies and the answers that are not JSON go through tests/contract/hooks.py.
# Fails on any failure, error or warning. Generation is deterministic (Hypothesis's
# derandomize, and a fixed seed: SCHEMATHESIS_SEED to explore others), so that a run can be
# repeated exactly and a pass is not luck; the cases are chosen by the document, so a change
# to it or to the service changes them.
#
#   bash tests/contract/schemathesis.sh BASE_URL [MAX_EXAMPLES]
set -euo pipefail
cd "$(dirname "$0")/../.."
BASE=${1:?base URL}
venv=target/venv-schemathesis
if [ ! -x "$venv/bin/schemathesis" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check 'schemathesis==4.32.5'
fi
hooks=$PWD/tests/contract
# Run from target/, so that the tool's cache (.schemathesis/) never lands in the checkout.
mkdir -p target/schemathesis
cd target/schemathesis
log=run.log
status=0
PYTHONPATH=$hooks SCHEMATHESIS_HOOKS=hooks "../venv-schemathesis/bin/schemathesis" run \
  "$BASE/openapi.json" --url "$BASE" \
  --phases examples,coverage,fuzzing,stateful \
  --checks all --exclude-checks positive_data_acceptance \
  --max-examples "${2:-100}" --workers 2 --request-timeout 30 \
  --generation-deterministic --seed "${SCHEMATHESIS_SEED:-20261217}" \
  --report ndjson --report-dir report > "$log" 2>&1 || status=$?
tail -n 25 "$log"
if [ "$status" -ne 0 ]; then
  echo "schemathesis: failures or errors (target/schemathesis/$log)"
  exit 1
fi
# A run that passes may still warn (e.g. an operation whose generated requests were all
# refused: the document and the validators disagree).
if grep -q "WARNINGS" "$log"; then
  echo "schemathesis: warnings (target/schemathesis/$log)"
  exit 1
fi
echo "schemathesis: no failures, errors or warnings"
