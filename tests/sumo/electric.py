"""Electric cars in a real SUMO with its electric energy model (MMPEVEM).

A mixed fleet: six electric cars of vehicles/ev-dev.csv (front, rear and all-wheel drive,
one without a published torque; `top_speed_limit_kmh` at the published top speed) and two
combustion cars of vehicles/fleet-dev.csv, as one table to `POST /v1/fleet/sumo-vtypes`;
and one electric car as JSON to `POST /v1/sumo/vtype`. Each electric vType must carry
`emissionClass="MMPEVEM"`, its `mass`, every parameter MMPEVEM reads and `maxSpeed` at the
limit (the combustion ones none of it). Each alone from rest (σ 0, step 0.1 s, emission output):
the energy model must give a finite number at every step, and 100 km/h must come within 5 %
of the prediction (`POST /v1/fleet/predictions`, `POST /v1/trajectories/summary`).
SUMO's own Ioniq 5 file at accel="2.0" gives NaN at some steps: the check can fail.

    python tests/sumo/electric.py BASE_URL WORK_DIR      (SUMO_HOME set)
"""

import csv
import io
import json
import math
import os
import re
import subprocess
import sys
import urllib.request
import xml.etree.ElementTree as ET

BASE = sys.argv[1].rstrip("/")
WORK = os.path.join(sys.argv[2], "electric")
SUMO_HOME = os.environ["SUMO_HOME"]
BIN = os.path.join(SUMO_HOME, "bin")
HERE = os.path.dirname(os.path.abspath(__file__))
TOLERANCE = 0.05
PARAMS = {"has.battery.device", "maximumTorque", "maximumPower", "maximumRecuperationTorque",
          "maximumRecuperationPower", "gearRatio", "gearEfficiency", "wheelRadius",
          "internalMomentOfInertia", "rollDragCoefficient", "radialDragCoefficient",
          "airDragCoefficient", "frontSurfaceArea", "constantPowerIntake", "nominalBatteryVoltage",
          "internalBatteryResistance", "propulsionEfficiency", "recuperationEfficiency", "powerLossMap"}
IONIQ = {"vehicle": {"specs": {"powertrain": "bev", "power_kw": 168, "max_torque_nm": 350, "empty_mass_kg": 1950,
                               "body": "suv_crossover", "width_m": 1.89, "height_m": 1.605, "driven_wheels": "rear"},
                     "top_speed_limit_kmh": 185, "physics": {"variant": "extended"}}}
os.makedirs(WORK, exist_ok=True)


def post(path, body, ctype, accept="*/*"):
    req = urllib.request.Request(BASE + path, data=body, method="POST",
                                 headers={"content-type": ctype, "accept": accept})
    with urllib.request.urlopen(req, timeout=120) as res:
        return res.read()


def fleet():
    """The mixed table (union of both tables' columns, the id first) and its electric ids."""
    with open(os.path.join(HERE, "..", "..", "vehicles", "ev-dev.csv"), newline="") as f:
        ev = list(csv.DictReader(f))
    with open(os.path.join(HERE, "..", "..", "vehicles", "fleet-dev.csv"), newline="") as f:
        ice = list(csv.DictReader(f))
    picked, counts = [], {}
    for r in ev:
        d = r["wheel_drive"]
        untorqued = not r["max_torque_nm"]
        if counts.get(d, 0) < 2 and (untorqued or counts.get(d, 0) == 0 or d != "rear"):
            counts[d] = counts.get(d, 0) + 1
            picked.append({**r, "top_speed_limit_kmh": r["vmax_kmh"]})
    assert len(picked) == 6 and any(not r["max_torque_nm"] for r in picked), picked
    rows = picked + [{**r, "id": r["db_id"]} for r in ice[:2]]
    columns = ["id"] + sorted({k for r in rows for k in r} - {"id", "db_id"})
    out = io.StringIO()
    w = csv.DictWriter(out, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
    w.writeheader()
    for r in rows:
        w.writerow(r)
    return out.getvalue().encode(), [r["id"] for r in picked], [r["db_id"] for r in ice[:2]]


def network(d):
    with open(os.path.join(d, "nodes.nod.xml"), "w") as f:
        f.write('<nodes><node id="a" x="0" y="0"/><node id="b" x="3000" y="0"/></nodes>\n')
    with open(os.path.join(d, "edges.edg.xml"), "w") as f:
        f.write('<edges><edge id="e" from="a" to="b" numLanes="1" speed="100"/></edges>\n')
    subprocess.run([os.path.join(BIN, "netconvert"), "--node-files", "nodes.nod.xml", "--edge-files", "edges.edg.xml",
                    "-o", "net.net.xml", "--no-turnarounds", "true"], cwd=d, check=True, capture_output=True)


def run_alone(name, additional, vtype):
    """(time to 100 km/h, steps, NaN steps) of one vehicle of `vtype` from rest."""
    d = os.path.join(WORK, name)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "types.add.xml"), "wb") as f:
        f.write(additional)
    network(d)
    with open(os.path.join(d, "routes.rou.xml"), "w") as f:
        f.write(f'<routes><vehicle id="v" type="{vtype}" depart="0" departPos="0" departSpeed="0" speedFactor="1">'
                '<route edges="e"/></vehicle></routes>\n')
    subprocess.run([os.path.join(BIN, "sumo"), "-n", "net.net.xml", "-r", "routes.rou.xml", "--additional-files",
                    "types.add.xml", "--step-length", "0.1", "--precision", "6", "--end", "30",
                    "--fcd-output", "fcd.xml", "--emission-output", "emission.xml",
                    "--no-step-log", "true", "--duration-log.disable", "true"], cwd=d, check=True, capture_output=True)
    fcd = [(float(ts.get("time")), float(v.get("speed")) * 3.6)
           for ts in ET.parse(os.path.join(d, "fcd.xml")).getroot().iter("timestep") for v in ts.iter("vehicle")]
    energy = [v.get("electricity") for ts in ET.parse(os.path.join(d, "emission.xml")).getroot().iter("timestep")
              for v in ts.iter("vehicle")]
    nan = sum(1 for e in energy if e is None or not math.isfinite(float(e)))
    t100 = next((t0 + (100 - v0) / (v1 - v0) * (t1 - t0)
                 for (t0, v0), (t1, v1) in zip(fcd, fcd[1:]) if v0 < 100 <= v1), None)
    return t100, len(energy), nan


def check_vtype(v, limit_kmh):
    """Problems with an electric vType element."""
    params = {p.get("key"): p.get("value") for p in v.iter("param")}
    bad = []
    if v.get("emissionClass") != "MMPEVEM" or not float(v.get("mass", "0")) > 0:
        bad.append("emissionClass/mass")
    if set(params) != PARAMS:
        bad.append(f"params {sorted(set(params) ^ PARAMS)}")
    if abs(float(v.get("maxSpeed")) - limit_kmh / 3.6) > 1e-5:
        bad.append(f"maxSpeed {v.get('maxSpeed')} for a limit of {limit_kmh} km/h")
    return bad


def main():
    ok = True
    body, electric, combustion = fleet()
    xml = post("/v1/fleet/sumo-vtypes?sigma=0", body, "text/csv")
    pred = {r["id"]: r for r in csv.DictReader(io.StringIO(post("/v1/fleet/predictions", body, "text/csv").decode()))}
    members = {v.get("id"): v for v in ET.fromstring(xml).iter("vType")}
    limits = {r["id"]: float(r["top_speed_limit_kmh"]) for r in csv.DictReader(io.StringIO(body.decode())) if r["id"] in electric}
    print("| vType | parameters | steps | NaN steps | t0_100_s predicted | in SUMO | difference |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    cases = [(vid, xml, vid, float(pred[vid]["t0_100_s"]), check_vtype(members[vid], limits[vid])) for vid in electric]
    for vid in combustion:
        if members[vid].get("emissionClass") or list(members[vid].iter("param")):
            ok = False
            print("FAIL: a combustion car with an electric energy model:", vid)
    single = post("/v1/sumo/vtype", json.dumps({**IONIQ, "vtype_id": "ioniq5", "attributes": {"sigma": 0}}).encode(), "application/json",
                  "application/xml")
    summary = json.loads(post("/v1/trajectories/summary", json.dumps(IONIQ).encode(), "application/json"))
    cases.append(("ioniq5", single, "ioniq5", summary["summary"]["time_to_100_kmh_s"],
                  check_vtype(ET.fromstring(single), 185)))
    for name, additional, vtype, predicted, bad in cases:
        t, steps, nan = run_alone(name, additional, vtype)
        diff = (t - predicted) / predicted if t is not None else float("inf")
        good = not bad and nan == 0 and steps >= 290 and abs(diff) <= TOLERANCE
        ok &= good
        print(f"| {name} | {'; '.join(bad) or 'all'} | {steps} | {nan} | {predicted:.2f} | "
              f"{t if t is None else round(t, 2)} | {100 * diff:+.2f} % |{'' if good else ' FAIL'}")
    # SUMO's own file asks more than its motor gives at accel 2.0: NaN.
    with open(os.path.join(SUMO_HOME, "data", "emissions", "MMPEVEM", "Hyundai_Ioniq_5.rou.xml"), "rb") as f:
        own = f.read()
    own = re.sub(rb"<vType ", b'<vType accel="2.0" decel="4.5" sigma="0" ', own.replace(b"<routes>", b"<additional>")
                 .replace(b"</routes>", b"</additional>"), count=1)
    _, steps, nan = run_alone("sumo-ioniq5", own, "Hyundai_Ioniq_5")
    print(f"SUMO's own Hyundai_Ioniq_5 at accel 2.0: NaN at {nan} of {steps} steps")
    ok &= nan > 0
    print("sumo electric:", "ok" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
