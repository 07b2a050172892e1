"""Ordinary clients that send their whole body before they read a byte of the answer
(Python's urllib, and requests): a 100 000-item NDJSON batch and a 150 000-row fleet table,
every answer read and counted. Before the batch's answer was spooled, such a client was
reset after the idle timeout: the answer filled the socket while it was still sending.

    python tests/contract/clients.py BASE_URL   (needs requests; tests/run.sh runs it)
"""

import csv
import io
import json
import pathlib
import sys
import time
import urllib.request

import requests
from tables import fleet_table

BASE = sys.argv[1].rstrip("/")
ROOT = pathlib.Path(__file__).resolve().parents[2]
ITEMS = 100_000
ROWS = 150_000


def batch_body(seed):
    # Distinct masses, so that no answer comes from the cache.
    lines = (
        '{"id":"%d","url":"/v1/equilibrium","body":{"vehicle":{"id":"geo-metro-1996","mass_kg":%.6f}}}\n'
        % (i, 900 + 600 * i / ITEMS + seed * 1e-4)
        for i in range(ITEMS)
    )
    return "".join(lines).encode()


def fleet_body():
    return fleet_table(ROWS)


def check_batch(text, who):
    lines = text.splitlines()
    assert len(lines) == ITEMS, f"{who}: {len(lines)} lines of {ITEMS}"
    for n, line in enumerate(lines):
        item = json.loads(line)
        assert item["id"] == str(n) and item["status"] == 200, f"{who}: line {n}: {line[:200]}"
        assert item["body"]["equilibrium_speed_kmh"] > 100, line[:200]


def check_fleet(text, who):
    rows = list(csv.DictReader(io.StringIO(text)))
    assert len(rows) == ROWS, f"{who}: {len(rows)} rows of {ROWS}"
    assert [r["id"] for r in rows[:3]] == ["0", "1", "2"], rows[:3]
    assert all(float(r["t0_100_s"]) > 0 for r in rows), who


def via_urllib(path, body, ctype):
    req = urllib.request.Request(BASE + path, data=body, method="POST", headers={"Content-Type": ctype})
    with urllib.request.urlopen(req, timeout=600) as res:
        assert res.status == 200, res.status
        return res.read().decode()


def via_requests(path, body, ctype):
    res = requests.post(BASE + path, data=body, headers={"Content-Type": ctype}, timeout=600)
    assert res.status_code == 200, (res.status_code, res.text[:300])
    return res.text


batch = batch_body(0)
table = fleet_body()
for who, send in (("urllib", via_urllib), ("requests", via_requests)):
    t = time.monotonic()
    check_batch(send("/v1/batch", batch, "application/x-ndjson"), who)
    print(f"{who}: {ITEMS} batch items ({len(batch) / 1e6:.1f} MB sent first), every answer read in {time.monotonic() - t:.1f} s")
    t = time.monotonic()
    check_fleet(send("/v1/fleet/predictions", table, "text/csv"), who)
    print(f"{who}: {ROWS} fleet rows ({len(table) / 1e6:.1f} MB sent first), every answer read in {time.monotonic() - t:.1f} s")
print("ordinary clients: 4 passed, 0 failed")
