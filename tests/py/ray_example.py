#!/usr/bin/env python3
"""`accel_profiles.predict` on Ray Data: `map_batches(..., batch_format="pyarrow")` over a
local Ray of two CPUs, and the answer equal to one process's.

    pip install 'ray[data]' && python tests/py/ray_example.py [ROWS]   # default 40 000

Not in the test command (Ray is a large install): the example of docs/scale.md, as run by
hand. Ray starts on this machine alone (no dashboard, no usage stats sent).
"""

import os
import sys
import warnings

os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")

import ray  # noqa: E402

import accel_profiles  # noqa: E402
from fleet import fleet  # noqa: E402

warnings.filterwarnings("ignore", "columns not read", UserWarning)


def predict_batch(batch):
    """One batch (a pyarrow Table) in, its predictions out: what every Ray task runs."""
    warnings.filterwarnings("ignore", "columns not read", UserWarning)
    return accel_profiles.predict(batch, threads=1)


def main() -> int:
    rows = int(sys.argv[1]) if len(sys.argv) > 1 else 40_000
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    failed = 0
    for kind in ("combustion", "electric"):
        table = fleet(kind, rows)
        one = accel_profiles.predict(table)
        ds = ray.data.from_arrow(table).repartition(8)
        got = ds.map_batches(predict_batch, batch_format="pyarrow", batch_size=4096).to_arrow_refs()
        got = ray.get(got)
        import pyarrow as pa

        got = pa.concat_tables(got).sort_by("id")
        ok = got.num_rows == rows and got.select(one.column_names).equals(one.sort_by("id"))
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} ray {kind}: {rows} rows by map_batches = one process's answer")
    ray.shutdown()
    print(f"ray: {2 - failed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
