"""The body a development table is posted with: as it is, or, for electric cars, with
`top_speed_limit_kmh` set to the published top speed (as the electric-car goal is judged:
the maker's limit is published, the 0–100 km/h time is what is predicted)."""
import csv
import io


def body(path):
    """The CSV bytes of `path`; an electric table gains `top_speed_limit_kmh` = `vmax_kmh`."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "powertrain" not in rows[0] or "top_speed_limit_kmh" in rows[0]:
        with open(path, "rb") as f:
            return f.read()
    out = io.StringIO()
    w = csv.DictWriter(out, fieldnames=list(rows[0]) + ["top_speed_limit_kmh"], lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({**r, "top_speed_limit_kmh": r["vmax_kmh"]})
    return out.getvalue().encode()


def electric(path):
    """Whether `path` is a table of electric cars (a `powertrain` column, every row `bev`)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return bool(rows) and all(r.get("powertrain") == "bev" for r in rows)
