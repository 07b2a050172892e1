"""The SUMO check: a real SUMO run of the exported vType against the service's own trajectory.

For the flat road and for a 3 % uphill edge (via node z) with the 3 % profile: a one-edge
network of 3 km, one vehicle of the exported vType from rest (sigma 0, speedFactor 1, departPos
0, step 0.1 s, FCD output at 6 decimals), and SUMO's speed compared with the service's
trajectory for the same scenario at every step. Passes when the largest difference is under
0.05 km/h on both. Prints the maximum and RMS difference and the time to 100 km/h in both.

    python tests/sumo/check.py BASE_URL WORK_DIR      (SUMO_HOME set, sumo and netconvert in it)
"""

import json
import math
import os
import subprocess
import sys
import urllib.request
import xml.etree.ElementTree as ET

BASE = sys.argv[1].rstrip("/")
WORK = sys.argv[2]
SUMO_HOME = os.environ["SUMO_HOME"]
BIN = os.path.join(SUMO_HOME, "bin")
VEHICLE = "dodge-intrepid-1995"
LENGTH_M = 3000.0
TOLERANCE_KMH = 0.05
os.makedirs(WORK, exist_ok=True)


def post(path, body, accept="application/json"):
    req = urllib.request.Request(BASE + path, data=json.dumps(body).encode(), method="POST",
                                 headers={"content-type": "application/json", "accept": accept})
    with urllib.request.urlopen(req, timeout=60) as res:
        return res.read()


def time_to(ts, speeds_kmh, target):
    for i in range(1, len(ts)):
        if speeds_kmh[i - 1] < target <= speeds_kmh[i]:
            w = (target - speeds_kmh[i - 1]) / (speeds_kmh[i] - speeds_kmh[i - 1])
            return ts[i - 1] + w * (ts[i] - ts[i - 1])
    return None


def run(grade_percent):
    name = f"grade{grade_percent:g}"
    d = os.path.join(WORK, name)
    os.makedirs(d, exist_ok=True)
    vtype = post("/v1/sumo/vtype", {"vehicle": {"id": VEHICLE}, "road": {"grade": {"kind": "constant", "grade_percent": grade_percent}},
                                     "vtype_id": "intrepid", "attributes": {"sigma": 0, "speedFactor": 1, "speedDev": 0}},
                 accept="application/xml")
    with open(os.path.join(d, "vtype.add.xml"), "wb") as f:
        f.write(vtype)
    z = LENGTH_M * grade_percent / 100.0
    with open(os.path.join(d, "nodes.nod.xml"), "w") as f:
        f.write(f'<nodes><node id="a" x="0" y="0" z="0"/><node id="b" x="{LENGTH_M}" y="0" z="{z}"/></nodes>\n')
    with open(os.path.join(d, "edges.edg.xml"), "w") as f:
        # The lane's limit far above the vehicle's equilibrium speed: only the vType limits it.
        f.write('<edges><edge id="e" from="a" to="b" numLanes="1" speed="100"/></edges>\n')
    with open(os.path.join(d, "routes.rou.xml"), "w") as f:
        f.write('<routes><vehicle id="v" type="intrepid" depart="0" departPos="0" departSpeed="0" departLane="0">'
                '<route edges="e"/></vehicle></routes>\n')
    subprocess.run([os.path.join(BIN, "netconvert"), "--node-files", "nodes.nod.xml", "--edge-files", "edges.edg.xml",
                    "-o", "net.net.xml", "--no-turnarounds", "true"], cwd=d, check=True, capture_output=True)
    subprocess.run([os.path.join(BIN, "sumo"), "-n", "net.net.xml", "-r", "routes.rou.xml", "--additional-files", "vtype.add.xml",
                    "--step-length", "0.1", "--fcd-output", "fcd.xml", "--precision", "6", "--end", "400",
                    "--no-step-log", "true", "--duration-log.disable", "true"], cwd=d, check=True, capture_output=True)
    fcd = [(float(ts.get("time")), float(v.get("speed")))
           for ts in ET.parse(os.path.join(d, "fcd.xml")).getroot().iter("timestep") for v in ts.iter("vehicle")]
    t_end = fcd[-1][0]
    traj = json.loads(post("/v1/trajectories", {"vehicle": {"id": VEHICLE}, "road": {"grade": {"kind": "constant", "grade_percent": grade_percent}},
                                                "simulation": {"dt_s": 0.1, "until": {"time_s": t_end}}}))
    model = dict(zip((round(t, 6) for t in traj["t_s"]), traj["speed_kmh"]))
    diffs = []
    for t, v in fcd:
        m = model.get(round(t, 6))
        if m is not None:
            diffs.append(v * 3.6 - m)
    worst = max(abs(x) for x in diffs)
    rms = math.sqrt(sum(x * x for x in diffs) / len(diffs))
    sumo_100 = time_to([t for t, _ in fcd], [v * 3.6 for _, v in fcd], 100.0)
    model_100 = traj["summary"]["time_to_100_kmh_s"]
    print(f"{grade_percent:g} % edge: {len(diffs)} steps to {t_end:g} s, max |SUMO − model| {worst:.4f} km/h, RMS {rms:.4f} km/h, "
          f"0–100 km/h {sumo_100:.2f} s in SUMO and {model_100:.2f} s in the model")
    return worst < TOLERANCE_KMH and len(diffs) > 100


results = [run(0.0), run(3.0)]
passed = sum(results)
print(f"sumo: {passed} passed, {len(results) - passed} failed")
sys.exit(0 if all(results) else 1)
