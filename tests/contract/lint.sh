#!/usr/bin/env bash
# The committed OpenAPI document against two common linters (npm packages, installed here
# into target/npm-lint): Redocly CLI with its recommended rules and Spectral with
# spectral:oas. Both must report no error and no warning.
#
#   bash tests/contract/lint.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
doc=$PWD/openapi/openapi.json
dir=target/npm-lint
if [ ! -x "$dir/node_modules/.bin/redocly" ] || [ ! -x "$dir/node_modules/.bin/spectral" ]; then
  mkdir -p "$dir"
  (cd "$dir" && npm install --silent --no-audit --no-fund --no-save \
    @redocly/cli@2 @stoplight/spectral-cli@6 > /dev/null)
fi
cd "$dir"
printf 'extends: ["spectral:oas"]\n' > .spectral.yaml
# Redocly: "recommended" is its default; --max-problems so that every problem is printed.
out=$(NO_UPDATE_NOTIFIER=1 REDOCLY_TELEMETRY=off ./node_modules/.bin/redocly lint "$doc" \
  --extends=recommended --format=summary 2>&1) || { echo "$out"; echo "redocly: errors"; exit 1; }
if grep -qE '^warning' <<< "$out"; then
  echo "$out"
  echo "redocly: warnings"
  exit 1
fi
echo "redocly (recommended): 0 errors, 0 warnings"
./node_modules/.bin/spectral lint "$doc" --ruleset .spectral.yaml --fail-severity=hint
echo "spectral (spectral:oas): 0 errors, 0 warnings"
