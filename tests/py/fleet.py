"""A registry-sized fleet for the engine checks: the development tables' cars repeated to N rows,
each with an id of its own, as a pyarrow Table (the same rows for every engine)."""

from pathlib import Path

import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.csv

ROOT = Path(__file__).resolve().parents[2]
TABLES = {
    "combustion": ROOT / "vehicles" / "fleet-dev.csv",
    "electric": ROOT / "vehicles" / "ev-dev.csv",
}


def fleet(kind: str, rows: int) -> pa.Table:
    """`rows` rows of the `kind` development table (combustion or electric), its cars in turn;
    the first column renamed `id` and made unique (`<id>#<copy>`); the published figures
    dropped (a registry has none)."""
    cars = pa.csv.read_csv(TABLES[kind])
    cars = cars.drop_columns([c for c in ("t0_100_s", "vmax_kmh", "v_at_pmax_rpm_top_gear_kmh") if c in cars.column_names])
    cars = cars.rename_columns(["id", *cars.column_names[1:]])
    cars = cars.set_column(0, "id", pc.cast(cars["id"], pa.string()))
    copies = -(-rows // cars.num_rows)
    parts = []
    for k in range(copies):
        ids = pc.binary_join_element_wise(cars["id"], pa.scalar(str(k)), "#")
        parts.append(cars.set_column(0, "id", ids))
    return pa.concat_tables(parts).slice(0, rows).combine_chunks()
