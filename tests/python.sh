#!/usr/bin/env bash
# The Python side, against a running service: the example of clients/python/ (requests +
# pandas), then a client generated from openapi/openapi.json by openapi-python-client, with
# every operation called once through it. Both in a venv of their own under target/.
#   bash tests/python.sh BASE_URL
set -euo pipefail
cd "$(dirname "$0")/.."
BASE=${1:-http://127.0.0.1:8080}
venv=target/venv-python
if [ ! -x "$venv/bin/python" ] || ! cmp -s clients/python/requirements.txt "$venv/requirements.txt"; then
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check -r clients/python/requirements.txt
  cp clients/python/requirements.txt "$venv/requirements.txt"
fi
"$venv/bin/python" clients/python/example.py "$BASE"

out=target/python-client
rm -rf "$out"
# The generator runs ruff (a dependency of it, in the venv) over what it wrote.
PATH="$PWD/$venv/bin:$PATH" "$venv/bin/openapi-python-client" generate --path openapi/openapi.json \
  --config clients/python/generator.yaml --output-path "$out/accel_profiles_client" --meta none \
  > target/python-client.log 2>&1 || { cat target/python-client.log; exit 1; }
# Its only warnings may be the media types it has no model for: the SUMO operations'
# application/xml answers, /v1/batch's NDJSON (answer and alternative body) and the fleet
# table's text/csv body, one "Unsupported content[_ ]type ..." line per warning.
warnings=$(grep -c '^WARNING' target/python-client.log || true)
xml=$(grep -cE 'Unsupported content[_ ]type (application/(xml|x-ndjson)|text/csv)' target/python-client.log || true)
if [ "$warnings" != "$xml" ]; then
  echo "openapi-python-client warned about more than the XML answers:"; cat target/python-client.log; exit 1
fi
"$venv/bin/python" clients/python/generated_check.py "$BASE" "$out"
