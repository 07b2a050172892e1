"""Three replicas behind nginx (deploy/nginx/nginx.conf, its ports rewritten): failover, a
shared cache, a rolling restart, under load. Holds:

- a mixed load (GET trajectories of a few vehicles, POST equilibria of many masses) from 16
  clients sees no error while one replica is killed (SIGKILL) and another stopped (SIGTERM)
  and started again, and the first started again: every answer 200 and complete;
- repeated GETs are served from nginx's cache (X-Cache-Status HIT) for nearly all;
- every replica answers the same request with the same bytes and the same ETag.

    python tests/deploy/replicas.py BINARY FIRST_PORT   (nginx on FIRST_PORT, replicas after)
"""

import hashlib
import json
import pathlib
import shutil
import signal
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request

import front

BIN, FRONT = sys.argv[1], int(sys.argv[2])
PORTS = [FRONT + 1, FRONT + 2, FRONT + 3]
ROOT = pathlib.Path(__file__).resolve().parents[2]
CLIENTS, SECONDS = 16, 24
GETS = [f"/v1/vehicles/{v}/trajectory?grade_percent={g}" for v in
        ("geo-metro-1996", "honda-accord-1998", "ford-taurus-1998") for g in (0, 2, 4, 6)]

work = front.workdir("accel-nginx-", FRONT, PORTS)
replicas = {}


def start(port):
    front.start_replica(BIN, port, work, replicas)


for p in PORTS:
    start(p)
nginx = front.start_nginx(work, FRONT)
BASE = f"http://127.0.0.1:{FRONT}"

counts = {"requests": 0, "errors": [], "gets": 0, "hits": 0, "statuses": {}}
lock = threading.Lock()
stop = threading.Event()


def client(k):
    n = 0
    while not stop.is_set():
        n += 1
        try:
            if n % 2:
                url = BASE + GETS[(k + n) % len(GETS)]
                with urllib.request.urlopen(url, timeout=30) as r:
                    body = json.loads(r.read())
                    assert body["t_s"], "an empty run"
                    status = r.headers.get("X-Cache-Status", "")
                with lock:
                    counts["gets"] += 1
                    counts["hits"] += status == "HIT"
                    counts["statuses"][status] = counts["statuses"].get(status, 0) + 1
            else:
                mass = 900 + (k * 100_000 + n) * 0.001
                data = json.dumps({"vehicle": {"id": "dodge-intrepid-1995", "mass_kg": mass}}).encode()
                req = urllib.request.Request(BASE + "/v1/equilibrium", data=data,
                                             headers={"Content-Type": "application/json"})
                with urllib.request.urlopen(req, timeout=30) as r:
                    assert json.loads(r.read())["equilibrium_speed_kmh"] > 100
            with lock:
                counts["requests"] += 1
        except Exception as e:
            with lock:
                counts["requests"] += 1
                counts["errors"].append(f"{type(e).__name__}: {e}")


threads = [threading.Thread(target=client, args=(k,)) for k in range(CLIENTS)]
for t in threads:
    t.start()
events = []
try:
    time.sleep(4)
    replicas[PORTS[0]].send_signal(signal.SIGKILL)
    replicas[PORTS[0]].wait()
    events.append(f"{PORTS[0]} killed (SIGKILL)")
    time.sleep(4)
    replicas[PORTS[1]].send_signal(signal.SIGTERM)
    code = replicas[PORTS[1]].wait(timeout=30)
    events.append(f"{PORTS[1]} stopped (SIGTERM, exit {code})")
    start(PORTS[1])
    events.append(f"{PORTS[1]} started again")
    time.sleep(4)
    start(PORTS[0])
    events.append(f"{PORTS[0]} started again")
    time.sleep(max(0, SECONDS - 14))
finally:
    stop.set()
    for t in threads:
        t.join()

# The same request, straight to each replica: the same bytes and ETag.
same = []
for path in GETS[:4] + ["/v1/vehicles", "/v1/vehicles/geo-metro-1996"]:
    seen = set()
    for p in PORTS:
        with urllib.request.urlopen(f"http://127.0.0.1:{p}{path}", timeout=30) as r:
            seen.add((hashlib.sha256(r.read()).hexdigest(), r.headers.get("ETag")))
    same.append(len(seen) == 1)
for path in ["/v1/equilibrium", "/v1/trajectories?view=summary"]:
    seen = set()
    for p in PORTS:
        req = urllib.request.Request(f"http://127.0.0.1:{p}{path}", data=b'{"vehicle":{"id":"geo-metro-1996"}}',
                                     headers={"Content-Type": "application/json"})
        with urllib.request.urlopen(req, timeout=30) as r:
            seen.add((hashlib.sha256(r.read()).hexdigest(), r.headers.get("ETag")))
    same.append(len(seen) == 1)

# The curl suite's load mode through nginx, as docs/operations.md shows it: every answer checked.
load = subprocess.run(["bash", str(ROOT / "tests/curl/suite.sh"), BASE, "load", "2000", "16"],
                      capture_output=True, text=True, timeout=300)
print(*(f"replicas: load through nginx: {line}" for line in load.stdout.splitlines()
        if line.startswith(("throughput", "errors"))), sep="\n")

nginx.terminate()
nginx.wait(timeout=10)
for p in replicas.values():
    p.terminate()
    p.wait(timeout=30)
errors_log = (work / "logs/error.log").read_text().splitlines()

repeated = counts["gets"] - len(GETS)
hit_share = counts["hits"] / repeated if repeated > 0 else 0
print("replicas:", "; ".join(events))
print(f"replicas: {counts['requests']} requests from {CLIENTS} clients, errors {len(counts['errors'])}; "
      f"GETs {counts['gets']}, cache {counts['statuses']}, HIT {100 * hit_share:.1f} % of the repeated ones")
print(f"replicas: same bytes and ETag on every replica for {sum(same)} of {len(same)} requests")
failed = counts["errors"][:5]
if hit_share < 0.95:
    failed.append(f"only {100 * hit_share:.1f} % of repeated GETs were cache hits")
if not all(same):
    failed.append("replicas answered the same request differently")
if load.returncode != 0:
    failed.append("the curl load mode through nginx: " + (load.stdout + load.stderr)[-600:])
if counts["requests"] < 500:
    failed.append(f"only {counts['requests']} requests made")
for f in failed:
    print("FAILED:", f)
if failed:
    print("nginx's error log ends:", *errors_log[-5:], sep="\n  ")
else:
    shutil.rmtree(work, ignore_errors=True)
print(f"replicas: {0 if failed else 1} passed, {1 if failed else 0} failed")
sys.exit(1 if failed else 0)
