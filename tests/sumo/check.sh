#!/usr/bin/env bash
# Installs eclipse-sumo from PyPI in a venv of its own, and runs the SUMO check against BASE_URL.
set -euo pipefail
cd "$(dirname "$0")/../.."
BASE=${1:?usage: check.sh BASE_URL}
VENV=target/venv-sumo
if [ ! -x "$VENV/bin/python" ] || ! "$VENV/bin/python" -c 'import sumo' 2> /dev/null; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --disable-pip-version-check eclipse-sumo
fi
SUMO_HOME=$("$VENV/bin/python" -c 'import sumo; print(sumo.SUMO_HOME)')
export SUMO_HOME
"$VENV/bin/python" tests/sumo/check.py "$BASE" target/sumo
# A fleet as one vTypeDistribution: the types drawn by weight, each type's 0–100 km/h time.
"$VENV/bin/python" tests/sumo/fleet.py "$BASE" target/sumo
# Electric cars under SUMO's electric energy model (MMPEVEM): no NaN, 0–100 km/h within 5 %.
"$VENV/bin/python" tests/sumo/electric.py "$BASE" target/sumo
