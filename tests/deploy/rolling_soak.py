"""A soak across rolling restarts: mixed load through nginx (deploy/nginx/nginx.conf, its ports
rewritten, two replicas) while the replicas are restarted one after the other, again and again,
every answer checked.

    python tests/deploy/rolling_soak.py BINARY FIRST_PORT [SECONDS] [RATE]

nginx on FIRST_PORT, the replicas on the next two. The load: the curl suite's load mode
(tests/curl/load.sh: catalogue GETs, cached and uncached trajectories, equilibria, batches;
each answer's status, media type, size and content checked) in 30-second rounds at RATE
requests/s over 16 connections (default 300), for SECONDS in all (default 600: ten minutes).
Meanwhile every 15 s one replica gets SIGTERM (it must finish what it serves and exit 0) and is
started again, the two in turn. Prints a line a round, the restarts, the totals, and
`N passed, N failed`; exits 1 on any failed answer or unclean stop.
"""

import pathlib
import re
import shutil
import signal
import subprocess
import sys
import threading
import time
import urllib.request

import front

BIN, FRONT = sys.argv[1], int(sys.argv[2])
SECONDS = float(sys.argv[3]) if len(sys.argv) > 3 else 600.0
RATE = int(sys.argv[4]) if len(sys.argv) > 4 else 300
PORTS = [FRONT + 1, FRONT + 2]
ROOT = pathlib.Path(__file__).resolve().parents[2]
ROUND_S, EVERY_S = 30, 15

work = front.workdir("accel-rolling-", FRONT, PORTS)
replicas = {}


def start(port):
    front.start_replica(BIN, port, work, replicas)


for p in PORTS:
    start(p)
nginx = front.start_nginx(work, FRONT)
BASE = f"http://127.0.0.1:{FRONT}"

stop = threading.Event()
restarts = []  # (port, exit code, seconds stopped)


def restarter():
    k = 0
    while not stop.wait(EVERY_S):
        port = PORTS[k % 2]
        k += 1
        began = time.monotonic()
        replicas[port].send_signal(signal.SIGTERM)
        code = replicas[port].wait(timeout=60)
        start(port)
        restarts.append((port, code, time.monotonic() - began))


rounds = []
mover = threading.Thread(target=restarter)
began = time.monotonic()
mover.start()
try:
    while time.monotonic() - began < SECONDS:
        left = SECONDS - (time.monotonic() - began)
        seconds = max(5, min(ROUND_S, int(left)))
        run = subprocess.run(
            ["bash", str(ROOT / "tests/curl/suite.sh"), BASE, "load", str(RATE * seconds), "16",
             "--rate", str(RATE), "--duration", str(seconds)],
            capture_output=True, text=True, timeout=seconds + 300,
        )
        closing = [l for l in run.stdout.splitlines() if re.match(r"^\S*:? ?\d+ passed, \d+ failed", l.strip())]
        numbers = re.search(r"(\d+) passed, (\d+) failed", closing[-1] if closing else "")
        ok, bad = (int(numbers[1]), int(numbers[2])) if numbers else (0, 1)
        rounds.append((run.returncode, ok, bad))
        print(f"rolling: round {len(rounds)}: {ok} answers checked, {bad} failed, exit {run.returncode}", flush=True)
        if run.returncode != 0:
            print((run.stdout + run.stderr)[-1500:])
finally:
    stop.set()
    mover.join()
elapsed = time.monotonic() - began

nginx.terminate()
nginx.wait(timeout=10)
final = []
for p in PORTS:
    replicas[p].send_signal(signal.SIGTERM)
    final.append(replicas[p].wait(timeout=60))

checked = sum(r[1] for r in rounds)
failed_answers = sum(r[2] for r in rounds)
unclean = [r for r in restarts if r[1] != 0] + [c for c in final if c != 0]
print(f"rolling: {len(restarts)} restarts over {elapsed:.0f} s, each replica stopped and back in "
      f"{max((r[2] for r in restarts), default=0):.2f} s at most; SIGTERM exits {sorted({r[1] for r in restarts} | set(final))}")
print(f"rolling: {checked} answers through nginx at {checked / elapsed:.0f}/s, {failed_answers} failed, "
      f"{sum(r[0] != 0 for r in rounds)} rounds failed")
failed = failed_answers > 0 or any(r[0] != 0 for r in rounds) or bool(unclean) or not restarts
if failed:
    print("nginx's error log ends:", *(work / "logs/error.log").read_text().splitlines()[-5:], sep="\n  ")
else:
    shutil.rmtree(work, ignore_errors=True)
print(f"rolling soak: {0 if failed else 1} passed, {1 if failed else 0} failed")
sys.exit(1 if failed else 0)
