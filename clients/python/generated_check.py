"""Calls every operation of openapi/openapi.json once through a client generated from it by
openapi-python-client, and checks each typed answer. Fails if the document gains an operation
this file does not call: the document must stay good enough for the tools users point at it.

    python clients/python/generated_check.py BASE_URL GENERATED_DIR

GENERATED_DIR holds the package `accel_profiles_client` (tests/python.sh generates it).
"""

from __future__ import annotations

import json
import pathlib
import sys

import httpx

BASE, GENERATED = sys.argv[1].rstrip("/"), sys.argv[2]
sys.path.insert(0, GENERATED)

from accel_profiles_client import Client  # noqa: E402
from accel_profiles_client.api.models import (  # noqa: E402
    get_trajectory, get_vtype, post_batch, post_calibration, post_comparison, post_equilibrium, post_platoon,
    post_queue_discharge, post_run_calibration, post_summary, post_trajectory, post_vtype)
from accel_profiles_client.api.operations import healthz, index, metrics_text, openapi_json, readyz  # noqa: E402
from accel_profiles_client.api.vehicles import detail, list_  # noqa: E402
from accel_profiles_client.models import (  # noqa: E402
    BatchRequest, CalibrationRequest, ComparisonRequest, PlatoonRequest, PolynomialRequest, Problem, QueueDischargeRequest, ScenarioRequest,
    SumoRequest)

client = Client(base_url=BASE, timeout=30.0, raise_on_unexpected_status=True)
# openapi-python-client 0.29 has no model for application/xml or NDJSON answers and treats
# their 200 as undocumented; the SUMO operations and the batch are called with a client that
# keeps the raw bytes instead.
xml_client = Client(base_url=BASE, timeout=30.0)
called: set[str] = set()
ACCORD = {"vehicle": {"id": "honda-accord-1998"}}


def call(module, *args, via=None, **kwargs):
    """The detailed response (status, headers, raw bytes, parsed model) of one operation."""
    called.add(module.__name__.rsplit(".", 1)[1].rstrip("_"))
    r = module.sync_detailed(*args, client=via or client, **kwargs)
    assert not isinstance(r.parsed, Problem), (module.__name__, r.parsed)
    return r


# Operations
assert call(healthz).parsed.status == "ok"
assert call(readyz).status_code == 200
assert "<title>" in call(index).content.decode()
assert "http_requests_total" in call(metrics_text).content.decode()
doc = json.loads(call(openapi_json).content)
assert doc["openapi"].startswith("3.")

# Vehicles
vehicles = call(list_).parsed.vehicles
# Table 1 and the development tables' cars (vehicles/README.md), electric ones among them.
assert len(vehicles) == 203 and any(v.id == "honda-accord-1998" for v in vehicles)
assert sum(1 for v in vehicles if str(v.powertrain) in ("bev", "Powertrain.BEV")) == 114
accord = call(detail, "honda-accord-1998").parsed
assert accord.mass_kg > 0 and accord.power_kw > 0

# Models: typed request bodies built from plain dicts, typed answers.
t = call(post_trajectory, body=ScenarioRequest.from_dict(ACCORD)).parsed
assert len(t.t_s) == t.summary.rows and t.summary.time_to_100_kmh_s > 0
g = call(get_trajectory, "honda-accord-1998", mass_kg=accord.mass_kg).parsed
assert g.t_s == t.t_s and g.speed_kmh == t.speed_kmh  # GET and POST: the same run
s = call(post_summary, body=ScenarioRequest.from_dict(ACCORD), speeds_kmh="100").parsed
assert s.to_speeds[0].time_s == t.summary.time_to_100_kmh_s  # the summary is the run's
e = call(post_equilibrium, body=ScenarioRequest.from_dict(
    {**ACCORD, "road": {"grade": {"kind": "constant", "grade_percent": 4}}})).parsed
assert 0 < e.equilibrium_speed_kmh < t.summary.equilibrium_speed_kmh  # slower uphill
p = call(post_calibration, body=PolynomialRequest.from_dict(ACCORD)).parsed
# Calibrated by the same run: u_f, t_f, x_f are its own, and ρ = (x_f/t_f − u_0)/(u_f − u_0)
# (Eq 12, u_avg = x_f/t_f) with u_0 = 0.
assert (p.uf_kmh, p.tf_s, p.xf_m) == (t.summary.equilibrium_speed_kmh, t.summary.duration_s, t.summary.distance_m)
assert abs(p.rho - p.xf_m / (p.uf_kmh / 3.6 * p.tf_s)) < 1e-12
c = call(post_comparison, body=ComparisonRequest.from_dict({**ACCORD, "simulation": {"until": {"time_s": 40}}})).parsed
assert {m.model for m in c.models} == {"dynamics", "polynomial", "dual_regime", "linear_decay", "searle"}
# The XML answers: the generator has no model for application/xml; the bytes are there.
x = call(post_vtype, body=SumoRequest.from_dict(ACCORD), via=xml_client)
assert x.status_code == 200 and b'<vType id="honda-accord-1998"' in x.content
y = call(get_vtype, "honda-accord-1998", grades_percent="0,4", via=xml_client)
assert y.status_code == 200 and y.content.count(b"<vType ") == 2

# Car following: Pipes' steady spacing behind a 40 km/h leader, h_j + c_3·u = 7 + 1.2·40/3.6.
pl = call(post_platoon, body=PlatoonRequest.from_dict({
    "leader": {"kind": "speed_profile", "t_s": [0], "speed_kmh": [40]},
    "followers": [{"vehicle": {"id": "honda-accord-1998"}, "initial_spacing_m": 100}], "duration_s": 300})).parsed
assert abs((pl.vehicles[0].x_m[-1] - pl.vehicles[1].x_m[-1]) - (7 + 1.2 * 40 / 3.6)) < 1e-6
qd = call(post_queue_discharge, body=QueueDischargeRequest.from_dict(
    {"vehicle": {"id": "honda-accord-1998"}, "count": 12, "grades_percent": [0, 6]})).parsed
assert [r.grade_percent for r in qd.results] == [0, 6] and qd.results[1].hcm_grade_factor == 0.97
# The batch answers NDJSON, which the generator has no model for: the raw lines.
bt = call(post_batch, body=BatchRequest.from_dict({"requests": [
    {"id": "a", "url": "/v1/equilibrium", "body": {"vehicle": {"id": "honda-accord-1998"}}},
    {"id": "b", "url": "/v1/equilibrium", "body": {"vehicle": {"id": "honda-accord-1998", "mass_kg": -1}}}]}), via=xml_client)
lines = [json.loads(line) for line in bt.content.decode().splitlines()]
assert [(x["id"], x["status"]) for x in lines] == [("a", 200), ("b", 422)]
# The item's answer is the endpoint's: the Accord's flat-road u_f, as in its trajectory's summary.
assert lines[0]["body"]["equilibrium_speed_kmh"] == t.summary.equilibrium_speed_kmh

# Calibration: η of the Accord recovered from its own run, sampled every second.
run = call(post_trajectory, body=ScenarioRequest.from_dict({**ACCORD, "simulation": {"until": {"time_s": 30}}})).parsed
obs = {"t_s": run.t_s[::10], "speed_kmh": run.speed_kmh[::10]}
fit = call(post_run_calibration, body=CalibrationRequest.from_dict(
    {"vehicle": {"id": "honda-accord-1998", "efficiency": 0.8}, "observations": obs, "parameters": ["efficiency"]})).parsed
assert abs(fit.fitted["efficiency"] - accord.efficiency) < 1e-3, fit.fitted
# The fleet table is text/csv, which the generator has no model for: the raw bytes.
csv_body = "id,power_kw,empty_mass_kg,wheel_drive,carbody,width_m,height_m\nx,74,1225,front,hatchback,1.76,1.51\n"
fleet = httpx.post(f"{BASE}/v1/fleet/predictions", content=csv_body, headers={"content-type": "text/csv"})
assert fleet.status_code == 200 and fleet.text.splitlines()[1].startswith("x,")
called.add("post_fleet_predictions")
# The same table as one SUMO vTypeDistribution (application/xml): the raw bytes too.
vtypes = httpx.post(f"{BASE}/v1/fleet/sumo-vtypes", params={"distribution_id": "cars"}, content=csv_body,
                    headers={"content-type": "text/csv"})
assert vtypes.status_code == 200 and '<vTypeDistribution id="cars">' in vtypes.text, vtypes.text[:300]
called.add("post_fleet_sumo_vtypes")

# Every operation of the document was called.
spec = json.loads(pathlib.Path(__file__).resolve().parents[2].joinpath("openapi/openapi.json").read_text())
operations = {op["operationId"] for item in spec["paths"].values() for op in item.values()}
missing = operations - called
assert not missing, f"operations not called through the generated client: {sorted(missing)}"
print(f"generated client: {len(called)} operations called, all checks passed")
