"""A large fleet table for the load tests: the development table's rows (their inputs only,
no targets), repeated under fresh ids."""

import csv
import io
import pathlib

DEV = pathlib.Path(__file__).resolve().parents[2] / "vehicles/fleet-dev.csv"
TARGETS = ("t0_100_s", "vmax_kmh", "v_at_pmax_rpm_top_gear_kmh")


def fleet_table(rows_wanted):
    """`rows_wanted` rows as CSV bytes, ids 0, 1, 2, …"""
    with open(DEV, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = [c for c in rows[0] if c not in TARGETS]
    out = io.StringIO()
    w = csv.DictWriter(out, fieldnames=cols, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for i in range(rows_wanted):
        r = dict(rows[i % len(rows)])
        r["db_id"] = str(i)
        w.writerow(r)
    return out.getvalue().encode()
