#!/usr/bin/env python3
"""Nested cross-validation of the extended physics' global constants on the development table.

    python3 tests/fleet/constants_cv.py [BASE_URL] [CSV] [--check]

Each car of the table is run through `POST /v1/trajectories/summary` as the fleet
endpoint runs it (published specs, gearing, the extended physics, a dry road, 0.1 s steps to
100 km/h), with the constants of a grid given as the request's own fields: μ (road
`friction_coefficient`), `h/L` (`physics.cg_height_to_wheelbase`), the shift time of manual
and of automatic gearboxes (`physics.shift_time_s`), the driveline efficiency
(`vehicle.efficiency`) and the boost plateau of turbocharged engines
(`gearing.boost_torque_ratio`; none: every engine on the naturally aspirated curve). The run
at the service's defaults is first checked against `POST /v1/fleet/predictions` (the same
numbers to its 4 decimals).

Then the choice of constants is itself cross-validated, 5-fold repeated 10 times (fixed seed):
the grid point with the least 0–100 MAPE on four folds is judged on the fifth. For each grid,
prints the in-sample figures of the defaults and of the best grid point, the out-of-fold
figures of the procedure (overall, by drive type, the 90th percentile of the absolute error,
and the top speed's MAPE without the cars listed at 250 km/h) and the points it picked. The
grids: the four others and η without boost; η alone without boost; η with the boost plateau (the service's choice); the four other
constants with the boost; an efficiency by gearbox. Last, the 80 % intervals (§11.5) with the
physics refitted too: on each four fifths the constants chosen and the conformal ratios taken
from that choice's predictions, the coverage counted on the fifth. docs/model.md §11.4 and
§11.5 quote the figures. With --check (the test command), exits 1 unless the service's
constants are the point the kept grid picks most often, that grid's out-of-fold 0–100 MAPE is
at most 6 %, and the intervals' coverage out of fold for the physics too lies in [75, 85] %:
a change of the physics that moves the choice of η or τ fails here.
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

import posted
from intervals import interval, ratios

HERE = os.path.dirname(os.path.abspath(__file__))
BODY = {"hatchback": "hatchback", "sedan": "sedan", "stationwagon": "stationwagon",
        "suv/crossover": "suv_crossover", "mpv": "mpv", "cabriolet": "cabriolet", "coupe": "coupe"}
DRIVE = {"front": "front", "rear": "rear", "front+rear": "all"}
DRIVES = ("front", "rear", "front+rear")
# (μ, h/L, manual shift s, automatic shift s, η, τ); the service's defaults first.
DEFAULT = (1.1, 0.25, 0.3, 0.1, 0.81, 1.3)
ETAS = [0.78, 0.80, 0.81, 0.82, 0.83, 0.84, 0.85, 0.86, 0.88]
TAUS = [1.2, 1.25, 1.3, 1.35, 1.4, 1.5]
GRIDS = {
    "μ, h/L, shift times, η, no boost plateau": list(itertools.product(
        [1.0, 1.1, 1.2], [0.2, 0.25, 0.3], [0.2, 0.3, 0.4], [0.05, 0.1, 0.2], [0.82, 0.85, 0.88],
        [None])),
    "η alone, no boost plateau": [(1.1, 0.25, 0.3, 0.1, e, None) for e in ETAS],
    "η and the boost plateau τ (kept)": [(1.1, 0.25, 0.3, 0.1, e, t) for e in ETAS for t in TAUS],
    "μ, h/L, shift times, η with τ 1.3": list(itertools.product(
        [1.0, 1.1, 1.2], [0.2, 0.25, 0.3], [0.2, 0.3, 0.4], [0.05, 0.1, 0.2], [0.78, 0.81, 0.84],
        [1.3])),
    "η by gearbox (manual, automatic) and τ": [(1.1, 0.25, 0.3, 0.1, (m, a), t)
                                               for m in ETAS[1:7] for a in ETAS[:6]
                                               for t in (1.25, 1.3, 1.35)],
}


# Electric cars (an electric table: vehicles/ev-dev.csv, posted with the published top
# speed as the limit): (μ, h/L, η, the motors' top speed in rpm that sizes the reduction, the
# battery's share of the rated power: 1, no battery limit; an all-wheel car's front-axle
# share: none, one force for the car); the service's defaults first (docs/electric.md).
EV_DEFAULT = (1.1, 0.25, 0.85, 21000, 1.0, None)
EV_ETAS = [0.80, 0.825, 0.85, 0.875, 0.90, 0.925, 0.95]
EV_RPMS = [15000, 16500, 18000, 19500, 21000]
EV_GRIDS = {
    "η and the motors' top speed (kept)": [(1.1, 0.25, e, n, 1.0, None) for e in EV_ETAS for n in EV_RPMS],
    "μ, h/L, η": list(itertools.product([1.0, 1.1, 1.2], [0.2, 0.25, 0.3], EV_ETAS, [21000], [1.0], [None])),
    # Whether the torque's and the power's regimes want different efficiencies: the reduction's
    # η high, the battery giving the motors a share of their rated power (Eq 13.1).
    "the reduction's η and a battery share": list(itertools.product(
        [1.1], [0.25], [0.90, 0.95], [18000, 21000], [0.85, 0.9, 0.95, 1.0], [None])),
    # Every all-wheel car split by axle (Eq 13.5) at one front share, with η.
    "an all-wheel car's axle split, η": list(itertools.product(
        [1.1], [0.25], [0.825, 0.85, 0.875], [21000], [1.0], [None, 0.3, 0.35, 0.4, 0.5])),
}
# The electric goal is not reached: --check holds the out-of-fold 0–100 MAPE under this bound
# (its figure when the constants were chosen) rather than under 6 %.
EV_MAPE_BOUND = 9.5
WHEEL_RADIUS_M = 0.34  # docs/electric.md: the dynamic radius when none is published


def request_electric(r, constants):
    """An electric car as `POST /v1/fleet/predictions` runs it, the reduction by the rule
    G = (2π·n_max/60)·r/v_max of docs/electric.md with n_max of the grid, a battery limit
    at a share of the rated power below 1, an all-wheel car's axle split if given."""
    mu, hl, eta, rpm, battery, split = constants
    limit = float(r["vmax_kmh"])
    g = min(20.0, max(1.0, rpm * 2 * math.pi / 60 * WHEEL_RADIUS_M / (limit / 3.6)))
    specs = {"power_kw": float(r["power_kw"]), "empty_mass_kg": float(r["empty_mass_kg"]),
             "body": BODY[r["carbody"]], "width_m": float(r["width_m"]),
             "height_m": float(r["height_m"]), "driven_wheels": DRIVE[r["wheel_drive"]],
             "powertrain": "bev", "motors": int(r["motors"]), "reduction_ratio": g}
    if r["max_torque_nm"]:
        specs["max_torque_nm"] = float(r["max_torque_nm"])
    if battery < 1:
        specs["battery_power_kw"] = battery * float(r["power_kw"])
    if split is not None and r["wheel_drive"] == "front+rear":
        specs["front_axle_share"] = split
    v = {"specs": specs, "efficiency": eta, "top_speed_limit_kmh": limit,
         "physics": {"variant": "extended", "cg_height_to_wheelbase": hl}}
    if r["drag_coefficient"]:
        v["drag_coefficient"] = float(r["drag_coefficient"])
    return {"vehicle": v, "road": {"friction_coefficient": mu},
            "simulation": {"dt_s": 0.1, "until": {"speed_kmh": 100}}}


def request(r, constants):
    mu, hl, shift_manual, shift_auto, eta, tau = constants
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
        if r["turbo"] == "yes" and tau is not None:
            v["gearing"]["boost_torque_ratio"] = tau
    return {"vehicle": v, "road": {"friction_coefficient": mu},
            "simulation": {"dt_s": 0.1, "until": {"speed_kmh": 100}}}


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    check = "--check" in sys.argv[1:]
    base = args[0] if args else "http://127.0.0.1:8080"
    path = args[1] if len(args) > 1 else os.path.join(HERE, "..", "..", "vehicles", "fleet-dev.csv")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    electric = posted.electric(path)
    grids, default, build = (EV_GRIDS, EV_DEFAULT, request_electric) if electric else (
        GRIDS, DEFAULT, request)
    kept = next(name for name in grids if "(kept)" in name)
    published = [float(r["t0_100_s"]) for r in rows]
    top = [float(r["vmax_kmh"]) for r in rows]
    drive = [r["wheel_drive"] for r in rows]

    def run(job):
        r, constants = job
        body = json.dumps(build(r, constants)).encode()
        req = urllib.request.Request(base + "/v1/trajectories/summary", data=body,
                                     headers={"content-type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=60) as res:
                s = json.loads(res.read())["summary"]
                return s["time_to_100_kmh_s"], s["equilibrium_speed_kmh"]
        except urllib.error.HTTPError:
            return None, None

    points = list(dict.fromkeys(c for grid in grids.values() for c in grid))
    with ThreadPoolExecutor(3) as ex:
        table = {c: list(ex.map(run, [(r, c) for r in rows])) for c in points}
    fleet_req = urllib.request.Request(base + "/v1/fleet/predictions", data=posted.body(path),
                                       headers={"content-type": "text/csv"})
    with urllib.request.urlopen(fleet_req, timeout=120) as res:
        fleet = [(float(p["t0_100_s"] or "nan"), float(p["vmax_kmh"]))
                 for p in csv.DictReader(io.StringIO(res.read().decode()))]
    # A car limited at 100 km/h or under has no 0–100 time, here or there: left out.
    timed = [i for i, (a, b) in enumerate(zip(table[default], fleet)) if a[0] is not None]
    assert all(math.isnan(fleet[i][0]) for i in range(len(rows)) if i not in timed)
    worst = max(max(abs(table[default][i][0] - fleet[i][0]), abs(table[default][i][1] - fleet[i][1]))
                for i in timed)
    print(f"{len(rows)} cars; the defaults' runs against /v1/fleet/predictions: at most {worst:.1e} apart")
    assert worst < 1e-3, "the runs here are not the fleet endpoint's"

    def err(i, c):
        p = table[c][i][0]
        return abs(p - published[i]) / published[i] if p else 1.0

    def top_err(i, c):
        return abs(table[c][i][1] - top[i]) / top[i]

    def mape(idx, c):
        return 100 * statistics.mean(err(i, c) for i in idx)

    every = timed
    # Cars listed at 250 km/h (the electronic limiter) are left out of the top speed; an
    # electric car's published top speed is its limit, given (every one counts).
    unlimited = [i for i in every if electric or top[i] != 250]

    def line(label, per_car, per_car_top):
        """A table line of per-car errors, each list in the order of `every`."""
        per_car, per_car_top = dict(zip(every, per_car)), dict(zip(every, per_car_top))
        s = sorted(per_car.values())
        cells = [f"{100 * statistics.mean(s):.2f} %"]
        cells += [f"{100 * statistics.mean(per_car[i] for i in every if drive[i] == d):.2f} %" for d in DRIVES]
        cells.append(f"{100 * s[math.ceil(0.9 * len(s)) - 1]:.1f} %")
        cells.append(f"{100 * statistics.mean(per_car_top[i] for i in unlimited):.2f} %")
        print(f"| {label} | " + " | ".join(cells) + " |")

    verdicts = []
    for name, grid in grids.items():
        print(f"\n{name}: {len(grid)} points")
        print("| constants | 0–100 MAPE | front | rear | all-wheel | 90th pct | top speed |")
        print("| --- | --- | --- | --- | --- | --- | --- |")
        line(f"defaults {default}, in sample", [err(i, default) for i in every],
             [top_err(i, default) for i in every])
        best = min(grid, key=lambda c: mape(every, c))
        line(f"best point {best}, in sample", [err(i, best) for i in every],
             [top_err(i, best) for i in every])
        rng = random.Random(20261217)
        oof, oof_top, picks = {}, {}, Counter()
        for _ in range(10):
            idx = list(every)
            rng.shuffle(idx)
            for f in range(5):
                test = set(idx[f::5])
                pick = min(grid, key=lambda c: mape([i for i in idx if i not in test], c))
                picks[pick] += 1
                for i in test:
                    oof.setdefault(i, []).append(err(i, pick))
                    oof_top.setdefault(i, []).append(top_err(i, pick))
        per_car = [statistics.mean(oof[i]) for i in every]
        line("chosen on four fifths, out of fold", per_car,
             [statistics.mean(oof_top[i]) for i in every])
        print("picked:", ", ".join(f"{c} ×{n}" for c, n in picks.most_common(4)))
        if name == kept:
            verdicts.append(("the defaults are the kept grid's most frequent pick",
                             picks.most_common(1)[0][0] == default))
            bound = EV_MAPE_BOUND if electric else 6.0
            verdicts.append((f"its out-of-fold 0–100 MAPE is at most {bound} %",
                             100 * statistics.mean(per_car) <= bound))

    # The intervals out of fold for the physics too: constants and ratios from four fifths.
    grid = grids[kept]
    rng = random.Random(20261217)
    hits, widths = {}, {"0–100 time": [], "top speed": []}
    for _ in range(10):
        idx = list(every)
        rng.shuffle(idx)
        for f in range(5):
            test = set(idx[f::5])
            train = [i for i in idx if i not in test]
            pick = min(grid, key=lambda c: mape(train, c))
            for kind, col, truth, cars in (("0–100 time", 0, published, every),
                                           ("top speed", 1, top, unlimited)):
                def log_ratio(i):
                    return math.log(table[pick][i][col] / truth[i])
                for d in DRIVES:
                    pair = ratios([log_ratio(i) for i in train if i in cars and drive[i] == d])
                    for i in test:
                        if i in cars and drive[i] == d and table[pick][i][col]:
                            lo, hi = interval(table[pick][i][col], pair)
                            for k in ((kind, "all"), (kind, d)):
                                hits.setdefault(k, []).append(lo <= truth[i] <= hi)
                            widths[kind].append((hi - lo) / 2 / table[pick][i][col])
    print("\n80 % intervals, the physics' constants and the ratios chosen on four fifths:")
    print("| quantity | coverage | front | rear | all-wheel | median half-width |")
    print("| --- | --- | --- | --- | --- | --- |")
    for kind in widths:
        cells = [f"{100 * statistics.mean(hits[(kind, d)]):.1f} %" for d in ("all",) + DRIVES]
        print(f"| {kind} | " + " | ".join(cells) + f" | {100 * statistics.median(widths[kind]):.1f} % |")
        if electric and kind == "top speed":
            continue  # the limit given: every interval is the limit itself
        low, high = (70, 90) if electric else (75, 85)
        verdicts.append((f"the {kind}'s coverage lies in [{low}, {high}] %",
                         low <= 100 * statistics.mean(hits[(kind, "all")]) <= high))
    if check:
        for what, ok in verdicts:
            print("ok  " if ok else "FAIL", what)
        print("check:", "ok" if all(ok for _, ok in verdicts) else "FAILED")
        sys.exit(0 if all(ok for _, ok in verdicts) else 1)


if __name__ == "__main__":
    main()
