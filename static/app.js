// The dashboard: a client of the public API only (GET /v1/vehicles, POST /v1/trajectories,
// POST /v1/comparisons). The scenario lives in the URL, so a view can be shared and reloaded.
"use strict";

const PARAMS = ["power_kw", "efficiency", "mass_kg", "tractive_axle_fraction", "frontal_area_m2", "drag_coefficient"];
const FIELDS = ["vehicle", ...PARAMS, "grade_kind", "grade_percent", "altitude_m", "friction_coefficient",
  "acceleration_factor", "smoothing_alpha", "dt_s", "until_kind", "until_value"];
const COLORS = ["#111111", "#d9480f", "#2b8a3e", "#1971c2", "#c2255c", "#7048e8", "#e8590c", "#0c8599"];
const PANELS = [
  { id: "chart-speed-distance", x: "x_m", y: "speed_kmh", xl: "Distance (m)", yl: "Speed (km/h)" },
  { id: "chart-speed-time", x: "t_s", y: "speed_kmh", xl: "Time (s)", yl: "Speed (km/h)" },
  { id: "chart-accel-distance", x: "x_m", y: "accel_mps2", xl: "Distance (m)", yl: "Acceleration (m/s²)" },
  { id: "chart-accel-time", x: "t_s", y: "accel_mps2", xl: "Time (s)", yl: "Acceleration (m/s²)" },
  { id: "chart-accel-speed", x: "speed_kmh", y: "accel_mps2", xl: "Speed (km/h)", yl: "Acceleration (m/s²)" },
];

const $ = (id) => document.getElementById(id);
const catalogue = new Map(); // id -> vehicle detail
const pinned = []; // { label, traj }
let shown = null; // { kind: "trajectory"|"comparison", label, data }
window.__charts = { panels: [], view: null };

function num(id) {
  const v = $(id).value.trim();
  return v === "" ? undefined : Number(v);
}

function scenario() {
  const id = $("vehicle").value;
  const vehicle = {};
  if (id) vehicle.id = id;
  const base = catalogue.get(id);
  for (const p of PARAMS) {
    const v = num(p);
    if (v === undefined) continue;
    // With a catalogue vehicle, send only what was edited (overrides).
    if (!base || base[p] !== v) vehicle[p] = v;
  }
  const grade = $("grade_kind").value === "smart_road"
    ? { kind: "smart_road" }
    : { kind: "constant", grade_percent: num("grade_percent") ?? 0 };
  const road = { grade };
  if (num("altitude_m") !== undefined) road.altitude_m = num("altitude_m");
  if (num("friction_coefficient") !== undefined) road.friction_coefficient = num("friction_coefficient");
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
  for (const e of errors) {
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

async function call(path, body) {
  const res = await fetch(path, { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body) });
  const data = await res.json();
  if (!res.ok) {
    showProblem(data);
    return null;
  }
  return data;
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
  return `<dl>${items.map(([k, v]) => `<dt>${k}</dt><dd>${v}</dd>`).join("")}</dl>`;
}

// Series for the dynamics model, split by active limit so that friction- and power-limited
// stretches show in their own colours.
function dynamicsSeries(t, name, colorIndex) {
  const friction = (col) => t[col].map((v, i) => (t.limit[i] === "friction" ? v : null));
  const power = (col) => t[col].map((v, i) => (t.limit[i] === "power" || t.limit[i + 1] === "power" ? v : null));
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
      legend: { show: panel.id === "chart-speed-time" || series.length <= 4 },
      series: [{ label: panel.xl }, ...series.map((s) => ({ label: s.name, stroke: s.color, width: 2, dash: s.dash ?? undefined, spanGaps: true }))],
    };
    window.__charts.panels.push(new uPlot(opts, data, el));
  }
}

function traceOf(cols) {
  return { t_s: cols.t_s, x_m: cols.x_m, speed_kmh: cols.speed_kmh, accel_mps2: cols.accel_mps2 };
}

async function runTrajectory() {
  clearErrors();
  saveUrl("trajectory");
  const t = await call("/v1/trajectories", scenario());
  if (!t) return;
  shown = { kind: "trajectory", label: label(), data: t };
  $("view-title").textContent = `Dynamics model: ${label()}`;
  $("summary").innerHTML = summaryHtml(t);
  $("tables").innerHTML = pinned.length ? `<p>Overlaid: ${pinned.map((p) => p.label).join("; ")}</p>` : "";
  const series = [];
  pinned.forEach((p, i) => series.push(...dynamicsSeries(p.traj, p.label, i + 1)));
  series.unshift(...dynamicsSeries(t, label(), 0));
  draw(series);
  window.__charts.view = "trajectory";
}

function table(head, rows) {
  return `<div class="tables-wrap"><table><thead><tr>${head.map((h) => `<th scope="col">${h}</th>`).join("")}</tr></thead><tbody>${rows
    .map((r) => `<tr>${r.map((c, i) => (i === 0 ? `<th scope="row">${c}</th>` : `<td${typeof c === "string" && c.length > 12 ? ' class="text"' : ""}>${c}</td>`)).join("")}</tr>`)
    .join("")}</tbody></table></div>`;
}

async function runComparison() {
  clearErrors();
  saveUrl("comparison");
  const c = await call("/v1/comparisons", scenario());
  if (!c) return;
  shown = { kind: "comparison", label: label(), data: c };
  $("view-title").textContent = `Five models: ${label()} (reference: ${c.reference.replace("_", " ")})`;
  $("summary").innerHTML = "";
  const series = c.models.filter((m) => m.trajectory).map((m, i) => ({ name: m.model.replace("_", " "), color: COLORS[i], t: traceOf(m.trajectory) }));
  draw(series);
  const params = c.models.map((m) => [m.model.replace("_", " "), m.calibration,
    Object.entries(m.parameters).map(([k, v]) => `${k} = ${Math.abs(v) >= 100 ? v.toFixed(1) : v.toPrecision(4)}`).join(", "),
    m.valid ? "yes" : `no: ${m.note ?? ""}`]);
  const fits = c.models.map((m) => [m.model.replace("_", " "),
    ...(m.fit ? [fmt(m.fit.speed_distance_kmh, 2), fmt(m.fit.speed_time_kmh, 2), fmt(m.fit.accel_speed_mps2, 3), fmt(m.fit.accel_time_mps2, 3), fmt(m.fit.accel_distance_mps2, 3)] : ["—", "—", "—", "—", "—"])]);
  $("tables").innerHTML = `<h3>Fitted parameters</h3>${table(["model", "calibration", "parameters", "in its domain"], params)}
    <h3>RMSE against the reference, in the paper's five domains</h3>${table(["model", "speed–distance (km/h)", "speed–time (km/h)", "accel–speed (m/s²)", "accel–time (m/s²)", "accel–distance (m/s²)"], fits)}`;
  window.__charts.view = "comparison";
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
}

async function init() {
  const res = await fetch("/v1/vehicles");
  const list = await res.json();
  for (const v of list.vehicles) {
    const o = document.createElement("option");
    o.value = v.id;
    o.textContent = `${v.name} (${v.power_kw} kW, ${v.mass_kg} kg)`;
    $("vehicle").append(o);
  }
  const q = new URLSearchParams(location.search);
  $("vehicle").value = q.get("vehicle") ?? "dodge-intrepid-1995";
  await fillVehicle($("vehicle").value);
  for (const f of FIELDS) if (q.has(f) && f !== "vehicle") $(f).value = q.get(f);
  $("vehicle").addEventListener("change", () => fillVehicle($("vehicle").value));
  $("grade_kind").addEventListener("change", () => {
    const smart = $("grade_kind").value === "smart_road";
    $("grade_percent").disabled = smart;
    if (smart && (num("altitude_m") ?? 0) === 0) $("altitude_m").value = 600; // the Smart Road's altitude
  });
  $("grade_percent").disabled = $("grade_kind").value === "smart_road";
  $("scenario").addEventListener("submit", (e) => { e.preventDefault(); runTrajectory(); });
  $("compare").addEventListener("click", runComparison);
  $("pin").addEventListener("click", () => {
    if (shown?.kind === "trajectory") {
      pinned.push({ label: shown.label, traj: shown.data });
      $("tables").innerHTML = `<p>Kept for overlay: ${pinned.map((p) => p.label).join("; ")}. Change the scenario and run again.</p>`;
    }
  });
  $("clear").addEventListener("click", () => { pinned.length = 0; $("tables").innerHTML = ""; });
  $("csv").addEventListener("click", downloadCsv);
  new ResizeObserver(() => {
    for (const [i, u] of window.__charts.panels.entries()) u.setSize({ width: Math.max(280, $(PANELS[i].id).clientWidth), height: 260 });
  }).observe($("charts"));
  const view = q.get("view");
  if (view === "comparison") await runComparison();
  else if (view === "trajectory") await runTrajectory();
  window.__charts.ready = true;
}

init().catch((e) => { $("form-error").textContent = `the page could not start: ${e}`; });
