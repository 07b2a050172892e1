#!/usr/bin/env python3
"""Posts a fleet table to the service and prints the error of its predictions by drive type.

    python3 tests/fleet/mape.py [BASE_URL] [CSV] [--physics extended|paper] [--check]

BASE_URL defaults to http://127.0.0.1:8080, CSV to vehicles/fleet-dev.csv (the
development half, EUPL: see LICENSE-EUPL-1.1-co2mpas_driver.txt beside it). The table's
`t0_100_s` and `vmax_kmh` are the published figures; cars listed at exactly 250 km/h (the
electronic limiter) are left out of the top-speed figure. Also prints a two-fold split
(odd and even rows) so that a figure can be read against its spread. With --check, exits 1
if the paper mapping does not reproduce the baseline of the data's README (16.7 / 8.7 /
63.2 / 9.4 / 6.3 %) or the extended physics does worse than it did when its constants were
chosen (docs/model.md §11.4). An electric table (vehicles/ev-dev.csv) is posted with
`top_speed_limit_kmh` at the published top speed, as the electric goal is judged; with
--check the extended physics must do no worse than when its constants were chosen
(docs/electric.md).
"""
import csv
import io
import os
import sys
import urllib.request

import posted

HERE = os.path.dirname(os.path.abspath(__file__))


def post(base, path, physics):
    body = posted.body(path)
    req = urllib.request.Request(
        f"{base}/v1/fleet/predictions?physics={physics}",
        data=body,
        headers={"Content-Type": "text/csv"},
        method="POST",
    )
    with urllib.request.urlopen(req, timeout=600) as r:
        return list(csv.DictReader(io.StringIO(r.read().decode())))


def table(truth, pred, rows):
    """MAPE (%) of 0-100 overall, front, rear, all-wheel; of the top speed; and the count."""
    by = {"front": [], "rear": [], "front+rear": []}
    top = []
    for i in rows:
        t, p = truth[i], pred[i]
        assert t[next(iter(t))] == p["id"], "answer rows out of order"
        published = float(t["t0_100_s"])
        if p["t0_100_s"]:
            by[t["wheel_drive"]].append(abs(float(p["t0_100_s"]) - published) / published)
        elif float(t["vmax_kmh"]) > 100:
            # No time: only a car whose top speed is 100 km/h or under may have none.
            by[t["wheel_drive"]].append(float("inf"))
        vt = float(t["vmax_kmh"])
        if vt != 250:
            top.append(abs(float(p["vmax_kmh"]) - vt) / vt)
    mean = lambda v: 100 * sum(v) / len(v) if v else float("nan")
    every = by["front"] + by["rear"] + by["front+rear"]
    return [mean(every), mean(by["front"]), mean(by["rear"]), mean(by["front+rear"]), mean(top)], [
        len(every), len(by["front"]), len(by["rear"]), len(by["front+rear"]), len(top)]


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    flags = [a for a in sys.argv[1:] if a.startswith("--")]
    base = args[0] if args else "http://127.0.0.1:8080"
    path = args[1] if len(args) > 1 else os.path.join(HERE, "..", "..", "vehicles", "fleet-dev.csv")
    physics = ["extended", "paper"]
    for f in flags:
        if f.startswith("--physics="):
            physics = [f.split("=", 1)[1]]
    with open(path, newline="") as f:
        truth = list(csv.DictReader(f))
    print(f"{path}: {len(truth)} cars")
    print(f"| physics | rows | 0-100 MAPE all | front | rear | all-wheel | top speed MAPE |")
    print(f"| --- | --- | --- | --- | --- | --- | --- |")
    results = {}
    for ph in physics:
        pred = post(base, path, ph)
        assert len(pred) == len(truth), f"{len(pred)} answers for {len(truth)} rows"
        for name, rows in (
            ("all", range(len(truth))),
            ("odd rows", range(0, len(truth), 2)),
            ("even rows", range(1, len(truth), 2)),
        ):
            m, n = table(truth, pred, rows)
            results[(ph, name)] = m
            cells = " | ".join(f"{v:.1f} % ({k})" for v, k in zip(m, n))
            print(f"| {ph} | {name} | {cells} |")
    if "--check" in flags:
        ok = True
        # The data's baseline of combustion cars; for electric cars the paper's mapping is a
        # baseline, not a target.
        if ("paper", "all") in results and not posted.electric(path):
            want = [16.7, 8.7, 63.2, 9.4, 6.3]
            got = results[("paper", "all")]
            ok &= all(abs(a - b) < 0.05 for a, b in zip(got, want))
        if ("extended", "all") in results:
            # The figures of docs/model.md §11.4 (docs/electric.md), to the rounding there.
            bound = [8.3, 7.95, 5.65, 9.9, 0.05] if posted.electric(path) else [5.75, 5.5, 8.1, 4.85, 3.65]
            ok &= all(a <= b for a, b in zip(results[("extended", "all")], bound))
        print("check:", "ok" if ok else "FAILED")
        sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
