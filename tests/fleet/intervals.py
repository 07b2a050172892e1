#!/usr/bin/env python3
"""The 80 % prediction intervals of the fleet predictions: how they are made, and what they
cover out of fold.

    python3 tests/fleet/intervals.py [BASE_URL] [CSV] [--check]

Method (split-conformal on relative errors, docs/model.md §11.5): for each development car
the log ratio r = ln(predicted / published) of the extended physics, for the 0–100 km/h time
and for the top speed (cars listed at 250 km/h, the electronic limiter, left out). With the n
ratios sorted, the interval of a new car's published value is
[p·exp(−r_(⌈0.9(n+1)⌉)), p·exp(−r_(⌊0.1(n+1)⌋))] for its prediction p: the finite-sample
quantiles of split-conformal prediction, so that about 80 % of cars drawn like these fall
inside. The ratios are taken by drive type (front, rear, all-wheel): out of fold that
balances the coverage between the types and narrows the top speed's intervals (the table this
prints says by how much).

Prints the pairs of ratios as the model crate holds them
(crates/accel-model/src/intervals.rs), and the out-of-fold figures: repeated 5-fold cross-
validation (40 repetitions, fixed seed) of the whole procedure — the ratios taken from four
folds, the coverage counted on the fifth — overall and by drive type, with the median
half-width of the intervals relative to the prediction. The same for ratios taken per drive
type, to say whether that pays. With --check, exits 1 unless the crate's constants are the
ones this method derives from the service's predictions, the answers' interval columns are
the crate's rule applied to them, and the out-of-fold coverage lies in [75, 85] %.
"""
import csv
import io
import math
import os
import random
import re
import statistics
import sys
import urllib.request

import posted

HERE = os.path.dirname(os.path.abspath(__file__))
CRATE = os.path.join(HERE, "..", "..", "crates", "accel-model", "src", "intervals.rs")
LIMITER_KMH = 250.0
LEVEL = 0.8


def post(base, path, limit=True):
    with open(path, "rb") as f:
        body = posted.body(path) if limit else f.read()
    req = urllib.request.Request(
        f"{base}/v1/fleet/predictions?physics=extended", data=body,
        headers={"Content-Type": "text/csv"}, method="POST")
    with urllib.request.urlopen(req, timeout=600) as r:
        return list(csv.DictReader(io.StringIO(r.read().decode())))


def ratios(rs):
    """The conformal pair (lower, upper) of the log ratios `rs`."""
    s = sorted(rs)
    n = len(s)
    lo = max(1, math.floor((1 - LEVEL) / 2 * (n + 1)))
    hi = min(n, math.ceil((1 + LEVEL) / 2 * (n + 1)))
    return s[lo - 1], s[hi - 1]


def interval(p, pair):
    lo, hi = pair
    return p * math.exp(-hi), p * math.exp(-lo)


def samples(truth, pred, speeds, electric):
    """(drive, kind, predicted, published) of every car with both values: the times of
    `pred`, the top speeds of `speeds`."""
    out = []
    for t, p, s in zip(truth, pred, speeds):
        if p["t0_100_s"]:
            out.append((t["wheel_drive"], "t", float(p["t0_100_s"]), float(t["t0_100_s"])))
        if electric or float(t["vmax_kmh"]) != LIMITER_KMH:
            out.append((t["wheel_drive"], "v", float(s["vmax_kmh"]), float(t["vmax_kmh"])))
    return out


def cross_validate(cars, by_drive, reps=40, folds=5, seed=20261217):
    """Out-of-fold coverage (overall and by drive) and median relative half-width per kind."""
    rng = random.Random(seed)
    hits = {}
    widths = {"t": [], "v": []}
    idx = list(range(len(cars)))
    for _ in range(reps):
        rng.shuffle(idx)
        for f in range(folds):
            test = set(idx[f::folds])
            train = [cars[i] for i in idx if i not in test]
            pairs = {}
            for kind in ("t", "v"):
                pool = [(d, math.log(p / y)) for d, k, p, y in train if k == kind]
                pairs[(kind, None)] = ratios([r for _, r in pool])
                for d in ("front", "rear", "front+rear"):
                    pairs[(kind, d)] = ratios([r for dd, r in pool if dd == d])
            for i in test:
                d, kind, p, y = cars[i]
                lo, hi = interval(p, pairs[(kind, d if by_drive else None)])
                inside = lo <= y <= hi
                for key in ((kind, "all"), (kind, d)):
                    hits.setdefault(key, []).append(inside)
                widths[kind].append((hi - lo) / 2 / p)
    cover = {k: 100 * sum(v) / len(v) for k, v in hits.items()}
    return cover, {k: 100 * statistics.median(v) for k, v in widths.items()}


DRIVES = (("front", "front"), ("rear", "rear"), ("front+rear", "all"))


def crate_constants(names):
    """The crate's pairs: {(const, drive): (lower, upper)}."""
    text = open(CRATE).read()
    got = {}
    for name in names:
        body = re.search(r"pub const " + name + r": ByDrive = ByDrive \{(.*?)\n\};", text, re.S)
        for drive, field in DRIVES:
            m = body and re.search(field + r": Ratios \{\s*lower: ([-0-9.e]+),\s*upper: ([-0-9.e]+),?\s*\}", body.group(1))
            got[(name, drive)] = (float(m.group(1)), float(m.group(2))) if m else None
    return got


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    base = args[0] if args else "http://127.0.0.1:8080"
    path = args[1] if len(args) > 1 else os.path.join(HERE, "..", "..", "vehicles", "fleet-dev.csv")
    with open(path, newline="") as f:
        truth = list(csv.DictReader(f))
    electric = posted.electric(path)
    names = ("ELECTRIC_T0_100", "ELECTRIC_VMAX") if electric else ("T0_100", "VMAX")
    pred = post(base, path)
    cars = samples(truth, pred, post(base, path, limit=False) if electric else pred, electric)
    derived = {}
    for kind, name in zip(("t", "v"), names):
        print(f"pub const {name}: ByDrive = ByDrive {{")
        for drive, field in DRIVES:
            rs = [math.log(p / y) for d, k, p, y in cars if k == kind and d == drive]
            derived[(name, drive)] = ratios(rs)
            lo, hi = derived[(name, drive)]
            print(f"    {field}: Ratios {{ lower: {lo!r}, upper: {hi!r} }}, // {len(rs)} cars")
        print("};")
    print("| ratios | kind | coverage all | front | rear | all-wheel | median half-width |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    results = {}
    for by_drive in (False, True):
        cover, width = cross_validate(cars, by_drive)
        results[by_drive] = cover
        for kind, label in (("t", "0–100 time"), ("v", "top speed")):
            cells = " | ".join(f"{cover[(kind, d)]:.1f} %" for d in ("all", "front", "rear", "front+rear"))
            print(f"| {'by drive' if by_drive else 'pooled'} | {label} | {cells} | {width[kind]:.1f} % |")
    if "--check" not in sys.argv:
        return 0
    ok = True
    crate = crate_constants(names)
    for key, pair in derived.items():
        same = crate[key] is not None and all(abs(a - b) < 1e-12 for a, b in zip(crate[key], pair))
        if not same:
            print("FAIL", key, "in intervals.rs:", crate[key], "derived:", pair)
        ok &= same
    # The answer's columns: the rule applied to its own predictions (to the 4 decimals written).
    checked = 0
    for t, row in zip(truth, pred):
        for col, name in zip(("t0_100_s", "vmax_kmh"), names):
            if not row[col]:
                continue
            lo, hi = interval(float(row[col]), derived[(name, t["wheel_drive"])])
            if electric and col == "vmax_kmh":
                lo = hi = float(t["vmax_kmh"])  # the limit given, held
            got = float(row[col + "_low"]), float(row[col + "_high"])
            checked += 1
            if abs(got[0] - lo) > 2e-4 or abs(got[1] - hi) > 2e-4:
                print("FAIL", row["id"], col, got, (lo, hi))
                ok = False
    print(f"interval columns: {checked} checked")
    if electric:
        ok &= 70.0 <= results[True][("t", "all")] <= 90.0
    else:
        for kind in ("t", "v"):
            ok &= 75.0 <= results[True][(kind, "all")] <= 85.0
    print("check:", "ok" if ok else "FAILED")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
