#!/usr/bin/env bash
# The Python package (crates/accel-py): the wheel built by maturin, installed offline in a fresh
# venv, every answer checked against the running service, and the Dask check.
#
#   bash tests/py/run.sh BASE           # wheel, offline install, check.py, Dask on 200 000 rows
#   bash tests/py/run.sh BASE spark     # PySpark's mapInArrow on local[2], 40 000 rows (the wheel
#                                       # built first if it is not there)
#
# Tools in venvs of their own under target/ (pinned in crates/accel-py/requirements-*.txt).
set -euo pipefail
cd "$(dirname "$0")/../.."
BASE=${1:?usage: tests/py/run.sh BASE [spark]}
tier=${2:-package}
wheels=target/wheels
venv=target/venv-py

if [ ! -x "$venv/bin/maturin" ] || ! cmp -s crates/accel-py/requirements-test.txt "$venv/requirements.txt"; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check -r crates/accel-py/requirements-test.txt
  cp crates/accel-py/requirements-test.txt "$venv/requirements.txt"
fi

build() {
  rm -rf "$wheels"
  "$venv/bin/maturin" build --release --locked --quiet -m crates/accel-py/Cargo.toml -o "$wheels"
}

wheel() { ls "$wheels"/accel_profiles-*.whl; }

case "$tier" in
  package)
    build
    # Offline: a fresh venv, no index, only the wheel and a folder holding its one dependency.
    "$venv/bin/pip" download --quiet --disable-pip-version-check --dest target/wheelhouse \
      "$(grep '^pyarrow==' crates/accel-py/requirements-test.txt)"
    rm -rf target/venv-wheel
    python3 -m venv target/venv-wheel
    PIP_NO_INDEX=1 target/venv-wheel/bin/pip install --quiet --disable-pip-version-check \
      --find-links target/wheelhouse "$(wheel)"
    target/venv-wheel/bin/python - "$BASE" << 'EOF'
import json, sys, urllib.request
import pyarrow as pa
import accel_profiles
with urllib.request.urlopen(sys.argv[1] + "/healthz", timeout=10) as r:
    version = json.load(r)["version"]
assert accel_profiles.__version__ == version, (accel_profiles.__version__, version)
cars = pa.table({"id": ["a"], "power_kw": [74.0], "empty_mass_kg": [1225.0], "wheel_drive": ["front"],
                 "carbody": ["hatchback"], "width_m": [1.76], "height_m": [1.51]})
answer = accel_profiles.predict(cars)
assert answer.num_rows == 1 and answer["t0_100_s"][0].as_py() > 0
print(f"python package: the wheel installs offline in a fresh venv, version {version}")
EOF
    "$venv/bin/pip" install --quiet --disable-pip-version-check --no-deps --force-reinstall "$(wheel)"
    "$venv/bin/python" tests/py/check.py "$BASE"
    # The type hints: the docs' uses type-check under --strict, and the planted misuses are
    # exactly the three errors they plant.
    (
      cd tests/py
      "../../$venv/bin/mypy" --config-file mypy.ini typed_use.py
      misuse=$("../../$venv/bin/mypy" --config-file mypy.ini typed_misuse.py || true)
      [ "$(printf '%s\n' "$misuse" | grep -c ': error:')" = 3 ] || { echo "FAIL the planted misuses: $misuse"; exit 1; }
      echo "python package: the planted misuses fail to type-check (3 errors)"
    )
    (cd tests/py && "../../$venv/bin/python" dask_check.py 200000)
    ;;
  spark)
    [ -n "$(ls "$wheels"/accel_profiles-*.whl 2> /dev/null)" ] || build
    # Spark runs on a Java 17 runtime (Debian's), installed here when it is missing.
    if ! command -v java > /dev/null; then
      if [ "$(id -u)" = 0 ]; then sudo=(); else sudo=(sudo -n); fi
      "${sudo[@]}" apt-get update -qq
      "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq openjdk-17-jre-headless > /dev/null
    fi
    spark=target/venv-spark
    if [ ! -x "$spark/bin/python" ] || ! cmp -s crates/accel-py/requirements-spark.txt "$spark/requirements.txt"; then
      python3 -m venv "$spark"
      "$spark/bin/pip" install --quiet --disable-pip-version-check -r crates/accel-py/requirements-spark.txt
      cp crates/accel-py/requirements-spark.txt "$spark/requirements.txt"
    fi
    "$spark/bin/pip" install --quiet --disable-pip-version-check --no-deps --force-reinstall "$(wheel)"
    (cd tests/py && "../../$spark/bin/python" spark_check.py 40000)
    ;;
  *)
    echo "unknown tier $tier (package or spark)"
    exit 2
    ;;
esac
