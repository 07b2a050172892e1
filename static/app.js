// The dashboard: a client of the public API only (GET /v1/vehicles, POST /v1/trajectories,
// POST /v1/comparisons, POST /v1/sumo/vtype, POST /v1/platoons, POST /v1/queue-discharge).
// The scenario lives in the URL (a view can be shared and reloaded); drawn on first load and on every
// change (debounced), each run numbered, an answer older than the newest request dropped.
"use strict";

const PARAMS = ["power_kw", "efficiency", "mass_kg", "tractive_axle_fraction", "frontal_area_m2", "drag_coefficient"];
const SPECS = ["spec_power_kw", "spec_empty_mass_kg", "spec_body", "spec_width_m", "spec_height_m"];
const FIELDS = ["vehicle", ...PARAMS, "physics", "driven_wheels", "surface", "source", ...SPECS, "grade_kind",
  "grade_percent", "altitude_m", "friction_coefficient", "acceleration_factor", "smoothing_alpha", "dt_s",
  "until_kind", "until_value"];
const COLORS = ["#111111", "#d9480f", "#2b8a3e", "#1971c2", "#c2255c", "#7048e8", "#e8590c", "#0c8599"];
const PANELS = [
  { id: "chart-speed-distance", x: "x_m", y: "speed_kmh", xl: "Distance (m)", yl: "Speed (km/h)" },
  { id: "chart-speed-time", x: "t_s", y: "speed_kmh", xl: "Time (s)", yl: "Speed (km/h)" },
  { id: "chart-accel-distance", x: "x_m", y: "accel_mps2", xl: "Distance (m)", yl: "Acceleration (m/s²)" },
  { id: "chart-accel-time", x: "t_s", y: "accel_mps2", xl: "Time (s)", yl: "Acceleration (m/s²)" },
  { id: "chart-accel-speed", x: "speed_kmh", y: "accel_mps2", xl: "Speed (km/h)", yl: "Acceleration (m/s²)" },
];

const $ = (id) => document.getElementById(id);

// A search box narrows a picker to the cars whose name or id holds its every word (any case);
// the fleet view's picker (fleet.js) too.
function narrow(box, options) {
  box.addEventListener("input", () => {
    const words = box.value.toLowerCase().split(/\s+/).filter(Boolean);
    for (const o of options()) o.hidden = !words.every((w) => `${o.textContent} ${o.value}`.toLowerCase().includes(w));
  });
}
const catalogue = new Map(); // id -> vehicle detail
const pinned = []; // { label, traj }
let shown = null; // { kind: "trajectory"|"comparison", label, data, scenario }
let view = "trajectory"; // what a change re-runs
let seq = 0; // the newest run's number
let inflight = null; // its AbortController
let debounce = null;
const DEBOUNCE_MS = 300;
// For the browser test: the drawn panels, the view, the scenario behind them, runs drawn.
window.__charts = { panels: [], view: null, scenario: null, drawn: 0 };

function num(id) {
  const v = $(id).value.trim();
  return v === "" ? undefined : Number(v);
}

function scenario() {
  const id = $("vehicle").value;
  const vehicle = {};
  const extended = $("physics").value === "extended";
  // The physics a catalogue car runs by its id alone (an inline vehicle: the paper's).
  const own = $("source").value === "specs" ? "paper" : (catalogue.get(id)?.physics ?? "paper");
  if ($("source").value === "specs") {
    // Published specs: the service estimates mass, area, C_d, axle share and η (and says so).
    vehicle.specs = {
      power_kw: num("spec_power_kw"), empty_mass_kg: num("spec_empty_mass_kg"), body: $("spec_body").value,
      width_m: num("spec_width_m"), height_m: num("spec_height_m"), driven_wheels: $("driven_wheels").value || "front",
    };
  } else {
    if (id) vehicle.id = id;
    const base = catalogue.get(id);
    for (const p of PARAMS) {
      const v = num(p);
      if (v === undefined) continue;
      // With a catalogue vehicle, send only what was edited (overrides).
      if (!base || base[p] !== v) vehicle[p] = v;
    }
    if (extended && $("driven_wheels").value) vehicle.driven_wheels = $("driven_wheels").value;
  }
  if ($("physics").value !== own) vehicle.physics = { variant: $("physics").value };
  const grade = $("grade_kind").value === "smart_road"
    ? { kind: "smart_road" }
    : { kind: "constant", grade_percent: num("grade_percent") ?? 0 };
  const road = { grade };
  if (num("altitude_m") !== undefined) road.altitude_m = num("altitude_m");
  if ($("surface").value) road.surface = $("surface").value;
  else if (num("friction_coefficient") !== undefined) road.friction_coefficient = num("friction_coefficient");
  const driver = {};
  if (num("acceleration_factor") !== undefined) driver.acceleration_factor = num("acceleration_factor");
  if (num("smoothing_alpha") !== undefined) driver.smoothing_alpha = num("smoothing_alpha");
  const simulation = {};
  if (num("dt_s") !== undefined) simulation.dt_s = num("dt_s");
  const kind = $("until_kind").value;
  simulation.until = kind === "equilibrium" ? { equilibrium: {} } : { [kind]: num("until_value") ?? null };
  return { vehicle, road, driver, simulation };
}

function label() {
  const id = $("vehicle").value;
  const name = id ? (catalogue.get(id)?.name ?? id) : "custom vehicle";
  const g = $("grade_kind").value === "smart_road" ? "Smart Road" : `${num("grade_percent") ?? 0} %`;
  return `${name}, ${g}`;
}

function saveUrl(view) {
  const q = new URLSearchParams();
  for (const f of FIELDS) {
    const v = $(f).value.trim();
    if (v !== "") q.set(f, v);
  }
  if (view) q.set("view", view);
  history.replaceState(null, "", `${location.pathname}?${q}`);
}

function clearErrors() {
  $("form-error").textContent = "";
  for (const el of document.querySelectorAll("[data-pointer]")) {
    el.removeAttribute("aria-invalid");
    const span = el.parentElement.querySelector(".error");
    if (span) span.textContent = "";
  }
}

// Shows each field error of a problem+json answer next to the field its pointer names.
function showProblem(problem) {
  const errors = problem.errors ?? [];
  let unplaced = errors.length ? [] : [problem.detail ?? problem.title ?? "request failed"];
  for (const raw of errors) {
    // The platoon's leader is the form's vehicle.
    const e = { ...raw, pointer: raw.pointer.replace(/^\/leader(?=\/vehicle)/, "") };
    let el = null;
    for (const cand of document.querySelectorAll("[data-pointer]")) {
      const p = cand.dataset.pointer;
      if (e.pointer === p || e.pointer.startsWith(p + "/")) el = cand;
    }
    if (!el && e.pointer.startsWith("/vehicle")) el = $("vehicle");
    if (!el && e.pointer.startsWith("/simulation")) el = $("until_value");
    if (el) {
      el.setAttribute("aria-invalid", "true");
      el.parentElement.querySelector(".error").textContent = e.detail;
    } else {
      unplaced.push(`${e.pointer}: ${e.detail}`);
    }
  }
  $("form-error").textContent = unplaced.join("; ");
}

// One POST; resolves to { ok, data } (data: the answer, or its problem+json). Throws only on
// abort or when the service does not answer.
async function post(path, body, signal) {
  const res = await fetch(path, { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body), signal });
  const type = res.headers.get("content-type") ?? "";
  const data = type.includes("json") ? await res.json() : await res.text();
  return { ok: res.ok, status: res.status, data };
}

// The loading / error / ready state, shown above the charts and on #results (aria-busy).
function setStatus(state, text) {
  const el = $("status");
  el.dataset.state = state;
  el.textContent = text;
  $("results").setAttribute("aria-busy", state === "loading" ? "true" : "false");
  $("charts").classList.toggle("stale", state === "error");
}

function fmt(v, digits = 1) {
  return v === null || v === undefined || !Number.isFinite(v) ? "—" : v.toFixed(digits);
}

function summaryHtml(t) {
  const s = t.summary;
  const items = [
    ["Equilibrium speed (km/h)", fmt(s.equilibrium_speed_kmh, 2)],
    ["Top speed reached (km/h)", fmt(s.top_speed_kmh, 2)],
    ["0–60 km/h (s)", fmt(s.time_to_60_kmh_s, 2)], ["0–60 km/h (m)", fmt(s.distance_to_60_kmh_m, 1)],
    ["0–100 km/h (s)", fmt(s.time_to_100_kmh_s, 2)], ["0–100 km/h (m)", fmt(s.distance_to_100_kmh_m, 1)],
    ["Peak acceleration (m/s²)", fmt(s.peak_accel_mps2, 3)],
    ["Friction → power limit at (km/h)", fmt(s.crossover_speed_kmh, 1)],
    ["Run", `${s.rows} steps, ${fmt(s.duration_s, 1)} s, ${fmt(s.distance_m, 0)} m`],
    ["Stopped", `${s.stop_reason.replace("_", " ")}: ${s.stop_detail}`],
  ];
  if (t.vehicle?.physics) items.push(["Physics", t.vehicle.physics]);
  // Every value the service estimated (published specs, extended-physics defaults), with its rule.
  for (const [k, e] of Object.entries(t.vehicle?.estimated ?? {})) items.push([`${k} (estimated)`, `${fmt(e.value, 4)} — ${e.rule}`]);
  // Each label with its value in one group: a value never wraps away from its label.
  return `<dl>${items.map(([k, v]) => `<div><dt>${k}</dt><dd>${v}</dd></div>`).join("")}</dl>`;
}

// Series for the dynamics model, split by active limit so that friction- and power-limited
// stretches show in their own colours.
function dynamicsSeries(t, name, colorIndex) {
  const friction = (col) => t[col].map((v, i) => (t.limit[i] === "friction" ? v : null));
  // Engine-limited, shifts included (the extended physics' "shift" rows).
  const engine = (l) => l === "power" || l === "shift";
  const power = (col) => t[col].map((v, i) => (engine(t.limit[i]) || engine(t.limit[i + 1]) ? v : null));
  const split = (col) => ({ friction: friction(col), power: power(col) });
  return [
    { name: `${name} — friction-limited`, color: COLORS[colorIndex % COLORS.length], dash: [6, 3], cols: split, part: "friction", t },
    { name: `${name} — power-limited`, color: COLORS[colorIndex % COLORS.length], dash: null, cols: split, part: "power", t },
  ];
}

function draw(series) {
  for (const u of window.__charts.panels) u.destroy();
  window.__charts.panels = [];
  for (const panel of PANELS) {
    const el = $(panel.id);
    el.innerHTML = "";
    const sets = series.map((s) => {
      const x = s.t[panel.x];
      const y = s.cols ? s.cols(panel.y)[s.part] : s.t[panel.y];
      // uPlot wants ascending x: order the points (speeds may fall on a downhill).
      const idx = x.map((_, i) => i).filter((i) => Number.isFinite(x[i])).sort((a, b) => x[a] - x[b]);
      return [idx.map((i) => x[i]), idx.map((i) => (y[i] === null || !Number.isFinite(y[i]) ? null : y[i]))];
    });
    const data = uPlot.join(sets);
    const yMax = panel.y === "accel_mps2" ? Math.min(8, Math.max(1, ...series.flatMap((s) => (s.cols ? s.cols(panel.y)[s.part] : s.t[panel.y]).filter((v) => v !== null && Number.isFinite(v))))) : null;
    const opts = {
      width: Math.max(280, el.clientWidth),
      height: 260,
      scales: { x: { time: false }, y: yMax ? { range: [Math.min(0, ...series.flatMap((s) => s.t[panel.y].filter((v) => v !== null && Number.isFinite(v)))), yMax * 1.05] } : {} },
      axes: [{ label: panel.xl }, { label: panel.yl }],
      legend: { show: true, live: false },
      series: [{ label: panel.xl }, ...series.map((s) => ({ label: s.name, stroke: s.color, width: s.width ?? 2, dash: s.dash ?? undefined, spanGaps: true }))],
    };
    window.__charts.panels.push(new uPlot(opts, data, el));
  }
}

function traceOf(cols) {
  return { t_s: cols.t_s, x_m: cols.x_m, speed_kmh: cols.speed_kmh, accel_mps2: cols.accel_mps2 };
}

function showTrajectory(t, lbl) {
  $("view-title").textContent = `Dynamics model: ${lbl}`;
  $("summary").innerHTML = summaryHtml(t);
  $("tables").innerHTML = pinned.length ? `<p>Overlaid: ${pinned.map((p) => p.label).join("; ")}</p>` : "";
  const series = [];
  pinned.forEach((p, i) => series.push(...dynamicsSeries(p.traj, p.label, i + 1)));
  // The current run last, so that it is drawn on top of the kept ones.
  series.push(...dynamicsSeries(t, lbl, 0));
  draw(series);
}

function table(head, rows) {
  return `<div class="tables-wrap"><table><thead><tr>${head.map((h) => `<th scope="col">${h}</th>`).join("")}</tr></thead><tbody>${rows
    .map((r) => `<tr>${r.map((c, i) => (i === 0 ? `<th scope="row">${c}</th>` : `<td${typeof c === "string" && c.length > 12 ? ' class="text"' : ""}>${c}</td>`)).join("")}</tr>`)
    .join("")}</tbody></table></div>`;
}

function showComparison(c, lbl) {
  $("view-title").textContent = `Five models: ${lbl} (reference: ${c.reference.replace("_", " ")})`;
  $("summary").innerHTML = "";
  // The closed forms first, the dynamics model last: drawn on top, black and wider.
  const withTrace = c.models.filter((m) => m.trajectory);
  const closed = withTrace.filter((m) => m.model !== "dynamics");
  const dyn = withTrace.filter((m) => m.model === "dynamics");
  const series = [
    ...closed.map((m, i) => ({ name: m.model.replace("_", " "), color: COLORS[i + 1], t: traceOf(m.trajectory) })),
    ...dyn.map((m) => ({ name: "dynamics model", color: COLORS[0], width: 3.5, t: traceOf(m.trajectory) })),
  ];
  draw(series);
  const params = c.models.map((m) => [m.model.replace("_", " "), m.calibration,
    Object.entries(m.parameters).map(([k, v]) => `${k} = ${Math.abs(v) >= 100 ? v.toFixed(1) : v.toPrecision(4)}`).join(", "),
    m.valid ? "yes" : `no: ${m.note ?? ""}`]);
  const fits = c.models.map((m) => [m.model.replace("_", " "),
    ...(m.fit ? [fmt(m.fit.speed_distance_kmh, 2), fmt(m.fit.speed_time_kmh, 2), fmt(m.fit.accel_speed_mps2, 3), fmt(m.fit.accel_time_mps2, 3), fmt(m.fit.accel_distance_mps2, 3)] : ["—", "—", "—", "—", "—"])]);
  $("tables").innerHTML = `<h3>Fitted parameters</h3>${table(["model", "calibration", "parameters", "in its domain"], params)}
    <h3>RMSE against the reference, in the paper's five domains</h3>${table(["model", "speed–distance (km/h)", "speed–time (km/h)", "accel–speed (m/s²)", "accel–time (m/s²)", "accel–distance (m/s²)"], fits)}`;
}

// The platoon: the form's vehicle stopped at the line until 1 s, then at its maximum up to
// 50 km/h, five catalogue cars behind it at jam spacing; on the form's road.
const PLATOON = ["geo-metro-1996", "honda-accord-1998", "ford-windstar-1998", "chevrolet-s10-1995", "bmw-740i-1995"];

function platoonBody(sc) {
  return {
    leader: { kind: "stopped", until_s: 1, vehicle: sc.vehicle, desired_speed_kmh: 50 },
    followers: PLATOON.map((id) => ({ vehicle: { id } })),
    road: sc.road,
    duration_s: 40,
  };
}

// The queue: twelve of the form's vehicle, on the level, the form's grade and 6 %.
function queueBody(sc) {
  const g = sc.road.grade.kind === "constant" ? sc.road.grade.grade_percent : 3;
  const grades = [...new Set([0, g, 6])].sort((a, b) => a - b);
  const road = { ...sc.road };
  delete road.grade;
  const body = { vehicle: sc.vehicle, count: 12, grades_percent: grades, road };
  if (sc.driver.acceleration_factor !== undefined) body.driver = { acceleration_factor: sc.driver.acceleration_factor };
  return body;
}

function lineChart(id, xLabel, yLabel, xs, series) {
  const el = $(id);
  el.innerHTML = "";
  const opts = {
    width: Math.max(280, el.clientWidth),
    height: 260,
    scales: { x: { time: false } },
    axes: [{ label: xLabel }, { label: yLabel }],
    legend: { show: true, live: false },
    series: [{ label: xLabel }, ...series.map((s, i) => ({ label: s.name, stroke: COLORS[i % COLORS.length], width: 2, points: s.points ? { show: true } : { show: false } }))],
  };
  return new uPlot(opts, [xs, ...series.map((s) => s.y)], el);
}

function showFollowing(kind, data, lbl) {
  for (const u of window.__charts.following ?? []) u.destroy();
  window.__charts.following = [];
  $("summary").innerHTML = "";
  if (kind === "platoon") {
    $("view-title").textContent = `Platoon: ${lbl} leading five cars`;
    const name = (v, i) => (i === 0 ? `leader (${v.vehicle?.id ?? "profile"})` : `${i}: ${v.vehicle.id}`);
    const xs = data.t_s;
    window.__charts.following.push(lineChart("chart-time-space", "Time (s)", "Position (m)", xs, data.vehicles.map((v, i) => ({ name: name(v, i), y: v.x_m }))));
    window.__charts.following.push(lineChart("chart-platoon-speed", "Time (s)", "Speed (km/h)", xs, data.vehicles.map((v, i) => ({ name: name(v, i), y: v.speed_kmh }))));
    // Only the panels this view fills: the queue's headways are hidden until a queue runs.
    for (const [id, shown] of [["chart-time-space", true], ["chart-platoon-speed", true], ["chart-headways", false]]) {
      $(id).closest("figure").hidden = !shown;
    }
    $("chart-headways").innerHTML = "";
    const rows = data.vehicles.slice(1).map((v, i) => [name(v, i + 1), fmt(v.min_spacing_m, 2), fmt(v.peak_decel_mps2, 2),
      `${v.steps_by_constraint.car_following} / ${v.steps_by_constraint.dynamics} / ${v.steps_by_constraint.collision}`]);
    $("tables").innerHTML = `<h3>Followers</h3>${table(["vehicle", "least spacing (m)", "peak deceleration (m/s²)", "steps: car following / dynamics / collision"], rows)}`;
  } else {
    $("view-title").textContent = `Queue discharge: twelve × ${lbl}`;
    const xs = data.results[0].headways_s.map((_, i) => i + 1);
    window.__charts.following.push(lineChart("chart-headways", "Queue position", "Headway (s)", xs, data.results.map((r) => ({ name: `${r.grade_percent} %`, y: r.headways_s, points: true }))));
    // No empty panel: the platoon's two are hidden in this view.
    for (const [id, shown] of [["chart-time-space", false], ["chart-platoon-speed", false], ["chart-headways", true]]) {
      $(id).closest("figure").hidden = !shown;
      if (!shown) $(id).innerHTML = "";
    }
    const rows = data.results.map((r) => [`${r.grade_percent} %`, fmt(r.saturation_headway_s, 3), fmt(r.saturation_flow_veh_per_h, 0),
      fmt(r.start_up_lost_time_s, 2), fmt(r.flow_ratio, 3), fmt(r.hcm_grade_factor, 3)]);
    $("tables").innerHTML = `<h3>Saturation flow by grade, next to the HCM's 1 − G/200</h3>${table(["grade", "saturation headway (s)", "saturation flow (veh/h)", "start-up lost time (s)", "flow / level", "HCM factor"], rows)}`;
  }
}

const ENDPOINTS = { trajectory: "/v1/trajectories", comparison: "/v1/comparisons", platoon: "/v1/platoons", queue: "/v1/queue-discharge" };

// Runs the current view for the current form. Only the newest run may draw: an older one is
// aborted, and an answer that arrives after a newer request is dropped.
async function run(which = view) {
  view = which;
  clearTimeout(debounce);
  const my = ++seq;
  if (inflight) inflight.abort();
  inflight = new AbortController();
  clearErrors();
  saveUrl(view);
  const sc = scenario();
  const lbl = label();
  const following = view === "platoon" || view === "queue";
  setStatus("loading", { comparison: "Computing the five models…", platoon: "Computing the platoon…", queue: "Discharging the queue…" }[view] ?? "Computing the trajectory…");
  const body = view === "platoon" ? platoonBody(sc) : view === "queue" ? queueBody(sc) : sc;
  let res;
  try {
    res = await post(ENDPOINTS[view], body, inflight.signal);
  } catch (e) {
    if (my === seq) setStatus("error", e.name === "AbortError" ? "" : `The service did not answer: ${e.message}`);
    return;
  }
  if (my !== seq) return; // a newer run was started meanwhile: this answer is stale
  if (!res.ok) {
    showProblem(res.data);
    setStatus("error", "Not updated: the answer below is for the last valid input. " + ($("form-error").textContent ? "" : "See the highlighted fields."));
    return;
  }
  $("charts").hidden = following;
  $("following").hidden = !following;
  if (view === "comparison") showComparison(res.data, lbl);
  else if (following) showFollowing(view, res.data, lbl);
  else showTrajectory(res.data, lbl);
  shown = { kind: view, label: lbl, data: res.data, scenario: sc };
  Object.assign(window.__charts, { view, scenario: sc, drawn: window.__charts.drawn + 1 });
  setStatus("ready", `${lbl}: up to date.`);
}

// Every change re-runs after a pause in typing.
function scheduleRun() {
  clearTimeout(debounce);
  debounce = setTimeout(() => run(), DEBOUNCE_MS);
}

// The vType of what is shown (constant grade only: SUMO applies one profile on any slope).
async function downloadSumo() {
  clearErrors();
  const sc = scenario();
  const body = { vehicle: sc.vehicle, road: sc.road };
  if (sc.driver.acceleration_factor !== undefined) body.driver = { acceleration_factor: sc.driver.acceleration_factor };
  const res = await post("/v1/sumo/vtype", body);
  if (!res.ok) {
    showProblem(res.data);
    return;
  }
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([res.data], { type: "application/xml" }));
  a.download = `${sc.vehicle.id ?? "vehicle"}.vtype.xml`;
  a.click();
  URL.revokeObjectURL(a.href);
  window.__charts.sumo = res.data;
}

function downloadCsv() {
  if (!shown) return;
  let csv;
  if (shown.kind === "trajectory") {
    const t = shown.data;
    const cols = ["t_s", "x_m", "speed_kmh", "accel_mps2", "grade_percent", "tractive_force_n", "aero_resistance_n", "rolling_resistance_n", "grade_resistance_n", "limit"];
    csv = [cols.join(","), ...t.t_s.map((_, i) => cols.map((c) => t[c][i]).join(","))].join("\n");
  } else {
    const rows = ["model,t_s,x_m,speed_kmh,accel_mps2"];
    for (const m of shown.data.models) {
      if (!m.trajectory) continue;
      const k = m.trajectory;
      k.t_s.forEach((_, i) => rows.push([m.model, k.t_s[i], k.x_m[i], k.speed_kmh[i], k.accel_mps2[i] ?? ""].join(",")));
    }
    csv = rows.join("\n");
  }
  const a = document.createElement("a");
  a.href = URL.createObjectURL(new Blob([csv + "\n"], { type: "text/csv" }));
  a.download = `accel-profiles-${shown.kind}.csv`;
  a.click();
  URL.revokeObjectURL(a.href);
}

async function fillVehicle(id) {
  if (!id) return;
  if (!catalogue.has(id)) {
    const res = await fetch(`/v1/vehicles/${encodeURIComponent(id)}`);
    if (!res.ok) return;
    catalogue.set(id, await res.json());
  }
  const v = catalogue.get(id);
  for (const p of PARAMS) $(p).value = v[p];
  // Its own physics, drive and μ, as the API takes {"vehicle": {"id": …}} (scenario() sends what differs).
  $("physics").value = v.physics;
  for (const f of ["driven_wheels", "surface", "friction_coefficient"]) $(f).value = "";
  $("friction_coefficient").placeholder = v.physics === "extended" ? "1.1 (dry: this car's default)" : "0.6 (the paper's default)";
}

async function init() {
  // A phone: the answer first (style.css), the inputs folded until asked for.
  if (window.matchMedia("(max-width: 820px)").matches) $("inputs").open = false;
  setStatus("loading", "Loading the catalogue…");
  const res = await fetch("/v1/vehicles");
  const list = await res.json();
  // Grouped: the paper's Table 1, then today's combustion and electric cars (their own physics).
  const groups = new Map([["paper", "The paper's Table 1 (1995–2001)"], ["ice", "Combustion cars, published specs"],
    ["bev", "Electric cars, published specs"]]);
  const optgroups = new Map();
  for (const [key, label] of groups) {
    const g = document.createElement("optgroup");
    g.label = label;
    optgroups.set(key, g);
    $("vehicle").append(g);
  }
  for (const v of list.vehicles) {
    const o = document.createElement("option");
    o.value = v.id;
    const published = v.published_t0_100_s ? `, 0–100 ${v.published_t0_100_s} s published` : "";
    o.textContent = `${v.name} (${v.power_kw.toFixed(0)} kW, ${v.mass_kg.toFixed(0)} kg${published})`;
    optgroups.get(v.physics === "paper" ? "paper" : v.powertrain).append(o);
  }
  narrow($("vehicle-search"), () => $("vehicle").querySelectorAll("optgroup option"));
  const q = new URLSearchParams(location.search);
  $("vehicle").value = q.get("vehicle") ?? "dodge-intrepid-1995";
  await fillVehicle($("vehicle").value);
  for (const f of FIELDS) if (q.has(f) && f !== "vehicle") $(f).value = q.get(f);
  $("vehicle").addEventListener("change", async () => { await fillVehicle($("vehicle").value); run(); });
  $("grade_kind").addEventListener("change", () => {
    const smart = $("grade_kind").value === "smart_road";
    $("grade_percent").disabled = smart;
    if (smart && (num("altitude_m") ?? 0) === 0) $("altitude_m").value = 600; // the Smart Road's altitude
  });
  $("grade_percent").disabled = $("grade_kind").value === "smart_road";
  for (const f of FIELDS) {
    if (f === "vehicle") continue;
    $(f).addEventListener("input", scheduleRun);
    $(f).addEventListener("change", scheduleRun);
  }
  $("scenario").addEventListener("submit", (e) => { e.preventDefault(); run("trajectory"); });
  $("compare").addEventListener("click", () => run("comparison"));
  $("platoon").addEventListener("click", () => run("platoon"));
  $("queue").addEventListener("click", () => run("queue"));
  $("pin").addEventListener("click", () => {
    if (shown?.kind === "trajectory") {
      pinned.push({ label: shown.label, traj: shown.data });
      $("tables").innerHTML = `<p>Kept for overlay: ${pinned.map((p) => p.label).join("; ")}. Change the scenario: it is drawn over them.</p>`;
    }
  });
  $("clear").addEventListener("click", () => { pinned.length = 0; if (shown?.kind === "trajectory") run(); });
  $("csv").addEventListener("click", downloadCsv);
  $("sumo").addEventListener("click", downloadSumo);
  new ResizeObserver(() => {
    for (const [i, u] of window.__charts.panels.entries()) u.setSize({ width: Math.max(280, $(PANELS[i].id).clientWidth), height: 260 });
  }).observe($("charts"));
  window.__charts.ready = true;
  // The fleet view is fleet.js's.
  if (q.get("view") === "fleet") return;
  // First load: the URL's view, or the default scenario's trajectory, drawn without a click.
  await run(ENDPOINTS[q.get("view")] ? q.get("view") : "trajectory");
}

init().catch((e) => setStatus("error", `The page could not start: ${e}`));
