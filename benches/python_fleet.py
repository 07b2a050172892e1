#!/usr/bin/env python3
"""Rows a second and peak memory of a fleet's predictions, side by side in one sitting: the Python
package on one thread and on two, Dask with two worker processes, and the service on the same
rows (POST /v1/fleet/predictions, Arrow answer, 200 000 rows a request: its limit).

    target/venv-py/bin/python benches/python_fleet.py target/release/accel-profiles [ROWS ...]

Default sizes 200 000 and 1 000 000 rows, combustion and electric (tests/py/fleet.py). Each
figure is one run in a process of its own. Peak resident memory: the process's while it
predicts (its peak reset once the input is built, so the input is counted but not its making);
Dask: the largest worker's, its partitions already held; the service: its VmHWM, the rows
arriving as CSV. Prints a Markdown table (docs/performance.md).
"""

import json
import os
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "py"))

CHILD = r"""
import json, sys, time, warnings
sys.path.insert(0, sys.argv[1])
warnings.filterwarnings("ignore", "columns not read", UserWarning)
import accel_profiles
from fleet import fleet
kind, rows, mode = sys.argv[2], int(sys.argv[3]), sys.argv[4]
table = fleet(kind, rows)
def peak_mib():
    status = open("/proc/self/status").read().splitlines()
    return next(int(l.split()[1]) for l in status if l.startswith("VmHWM")) / 1024
# The peak from here on: the table is built (its own peak is the fleet's making, not the run's).
open("/proc/self/clear_refs", "w").write("5")
if mode.startswith("threads="):
    start = time.perf_counter()
    accel_profiles.predict(table, threads=int(mode.split("=")[1]))
    s = time.perf_counter() - start
    peak = peak_mib()
else:
    import tempfile
    from pathlib import Path
    import dask.dataframe as dd
    import pyarrow as pa, pyarrow.parquet as pq
    from dask.distributed import Client, LocalCluster, wait
    def part(df):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            return accel_profiles.predict(df).to_pandas()
    with tempfile.TemporaryDirectory() as tmp, LocalCluster(n_workers=2, threads_per_worker=1,
            processes=True, dashboard_address=None) as cluster, Client(cluster) as client:
        n = max(8, rows // 25_000)
        for i, b in enumerate(table.to_batches(max_chunksize=-(-rows // n))):
            pq.write_table(pa.Table.from_batches([b]), Path(tmp) / f"p{i:03}.parquet")
        meta = accel_profiles.predict(table.slice(0, 0)).to_pandas()
        # Each worker imports the package and runs it once before the clock starts.
        client.run(part, table.slice(0, 10).to_pandas())
        ddf = dd.read_parquet(tmp).persist(); wait(ddf)
        client.run(lambda: open("/proc/self/clear_refs", "w").write("5"))
        start = time.perf_counter()
        out = ddf.map_partitions(part, meta=meta).persist(); wait(out)
        s = time.perf_counter() - start
        peak = max(client.run(peak_mib).values())
print(json.dumps({"s": s, "peak_mib": peak}))
"""


def child(kind, rows, mode):
    out = subprocess.run(
        [sys.executable, "-c", CHILD, str(ROOT / "tests" / "py"), kind, str(rows), mode],
        check=True, capture_output=True, text=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def service(binary, kind, rows):
    """The same rows through a fresh service, 200 000 a request, one after the other."""
    import pyarrow.csv as pacsv
    import io
    from fleet import fleet

    table = fleet(kind, rows)
    bodies = []
    for at in range(0, rows, 200_000):
        buf = io.BytesIO()
        pacsv.write_csv(table.slice(at, 200_000), buf)
        bodies.append(buf.getvalue())
    port = free_port()
    env = dict(os.environ, ACCEL_BIND=f"127.0.0.1:{port}", ACCEL_LOG_FORMAT="json")
    proc = subprocess.Popen([binary], env=env, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        base = f"http://127.0.0.1:{port}"
        for _ in range(200):
            try:
                urllib.request.urlopen(base + "/readyz", timeout=1)
                break
            except OSError:
                time.sleep(0.05)
        start = time.perf_counter()
        for body in bodies:
            req = urllib.request.Request(base + "/v1/fleet/predictions", data=body, headers={
                "content-type": "text/csv", "accept": "application/vnd.apache.arrow.stream"})
            with urllib.request.urlopen(req, timeout=600) as r:
                r.read()
        s = time.perf_counter() - start
        status = Path(f"/proc/{proc.pid}/status").read_text()
        peak = next(int(l.split()[1]) for l in status.splitlines() if l.startswith("VmHWM")) / 1024
        return {"s": s, "peak_mib": peak}
    finally:
        proc.terminate()
        proc.wait()


def main():
    binary = sys.argv[1]
    sizes = [int(a) for a in sys.argv[2:]] or [200_000, 1_000_000]
    print("| table | rows | package, 1 thread | package, 2 threads | Dask, 2 workers | service (2 cores) |")
    print("|---|---:|---:|---:|---:|---:|")
    for kind in ("combustion", "electric"):
        for rows in sizes:
            cells = []
            for fig in (child(kind, rows, "threads=1"), child(kind, rows, "threads=2"),
                        child(kind, rows, "dask"), service(binary, kind, rows)):
                cells.append(f"{rows / fig['s']:,.0f} rows/s, {fig['peak_mib']:,.0f} MiB")
            print(f"| {kind} | {rows:,} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
