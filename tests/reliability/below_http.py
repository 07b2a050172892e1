#!/usr/bin/env python3
"""Faults below HTTP: a full disk under the batch spool, and exhausted file descriptors.

    python3 tests/reliability/below_http.py BINARY

1. A full disk: TMPDIR on a 2 MiB tmpfs (mounted here: it needs root; without the right to
   mount it says so and skips this part). A 100 000-item NDJSON batch from Python's urllib,
   which sends its whole body before it reads, gets every answer line, in order (the spool's
   file fails, the answer waits in memory against the budget); a server whose memory budget
   cannot hold the answer either refuses the batch before its answer starts (503
   problem+json with Retry-After), and answers a small batch right after. A batch longer than
   half the request timeout starts its answer then and gets every line.
2. Descriptors: a server under `ulimit -n 256` with 400 idle connections open answers
   `/healthz` at once with a problem+json 503, and 200 requests after they close all succeed.
Each server on a free port of its own. Prints a line a check and `N passed, N failed`.
"""

import json
import os
import resource
import socket
import subprocess
import sys
import tempfile
import time
import urllib.error
import urllib.request

BIN = sys.argv[1]
passed = failed = skipped = 0


def check(name, ok, detail=""):
    global passed, failed
    passed += bool(ok)
    failed += not ok
    print(f"{'ok  ' if ok else 'FAIL'} {name}" + ("" if ok else f": {detail}"), flush=True)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start(env=None, preexec=None):
    port = free_port()
    log = tempfile.TemporaryFile()
    proc = subprocess.Popen(
        [BIN],
        env=dict(os.environ, ACCEL_BIND=f"127.0.0.1:{port}", RUST_LOG="warn", **(env or {})),
        stdout=log,
        stderr=subprocess.STDOUT,
        preexec_fn=preexec,
    )
    base = f"http://127.0.0.1:{port}"
    for _ in range(300):
        try:
            urllib.request.urlopen(base + "/readyz", timeout=1).read()
            return proc, base, port, log
        except OSError:
            time.sleep(0.05)
    proc.kill()
    sys.exit("the service did not start")


def stop(proc):
    proc.terminate()
    proc.wait(timeout=30)


def batch_body(n):
    # Uncached equilibria (a mass each): about 370 bytes of answer a line, 37 MB for 100 000.
    return "".join(
        json.dumps(
            {
                "id": str(i),
                "url": "/v1/equilibrium",
                "body": {"vehicle": {"id": "geo-metro-1996", "mass_kg": 900 + (i % 50_000) / 100}},
            }
        )
        + "\n"
        for i in range(n)
    ).encode()


def send(base, body):
    req = urllib.request.Request(
        base + "/v1/batch", data=body, headers={"content-type": "application/x-ndjson"}
    )
    try:
        with urllib.request.urlopen(req, timeout=600) as r:
            return r.status, r.headers, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.headers, e.read()


def metric(base, name):
    text = urllib.request.urlopen(base + "/metrics", timeout=10).read().decode()
    return sum(float(l.split()[-1]) for l in text.splitlines() if l.startswith(name))


def full_disk():
    global skipped
    mnt = tempfile.mkdtemp(prefix="accel-tmpfs-")
    mounted = subprocess.run(
        ["mount", "-t", "tmpfs", "-o", "size=2m", "tmpfs", mnt], capture_output=True, text=True
    )
    if mounted.returncode != 0:
        skipped += 1
        print(f"skip a full disk: cannot mount a tmpfs here ({mounted.stderr.strip() or 'not root'})")
        os.rmdir(mnt)
        return
    try:
        n = 100_000
        body = batch_body(n)
        proc, base, _, log = start({"TMPDIR": mnt})
        try:
            status, headers, answer = send(base, body)
            lines = answer.decode().splitlines()
            ids = [json.loads(l)["id"] for l in lines]
            check("full disk: the batch is answered 200", status == 200, status)
            check(
                f"full disk: all {n} answers arrive, in order",
                ids == [str(i) for i in range(n)],
                f"{len(ids)} lines",
            )
            check(
                "full disk: every answer is the endpoint's",
                all(json.loads(l)["status"] == 200 for l in lines),
            )
            check(
                "full disk: the spool's file failed and memory held the answer",
                metric(base, "spool_budget_bytes_total") > 0,
            )
        finally:
            stop(proc)
        # Neither the file nor the budget can hold it: refused before the answer starts.
        small = {"TMPDIR": mnt, "ACCEL_MEMORY_BUDGET_BYTES": str(4 << 20),
                 "ACCEL_FLEET_MAX_BYTES": str(1 << 20)}
        proc, base, _, log = start(small)
        try:
            status, headers, answer = send(base, body)
            problem = json.loads(answer) if status == 503 else {}
            check(
                "no room at all: 503 problem+json with Retry-After, before the answer",
                status == 503
                and headers.get("Content-Type", "").startswith("application/problem+json")
                and headers.get("Retry-After") == "1"
                and problem.get("type", "").endswith("memory-busy"),
                (status, headers.get("Content-Type"), answer[:200]),
            )
            status, _, answer = send(base, batch_body(100))
            check(
                "no room at all: a small batch right after is answered whole",
                status == 200 and len(answer.decode().splitlines()) == 100,
                status,
            )
        finally:
            stop(proc)
    finally:
        subprocess.run(["umount", mnt], check=False)
        os.rmdir(mnt)


def long_batch():
    # A batch whose items take longer than half the request timeout to compute: its answer
    # starts then (never a 503 timeout), and every line still arrives, in order.
    n = 100_000
    proc, base, _, log = start({"ACCEL_REQUEST_TIMEOUT_MS": "500"})
    try:
        status, _, answer = send(base, batch_body(n))
        ids = [json.loads(l)["id"] for l in answer.decode().splitlines()]
        check(
            "a batch longer than half the request timeout: 200, every answer in order",
            status == 200 and ids == [str(i) for i in range(n)],
            (status, len(ids)),
        )
    finally:
        stop(proc)


def descriptors():
    soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
    resource.setrlimit(resource.RLIMIT_NOFILE, (max(soft, min(hard, 4096)), hard))

    def limit():
        resource.setrlimit(resource.RLIMIT_NOFILE, (256, 256))

    proc, base, port, log = start(preexec=limit)
    idle = []
    try:
        for _ in range(400):
            s = socket.socket()
            s.connect(("127.0.0.1", port))
            idle.append(s)
        time.sleep(0.5)
        start_s = time.monotonic()
        try:
            urllib.request.urlopen(base + "/healthz", timeout=5)
            status, ctype = 200, ""
        except urllib.error.HTTPError as e:
            status, ctype = e.code, e.headers.get("Content-Type", "")
        except OSError as e:
            status, ctype = str(e), ""
        took = time.monotonic() - start_s
        check(
            "400 idle connections under ulimit -n 256: /healthz answers a problem+json 503 at once",
            status == 503 and ctype.startswith("application/problem+json") and took < 2,
            (status, ctype, round(took, 2)),
        )
        for s in idle:
            s.close()
        idle.clear()
        time.sleep(0.5)
        ok = 0
        for _ in range(200):
            try:
                with urllib.request.urlopen(base + "/healthz", timeout=5) as r:
                    ok += r.status == 200
            except OSError:
                pass
        check("after they close, 200 requests all succeed", ok == 200, f"{ok} of 200")
    finally:
        for s in idle:
            s.close()
        stop(proc)


full_disk()
long_batch()
descriptors()
print(f"below HTTP: {passed} passed, {failed} failed" + (f", {skipped} skipped" if skipped else ""))
sys.exit(1 if failed else 0)
