#!/usr/bin/env bash
# The curl suite: exercises every endpoint and every error class of a running accel-profiles.
#
#   tests/curl/suite.sh BASE_URL                  # functional checks
#   tests/curl/suite.sh BASE_URL load N P [...]   # the load mode: tests/curl/load.sh
#
# Prints "N passed, N failed" and exits non-zero on any failure. Needs bash, curl, jq.
set -uo pipefail

BASE=${1:?usage: suite.sh BASE_URL [load N P]}
BASE=${BASE%/}
MODE=${2:-functional}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
pass=0
fail=0

ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); printf 'FAIL %s\n' "$*" >&2; }

# req NAME METHOD PATH [curl args...]: leaves status in $S, content type in $CT, body in $TMP/body
req() {
  local method=$2 path=$3
  shift 3
  local out
  out=$(curl -sS -o "$TMP/body" -D "$TMP/headers" -w '%{http_code} %{content_type}' -X "$method" "$@" "$BASE$path") || {
    S=000
    CT=
    return
  }
  S=${out%% *}
  CT=${out#* }
}

post() { req "$1" POST "$2" -H 'content-type: application/json' --data-binary "$3" "${@:4}"; }

expect_status() { # NAME STATUS
  if [ "$S" = "$2" ]; then ok; else bad "$1: status $S, expected $2: $(head -c 300 "$TMP/body")"; fi
}
expect_type() { # NAME PREFIX
  case "$CT" in "$2"*) ok ;; *) bad "$1: content type '$CT', expected $2" ;; esac
}
expect_jq() { # NAME JQ-EXPRESSION (must print true)
  if [ "$(jq -r "$2" "$TMP/body" 2>/dev/null)" = "true" ]; then ok; else bad "$1: jq '$2' is not true on $(head -c 300 "$TMP/body")"; fi
}
expect_header() { # NAME HEADER-REGEX
  if grep -qiE "$2" "$TMP/headers"; then ok; else bad "$1: no header matching $2"; fi
}
expect_problem() { # NAME STATUS TYPE
  expect_status "$1" "$2"
  expect_type "$1" application/problem+json
  expect_jq "$1" ".status == $2 and .type == \"/problems/$3\" and (.title | type) == \"string\" and (.detail | type) == \"string\""
}

INTREPID='{"vehicle":{"id":"dodge-intrepid-1995"}}'

functional() {
  # --- operations
  req health GET /healthz
  expect_status healthz 200
  expect_jq healthz '.status == "ok" and .vehicles == 203'
  expect_header healthz '^x-request-id: .+'
  req readyz GET /readyz
  expect_status readyz 200
  req request-id GET /healthz -H 'x-request-id: suite-42'
  expect_header request-id '^x-request-id: suite-42'
  req metrics GET /metrics
  expect_status metrics 200
  expect_type metrics text/plain
  if grep -q 'http_requests_total' "$TMP/body"; then ok; else bad "metrics: no http_requests_total"; fi
  req openapi GET /openapi.json
  expect_status openapi 200
  expect_jq openapi '.openapi == "3.1.0" and (.paths | has("/v1/trajectories") and has("/v1/comparisons"))'
  req docs GET /docs/
  expect_status docs 200
  expect_type docs text/html

  # --- vehicles
  req vehicles GET /v1/vehicles
  expect_status vehicles 200
  expect_type vehicles application/json
  expect_jq vehicles '.count == 203 and (.vehicles | map(.id) | index("dodge-intrepid-1995")) == 8'
  # docs/model.md §9: the Intrepid's flat-road equilibrium speed is 192.8 km/h with C_h = 1.
  expect_jq vehicles '.vehicles[8].flat_road_equilibrium_speed_kmh - 192.8 | fabs < 0.05'
  req vehicle GET /v1/vehicles/chevrolet-s10-1995
  expect_status vehicle 200
  expect_jq vehicle '.power_hp == 155 and .power_kw == 145.47 and (.notes | any(test("195 hp")))'
  req vehicle-404 GET /v1/vehicles/batmobile
  expect_problem vehicle-404 404 unknown-vehicle

  # --- trajectories
  post trajectory /v1/trajectories "$INTREPID"
  expect_status trajectory 200
  expect_type trajectory application/json
  expect_header trajectory '^etag: "'
  expect_jq trajectory '.summary.stop_reason == "equilibrium" and (.summary.equilibrium_speed_kmh - 192.8 | fabs) < 0.05'
  expect_jq trajectory '(.t_s | length) == (.speed_kmh | length) and (.limit[0] == "friction") and (.limit[-1] == "power")'
  post smart-road /v1/trajectories '{"vehicle":{"id":"dodge-intrepid-1995"},"road":{"grade":{"kind":"smart_road"}}}'
  expect_status smart-road 200
  # docs/model.md §9: u_f 169.09 km/h, about 151.3 s and 5999 m.
  expect_jq smart-road '(.summary.equilibrium_speed_kmh - 169.09 | fabs) < 0.01 and (.summary.duration_s - 151.3 | fabs) < 0.25 and (.summary.distance_m - 5999 | fabs) < 10'
  post stations /v1/trajectories '{"vehicle":{"id":"honda-accord-1998"},"road":{"grade":{"kind":"stations","stations":[{"distance_m":0,"elevation_m":600},{"distance_m":500,"elevation_m":615},{"distance_m":1000,"elevation_m":630},{"distance_m":1500,"elevation_m":645}]}},"simulation":{"until":{"distance_m":1000}}}'
  expect_status stations 200
  expect_jq stations '(.grade_percent[0] - 3 | fabs) < 1e-9 and .summary.stop_reason == "distance"'
  post csv /v1/trajectories '{"vehicle":{"id":"geo-metro-1996"},"simulation":{"until":{"time_s":1}}}' -H 'accept: text/csv'
  expect_status csv 200
  expect_type csv text/csv
  if [ "$(head -1 "$TMP/body")" = "t_s,x_m,speed_kmh,accel_mps2,grade_percent,tractive_force_n,aero_resistance_n,rolling_resistance_n,grade_resistance_n,limit" ] && [ "$(wc -l < "$TMP/body")" = 12 ]; then ok; else bad "csv: header or rows"; fi
  req gzip GET /v1/vehicles/dodge-intrepid-1995/trajectory -H 'accept-encoding: gzip'
  expect_header gzip '^content-encoding: gzip'

  # GET with ETag and If-None-Match
  req get-trajectory GET '/v1/vehicles/dodge-intrepid-1995/trajectory?grade_percent=3&until_time_s=10'
  expect_status get-trajectory 200
  expect_jq get-trajectory '(.t_s | length) == 101 and (.grade_resistance_n[0] - 600.163920 | fabs) < 1e-6'
  local etag
  etag=$(grep -i '^etag:' "$TMP/headers" | cut -d' ' -f2 | tr -d '\r')
  req not-modified GET '/v1/vehicles/dodge-intrepid-1995/trajectory?grade_percent=3&until_time_s=10' -H "if-none-match: $etag"
  expect_status not-modified 304
  req decimals GET '/v1/vehicles/dodge-intrepid-1995/trajectory?until_time_s=1&decimals=2'
  expect_jq decimals '.x_m[1] == 0.03'

  # --- equilibrium
  post equilibrium /v1/equilibrium '{"vehicle":{"id":"dodge-intrepid-1995"},"road":{"altitude_coefficient":0.95}}'
  expect_status equilibrium 200
  expect_jq equilibrium '(.equilibrium_speed_kmh - 195.7 | fabs) < 0.05 and .criterion.kind == "accel_below_mps2" and .criterion.value == 0.005'
  post cannot-climb /v1/equilibrium '{"vehicle":{"id":"dodge-intrepid-1995"},"road":{"grade":{"kind":"constant","grade_percent":40}}}'
  expect_problem cannot-climb 422 unreachable
  expect_jq cannot-climb '.errors[0].pointer == "/road/grade"'

  # --- car following (docs/model.md §7)
  post platoon /v1/platoons '{"leader":{"kind":"speed_profile","t_s":[0],"speed_kmh":[40]},"followers":[{"vehicle":{"id":"honda-accord-1998"},"initial_spacing_m":100}],"duration_s":300}'
  expect_status platoon 200
  # Behind a 40 km/h leader, Pipes' spacing h_j + c_3·u = 7 + 1.2·40/3.6 = 20.333 m.
  expect_jq platoon '((.vehicles[0].x_m[-1] - .vehicles[1].x_m[-1]) - 20.3333333 | fabs) < 1e-6 and .vehicles[1].min_spacing_m >= 7'
  post queue /v1/queue-discharge '{"vehicle":{"id":"honda-accord-1998"},"count":12,"grades_percent":[0,6]}'
  expect_status queue 200
  expect_jq queue '(.results | length) == 2 and (.results[0].headways_s | length) == 12 and .results[1].hcm_grade_factor == 0.97 and .results[1].flow_ratio < 1 and .results[1].flow_ratio > 0.97'
  post queue-mixed-bad /v1/queue-discharge '{"vehicle":{"id":"honda-accord-1998"},"vehicles":[],"grades_percent":[0]}'
  expect_problem queue-mixed-bad 422 invalid-input

  # --- real cars (docs/model.md §10–12)
  # The paper's model through the published-specs path: u_f of η 0.70, M = empty + 75 kg.
  post specs-paper /v1/equilibrium '{"vehicle":{"specs":{"power_kw":74,"empty_mass_kg":1225,"body":"hatchback","width_m":1.76,"height_m":1.51,"driven_wheels":"front"}}}'
  expect_status specs-paper 200
  expect_jq specs-paper '.vehicle.estimated.mass_kg.value == 1300 and .vehicle.estimated.efficiency.value == 0.7 and (.vehicle | has("physics") | not)'
  post specs-extended /v1/trajectories?view=summary '{"vehicle":{"specs":{"power_kw":74,"empty_mass_kg":1225,"body":"hatchback","width_m":1.76,"height_m":1.51,"driven_wheels":"front"},"gearing":{"gear_ratios":[3.55,1.9,1.31,0.97,0.82],"final_drive":4.06,"wheel_radius_m":0.307,"rated_rpm":6000},"physics":{"variant":"extended"}}}'
  expect_jq specs-extended '.vehicle.physics == "extended" and .summary.time_to_100_kmh_s > 8 and .summary.time_to_100_kmh_s < 16'
  post paper-gearing-bad /v1/equilibrium '{"vehicle":{"id":"geo-metro-1996","transmission":"manual"}}'
  expect_problem paper-gearing-bad 422 invalid-input
  expect_jq paper-gearing-bad '.errors[0].pointer == "/vehicle/transmission"'
  req fleet POST /v1/fleet/predictions -H 'content-type: text/csv' --data-binary $'id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m\na,74,1225,front,hatchback,1.76,1.51\nb,150,1500,rear,coupe,1.8,1.3\n'
  expect_status fleet 200
  expect_type fleet text/csv
  if [ "$(wc -l < "$TMP/body")" = 3 ] && head -1 "$TMP/body" | grep -q '^id,t0_100_s,vmax_kmh,'; then ok; else bad "fleet: $(head -c 300 "$TMP/body")"; fi
  req fleet-bad POST /v1/fleet/predictions -H 'content-type: text/csv' --data-binary $'id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m\na,x,1225,front,hatchback,1.76,1.51\nb,150,1500,rear,boat,1.8,1.3\n'
  expect_problem fleet-bad 422 invalid-input
  expect_jq fleet-bad '[.errors[].pointer] == ["/lines/2/power_kw", "/lines/3/carbody"]'
  post calibration /v1/calibrations '{"vehicle":{"id":"dodge-intrepid-1995","efficiency":0.8},"observations":{"t_s":[0,2,4,6,8,10],"speed_kmh":[0,22.2,44.2,62.8,76.6,87.8]},"parameters":["efficiency"]}'
  expect_jq calibration '(.fitted.efficiency - 0.68 | fabs) < 0.005 and .after.residual_rmse < .before.residual_rmse'

  # --- polynomial
  post polynomial /v1/polynomial/calibration '{"uf_kmh":169,"xf_m":5994,"tf_s":152}'
  expect_status polynomial 200
  expect_jq polynomial '(.rho - 0.840 | fabs) < 5e-4 and (.m + 0.643 | fabs) < 5e-4 and .valid == false and (.invalid_reason | test("−0.5"))'
  post polynomial-scenario /v1/polynomial/calibration '{"vehicle":{"id":"dodge-intrepid-1995"},"road":{"grade":{"kind":"smart_road"}}}'
  expect_jq polynomial-scenario '.source == "dynamics_model" and (.uf_kmh - 169.09 | fabs) < 0.01'

  # --- comparisons
  post comparison /v1/comparisons '{"vehicle":{"id":"dodge-intrepid-1995"},"road":{"grade":{"kind":"smart_road"},"altitude_coefficient":0.95},"simulation":{"until":{"distance_m":1500}}}'
  expect_status comparison 200
  expect_jq comparison '(.models | map(.model)) == ["dynamics","polynomial","dual_regime","linear_decay","searle"] and .models[0].fit.speed_time_kmh == 0'
  expect_jq comparison '[.models[2:][] | .fit.speed_time_kmh > 0 and .fit.speed_time_kmh < 15] | all'
  post observed /v1/comparisons '{"vehicle":{"id":"dodge-intrepid-1995"},"observations":{"t_s":[0,1,2,3,4,5,6,7,8],"speed_kmh":[0,9,18,26,33,40,46,52,57]}}'
  expect_status observed 200
  expect_jq observed '.reference == "observations" and .reference_points == 9'

  # --- SUMO vType
  req sumo-get GET '/v1/vehicles/dodge-intrepid-1995/sumo-vtype?grade_percent=3'
  expect_status sumo-get 200
  expect_type sumo-get application/xml
  if grep -q '<vType id="dodge-intrepid-1995" accel="' "$TMP/body" && grep -q 'speedTable="0 0.5 1 ' "$TMP/body" && grep -q 'maxSpeed="46.005' "$TMP/body"; then ok; else bad "sumo-get: vType attributes: $(head -c 300 "$TMP/body")"; fi
  post sumo-post /v1/sumo/vtype '{"vehicle":{"id":"geo-metro-1996"},"grades_percent":[0,3],"attributes":{"sigma":0}}'
  expect_status sumo-post 200
  if grep -q '<additional>' "$TMP/body" && [ "$(grep -c '<vType ' "$TMP/body")" = 2 ] && grep -q 'id="geo-metro-1996_grade3"' "$TMP/body"; then ok; else bad "sumo-post: additional file"; fi
  post sumo-smoothing /v1/sumo/vtype '{"vehicle":{"id":"geo-metro-1996"},"driver":{"smoothing_alpha":0.08}}'
  expect_problem sumo-smoothing 422 invalid-input

  # --- dashboard
  req dashboard GET /
  expect_status dashboard 200
  expect_type dashboard text/html
  req dashboard-js GET /static/app.js
  expect_status dashboard-js 200

  # --- every error class
  post malformed /v1/trajectories '{"vehicle":'
  expect_problem malformed 400 malformed-json
  post wrong-type /v1/trajectories '{"vehicle":{"id":"dodge-intrepid-1995","mass_kg":"heavy"}}'
  expect_problem wrong-type 422 invalid-input
  expect_jq wrong-type '.errors[0].pointer == "/vehicle/mass_kg"'
  post missing /v1/trajectories '{"road":{}}'
  expect_problem missing 422 invalid-input
  post typo /v1/trajectories '{"vehicle":{"id":"dodge-intrepid-1995","mass_kgs":2000}}'
  expect_problem typo 422 invalid-input
  expect_jq typo '.errors[0].pointer == "/vehicle/mass_kgs"'
  post range /v1/trajectories '{"vehicle":{"id":"dodge-intrepid-1995","efficiency":1.5},"simulation":{"dt_s":5}}'
  expect_problem range 422 invalid-input
  expect_jq range '(.errors | map(.pointer)) == ["/vehicle/efficiency","/simulation/dt_s"]'
  post unknown-vehicle /v1/trajectories '{"vehicle":{"id":"batmobile"}}'
  expect_problem unknown-vehicle 404 unknown-vehicle
  req unknown-route GET /v2/nothing
  expect_problem unknown-route 404 not-found
  req wrong-method DELETE /v1/vehicles
  expect_problem wrong-method 405 method-not-allowed
  head -c 3000000 /dev/zero | tr '\0' ' ' > "$TMP/big"
  req too-large POST /v1/trajectories -H 'content-type: application/json' --data-binary "@$TMP/big"
  expect_problem too-large 413 payload-too-large
  req media-type POST /v1/trajectories -H 'content-type: text/plain' --data-binary "$INTREPID"
  expect_problem media-type 415 unsupported-media-type
  post too-many-steps /v1/trajectories '{"vehicle":{"id":"dodge-intrepid-1995"},"simulation":{"dt_s":0.001,"until":{"time_s":1000}}}'
  expect_problem too-many-steps 422 too-many-steps
  post unreachable /v1/trajectories '{"vehicle":{"id":"geo-metro-1996"},"simulation":{"until":{"speed_kmh":200}}}'
  expect_problem unreachable 422 unreachable
  expect_jq unreachable '.errors[0].pointer == "/simulation/until/speed_kmh"'
  req query-typo GET '/v1/vehicles/dodge-intrepid-1995/trajectory?grade_percen=3'
  expect_problem query-typo 422 invalid-input
  expect_jq query-typo '.errors[0].pointer == "/grade_percen"'
  post cannot-move /v1/trajectories '{"vehicle":{"id":"geo-metro-1996"},"road":{"grade":{"kind":"constant","grade_percent":30}}}'
  expect_status cannot-move 200
  expect_jq cannot-move '.summary.stop_reason == "cannot_move"'
}

case "$MODE" in
  functional) functional ;;
  # curl's own parallel transfers, every answer checked in bulk (its options: tests/curl/load.sh).
  load) exec bash "$(dirname "$0")/load.sh" "$BASE" "${@:3}" ;;
  *) echo "unknown mode $MODE" >&2; exit 2 ;;
esac

echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
