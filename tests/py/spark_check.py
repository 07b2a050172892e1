#!/usr/bin/env python3
"""`accel_profiles.predict` on PySpark: `mapInArrow` on `local[2]`, and the answer equal to one
process's, row for row and value for value.

    python tests/py/spark_check.py [ROWS]     # default 40 000 rows, combustion and electric

Spark runs on this machine alone (local[2], its UI off, bound to 127.0.0.1). Prints the rows a
second (a figure, not a check) and `N passed, 0 failed`; exits 1 on any failure. The example
of docs/scale.md, as run.
"""

import os
import sys
import time
import warnings

import pyarrow as pa
from pyspark.sql import SparkSession

import accel_profiles
from fleet import fleet

warnings.filterwarnings("ignore", "columns not read", UserWarning)


def predict_batches(batches):
    """A partition's Arrow record batches in, their predictions out: what every task runs."""
    warnings.filterwarnings("ignore", "columns not read", UserWarning)
    for batch in batches:
        yield from accel_profiles.predict(batch, threads=1).to_batches()


def main() -> int:
    rows = int(sys.argv[1]) if len(sys.argv) > 1 else 40_000
    os.environ.setdefault("SPARK_LOCAL_IP", "127.0.0.1")
    # The workers run this venv's Python, where the wheel is installed.
    os.environ["PYSPARK_PYTHON"] = sys.executable
    spark = (
        SparkSession.builder.master("local[2]")
        .appName("accel-profiles check")
        .config("spark.ui.enabled", "false")
        .config("spark.ui.showConsoleProgress", "false")
        .config("spark.driver.bindAddress", "127.0.0.1")
        .config("spark.sql.execution.arrow.pyspark.enabled", "true")
        .config("spark.sql.execution.arrow.maxRecordsPerBatch", "4096")
        .getOrCreate()
    )
    spark.sparkContext.setLogLevel("ERROR")
    passed = failed = 0
    try:
        for kind in ("combustion", "electric"):
            table = fleet(kind, rows)
            one = accel_profiles.predict(table)
            # The answer's schema, for Spark: Arrow's, without the field metadata Spark drops.
            schema = pa.schema([f.remove_metadata() for f in one.schema])
            frame = spark.createDataFrame(table).repartition(4).cache()
            frame.count()
            start = time.perf_counter()
            out = frame.mapInArrow(predict_batches, schema=spark_schema(spark, schema))
            got = out.toArrow()
            spark_s = time.perf_counter() - start
            # Spark's repartition shuffles rows: ordered by id, as one process's answer is.
            got = got.cast(schema).sort_by("id")
            want = one.cast(schema).sort_by("id")
            ok = got.num_rows == rows and got.equals(want)
            passed += ok
            failed += not ok
            print(f"{'ok  ' if ok else 'FAIL'} spark {kind}: {rows} rows by mapInArrow on local[2] = one process's answer")
            print(f"     {rows / spark_s:,.0f} rows/s (answer gathered to the driver)")
    finally:
        spark.stop()
    print(f"spark: {passed} passed, {failed} failed")
    return 1 if failed else 0


def spark_schema(spark, schema: pa.Schema):
    """The Spark schema of an Arrow schema of strings and doubles (the answer's columns)."""
    from pyspark.sql.types import DoubleType, StringType, StructField, StructType

    kinds = {pa.string(): StringType(), pa.float64(): DoubleType()}
    return StructType([StructField(f.name, kinds[f.type], f.nullable) for f in schema])


if __name__ == "__main__":
    sys.exit(main())
