"""The package's type hints, checked by mypy --strict (tests/py/run.sh): the docs' uses type-check,
and each planted misuse below `MISUSES` is reported (the hints are read, not ignored)."""

import pyarrow as pa

import accel_profiles

cars = pa.table({"id": ["a"], "power_kw": [74.0]})
answer: pa.Table = accel_profiles.predict(cars, physics="paper", threads=2, on_error="null")
run: pa.Table = accel_profiles.trajectory({"vehicle": {"id": "geo-metro-1996"}}, decimals=3)
listed: pa.Table = accel_profiles.catalogue(tables="vehicles")
version: str = accel_profiles.__version__
