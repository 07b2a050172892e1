// Every JSON operation of the service called through a client generated from its OpenAPI
// document (openapi-typescript) and openapi-fetch, type-checked under `strict`: each answer
// is read as its one documented shape, with no narrowing written by hand.
//
//   node out/check.js BASE_URL   (tests/typescript.sh generates, compiles and runs it)

import createClient from "openapi-fetch";
import type { paths } from "./generated/schema.js";

const base = process.argv[2] ?? "http://127.0.0.1:8080";
const client = createClient<paths, "application/json">({ baseUrl: base });

const called = new Set<string>();

/** The answer's body, or a thrown error naming the call and its status. */
function ok<T>(what: string, r: { data?: T; error?: unknown; response: Response }): T {
  called.add(what.split(" (")[0] ?? what);
  if (r.data === undefined || !r.response.ok) {
    throw new Error(`${what}: ${r.response.status} ${JSON.stringify(r.error)}`);
  }
  return r.data;
}

function expect(what: string, cond: boolean): void {
  if (!cond) {
    throw new Error(`FAIL ${what}`);
  }
}

function near(a: number, b: number, tol: number): boolean {
  return Math.abs(a - b) <= tol;
}

const health = ok("GET /healthz", await client.GET("/healthz"));
expect("health counts the catalogue", health.vehicles > 13);
const ready = ok("GET /readyz", await client.GET("/readyz"));
expect("ready", ready.status === health.status);
const doc = ok("GET /openapi.json", await client.GET("/openapi.json"));
expect("the document is an OpenAPI 3.1 one", String(doc["openapi"]).startsWith("3.1"));

// The catalogue, filtered and paged: two pages of electric cars, none twice.
const page = ok(
  "GET /v1/vehicles",
  await client.GET("/v1/vehicles", { params: { query: { powertrain: "bev", limit: 5 } } }),
);
expect("five electric cars", page.vehicles.length === 5 && page.vehicles.every((v) => v.powertrain === "bev"));
const cursor = page.next_cursor;
expect("a next page", typeof cursor === "string");
const next = ok(
  "GET /v1/vehicles (next page)",
  await client.GET("/v1/vehicles", {
    params: { query: { powertrain: "bev", limit: 5, cursor: cursor ?? "" } },
  }),
);
const seen = new Set(page.vehicles.map((v) => v.id));
expect("the next page is new", next.vehicles.every((v) => !seen.has(v.id)));

const id = "honda-accord-1998";
const detail = ok("GET /v1/vehicles/{id}", await client.GET("/v1/vehicles/{id}", { params: { path: { id } } }));
expect("the detail is the paper's car", detail.id === id && detail.powertrain === "ice");

// One run three ways: its columns by GET and by POST, its summary alone.
const until = { until: { speed_kmh: 100 } };
const byGet = ok(
  "GET /v1/vehicles/{id}/trajectory",
  await client.GET("/v1/vehicles/{id}/trajectory", {
    params: { path: { id }, query: { until_speed_kmh: 100 } },
  }),
);
const run = ok(
  "POST /v1/trajectories",
  await client.POST("/v1/trajectories", { body: { vehicle: { id }, simulation: until } }),
);
const last = run.speed_kmh[run.speed_kmh.length - 1] ?? 0;
expect("the run reaches 100 km/h", last >= 100 && run.summary.stop_reason === byGet.summary.stop_reason);
expect("GET and POST are one run", byGet.t_s.length === run.t_s.length);
const summary = ok(
  "POST /v1/trajectories/summary",
  await client.POST("/v1/trajectories/summary", {
    params: { query: { speeds_kmh: "100" } },
    body: { vehicle: { id } },
  }),
);
const t100 = summary.to_speeds[0]?.time_s;
expect("the summary's 0–100 is the run's", t100 === run.summary.time_to_100_kmh_s);

// The equilibrium speed on a flat road is the catalogue's figure for it.
const eq = ok("POST /v1/equilibrium", await client.POST("/v1/equilibrium", { body: { vehicle: { id } } }));
expect(
  "the equilibrium is the catalogue's flat-road speed",
  near(eq.equilibrium_speed_kmh, detail.flat_road_equilibrium_speed_kmh, 0.5),
);

const poly = ok(
  "POST /v1/polynomial/calibration",
  await client.POST("/v1/polynomial/calibration", { body: { uf_kmh: 150, xf_m: 1500, tf_s: 60 } }),
);
expect("the polynomial's rho is in (0, 1)", poly.rho > 0 && poly.rho < 1 && poly.uf_kmh === 150);

const cmp = ok(
  "POST /v1/comparisons",
  await client.POST("/v1/comparisons", { body: { vehicle: { id }, simulation: { until: { time_s: 40 } } } }),
);
expect("the comparison has its models", cmp.models.length >= 4);

const platoon = ok(
  "POST /v1/platoons",
  await client.POST("/v1/platoons", {
    body: {
      leader: { kind: "stopped", until_s: 2, vehicle: { id }, desired_speed_kmh: 50 },
      followers: [{ vehicle: { id: "geo-metro-1996" } }],
      duration_s: 20,
    },
  }),
);
expect("a leader and a follower", platoon.vehicles.length === 2);

const queue = ok(
  "POST /v1/queue-discharge",
  await client.POST("/v1/queue-discharge", {
    body: { vehicle: { id: "geo-metro-1996" }, count: 12, grades_percent: [0, 3] },
  }),
);
const flat = queue.results[0];
const uphill = queue.results[1];
expect(
  "a queue discharges more slowly uphill",
  flat !== undefined && uphill !== undefined && uphill.saturation_flow_veh_per_h < flat.saturation_flow_veh_per_h,
);

const cal = ok(
  "POST /v1/calibrations",
  await client.POST("/v1/calibrations", {
    body: {
      vehicle: { id: "dodge-intrepid-1995", efficiency: 0.8 },
      observations: { t_s: [0, 2, 4, 6, 8, 10], speed_kmh: [0, 22.2, 44.2, 62.8, 76.6, 87.8] },
      parameters: ["efficiency"],
    },
  }),
);
expect("the fit improves", cal.after.residual_rmse < cal.before.residual_rmse);

// The batch answers NDJSON (one JSON line per call): read as text.
const batch = await client.POST("/v1/batch", {
  body: { requests: [{ id: "a", url: "/v1/equilibrium", body: { vehicle: { id } } }] },
  parseAs: "text",
});
called.add("POST /v1/batch");
const line = JSON.parse(String(batch.data).trim()) as { id: string; status: number };
expect("the batch's one line", batch.response.ok && line.id === "a" && line.status === 200);

// A refusal is problem+json, with the field named.
const bad = await client.POST("/v1/equilibrium", { body: { vehicle: { id, mass_kg: -1 } } });
expect(
  "a negative mass is refused as problem+json",
  bad.response.status === 422 && bad.response.headers.get("content-type") === "application/problem+json",
);

// The SUMO vType is XML, asked for with a JSON body: read as text.
const vtype = await client.POST("/v1/sumo/vtype", { body: { vehicle: { id } }, parseAs: "text" });
called.add("POST /v1/sumo/vtype");
expect("a SUMO vType", vtype.response.ok && String(vtype.data).includes("<vType "));

// Every operation of the document with a JSON body or a JSON answer was called.
type Operation = { requestBody?: { content?: object }; responses?: Record<string, { content?: object }> };
const json = (content?: object) => content !== undefined && "application/json" in content;
const operations = Object.entries(doc["paths"] as Record<string, Record<string, Operation>>).flatMap(
  ([path, item]) =>
    Object.entries(item)
      .filter(([, op]) => json(op.requestBody?.content) || Object.values(op.responses ?? {}).some((r) => json(r.content)))
      .map(([method]) => `${method.toUpperCase()} ${path}`),
);
const missing = operations.filter((op) => !called.has(op));
expect(`every JSON operation called (missing: ${missing.join(", ")})`, missing.length === 0);
console.log(`typescript client: ${called.size} JSON operations called, each answer read as its one shape`);
