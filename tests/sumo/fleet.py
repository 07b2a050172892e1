"""The fleet's SUMO check: a vTypeDistribution from `POST /v1/fleet/sumo-vtypes` in a real
SUMO run.

Ten cars of the development table (front, rear and all-wheel drive; manual and automatic),
weights 1 to 4. (1) 400 vehicles of the distribution on a 3 km lane, one departing each
second: the types SUMO draws must follow the weights (every type's count within 3.5 standard
deviations of its binomial expectation, and Pearson's χ² below its 0.999 quantile). (2) Each
type alone from rest (σ 0, speedFactor 1, step 0.1 s, FCD at 6 decimals): its time to
100 km/h within 5 % of the row's `t0_100_s` from `POST /v1/fleet/predictions` — the shifts
included, which the profile carries on average. Prints both tables.

    python tests/sumo/fleet.py BASE_URL WORK_DIR      (SUMO_HOME set, sumo and netconvert in it)
"""

import csv
import io
import math
import os
import subprocess
import sys
import urllib.request
import xml.etree.ElementTree as ET

BASE = sys.argv[1].rstrip("/")
WORK = os.path.join(sys.argv[2], "fleet")
BIN = os.path.join(os.environ["SUMO_HOME"], "bin")
HERE = os.path.dirname(os.path.abspath(__file__))
LENGTH_M = 3000.0
VEHICLES = 400
TOLERANCE = 0.05
CHI2_999 = {9: 27.877}  # the χ² distribution's 0.999 quantile, 9 degrees of freedom
os.makedirs(WORK, exist_ok=True)


def post(path, body):
    req = urllib.request.Request(BASE + path, data=body, method="POST", headers={"content-type": "text/csv"})
    with urllib.request.urlopen(req, timeout=120) as res:
        return res.read()


def table():
    """Ten rows of the development table spanning drives and gearboxes, with weights 1–4."""
    with open(os.path.join(HERE, "..", "..", "vehicles", "fleet-dev.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    picked, counts = [], {}
    want = {("front", "manual"): 3, ("front", "automatic"): 2, ("rear", "manual"): 1,
            ("rear", "automatic"): 2, ("front+rear", "manual"): 1, ("front+rear", "automatic"): 1}
    for r in rows:
        key = (r["wheel_drive"], r["transmission"])
        if counts.get(key, 0) < want.get(key, 0):
            counts[key] = counts.get(key, 0) + 1
            picked.append(r)
    assert len(picked) == 10, f"{len(picked)} rows picked"
    out = io.StringIO()
    w = csv.DictWriter(out, fieldnames=list(picked[0].keys()) + ["weight"], lineterminator="\n")
    w.writeheader()
    for i, r in enumerate(picked):
        w.writerow({**r, "weight": 1 + i % 4})
    return out.getvalue().encode(), picked


def network(d):
    with open(os.path.join(d, "nodes.nod.xml"), "w") as f:
        f.write(f'<nodes><node id="a" x="0" y="0"/><node id="b" x="{LENGTH_M}" y="0"/></nodes>\n')
    with open(os.path.join(d, "edges.edg.xml"), "w") as f:
        f.write('<edges><edge id="e" from="a" to="b" numLanes="1" speed="100"/></edges>\n')
    subprocess.run([os.path.join(BIN, "netconvert"), "--node-files", "nodes.nod.xml", "--edge-files", "edges.edg.xml",
                    "-o", "net.net.xml", "--no-turnarounds", "true"], cwd=d, check=True, capture_output=True)


def sumo(d, routes, *outputs):
    with open(os.path.join(d, "routes.rou.xml"), "w") as f:
        f.write("<routes>\n" + routes + "</routes>\n")
    subprocess.run([os.path.join(BIN, "sumo"), "-n", "net.net.xml", "-r", "routes.rou.xml", "--additional-files",
                    "fleet.add.xml", "--step-length", "0.1", "--precision", "6", "--seed", "20261217",
                    "--no-step-log", "true", "--duration-log.disable", "true", *outputs],
                   cwd=d, check=True, capture_output=True)


def time_to(samples, target):
    for (t0, v0), (t1, v1) in zip(samples, samples[1:]):
        if v0 < target <= v1:
            return t0 + (target - v0) / (v1 - v0) * (t1 - t0)
    return None


def main():
    body, picked = table()
    xml = post("/v1/fleet/sumo-vtypes?sigma=0", body)
    dist = ET.fromstring(xml).find("vTypeDistribution")
    weights = {v.get("id"): float(v.get("probability")) for v in dist.iter("vType")}
    assert dist.get("id") == "fleet" and list(weights) == [r["db_id"] for r in picked], weights
    pred = {r["id"]: float(r["t0_100_s"]) for r in csv.DictReader(io.StringIO(post("/v1/fleet/predictions", body).decode()))}
    d = os.path.join(WORK, "draw")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "fleet.add.xml"), "wb") as f:
        f.write(xml)
    network(d)
    sumo(d, "".join(f'<vehicle id="v{i}" type="fleet" depart="{i}" departPos="0" departSpeed="0"><route edges="e"/></vehicle>\n'
                    for i in range(VEHICLES)),
         "--tripinfo-output", "trips.xml", "--tripinfo-output.write-unfinished", "true", "--end", "3000")
    drawn = [t.get("vType") for t in ET.parse(os.path.join(d, "trips.xml")).getroot().iter("tripinfo")]
    assert len(drawn) == VEHICLES, f"{len(drawn)} trips"
    total = sum(weights.values())
    ok = True
    chi2 = 0.0
    print("| vType | weight | expected | drawn |")
    print("| --- | --- | --- | --- |")
    for vid, w in weights.items():
        p = w / total
        n, e = drawn.count(vid), VEHICLES * p
        chi2 += (n - e) ** 2 / e
        sd = math.sqrt(VEHICLES * p * (1 - p))
        ok &= abs(n - e) <= 3.5 * sd
        print(f"| {vid} | {w:g} | {e:.1f} | {n} |")
    print(f"χ² = {chi2:.2f} on {len(weights) - 1} degrees of freedom (0.999 quantile {CHI2_999[len(weights) - 1]})")
    ok &= chi2 < CHI2_999[len(weights) - 1]
    print("| vType | drive | gearbox | t0_100_s predicted | in SUMO | difference |")
    print("| --- | --- | --- | --- | --- | --- |")
    for r in picked:
        vid = r["db_id"]
        d = os.path.join(WORK, vid)
        os.makedirs(d, exist_ok=True)
        with open(os.path.join(d, "fleet.add.xml"), "wb") as f:
            f.write(xml)
        network(d)
        sumo(d, f'<vehicle id="v" type="{vid}" depart="0" departPos="0" departSpeed="0" speedFactor="1"><route edges="e"/></vehicle>\n',
             "--fcd-output", "fcd.xml", "--end", "200")
        fcd = [(float(ts.get("time")), float(v.get("speed")) * 3.6)
               for ts in ET.parse(os.path.join(d, "fcd.xml")).getroot().iter("timestep") for v in ts.iter("vehicle")]
        t = time_to(fcd, 100.0)
        diff = (t - pred[vid]) / pred[vid] if t is not None else float("inf")
        ok &= abs(diff) <= TOLERANCE
        print(f"| {vid} | {r['wheel_drive']} | {r['transmission']} | {pred[vid]:.2f} | {t if t is None else round(t, 2)} | {100 * diff:+.2f} % |")
    print("sumo fleet:", "ok" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
