"""Misuses the hints must refuse (tests/py/run.sh expects exactly these three errors)."""

import pyarrow as pa

import accel_profiles

cars = pa.table({"id": ["a"]})
accel_profiles.predict(cars, physics="fast")  # not one of the physics' words
accel_profiles.predict(cars, threads="2")  # threads is a number
accel_profiles.trajectory({"vehicle": {}}, decimals=2.5)  # decimals is a whole number
