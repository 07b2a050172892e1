#!/usr/bin/env python3
"""The Python package against the running service: the same answers, value for value.

    python tests/py/check.py http://127.0.0.1:8080

- `predict` on both development tables (each physics), read by pyarrow, polars and pandas,
  as a Table and as a RecordBatch, on one thread and two: the schema (names, types,
  nullability, units) and every value those of `POST /v1/fleet/predictions` with
  `Accept: application/vnd.apache.arrow.stream`;
- a bad cell: `ValueError` naming the row, the column and the service's rule; with
  `on_error="null"` the bad row's nulls and reason, the other rows the service's answer;
- `trajectory` equal to `POST /v1/trajectories`' Arrow answer (metadata included), and its
  refusal the service's; `catalogue` the service's list; the version the service's.
Prints a line a check and `N passed, 0 failed`; exits 1 on any failure.
"""

import io
import json
import sys
import urllib.error
import urllib.request
import warnings
from pathlib import Path

import pandas as pd
import polars as pl
import pyarrow as pa
import pyarrow.csv
import pyarrow.ipc

import accel_profiles

ROOT = Path(__file__).resolve().parents[2]
TABLES = [ROOT / "vehicles" / "fleet-dev.csv", ROOT / "vehicles" / "ev-dev.csv"]
ARROW = "application/vnd.apache.arrow.stream"

base = sys.argv[1].rstrip("/")
passed = failed = 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print(f"ok   {name}")
    else:
        failed += 1
        print(f"FAIL {name} {detail}")


def post(path, body, content_type, accept=ARROW):
    req = urllib.request.Request(
        base + path, data=body, headers={"content-type": content_type, "accept": accept}
    )
    try:
        with urllib.request.urlopen(req, timeout=120) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def service_fleet(csv_bytes, physics):
    status, body = post(f"/v1/fleet/predictions?physics={physics}", csv_bytes, "text/csv")
    assert status == 200, (status, body[:300])
    return pa.ipc.open_stream(body).read_all()


def same(a: pa.Table, b: pa.Table):
    """Equal schemas (field metadata included) and equal columns, whatever the chunks."""
    if not a.schema.equals(b.schema, check_metadata=True):
        return False, f"schemas differ:\n{a.schema}\n{b.schema}"
    for name in a.column_names:
        if not a[name].combine_chunks().equals(b[name].combine_chunks()):
            return False, f"column {name} differs"
    return True, ""


def quiet(f, *args, **kw):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return f(*args, **kw)


# The version is the service's.
with urllib.request.urlopen(base + "/healthz", timeout=10) as r:
    check("version is the service's", json.load(r)["version"] == accel_profiles.__version__)

for path in TABLES:
    raw = path.read_bytes()
    for physics in ("extended", "paper"):
        want = service_fleet(raw, physics)
        got = quiet(accel_profiles.predict, pa.csv.read_csv(path), physics=physics)
        check(f"{path.name} {physics}: pyarrow Table = service", *same(got, want))
    want = service_fleet(raw, "extended")
    table = pa.csv.read_csv(path)
    check(
        f"{path.name}: two threads = service",
        *same(quiet(accel_profiles.predict, table, threads=2), want),
    )
    batch = table.combine_chunks().to_batches()[0]
    check(f"{path.name}: RecordBatch = service", *same(quiet(accel_profiles.predict, batch), want))
    check(
        f"{path.name}: polars frame = service",
        *same(quiet(accel_profiles.predict, pl.read_csv(path)), want),
    )
    check(
        f"{path.name}: pandas frame = service",
        *same(quiet(accel_profiles.predict, pd.read_csv(path)), want),
    )
    check(f"{path.name}: the answer has a row per car", want.num_rows == table.num_rows)

# Columns not read are named, as the service's X-Ignored-Columns.
with warnings.catch_warnings(record=True) as seen:
    warnings.simplefilter("always")
    accel_profiles.predict(pa.csv.read_csv(TABLES[0]))
check(
    "columns not read: a UserWarning names them",
    any("displacement_cc" in str(w.message) for w in seen),
    [str(w.message) for w in seen],
)

# A bad cell: the row, the column and the service's rule.
table = pa.csv.read_csv(TABLES[0])
power = table["power_kw"].to_pylist()
power[3] = -5.0
bad = table.set_column(table.schema.get_field_index("power_kw"), "power_kw", pa.array(power))
buf = io.BytesIO()
pa.csv.write_csv(bad, buf)
status, body = post("/v1/fleet/predictions", buf.getvalue(), "text/csv", "text/csv")
service_rule = next(
    e["detail"] for e in json.loads(body)["errors"] if e["pointer"].endswith("/power_kw")
)
rule = service_rule.split(": ", 1)[1]
try:
    quiet(accel_profiles.predict, bad)
    check("a bad cell raises ValueError", False, "no error")
except ValueError as e:
    check(
        "a bad cell raises ValueError naming row, column and the service's rule",
        str(e) == f"row 3, column power_kw: {rule}",
        repr(str(e)),
    )
nulls = quiet(accel_profiles.predict, bad, on_error="null")
check("on_error=null: a row per input row", nulls.num_rows == table.num_rows)
check(
    "on_error=null: the bad row's note is its refusal, its values null",
    nulls["note"][3].as_py() == f"row 3, column power_kw: {rule}"
    and nulls["t0_100_s"][3].as_py() is None
    and nulls["mass_kg"][3].as_py() is None
    and nulls["id"][3].as_py() == str(table[0][3].as_py()),
)
rest = pa.concat_tables([table.slice(0, 3), table.slice(4)])
want = quiet(accel_profiles.predict, rest)
kept = pa.concat_tables([nulls.slice(0, 3), nulls.slice(4)]).cast(want.schema)
check("on_error=null: the other rows are the good table's answer", *same(kept, want))
try:
    accel_profiles.predict(table, physics="fast")
    check("a bad physics word is refused", False)
except ValueError as e:
    check("a bad physics word is refused, naming the words", "physics" in str(e) and "extended" in str(e), str(e))
try:
    accel_profiles.predict(table.drop_columns(["power_kw"]))
    check("a missing column is refused", False)
except ValueError as e:
    check("a missing column is refused by name", "power_kw" in str(e), str(e))

# No rows: an answer of no rows, the same schema.
empty = quiet(accel_profiles.predict, table.slice(0, 0))
check("no rows: no rows, the answer's schema", empty.num_rows == 0 and empty.schema.equals(want.schema))

# One vehicle's run: the service's Arrow answer, metadata and all.
scenario = {
    "vehicle": {"id": "dodge-intrepid-1995"},
    "road": {"grade": {"kind": "smart_road"}, "altitude_m": 600},
    "simulation": {"until": {"distance_m": 1600}},
}
status, body = post("/v1/trajectories", json.dumps(scenario).encode(), "application/json")
want = pa.ipc.open_stream(body).read_all()
got = accel_profiles.trajectory(scenario)
check("trajectory = POST /v1/trajectories' Arrow answer", *same(got, want))
check("trajectory: the schema's metadata is the service's", got.schema.metadata == want.schema.metadata)
today = {"vehicle": {"id": "audi-q4-e-tron-2025-40-rear"}, "simulation": {"until": {"speed_kmh": 100}}}
status, body = post("/v1/trajectories?decimals=3", json.dumps(today).encode(), "application/json")
want = pa.ipc.open_stream(body).read_all()
got = accel_profiles.trajectory(today, decimals=3, tables=ROOT / "vehicles")
check("trajectory of a today's car with decimals = the service's", *same(got, want))
wrong = {"vehicle": {"id": "dodge-intrepid-1995", "mass_kgs": 2000}}
status, body = post("/v1/trajectories", json.dumps(wrong).encode(), "application/json", "application/json")
problem = json.loads(body)
try:
    accel_profiles.trajectory(wrong)
    check("a bad scenario raises ValueError", False)
except ValueError as e:
    check(
        "a bad scenario's ValueError has the service's pointer and rule",
        all(f"{x['pointer']}: {x['detail']}" in str(e) for x in problem["errors"]),
        str(e),
    )

# The catalogue: the service's list.
with urllib.request.urlopen(base + "/v1/vehicles?limit=1000", timeout=30) as r:
    listed = json.load(r)
mine = accel_profiles.catalogue(tables=ROOT / "vehicles").to_pylist()
clean = [{k: v for k, v in row.items() if v is not None} for row in mine]
check("catalogue(tables=vehicles/) = GET /v1/vehicles", clean == listed["vehicles"], f"{len(clean)} vs {listed['count']}")
paper = accel_profiles.catalogue()
check("catalogue(): the paper's 13 vehicles", paper.num_rows == 13 and paper["id"].to_pylist() == [v["id"] for v in listed["vehicles"][:13]])

print(f"python package: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
