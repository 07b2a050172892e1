#!/usr/bin/env python3
"""Two builds of the service answer the same requests with the same bytes.

Replays every request that Schemathesis sent (its NDJSON reports, as
tests/contract/schemathesis.sh writes them under target/schemathesis/report/) byte for byte
to two binaries side by side, and compares the status, the headers that carry meaning and
the body. For a change that must not change behaviour (a refactor): build the old commit's
release binary, keep a copy, build the new one, then

    python3 tests/compare/same_bytes.py OLD_BINARY NEW_BINARY REPORT.ndjson [REPORT …]

Beside them, large answers in every media type (see `extra`). Prints the number of requests
compared by operation, the differences counted by kind (status to status; for two refusals,
whether they name the same fields), and the differences (at most 20 shown);
exits non-zero on any. `/metrics` is compared by status and media type only (its counters
are the two processes' own), and the OpenAPI document and dashboard by their bytes like any
other answer.
"""
import base64
import collections
import http.client
import itertools
import json
import os
import socket
import subprocess
import sys
import tempfile
import time
from urllib.parse import urlsplit

# Headers whose value is part of the answer (the rest — date, request id — are per process).
COMPARED = ("content-type", "etag", "cache-control", "vary", "allow", "retry-after",
            "content-length", "location", "content-encoding", "x-accel-cache")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def start(binary: str) -> tuple[subprocess.Popen, int]:
    port = free_port()
    env = dict(os.environ, ACCEL_BIND=f"127.0.0.1:{port}", RUST_LOG="warn")
    log = tempfile.TemporaryFile()
    proc = subprocess.Popen([binary], env=env, stdout=log, stderr=log)
    for _ in range(300):
        try:
            c = http.client.HTTPConnection("127.0.0.1", port, timeout=2)
            c.request("GET", "/readyz")
            if c.getresponse().status == 200:
                return proc, port
        except OSError:
            time.sleep(0.1)
    raise SystemExit(f"{binary} did not start")


def interactions(paths: list[str]):
    """(operation label, method, target, headers, body) of each recorded request, once each."""
    seen = set()
    for path in paths:
        with open(path) as fh:
            for line in fh:
                event = json.loads(line)
                rec = event.get("ScenarioFinished", {}).get("recorder")
                if not rec:
                    continue
                for item in rec.get("interactions", {}).values():
                    req = item["request"]
                    url = urlsplit(req["uri"])
                    target = url.path + (f"?{url.query}" if url.query else "")
                    body = req.get("body") or {}
                    data = base64.b64decode(body["$base64"]) if "$base64" in body else (
                        body.get("string", "").encode() if isinstance(body, dict) else b"")
                    headers = {k: v[0] for k, v in (req.get("headers") or {}).items()
                               if k.lower() in ("content-type", "accept", "if-none-match")}
                    key = (req["method"], target, data, tuple(sorted(headers.items())))
                    if key in seen:
                        continue
                    seen.add(key)
                    yield rec["label"], req["method"], target, headers, data


ARROW = "application/vnd.apache.arrow.stream"


def extra():
    """Requests beyond Schemathesis': large answers in every media type (the fleet table
    with both physics as CSV and Arrow, every catalogue vehicle's trajectory as JSON, CSV and
    Arrow, a batch of 2 000 NDJSON items)."""
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
    with open(os.path.join(root, "vehicles", "fleet-dev.csv"), "rb") as f:
        table = f.read()
    for physics in ("paper", "extended"):
        for accept in ("text/csv", ARROW):
            yield ("fleet table", "POST", f"/v1/fleet/predictions?physics={physics}",
                   {"Content-Type": "text/csv", "Accept": accept}, table)
    ids = sorted(os.path.splitext(n)[0] for n in os.listdir(os.path.join(root, "vehicles")))
    for vid in ids:
        for accept in ("application/json", "text/csv", ARROW):
            for q in ("", "?grade_percent=3&until_time_s=60", "?decimals=2&until_speed_kmh=100"):
                yield ("catalogue trajectory", "GET", f"/v1/vehicles/{vid}/trajectory{q}",
                       {"Accept": accept}, b"")
        yield ("catalogue vType", "GET", f"/v1/vehicles/{vid}/sumo-vtype", {}, b"")
    lines = []
    for i in range(2000):
        vid = ids[i % len(ids)]
        url = "/v1/equilibrium" if i % 2 else "/v1/trajectories?view=summary"
        body = {"vehicle": {"id": vid, "mass_kg": 900 + i % 700}, "road": {"grade_percent": i % 7}}
        lines.append(json.dumps({"id": str(i), "method": "POST", "url": url, "body": body}))
    yield ("batch of 2 000", "POST", "/v1/batch", {"Content-Type": "application/x-ndjson"},
           ("\n".join(lines) + "\n").encode())


def ask(conn: http.client.HTTPConnection, method, target, headers, data):
    conn.request(method, target, body=data or None, headers=headers)
    r = conn.getresponse()
    body = r.read()
    kept = {k: r.getheader(k) for k in COMPARED if r.getheader(k) is not None}
    return r.status, kept, body


def kind(target: str, a, b) -> str:
    """What a difference is, for counting: the status of each, and for two refusals whether
    they name the same fields (only the words changed) or not."""
    if a[0] == "error" or b[0] == "error":
        return f"transport: {a[0]} -> {b[0]}"
    if target.startswith("/openapi.json"):
        return "the OpenAPI document"
    if a[0] != b[0]:
        return f"status {a[0]} -> {b[0]}"
    if a[0] == 422:
        try:
            pa, pb = (sorted(e["pointer"] for e in json.loads(x[2])["errors"]) for x in (a, b))
        except (ValueError, KeyError, TypeError):
            return "422 -> 422, bodies not comparable"
        return "422 -> 422, same fields, other words" if pa == pb else "422 -> 422, other fields"
    return f"{a[0]} -> {b[0]}, other body"


def main() -> int:
    old_bin, new_bin, reports = sys.argv[1], sys.argv[2], sys.argv[3:]
    (old, old_port), (new, new_port) = start(old_bin), start(new_bin)
    counts, diffs = collections.Counter(), []
    try:
        conns = [http.client.HTTPConnection("127.0.0.1", p, timeout=60) for p in (old_port, new_port)]
        for label, method, target, headers, data in itertools.chain(interactions(reports), extra()):
            headers = {"Accept-Encoding": "identity", **headers}
            answers = []
            for i, port in enumerate((old_port, new_port)):
                # A connection the server closed after its last answer is opened again once.
                for attempt in (0, 1):
                    try:
                        answers.append(ask(conns[i], method, target, headers, data))
                        break
                    except (OSError, http.client.HTTPException) as e:
                        conns[i].close()
                        conns[i] = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
                        if attempt:
                            answers.append(("error", type(e).__name__, b""))
            a, b = answers
            if target.startswith("/metrics"):
                a, b = (a[0], a[1].get("content-type")), (b[0], b[1].get("content-type"))
            counts[label] += 1
            if a != b:
                diffs.append((label, method, target, data[:200], a, b))
    finally:
        for p in (old, new):
            p.terminate()
            p.wait()
    differ = collections.Counter(d[0] for d in diffs)
    for label, n in sorted(counts.items()):
        print(f"{n:6} {label}" + (f" ({differ[label]} different)" if differ[label] else ""))
    total = sum(counts.values())
    for k, n in collections.Counter(kind(d[2], d[4], d[5]) for d in diffs).most_common():
        print(f"{n:6} different: {k}")
    for d in diffs[:20]:
        label, method, target, data, a, b = d
        print("DIFF", method, target, data)
        print("  old:", str(a)[:400])
        print("  new:", str(b)[:400])
    print(f"same bytes: {total - len(diffs)} of {total} requests the same, {len(diffs)} different")
    return 1 if diffs or not total else 0


if __name__ == "__main__":
    sys.exit(main())
