"""The memory budget under the load that once took the service to 217 MiB and climbing: six
fleet tables of 190 000 rows (about 28 MB each) posted at once with four 100 000-item NDJSON
batches and 32 clients asking for trajectories, every client sending its whole body before it
reads (urllib). A release binary of its own, on its own port; its peak resident memory is the
kernel's (VmHWM). Holds:

- peak resident memory under 200 MiB;
- nothing reset or lost: every answer complete, or a 503 problem+json with Retry-After (the
  client then retries, as it was told), and every table and batch answered in the end;
- every streamed answer logged with its whole duration and its bytes;
- the service healthy afterwards.

    python tests/contract/memory.py BINARY PORT   (tests/run.sh runs it)
"""

import csv
import io
import json
import os
import pathlib
import re
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request

from tables import fleet_table

BIN, PORT = sys.argv[1], int(sys.argv[2])
BASE = f"http://127.0.0.1:{PORT}"
ROOT = pathlib.Path(__file__).resolve().parents[2]
LIMIT_MIB = 200
TABLES, ROWS = 6, 190_000
BATCHES, ITEMS = 4, 100_000
TRAJECTORY_CLIENTS, TRAJECTORIES_EACH = 32, 40


def table():
    return fleet_table(ROWS)


def batch(seed):
    return "".join(
        '{"id":"%d","url":"/v1/equilibrium","body":{"vehicle":{"id":"honda-accord-1998","mass_kg":%.6f}}}\n'
        % (i, 1000 + 800 * i / ITEMS + seed * 1e-3)
        for i in range(ITEMS)
    ).encode()


results = {"ok": 0, "busy": 0, "bad": []}
lock = threading.Lock()


def post(path, body, ctype, check):
    """POST until answered: a 503 must be problem+json with Retry-After, then it is retried."""
    deadline = time.monotonic() + 300
    while True:
        req = urllib.request.Request(BASE + path, data=body, method="POST", headers={"Content-Type": ctype})
        try:
            with urllib.request.urlopen(req, timeout=300) as res:
                check(res.read())
                with lock:
                    results["ok"] += 1
                return
        except urllib.error.HTTPError as e:
            text = e.read()
            ok = (
                e.code == 503
                and e.headers.get("Content-Type") == "application/problem+json"
                and e.headers.get("Retry-After")
                and json.loads(text)["status"] == 503
            )
            with lock:
                if not ok:
                    results["bad"].append(f"{path}: {e.code} {text[:200]!r}")
                    return
                results["busy"] += 1
            if time.monotonic() > deadline:
                with lock:
                    results["bad"].append(f"{path}: still refused after 300 s")
                return
            time.sleep(float(e.headers["Retry-After"]))
        except Exception as e:  # a reset, a timeout, a short answer
            with lock:
                results["bad"].append(f"{path}: {type(e).__name__}: {e}")
            return


def rows_of(n):
    def check(body):
        got = body.count(b"\n") - 1
        assert got == n, f"{got} rows of {n}"
    return check


def lines_of(n):
    def check(body):
        lines = body.splitlines()
        assert len(lines) == n, f"{len(lines)} lines of {n}"
        assert all(b'"status":200' in l for l in lines), "an item failed"
    return check


def trajectories(k):
    for j in range(TRAJECTORIES_EACH):
        mass = 1100 + k * 10 + j * 0.25
        url = f"{BASE}/v1/vehicles/ford-taurus-1998/trajectory?mass_kg={mass}"
        try:
            with urllib.request.urlopen(url, timeout=120) as res:
                json.loads(res.read())["t_s"]
            with lock:
                results["ok"] += 1
        except urllib.error.HTTPError as e:
            with lock:
                if e.code == 503 and e.headers.get("Retry-After"):
                    results["busy"] += 1
                else:
                    results["bad"].append(f"trajectory: {e.code}")
        except Exception as e:
            with lock:
                results["bad"].append(f"trajectory: {type(e).__name__}: {e}")


def peak_mib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    raise RuntimeError("no VmHWM")


log = open(ROOT / "target/memory-server.log", "w")
env = dict(os.environ, ACCEL_BIND=f"127.0.0.1:{PORT}", RUST_LOG="info")
server = subprocess.Popen([BIN], env=env, stdout=log, stderr=subprocess.STDOUT)
try:
    for _ in range(100):
        try:
            urllib.request.urlopen(BASE + "/readyz", timeout=1)
            break
        except Exception:
            time.sleep(0.1)
    csv_body = table()
    bodies = [batch(s) for s in range(BATCHES)]
    print(f"load: {TABLES} tables of {ROWS} rows ({len(csv_body) / 1e6:.1f} MB each), {BATCHES} batches of "
          f"{ITEMS} items ({len(bodies[0]) / 1e6:.1f} MB each), {TRAJECTORY_CLIENTS} trajectory clients")
    threads = [threading.Thread(target=post, args=("/v1/fleet/predictions", csv_body, "text/csv", rows_of(ROWS)))
               for _ in range(TABLES)]
    threads += [threading.Thread(target=post, args=("/v1/batch", b, "application/x-ndjson", lines_of(ITEMS)))
                for b in bodies]
    threads += [threading.Thread(target=trajectories, args=(k,)) for k in range(TRAJECTORY_CLIENTS)]
    t0 = time.monotonic()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    took = time.monotonic() - t0
    peak = peak_mib(server.pid)
    health = json.loads(urllib.request.urlopen(BASE + "/healthz", timeout=5).read())
    metrics = urllib.request.urlopen(BASE + "/metrics", timeout=5).read().decode()
    refusals = sum(float(m) for m in re.findall(r"^memory_budget_refusals_total (\S+)$", metrics, re.M))
finally:
    server.terminate()
    server.wait(timeout=30)
    log.close()
text = (ROOT / "target/memory-server.log").read_text()
streamed = re.findall(r"streamed answer ended.*route=(\S+) status=200 latency_us=(\d+) bytes=(\d+)", text)
print(f"load: {took:.1f} s, answers {results['ok']}, 503 then retried {results['busy']} "
      f"(memory budget refusals counted: {refusals:.0f}), failures {len(results['bad'])}")
print(f"load: peak resident memory {peak:.1f} MiB (limit {LIMIT_MIB} MiB)")
failed = list(results["bad"][:10])
if peak >= LIMIT_MIB:
    failed.append(f"peak resident memory {peak:.1f} MiB")
if health.get("status") != "ok":
    failed.append(f"unhealthy afterwards: {health}")
long_ones = [s for s in streamed if s[0] in ("/v1/batch", "/v1/fleet/predictions") and int(s[2]) > 1_000_000]
if len(long_ones) < TABLES + BATCHES:
    failed.append(f"{len(long_ones)} streamed answers logged with their bytes, not {TABLES + BATCHES}")
elif min(int(s[1]) for s in long_ones) < 100_000:
    failed.append("a streamed answer logged shorter than 0.1 s: its line was written before it ended")
for f in failed:
    print("FAILED:", f)
print(f"memory budget: {1 if not failed else 0} passed, {1 if failed else 0} failed")
sys.exit(1 if failed else 0)
