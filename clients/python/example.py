"""accel-profiles from Python: a trajectory (JSON, CSV and Arrow), a grade sweep and the
five-model comparison as pandas DataFrames, with requests and pyarrow.

    pip install -r clients/python/requirements.txt
    python clients/python/example.py [BASE_URL]        # default http://127.0.0.1:8080

Every answer is checked against what it must satisfy (the test command runs this file against
the real service), so the script doubles as a test of the API from Python.
"""

from __future__ import annotations

import io
import json
import pathlib
import sys

import pandas as pd
import pyarrow as pa
import requests

BASE = (sys.argv[1] if len(sys.argv) > 1 else "http://127.0.0.1:8080").rstrip("/")
session = requests.Session()


class ApiError(Exception):
    """A problem+json answer: `status`, `title`, and each offending field by JSON pointer."""

    def __init__(self, problem: dict):
        self.problem = problem
        fields = "; ".join(f"{e['pointer']}: {e['detail']}" for e in problem.get("errors", []))
        super().__init__(f"{problem['status']} {problem['title']}: {fields or problem.get('detail', '')}")


def post(path: str, body: dict, **kwargs) -> requests.Response:
    r = session.post(f"{BASE}{path}", json=body, timeout=30, **kwargs)
    if r.headers.get("content-type", "").startswith("application/problem+json"):
        raise ApiError(r.json())
    r.raise_for_status()
    return r


def trajectory(scenario: dict) -> tuple[pd.DataFrame, dict]:
    """The dynamics model's run: one row per time step, and the run's summary."""
    body = post("/v1/trajectories", scenario).json()
    columns = {name: values for name, values in body.items() if isinstance(values, list)}
    return pd.DataFrame(columns), body["summary"]


def trajectory_csv(scenario: dict) -> pd.DataFrame:
    """The same run as CSV (`Accept: text/csv`), read straight into pandas."""
    r = post("/v1/trajectories", scenario, headers={"accept": "text/csv"})
    # Every column is f64 but `limit`. pandas 3's parser reads each number exactly (its
    # `float_precision` modes are one converter now, and the argument is deprecated); the
    # frame is checked equal to the JSON answer's bit for bit below.
    frame = pd.read_csv(io.StringIO(r.text), dtype={"limit": str})
    return frame.astype({c: "float64" for c in frame.columns if c != "limit"})


def trajectory_arrow(scenario: dict) -> tuple[pd.DataFrame, dict]:
    """The same run as an Arrow IPC stream: one record batch, the summary in its metadata."""
    r = post("/v1/trajectories", scenario, headers={"accept": "application/vnd.apache.arrow.stream"})
    table = pa.ipc.open_stream(r.content).read_all()
    meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
    return table.to_pandas(), json.loads(meta["summary"])


def platoon_arrow(platoon: dict) -> tuple[pd.DataFrame, list]:
    """A platoon as Arrow: one long table (a row per vehicle and step), the vehicles' other
    fields in the schema's metadata."""
    r = post("/v1/platoons", platoon, headers={"accept": "application/vnd.apache.arrow.stream"})
    table = pa.ipc.open_stream(r.content).read_all()
    return table.to_pandas(), json.loads(table.schema.metadata[b"vehicles"])


def equilibrium_by_grade(vehicle: dict, grades_percent: list[float]) -> pd.DataFrame:
    """Top (or crawl) speed and the time and distance to reach it, one row per grade."""
    rows = []
    for g in grades_percent:
        e = post("/v1/equilibrium", {"vehicle": vehicle, "road": {"grade": {"kind": "constant", "grade_percent": g}}}).json()
        rows.append({"grade_percent": g, "equilibrium_speed_kmh": e["equilibrium_speed_kmh"],
                     "time_s": e["time_s"], "distance_m": e["distance_m"]})
    return pd.DataFrame(rows).set_index("grade_percent")


def comparison(scenario: dict) -> pd.DataFrame:
    """RMSE of each model against the dynamics model, in the paper's five domains."""
    c = post("/v1/comparisons", scenario).json()
    return pd.DataFrame({m["model"]: m["fit"] for m in c["models"] if m["fit"]}).T


def fleet_predictions(table: pd.DataFrame, physics: str = "extended") -> pd.DataFrame:
    """POST /v1/fleet/predictions: a table of published specs in, one prediction per row out."""
    r = session.post(f"{BASE}/v1/fleet/predictions", params={"physics": physics},
                     data=table.to_csv(index=False).encode(), headers={"Content-Type": "text/csv"}, timeout=120)
    if r.status_code != 200:
        raise ApiError(r.json())
    return pd.read_csv(io.StringIO(r.text))


def main() -> None:
    accord = {"vehicle": {"id": "honda-accord-1998"}}

    run, summary = trajectory(accord)
    print(f"1998 Honda Accord: 0-100 km/h in {summary['time_to_100_kmh_s']:.2f} s, "
          f"top speed {summary['equilibrium_speed_kmh']:.1f} km/h, {len(run)} steps")
    print(run[["t_s", "x_m", "speed_kmh", "accel_mps2", "limit"]].iloc[::200].to_string(index=False))
    # The summary's 0-100 time lies between the last step below and the first at 100 km/h.
    first = run.index[run.speed_kmh >= 100][0]
    assert run.t_s[first - 1] <= summary["time_to_100_kmh_s"] <= run.t_s[first], summary
    assert len(run) == summary["rows"]
    # Friction-limited from rest, power-limited above the crossover speed (Eq 26).
    assert run.limit.iloc[0] == "friction" and run.limit.iloc[-1] == "power"
    # CSV and JSON carry the same numbers (both shortest round-trip decimals).
    pd.testing.assert_frame_equal(trajectory_csv(accord), run, check_exact=True)
    # Arrow: the very same f64s, and the summary in the schema's metadata.
    arrow_run, arrow_summary = trajectory_arrow(accord)
    pd.testing.assert_frame_equal(arrow_run, run, check_exact=True)
    assert arrow_summary == summary

    sweep = equilibrium_by_grade(accord["vehicle"], [0, 2, 4, 6])
    print("\nEquilibrium speed by grade:\n" + sweep.round(2).to_string())
    assert sweep.equilibrium_speed_kmh.is_monotonic_decreasing
    # The flat-road equilibrium is the summary's u_f of the same vehicle.
    assert abs(sweep.equilibrium_speed_kmh[0] - summary["equilibrium_speed_kmh"]) < 1e-9

    rmse = comparison({**accord, "simulation": {"until": {"time_s": 40}}})
    print("\nRMSE against the dynamics model (five domains):\n" + rmse.round(3).to_string())
    assert (rmse.loc["dynamics"].drop("points") == 0).all()  # the reference against itself
    assert set(rmse.index) >= {"polynomial", "dual_regime", "linear_decay", "searle"}

    # Bad input is a problem+json naming the field and the rule.
    try:
        post("/v1/trajectories", {"vehicle": {"id": "honda-accord-1998", "mass_kg": -5}})
        raise AssertionError("a negative mass was accepted")
    except ApiError as e:
        print(f"\nRefused as expected: {e}")
        assert e.problem["errors"][0]["pointer"] == "/vehicle/mass_kg"
    # A platoon discharging behind a leader stopped for 5 s: Arrow in long form, the JSON's
    # very numbers; a polars or DuckDB user groups it by `vehicle`.
    queue = {"leader": {"kind": "stopped", "until_s": 5, "vehicle": accord["vehicle"]},
             "followers": [{"vehicle": {"id": "geo-metro-1996"}}] * 3, "duration_s": 30}
    long, vehicles = platoon_arrow(queue)
    as_json = post("/v1/platoons", queue).json()
    for i, v in enumerate(as_json["vehicles"]):
        rows = long[long.vehicle == i].reset_index(drop=True)
        for name in ("x_m", "speed_kmh", "accel_mps2", "constraint"):
            assert rows[name].tolist() == v[name], (i, name)
        assert rows.t_s.tolist() == as_json["t_s"]
        assert vehicles[i]["peak_decel_mps2"] == v["peak_decel_mps2"]
    print(f"\nPlatoon as Arrow: {len(long)} rows, the last follower at "
          f"{long[long.vehicle == 3].speed_kmh.iloc[-1]:.1f} km/h after 30 s")
    # A fleet: the development table of real cars, the extended physics against the paper's.
    cars = pd.read_csv(pathlib.Path(__file__).resolve().parents[2] / "vehicles/fleet-dev.csv")
    ext, paper = fleet_predictions(cars), fleet_predictions(cars, "paper")
    # The same rows as Arrow (a record batch per 256 rows): the CSV's very values.
    r = session.post(f"{BASE}/v1/fleet/predictions", data=cars.to_csv(index=False).encode(),
                     headers={"Content-Type": "text/csv", "Accept": "application/vnd.apache.arrow.stream"},
                     timeout=120)
    as_arrow = pa.ipc.open_stream(r.content).read_all().to_pandas()
    assert list(as_arrow.columns) == list(ext.columns)
    for name in ext.columns:
        if pd.api.types.is_numeric_dtype(as_arrow[name]):
            # The CSV reader makes whole numbers int64; Arrow's column is float64, as typed.
            pd.testing.assert_series_equal(as_arrow[name], ext[name].astype("float64"), check_exact=True)
        else:  # text: the CSV's empty cells are Arrow's nulls (an all-empty column reads as NaN)
            assert (as_arrow[name].fillna("") == ext[name].astype(object).fillna("").astype(str)).all(), name
    # The 80 % intervals hold each prediction (docs/model.md §11.5).
    assert (ext["t0_100_s_low"] < ext["t0_100_s"]).all() and (ext["t0_100_s"] < ext["t0_100_s_high"]).all()
    assert paper["t0_100_s_low"].isna().all()
    assert len(ext) == len(cars) and (ext["id"] == cars["db_id"]).all()
    err = lambda p: (p["t0_100_s"] - cars["t0_100_s"]).abs() / cars["t0_100_s"] * 100
    by_drive = pd.DataFrame({"extended": err(ext), "paper": err(paper), "drive": cars["wheel_drive"]})
    table = by_drive.groupby("drive").mean().round(1)
    print("\n0-100 km/h mean absolute error by drive type (%):\n" + table.to_string())
    assert table.loc["rear", "extended"] < table.loc["rear", "paper"] / 3
    print("\npython example: all checks passed")


if __name__ == "__main__":
    main()
