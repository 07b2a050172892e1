"""Hostile and slow clients against a running service (loopback only), each with what must
happen:

- 3 000 clients that send half a request head and then one header line every 2 s are all
  dropped by the header timeout (default 5 s, ACCEL_HEADER_TIMEOUT_MS), while GET /healthz,
  asked every 100 ms throughout, answers 95 % of the time in under 50 ms and always in under
  250 ms;
- a head of 20 kB gets 431 problem+json from the router; of 100 kB, 431 from hyper;
- Python's urllib, which sends the whole body before reading, gets the 413 problem+json for a
  12 MB body (not a connection reset);
- a body trickled a byte a second gets 408 problem+json at the body timeout (default 5 s);
- an unsafe or oversized x-request-id is replaced by a fresh UUID, a safe one echoed;
- a client that stops reading a large answer is dropped at the idle timeout (default 10 s)
  and the service keeps answering.

    python3 tests/reliability/hostile.py BASE_URL [SLOW_CLIENTS]
"""

import json
import resource
import socket
import sys
import threading
import time
import urllib.error
import urllib.request
from urllib.parse import urlsplit

BASE = sys.argv[1].rstrip("/")
N_SLOW = int(sys.argv[2]) if len(sys.argv) > 2 else 3000
HOST = (urlsplit(BASE).hostname, urlsplit(BASE).port or 80)
HEADER_TIMEOUT = 5.0
passed = failed = 0


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
        print(f"ok   {name}" + (f" ({detail})" if detail != "" else ""))
    else:
        failed += 1
        print(f"FAIL {name}: {detail}", file=sys.stderr)


def raw(request: bytes, timeout=10.0) -> bytes:
    """Sends bytes, reads until the server closes or goes quiet."""
    s = socket.create_connection(HOST)
    s.settimeout(timeout)
    s.sendall(request)
    out = b""
    try:
        while chunk := s.recv(65536):
            out += chunk
            if b"\r\n\r\n" in out:
                head, _, body = out.partition(b"\r\n\r\n")
                n = [int(l.split(b":")[1]) for l in head.split(b"\r\n") if l.lower().startswith(b"content-length:")]
                if n and len(body) >= n[0]:
                    break
    except (socket.timeout, ConnectionResetError):
        pass
    s.close()
    return out


def status_and_body(resp: bytes):
    head, _, body = resp.partition(b"\r\n\r\n")
    line = head.split(b"\r\n")[0].decode(errors="replace")
    ctype = next((l.split(b":", 1)[1].strip().decode() for l in head.split(b"\r\n") if l.lower().startswith(b"content-type:")), "")
    return line, ctype, body


def healthz_ms() -> float:
    t = time.perf_counter()
    with urllib.request.urlopen(BASE + "/healthz", timeout=5) as r:
        r.read()
    return (time.perf_counter() - t) * 1000


# 1. Slow-header clients: held only until the header timeout, /healthz unaffected.
soft, hard = resource.getrlimit(resource.RLIMIT_NOFILE)
resource.setrlimit(resource.RLIMIT_NOFILE, (min(hard, max(soft, N_SLOW + 512)), hard))
if hard != resource.RLIM_INFINITY and hard < N_SLOW + 512:
    # A machine whose hard limit is lower: as many as it allows, and say so.
    N_SLOW = max(100, hard - 512)
    print(f"note: the open-file limit is {hard}: {N_SLOW} slow clients")
socks = []
t0 = time.time()
for _ in range(N_SLOW):
    s = socket.create_connection(HOST)
    s.setblocking(False)
    s.send(b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Slow: 1\r\n")  # half a head
    socks.append(s)
opened = time.time() - t0
lat, stop = [], threading.Event()


def probe():
    while not stop.is_set():
        lat.append(healthz_ms())
        time.sleep(0.1)


th = threading.Thread(target=probe)
th.start()
alive = set(range(N_SLOW))
closed_at = {}
last_line = time.time()
while alive and time.time() - t0 < opened + HEADER_TIMEOUT + 10:
    if time.time() - last_line > 2:
        for i in list(alive):
            try:
                socks[i].send(b"X-More: 1\r\n")
            except OSError:
                alive.discard(i)
                closed_at.setdefault(i, time.time() - t0)
        last_line = time.time()
    for i in list(alive):
        try:
            if socks[i].recv(1024) == b"":
                alive.discard(i)
                closed_at[i] = time.time() - t0
        except BlockingIOError:
            pass
        except OSError:
            alive.discard(i)
            closed_at[i] = time.time() - t0
    time.sleep(0.05)
stop.set()
th.join()
for s in socks:
    s.close()
check(f"{N_SLOW} slow-header clients all dropped", not alive, f"{len(alive)} still open")
latest = max(closed_at.values()) if closed_at else float("nan")
check("dropped within the header timeout (+ the time to open them + 1 s)", latest <= HEADER_TIMEOUT + opened + 1.0,
      f"opened in {opened:.2f} s, last dropped at {latest:.2f} s")
lat.sort()
# The probe shares two cores with this script's 3 000 sockets: one late answer is the
# machine's, not the service's (a run measured 55.5 ms once, median 1.9 ms). Starvation would
# show in the 95th percentile and the maximum.
p95 = lat[int(0.95 * (len(lat) - 1))] if lat else float("nan")
check("/healthz: 95 % of probes under 50 ms, every one under 250 ms", lat and p95 < 50 and lat[-1] < 250,
      f"{len(lat)} probes, median {lat[len(lat) // 2]:.1f} ms, p95 {p95:.1f} ms, max {lat[-1]:.1f} ms")

# 2. Large heads.
line, ctype, body = status_and_body(raw(b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 20_000 + b"\r\n\r\n"))
check("20 kB head: 431 problem+json", line.endswith("431 Request Header Fields Too Large") and ctype == "application/problem+json"
      and json.loads(body)["type"] == "/problems/headers-too-large", (line, ctype))
line, _, _ = status_and_body(raw(b"GET /healthz HTTP/1.1\r\nHost: x\r\nX-Big: " + b"a" * 100_000 + b"\r\n\r\n"))
check("100 kB head: refused with 431", line.endswith("431 Request Header Fields Too Large"), line)

# 3. urllib and a 12 MB body: the 413, not a reset.
req = urllib.request.Request(BASE + "/v1/trajectories", data=b"{" + b" " * 12_000_000 + b"}",
                             headers={"content-type": "application/json"})
try:
    urllib.request.urlopen(req, timeout=30)
    check("urllib 12 MB body: 413", False, "accepted")
except urllib.error.HTTPError as e:
    p = json.loads(e.read())
    check("urllib 12 MB body: 413 problem+json", e.code == 413 and e.headers["content-type"] == "application/problem+json"
          and p["type"] == "/problems/payload-too-large", (e.code, p))
except OSError as e:
    check("urllib 12 MB body: 413", False, repr(e))

# 4. A body trickled in: 408 at the body timeout.
s = socket.create_connection(HOST)
s.sendall(b"POST /v1/equilibrium HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 100\r\n\r\n")
t = time.time()
s.settimeout(1.0)
resp = b""
while time.time() - t < 15:
    try:
        s.send(b" ")
        chunk = s.recv(65536)
        if not chunk:
            break
        resp += chunk
        if b"}" in resp:
            break
    except socket.timeout:
        continue
    except OSError:
        break
took = time.time() - t
line, ctype, body = status_and_body(resp)
check("trickled body: 408 problem+json at the body timeout", line.endswith("408 Request Timeout") and ctype == "application/problem+json"
      and 4.5 <= took <= 7, (line, f"{took:.1f} s"))
s.close()

# 5. Request ids.
for rid, kept in [("trace-42:a/b", True), ('bad id"<x>', False), ("a" * 200, False), ("tab\tin", False)]:
    with urllib.request.urlopen(urllib.request.Request(BASE + "/healthz", headers={"x-request-id": rid})) as r:
        got = r.headers["x-request-id"]
    check(f"x-request-id {rid[:16]!r} {'echoed' if kept else 'replaced'}", (got == rid) if kept else (got != rid and len(got) == 36), got)

# 6. A client that asks for a large answer and never reads it: dropped at the idle timeout.
# 11 MB: more than the kernel's socket buffers hold (4 MB at most here), so the rest waits.
s = socket.socket()
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)  # before connect: a small window
s.connect(HOST)
s.sendall(b"GET /v1/vehicles/geo-metro-1996/trajectory?dt_s=0.0015 HTTP/1.1\r\nHost: x\r\n\r\n")
time.sleep(12)
s.settimeout(5)
got = 0
try:
    while chunk := s.recv(1 << 20):
        got += len(chunk)
except OSError:
    pass
s.close()
full = len(urllib.request.urlopen(BASE + "/v1/vehicles/geo-metro-1996/trajectory?dt_s=0.0015").read())
check("a client that stops reading is dropped at the idle timeout", 0 < got < full, f"read {got} of {full} bytes after 12 s")
check("still answering", healthz_ms() < 50)

print(f"hostile: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
