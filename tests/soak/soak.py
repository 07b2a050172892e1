"""Soak test with faults: a mixed load of every endpoint against the real binary for a given
time, with a SIGTERM and a restart in the middle (loopback only).

The load: cached and uncached trajectories (GET and POST, JSON and CSV), equilibrium,
polynomial, comparisons, SUMO vTypes, vehicles, operations; invalid input (422), malformed
JSON (400), unknown routes (404); and faults: clients that send half a head and stall, bodies
over the limit (413), clients that disconnect mid-response, clients that trickle a body.

It reports requests by outcome, the 5xx (0 allowed but 503 shedding, each with its problem
type), the server's resident memory after warm-up, before the SIGTERM and at the end of each
process (no growth after warm-up), and checks that every request sent before the SIGTERM
that the server started answering got a whole answer.

    python3 tests/soak/soak.py BINARY SECONDS [PORT]
"""

import collections
import http.client
import json
import os
import random
import signal
import socket
import subprocess
import sys
import threading
import time
import urllib.request

BIN, SECONDS = sys.argv[1], float(sys.argv[2])
PORT = int(sys.argv[3]) if len(sys.argv) > 3 else 8181
HOST = "127.0.0.1"
BASE = f"http://{HOST}:{PORT}"
WORKERS = 6  # requests of every kind, one at a time each
FAULTS = 3  # slow heads, trickled bodies, disconnects mid-response

lock = threading.Lock()
outcomes = collections.Counter()
server_errors = collections.Counter()
truncated = []  # requests the server started answering but did not finish
refused = []  # (time) requests that got no byte at all
stop = threading.Event()
sigterm_at = [None]
ready_again_at = [None]


def start_server():
    env = dict(os.environ, ACCEL_BIND=f"{HOST}:{PORT}", RUST_LOG="warn")
    p = subprocess.Popen([BIN], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.time() + 20
    while time.time() < deadline:
        try:
            with urllib.request.urlopen(BASE + "/readyz", timeout=1) as r:
                if r.status == 200:
                    return p
        except OSError:
            time.sleep(0.05)
    raise SystemExit("the server did not start")


def rss_mb(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def record(kind, status=None, detail=None):
    with lock:
        outcomes[f"{kind} {status}" if status is not None else kind] += 1
        if status is not None and status >= 500:
            server_errors[(status, detail)] += 1


def request(kind, method, path, body=None, headers=None, expect=(200,)):
    """One request on its own connection; checks that a started answer is whole."""
    sent_at = time.time()
    conn = http.client.HTTPConnection(HOST, PORT, timeout=30)
    h = {"connection": "close", **(headers or {})}
    data = None
    if body is not None:
        data = body if isinstance(body, bytes) else json.dumps(body).encode()
        h.setdefault("content-type", "application/json")
    try:
        conn.request(method, path, body=data, headers=h)
        res = conn.getresponse()
    except (ConnectionError, http.client.RemoteDisconnected, socket.timeout, OSError) as e:
        with lock:
            refused.append((sent_at, kind, repr(e)))
        record(f"{kind} no-answer")
        conn.close()
        return
    try:
        payload = res.read()
        length = res.getheader("content-length")
        if length is not None and int(length) != len(payload):
            raise http.client.IncompleteRead(payload)
    except (http.client.IncompleteRead, ConnectionError, OSError) as e:
        with lock:
            truncated.append((sent_at, kind, res.status, repr(e)[:100]))
        record(f"{kind} truncated")
        conn.close()
        return
    detail = None
    if res.status >= 500:
        try:
            detail = json.loads(payload).get("type")
        except ValueError:
            detail = payload[:80]
    record(kind, res.status, detail)
    if res.status not in expect and res.status != 503:
        with lock:
            outcomes[f"{kind} UNEXPECTED {res.status}"] += 1
    conn.close()


def slow_header():
    try:
        s = socket.create_connection((HOST, PORT), timeout=10)
        s.sendall(b"GET /healthz HTTP/1.1\r\nHost: x\r\n")
        s.settimeout(10)
        got = s.recv(100)  # the server drops it at the header timeout
        record("slow-header dropped" if got in (b"",) or got.startswith(b"HTTP/1.1 408") else "slow-header answered?")
        s.close()
    except OSError:
        record("slow-header dropped")


def disconnect_mid_response():
    try:
        s = socket.create_connection((HOST, PORT), timeout=10)
        s.sendall(f"GET /v1/vehicles/honda-accord-1998/trajectory?dt_s=0.01&mass_kg={random.randint(1000, 2000)} HTTP/1.1\r\nHost: x\r\n\r\n".encode())
        s.recv(5000)
        s.close()
        record("disconnect mid-response")
    except OSError:
        record("disconnect mid-response no-answer")


def trickle():
    try:
        s = socket.create_connection((HOST, PORT), timeout=10)
        s.sendall(b"POST /v1/equilibrium HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 50\r\n\r\n{")
        s.settimeout(10)
        got = s.recv(200)
        record("trickled body 408" if got.startswith(b"HTTP/1.1 408") else "trickled body dropped")
        s.close()
    except OSError:
        record("trickled body dropped")


VEHICLES = ["dodge-intrepid-1995", "honda-accord-1998", "geo-metro-1996", "ford-taurus-1998"]


def one():
    r = random.random() * 0.85
    v = random.choice(VEHICLES)
    if r < 0.20:
        request("trajectory cached", "GET", f"/v1/vehicles/{v}/trajectory")
    elif r < 0.35:
        request("trajectory uncached", "POST", "/v1/trajectories",
                {"vehicle": {"id": v, "mass_kg": random.uniform(900, 2500)}})
    elif r < 0.40:
        request("trajectory csv", "GET", f"/v1/vehicles/{v}/trajectory?grade_percent={random.randint(0, 6)}", headers={"accept": "text/csv"})
    elif r < 0.52:
        request("equilibrium", "POST", "/v1/equilibrium",
                {"vehicle": {"id": v, "mass_kg": random.uniform(900, 2500)}, "road": {"grade": {"kind": "constant", "grade_percent": random.uniform(-3, 6)}}})
    elif r < 0.56:
        request("polynomial", "POST", "/v1/polynomial/calibration", {"vehicle": {"id": v}})
    elif r < 0.59:
        request("comparison", "POST", "/v1/comparisons", {"vehicle": {"id": v}, "simulation": {"until": {"time_s": random.randint(20, 60)}}})
    elif r < 0.63:
        request("sumo", "GET", f"/v1/vehicles/{v}/sumo-vtype?grades_percent=0,{random.randint(1, 6)}")
    elif r < 0.67:
        request("vehicles", "GET", random.choice(["/v1/vehicles", f"/v1/vehicles/{v}"]))
    elif r < 0.70:
        request("operations", "GET", random.choice(["/healthz", "/readyz", "/metrics", "/openapi.json", "/"]), expect=(200, 503))
    elif r < 0.78:
        request("invalid", "POST", "/v1/trajectories", {"vehicle": {"id": v, "mass_kg": -random.random()}}, expect=(422,))
    elif r < 0.81:
        request("malformed", "POST", "/v1/equilibrium", b'{"vehicle":', expect=(400,))
    elif r < 0.83:
        request("not found", "GET", "/v1/nothing", expect=(404,))
    else:
        request("oversized", "POST", "/v1/trajectories", b"{" + b" " * 3_000_000 + b"}", expect=(413,))


def fault():
    random.choice([disconnect_mid_response, disconnect_mid_response, slow_header, trickle])()


def worker(what):
    while not stop.is_set():
        what()


server = start_server()
t0 = time.time()
threads = [threading.Thread(target=worker, args=(one,), daemon=True) for _ in range(WORKERS)]
threads += [threading.Thread(target=worker, args=(fault,), daemon=True) for _ in range(FAULTS)]
for t in threads:
    t.start()
memory = []
warm = SECONDS * 0.15
time.sleep(warm)
memory.append(("process 1 after warm-up", rss_mb(server.pid)))
time.sleep(SECONDS * 0.5 - warm)
memory.append(("process 1 before SIGTERM", rss_mb(server.pid)))
sigterm_at[0] = time.time()
server.send_signal(signal.SIGTERM)
code = server.wait(timeout=60)
err = server.stderr.read().decode(errors="replace")
server = start_server()
ready_again_at[0] = time.time()
time.sleep(SECONDS * 0.15)
memory.append(("process 2 after warm-up", rss_mb(server.pid)))
time.sleep(max(0.0, t0 + SECONDS - time.time()))
memory.append(("process 2 at the end", rss_mb(server.pid)))
stop.set()
for t in threads:
    t.join(timeout=60)
server.send_signal(signal.SIGTERM)
code2 = server.wait(timeout=60)

total = sum(outcomes.values())
print(f"soak: {SECONDS:.0f} s, {total} requests ({total / SECONDS:.0f}/s), SIGTERM at {sigterm_at[0] - t0:.1f} s, "
      f"ready again {ready_again_at[0] - sigterm_at[0]:.2f} s later; exit codes {code}, {code2}")
for k, n in sorted(outcomes.items()):
    print(f"  {n:7d}  {k}")
print("memory (resident, MB): " + ", ".join(f"{k} {v:.1f}" for k, v in memory))
failures = []
unexplained = {k: n for k, n in server_errors.items() if k[0] != 503 or k[1] not in ("/problems/overloaded", "/problems/timeout")}
if unexplained:
    failures.append(f"unexplained 5xx: {unexplained}")
if server_errors:
    print(f"503 shedding: {dict(server_errors)}")
if any("UNEXPECTED" in k for k in outcomes):
    failures.append("unexpected statuses (see above)")
before = [t for t in truncated if t[0] < sigterm_at[0]]
if before:
    failures.append(f"{len(before)} requests sent before the SIGTERM got a partial answer: {before[:3]}")
if truncated:
    failures.append(f"{len(truncated)} partial answers: {truncated[:3]}")
outside = [r for r in refused if not (sigterm_at[0] - 0.5 <= r[0] <= ready_again_at[0] + 0.5)]
print(f"no answer at all: {len(refused)} ({len(refused) - len(outside)} while the server restarted)")
if outside:
    failures.append(f"{len(outside)} requests got no answer outside the restart: {outside[:3]}")
if code != 0 or code2 != 0:
    failures.append(f"exit codes {code}, {code2}: {err[-500:]}")
for (a, ma), (b, mb) in [(memory[0], memory[1]), (memory[2], memory[3])]:
    if mb > ma * 1.25 + 16:
        failures.append(f"memory grew after warm-up: {a} {ma:.1f} MB, {b} {mb:.1f} MB")
for f in failures:
    print("FAIL", f, file=sys.stderr)
print(f"soak: {'passed' if not failures else 'FAILED'}")
sys.exit(1 if failures else 0)
