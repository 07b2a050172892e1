#!/usr/bin/env python3
"""Nested cross-validation of the extended physics' global constants on the development table.

    python3 tests/fleet/constants_cv.py [BASE_URL] [CSV]

Each car of the table is run through `POST /v1/trajectories?view=summary` as the fleet
endpoint runs it (published specs, gearing, the extended physics, a dry road, 0.1 s steps to
100 km/h), with the constants of a grid given as the request's own fields: μ (road
`friction_coefficient`), `h/L` (`physics.cg_height_to_wheelbase`), the shift time of manual
and of automatic gearboxes (`physics.shift_time_s`) and the driveline efficiency
(`vehicle.efficiency`). The run at the service's defaults is first checked against
`POST /v1/fleet/predictions` (the same numbers to its 4 decimals).

Then the choice of constants is itself cross-validated, 5-fold repeated 10 times (fixed seed):
the grid point with the least 0–100 MAPE on four folds is judged on the fifth. Prints the
in-sample figures of the defaults and of the best grid point, the out-of-fold figures of the
procedure (overall, by drive type, the 90th percentile of the absolute error) and the points
it picked. A second grid asks whether an efficiency by gearbox pays. docs/model.md §11.4
quotes the figures.
"""
import csv
import io
import itertools
import json
import math
import os
import random
import statistics
import sys
import urllib.error
import urllib.request
from collections import Counter
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
BODY = {"hatchback": "hatchback", "sedan": "sedan", "stationwagon": "stationwagon",
        "suv/crossover": "suv_crossover", "mpv": "mpv", "cabriolet": "cabriolet", "coupe": "coupe"}
DRIVE = {"front": "front", "rear": "rear", "front+rear": "all"}
DRIVES = ("front", "rear", "front+rear")
# (μ, h/L, manual shift s, automatic shift s, η); the service's defaults first.
DEFAULT = (1.1, 0.25, 0.3, 0.1, 0.85)
GRID = list(itertools.product([1.0, 1.1, 1.2], [0.2, 0.25, 0.3], [0.2, 0.3, 0.4], [0.05, 0.1, 0.2],
                              [0.82, 0.85, 0.88]))
ETAS = [0.80, 0.82, 0.84, 0.85, 0.86, 0.88, 0.90]
GEARBOX_GRID = [(1.1, 0.25, 0.3, 0.1, (m, a)) for m in ETAS for a in ETAS]


def request(r, constants):
    mu, hl, shift_manual, shift_auto, eta = constants
    manual = r["transmission"] == "manual"
    if isinstance(eta, tuple):
        eta = eta[0] if manual else eta[1]
    v = {"specs": {"power_kw": float(r["power_kw"]), "empty_mass_kg": float(r["empty_mass_kg"]),
                   "body": BODY[r["carbody"]], "width_m": float(r["width_m"]),
                   "height_m": float(r["height_m"]), "driven_wheels": DRIVE[r["wheel_drive"]]},
         "fuel": r["fuel"], "transmission": r["transmission"], "efficiency": eta,
         "physics": {"variant": "extended", "cg_height_to_wheelbase": hl,
                     "shift_time_s": shift_manual if manual else shift_auto}}
    if r["gear_ratios"] and r["r_dyn_mm"] and r["rpm_at_pmax"] and (r["final_drive"] or r["rpm_at_120kmh"]):
        g = [float(x) for x in r["gear_ratios"].strip("[]").replace("-", " ").split()]
        radius = float(r["r_dyn_mm"]) / 1000
        # docs/model.md §11: the final drive from the engine speed at 120 km/h when absent.
        fd = float(r["final_drive"]) if r["final_drive"] else (
            float(r["rpm_at_120kmh"]) * 2 * math.pi / 60 * radius / (120 / 3.6) / g[-1])
        v["gearing"] = {"gear_ratios": g, "final_drive": fd, "wheel_radius_m": radius,
                        "rated_rpm": float(r["rpm_at_pmax"])}
    return {"vehicle": v, "road": {"friction_coefficient": mu},
            "simulation": {"dt_s": 0.1, "until": {"speed_kmh": 100}}}


def main():
    args = sys.argv[1:]
    base = args[0] if args else "http://127.0.0.1:8080"
    path = args[1] if len(args) > 1 else os.path.join(HERE, "fleet-dev.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    published = [float(r["t0_100_s"]) for r in rows]
    drive = [r["wheel_drive"] for r in rows]

    def t100(job):
        r, constants = job
        body = json.dumps(request(r, constants)).encode()
        req = urllib.request.Request(base + "/v1/trajectories?view=summary", data=body,
                                     headers={"content-type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=60) as res:
                return json.loads(res.read())["summary"]["time_to_100_kmh_s"]
        except urllib.error.HTTPError:
            return None

    with ThreadPoolExecutor(3) as ex:
        table = {c: list(ex.map(t100, [(r, c) for r in rows])) for c in GRID + GEARBOX_GRID}
    with open(path, "rb") as f:
        fleet_req = urllib.request.Request(base + "/v1/fleet/predictions", data=f.read(),
                                           headers={"content-type": "text/csv"})
    with urllib.request.urlopen(fleet_req, timeout=120) as res:
        fleet = [float(p["t0_100_s"]) for p in csv.DictReader(io.StringIO(res.read().decode()))]
    worst = max(abs(a - b) for a, b in zip(table[DEFAULT], fleet))
    print(f"{len(rows)} cars; the defaults' runs against /v1/fleet/predictions: at most {worst:.1e} s apart")
    assert worst < 1e-3, "the runs here are not the fleet endpoint's"

    def err(i, c):
        p = table[c][i]
        return abs(p - published[i]) / published[i] if p else 1.0

    def mape(idx, c):
        return 100 * statistics.mean(err(i, c) for i in idx)

    every = range(len(rows))

    def line(label, per_car):
        s = sorted(per_car)
        cells = [f"{100 * statistics.mean(per_car):.2f} %"]
        cells += [f"{100 * statistics.mean(per_car[i] for i in every if drive[i] == d):.2f} %" for d in DRIVES]
        cells.append(f"{100 * s[math.ceil(0.9 * len(s)) - 1]:.1f} %")
        print(f"| {label} | " + " | ".join(cells) + " |")

    for name, grid in (("μ, h/L, shift times, η", GRID), ("η by gearbox (manual, automatic)", GEARBOX_GRID)):
        print(f"\n{name}: {len(grid)} points")
        print("| constants | 0–100 MAPE | front | rear | all-wheel | 90th pct |")
        print("| --- | --- | --- | --- | --- | --- |")
        line(f"defaults {DEFAULT}, in sample", [err(i, DEFAULT) for i in every])
        best = min(grid, key=lambda c: mape(every, c))
        line(f"best point {best}, in sample", [err(i, best) for i in every])
        rng = random.Random(20261217)
        oof, picks = {}, Counter()
        for _ in range(10):
            idx = list(every)
            rng.shuffle(idx)
            for f in range(5):
                test = set(idx[f::5])
                pick = min(grid, key=lambda c: mape([i for i in idx if i not in test], c))
                picks[pick] += 1
                for i in test:
                    oof.setdefault(i, []).append(err(i, pick))
        line("chosen on four fifths, out of fold", [statistics.mean(oof[i]) for i in every])
        print("picked:", ", ".join(f"{c} ×{n}" for c, n in picks.most_common(4)))


if __name__ == "__main__":
    main()
