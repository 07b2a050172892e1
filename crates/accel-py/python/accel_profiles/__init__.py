"""accel_profiles: maximum light-duty vehicle acceleration (Rakha, Snare & Dion 2004) for
tables of cars, in Arrow.

The very code of the accel-profiles HTTP service, compiled into this package:

- ``predict(table, ...)``: the fleet table's predictions (``POST /v1/fleet/predictions``),
  one row per car, for a ``pyarrow.Table`` or ``RecordBatch``, a polars or a pandas frame;
- ``trajectory(scenario, ...)``: one vehicle's maximum-acceleration run
  (``POST /v1/trajectories``), a row per step;
- ``catalogue(...)``: the built-in vehicles (``GET /v1/vehicles``).

Each answer is a ``pyarrow.Table``. The functions are module-level, so that Dask, Spark and
Ray send them to their workers by reference; the physics runs with the GIL released.
"""

from __future__ import annotations

import json
import os
from typing import Any, Literal, Mapping, Optional, Union

import pyarrow as pa
import pyarrow.ipc

from . import _native

__version__: str = _native.__version__

__all__ = ["predict", "trajectory", "catalogue", "__version__"]


def predict(
    table: Any,
    *,
    physics: Literal["extended", "paper"] = "extended",
    surface: Optional[str] = None,
    threads: int = 1,
    on_error: Literal["raise", "null"] = "raise",
) -> pa.Table:
    """Predicts every row of a fleet table: its 0–100 km/h time, top speed, time to 60 mph,
    distance to 100 km/h, the speed where the engine takes over from friction, the 80 %
    intervals (extended physics) and every estimated input.

    ``table`` has the columns of ``POST /v1/fleet/predictions`` (docs/api.md): the first is
    the car's id; required ``power_kw``, ``empty_mass_kg``, ``wheel_drive``, ``carbody``,
    ``width_m``, ``height_m``; optional ``fuel``, ``transmission``, ``turbo``,
    ``gear_ratios`` (text or a list of numbers), ``final_drive``, ``r_dyn_mm``,
    ``rpm_at_pmax``, ``rpm_at_120kmh``, ``max_torque_nm`` and the electric columns. Numbers
    may be any Arrow number type, words text or categoricals; a null is a missing value.
    Other columns are not read (a ``UserWarning`` names them).

    ``physics``: ``extended`` (default) or ``paper``. ``surface``: the road's surface
    (default ``dry`` with the extended physics, ``paper`` with the paper's). ``threads``: how
    many threads compute (default 1: an engine gives each worker its own cores).
    ``on_error``: ``raise`` (default) refuses a table with a bad cell with a ``ValueError``
    naming every bad cell by row (0-based), column and rule, in the service's words;
    ``null`` gives a bad row nulls and its refusal in ``note``, and computes the others.

    The answer has the service's columns and values, one row per input row, in order; a table
    of no rows gives an answer of no rows.
    """
    return _native.predict(
        table, physics=physics, surface=surface, threads=threads, on_error=on_error
    )


Tables = Optional[Union[str, "os.PathLike[str]"]]


def trajectory(
    scenario: Union[Mapping[str, Any], str],
    *,
    decimals: Optional[int] = None,
    tables: Tables = None,
) -> pa.Table:
    """One vehicle's maximum-acceleration run: the body of ``POST /v1/trajectories`` (a dict
    or its JSON text: ``vehicle``, ``road``, ``driver``, ``simulation``) in, its Arrow answer
    out: a row per step (``t_s``, ``x_m``, ``speed_kmh``, ``accel_mps2``, ``grade_percent``,
    the tractive force, each resistance part and the active limit), the vehicle, the summary
    and the units in the schema's metadata.

    ``decimals`` rounds as the service's ``decimals``. ``tables`` is a folder holding the
    development tables (the repository's ``vehicles/``), for the ids of today's cars; without
    it, ``{"id": ...}`` names one of the paper's 13 vehicles. A bad scenario raises
    ``ValueError`` with each field's JSON pointer and rule, as the service's problem.
    """
    text = scenario if isinstance(scenario, str) else json.dumps(scenario)
    ipc = _native.trajectory_ipc(
        text, decimals=decimals, tables=None if tables is None else os.fspath(tables)
    )
    return pa.ipc.open_stream(ipc).read_all()


def catalogue(*, tables: Tables = None) -> pa.Table:
    """The built-in vehicles as ``GET /v1/vehicles`` lists them: the paper's 13 test
    vehicles, and with ``tables`` (a folder holding the development tables, the repository's
    ``vehicles/``) the cars of those tables, a row each."""
    text = _native.catalogue_json(tables=None if tables is None else os.fspath(tables))
    rows = json.loads(text)
    # Every field any line has, in the order they first appear (a field the paper's vehicles
    # leave out is null for them).
    names = list(dict.fromkeys(k for row in rows for k in row))
    return pa.table({k: [row.get(k) for row in rows] for k in names})
