"""Schemathesis hooks: serialisers for the two request media types that are not JSON.

Loaded with SCHEMATHESIS_HOOKS=hooks (tests/contract/schemathesis.sh puts this folder on
PYTHONPATH). A generated value becomes the bytes a client would send:

- application/x-ndjson (POST /v1/batch): a string is sent as it is (its lines the items);
  an object is one item on one line; an array is one line per element;
- text/csv (POST /v1/fleet/predictions): a string is sent as it is; an array of objects is a
  table with the first object's keys as the header; anything else as its JSON text.
"""

import csv
import io
import json

import schemathesis


def _line(value):
    return json.dumps(value, separators=(",", ":"), allow_nan=False)


@schemathesis.serializer("application/x-ndjson")
def ndjson(ctx, value):
    if isinstance(value, bytes):
        return value
    if isinstance(value, str):
        return value.encode("utf-8", "surrogatepass")
    if isinstance(value, list):
        return "".join(_line(v) + "\n" for v in value).encode()
    return (_line(value) + "\n").encode()


@schemathesis.serializer("text/csv")
def table(ctx, value):
    if isinstance(value, bytes):
        return value
    if isinstance(value, str):
        return value.encode("utf-8", "surrogatepass")
    if isinstance(value, list) and value and all(isinstance(r, dict) for r in value):
        out = io.StringIO()
        writer = csv.DictWriter(out, fieldnames=list(value[0]), extrasaction="ignore")
        writer.writeheader()
        writer.writerows(value)
        return out.getvalue().encode()
    return _line(value).encode()




# Deserialisers for the answers that are not JSON, so that schemathesis checks them too:
# each is read as its format and refused (an error the run reports) if it is not one; what
# is handed back is the text, for the schema's `type: string`.


@schemathesis.deserializer("text/csv")
def csv_answer(ctx, response):
    text = response.content.decode("utf-8")
    rows = list(csv.reader(io.StringIO(text)))
    if not rows or not rows[0] or not all(rows[0]):
        raise ValueError("a CSV answer starts with a header row of names")
    width = len(rows[0])
    bad = [i for i, r in enumerate(rows[1:], 2) if len(r) != width]
    if bad:
        raise ValueError(f"CSV rows {bad[:5]} do not have the header's {width} fields")
    return text


@schemathesis.deserializer("application/x-ndjson")
def ndjson_answer(ctx, response):
    text = response.content.decode("utf-8")
    # Lines end at "\n" only: str.splitlines would also split inside a string at U+0085,
    # U+2028 and the like, which JSON carries raw.
    for n, line in enumerate((l for l in text.split("\n") if l), 1):
        item = json.loads(line)
        if not (
            isinstance(item, dict)
            and set(item) == {"id", "status", "body"}
            and isinstance(item["id"], str)
            and isinstance(item["status"], int)
            and 200 <= item["status"] < 600
        ):
            raise ValueError(f"NDJSON line {n} is not a BatchAnswerLine: {line[:200]}")
        if item["status"] >= 400 and not (
            isinstance(item["body"], dict) and {"type", "title", "status"} <= set(item["body"])
        ):
            raise ValueError(f"NDJSON line {n}: a refused item's body is a problem: {line[:200]}")
    return text


@schemathesis.deserializer("application/vnd.apache.arrow.stream")
def arrow_answer(ctx, response):
    data = response.content
    # An IPC stream: messages behind the continuation marker, closed by the end-of-stream one.
    if not (data.startswith(b"\xff\xff\xff\xff") and data.endswith(b"\xff\xff\xff\xff\x00\x00\x00\x00")):
        raise ValueError("not an Arrow IPC stream (continuation and end-of-stream markers)")
    return f"Arrow IPC stream of {len(data)} bytes"


@schemathesis.deserializer("text/html")
def html_answer(ctx, response):
    text = response.content.decode("utf-8")
    if "<html" not in text.lower():
        raise ValueError("not an HTML page")
    return text


# Query parameters that exclude each other, as their descriptions say (OpenAPI cannot state a
# rule between parameters, so the generator is told here): a query with two of a group is
# refused by the service, whether the generator meant it as valid or not.
EXCLUSIVE = {
    "/v1/vehicles/{id}/sumo-vtype": [
        ("grade_percent", "grades_percent"),
        ("altitude_m", "altitude_coefficient"),
        ("friction_coefficient", "surface"),
    ],
    "/v1/vehicles/{id}/trajectory": [
        ("until_time_s", "until_distance_m", "until_speed_kmh"),
        ("altitude_m", "altitude_coefficient"),
        ("friction_coefficient", "surface"),
    ],
}


@schemathesis.hook
def filter_case(ctx, case):
    """Cases that stand for no request a client could send, or that break a rule between
    query parameters which the document states in words only (EXCLUSIVE):

    - any text is an NDJSON body (each line answered on its own, a bad line by its own
      problem+json), so a generated value that is not a string is not sent as a
      "schema-violating" one;
    - a query with two parameters of an EXCLUSIVE group is not sent."""
    if case.media_type == "application/x-ndjson" and not isinstance(case.body, str):
        return False
    query = case.query or {}
    groups = EXCLUSIVE.get(case.operation.path, [])
    return not any(sum(query.get(k) is not None for k in g) > 1 for g in groups)
