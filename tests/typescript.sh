#!/usr/bin/env bash
# The TypeScript side, against a running service: a client generated from
# openapi/openapi.json by openapi-typescript, used through openapi-fetch as
# createClient<paths, "application/json">, type-checked under `strict` (clients/typescript/
# tsconfig.json) and run: every JSON operation called, each answer read as its one shape.
# First a planted misuse must fail to type-check (a column read off the summary operation's
# answer, a query option it does not take), so that a pass means the types hold.
# The npm packages are the lock file's (npm ci), in target/ts-client.
#   bash tests/typescript.sh BASE_URL
set -euo pipefail
cd "$(dirname "$0")/.."
BASE=${1:-http://127.0.0.1:8080}
dir=target/ts-client
mkdir -p "$dir"
if [ ! -d "$dir/node_modules" ] || ! cmp -s clients/typescript/package-lock.json "$dir/package-lock.json"; then
  cp clients/typescript/package.json clients/typescript/package-lock.json "$dir/"
  (cd "$dir" && npm ci --silent --no-audit --no-fund > /dev/null)
fi
cp clients/typescript/tsconfig.json clients/typescript/check.ts clients/typescript/planted.ts "$dir/"
export NO_UPDATE_NOTIFIER=1
"$dir/node_modules/.bin/openapi-typescript" openapi/openapi.json --output "$dir/generated/schema.d.ts" > "$dir/generate.log" 2>&1 \
  || { cat "$dir/generate.log"; exit 1; }
cd "$dir"
# The planted misuse: both faults named, nothing else.
planted=$(./node_modules/.bin/tsc --noEmit --strict --target ES2022 --module NodeNext --moduleResolution NodeNext \
  --types node planted.ts 2>&1 || true)
grep -q "error TS2353: Object literal may only specify known properties, and 'view'" <<< "$planted" \
  && grep -q "error TS2339: Property 'speed_kmh' does not exist" <<< "$planted" \
  || { echo "FAIL the planted misuse type-checked:"; echo "$planted"; exit 1; }
echo "typescript: the planted misuse fails to type-check (2 errors)"
./node_modules/.bin/tsc -p tsconfig.json
node out/check.js "$BASE"
