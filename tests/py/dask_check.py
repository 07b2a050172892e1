#!/usr/bin/env python3
"""`accel_profiles.predict` on Dask: `map_partitions` on a LocalCluster of two worker processes
(a thread each), and the answer equal to one process's, row for row and value for value.

    python tests/py/dask_check.py [ROWS]      # default 200 000 rows, combustion and electric

Prints the rows a second of both (a figure, not a check: docs/performance.md) and
`N passed, 0 failed`; exits 1 on any failure. The example of docs/scale.md, as run.
"""

import sys
import tempfile
import time
from pathlib import Path

import dask
import dask.dataframe as dd
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq
from dask.distributed import Client, LocalCluster, wait

import warnings

import accel_profiles
from fleet import fleet

# The registry's other columns (make, model, …) are not read: said once, not per partition.
warnings.filterwarnings("ignore", "columns not read", UserWarning)


def predict_partition(part):
    """One partition (a pandas frame) in, its predictions out: what every worker runs."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        # Arrow-backed columns both ways: no conversion of each cell to a Python object.
        return accel_profiles.predict(part, threads=1).to_pandas(types_mapper=pd.ArrowDtype)


def main() -> int:
    rows = int(sys.argv[1]) if len(sys.argv) > 1 else 200_000
    passed = failed = 0
    # Workers of their own processes; nothing from a dashboard (no port is bound for it).
    dask.config.set({"distributed.scheduler.work-stealing": True})
    with tempfile.TemporaryDirectory() as tmp, LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, Client(cluster) as client:
        # Each worker imports the package and runs it once before the clock starts, as the
        # workers of a long job have.
        warm = fleet("electric", 10).to_pandas(types_mapper=pd.ArrowDtype)
        client.run(predict_partition, warm)
        for kind in ("combustion", "electric"):
            table = fleet(kind, rows)
            start = time.perf_counter()
            one = accel_profiles.predict(table, threads=1)
            one_s = time.perf_counter() - start

            # The registry on the workers first, as a job that reads its partitions there
            # has it; then the predictions, timed, kept on the workers; then gathered.
            folder = Path(tmp) / kind
            folder.mkdir()
            for i, part in enumerate(table.to_batches(max_chunksize=-(-rows // 8))):
                pq.write_table(pa.Table.from_batches([part]), folder / f"part-{i:02}.parquet")
            ddf = dd.read_parquet(folder, dtype_backend="pyarrow").persist()
            wait(ddf)
            meta = one.slice(0, 0).to_pandas(types_mapper=pd.ArrowDtype)
            start = time.perf_counter()
            answer = ddf.map_partitions(predict_partition, meta=meta).persist()
            wait(answer)
            dask_s = time.perf_counter() - start
            got = answer.compute()

            # Back to Arrow on the answer's schema: the same values, whatever pandas made of them.
            got = pa.Table.from_pandas(got.reset_index(drop=True), schema=one.schema, preserve_index=False)
            ok = got.num_rows == rows and all(
                got[c].combine_chunks().equals(one[c].combine_chunks()) for c in one.column_names
            )
            passed += ok
            failed += not ok
            print(
                f"{'ok  ' if ok else 'FAIL'} dask {kind}: {rows} rows on two worker processes = one process's answer"
            )
            print(
                f"     one thread {rows / one_s:,.0f} rows/s; two Dask workers {rows / dask_s:,.0f} rows/s"
                f" ({one_s / dask_s:.2f}x)"
            )
        print(f"workers: {len(client.scheduler_info()['workers'])}")
    print(f"dask: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
