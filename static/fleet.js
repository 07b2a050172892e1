// The fleet view (?view=fleet): a fleet table in (pasted, uploaded, or catalogue cars picked),
// each car's predicted 0–100 km/h with its 80 % interval as a sorted dot-and-whisker chart
// beside the published time where known, predicted against published, and downloads of the
// answer (CSV) and of the fleet's SUMO vTypeDistribution. A client of the public API only.
(() => {
  if (new URLSearchParams(location.search).get("view") !== "fleet") return;
  const $ = (id) => document.getElementById(id);
  const SVG = "http://www.w3.org/2000/svg";
  const MAX_PICKED = 50;
  document.body.classList.add("fleet-mode");
  $("fleet").hidden = false;
  window.__fleet = { drawn: 0, cars: [] };

  // A CSV table as rows of cells (quoted cells with commas and doubled quotes allowed).
  function parseCsv(text) {
    const rows = [];
    let row = [], cell = "", quoted = false;
    for (let i = 0; i < text.length; i++) {
      const c = text[i];
      if (quoted) {
        if (c === '"' && text[i + 1] === '"') { cell += '"'; i++; } else if (c === '"') quoted = false; else cell += c;
      } else if (c === '"') quoted = true;
      else if (c === ",") { row.push(cell); cell = ""; }
      else if (c === "\n" || c === "\r") {
        if (c === "\r" && text[i + 1] === "\n") i++;
        row.push(cell); rows.push(row); row = []; cell = "";
      } else cell += c;
    }
    if (cell !== "" || row.length) { row.push(cell); rows.push(row); }
    return rows.filter((r) => r.some((x) => x.trim() !== ""));
  }
  const records = (text) => {
    const [head, ...rest] = parseCsv(text);
    return rest.map((r) => Object.fromEntries(head.map((h, i) => [h.trim(), (r[i] ?? "").trim()])));
  };
  const number = (s) => (s === undefined || s === "" ? null : Number(s));

  function status(text, error = false) {
    $("fleet-status").textContent = text;
    $("fleet-status").dataset.state = error ? "error" : "ok";
  }

  function link(id, blob) {
    const a = $(id);
    if (a.href) URL.revokeObjectURL(a.href);
    a.href = URL.createObjectURL(blob);
    a.hidden = false;
  }

  function el(name, attrs, parent) {
    const e = document.createElementNS(SVG, name);
    for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
    parent.append(e);
    return e;
  }

  // Whole seconds from lo to hi, about eight of them.
  function ticks(lo, hi) {
    const step = Math.max(1, Math.round((hi - lo) / 8)), out = [];
    for (let v = lo; v <= hi; v += step) out.push(v);
    return out;
  }

  // Sorted by prediction: the interval as a whisker, the prediction a dot, the published a diamond.
  function dots(cars) {
    const box = $("fleet-dots");
    box.innerHTML = "";
    const width = Math.max(300, box.clientWidth), row = 18, left = 170, top = 24;
    const height = top + row * cars.length + 30;
    const values = cars.flatMap((c) => [c.low, c.high, c.t, c.published]).filter((v) => v !== null);
    const lo = Math.floor(Math.min(...values)), hi = Math.ceil(Math.max(...values));
    const x = (v) => left + ((v - lo) / Math.max(hi - lo, 1)) * (width - left - 16);
    const svg = el("svg", { width, height, role: "img", "aria-labelledby": "fleet-dots-title" }, box);
    el("title", { id: "fleet-dots-title" }, svg).textContent =
      `Predicted 0–100 km/h of ${cars.length} cars with their 80 % intervals, sorted; published times as diamonds`;
    for (const v of ticks(lo, hi)) {
      el("line", { x1: x(v), x2: x(v), y1: top - 6, y2: height - 26, stroke: "#dde2e8" }, svg);
      el("text", { x: x(v), y: height - 10, "text-anchor": "middle", "font-size": 11 }, svg).textContent = `${v} s`;
    }
    cars.forEach((c, i) => {
      const y = top + row * i + row / 2;
      // A long id cut to fit, the whole of it in the label's title.
      const label = el("text", { x: left - 6, y: y + 4, "text-anchor": "end", "font-size": 11 }, svg);
      label.textContent = c.id.length > 26 ? `${c.id.slice(0, 25)}…` : c.id;
      el("title", {}, label).textContent = c.id;
      if (c.low !== null) el("line", { x1: x(c.low), x2: x(c.high), y1: y, y2: y, stroke: "#1f5fbf", "stroke-width": 2, class: "whisker" }, svg);
      el("circle", { cx: x(c.t), cy: y, r: 4, fill: "#1f5fbf", class: "predicted" }, svg);
      if (c.published !== null) {
        el("rect", { x: x(c.published) - 3.5, y: y - 3.5, width: 7, height: 7, fill: "#d9480f",
          transform: `rotate(45 ${x(c.published)} ${y})`, class: "published" }, svg);
      }
    });
  }

  // Predicted against published, with the line where they agree.
  function scatter(cars) {
    const box = $("fleet-scatter");
    box.innerHTML = "";
    const known = cars.filter((c) => c.published !== null);
    const size = Math.min(Math.max(260, box.clientWidth), 420), pad = 40;
    const values = known.flatMap((c) => [c.t, c.published]);
    const svg = el("svg", { width: size, height: size, role: "img", "aria-labelledby": "fleet-scatter-title" }, box);
    el("title", { id: "fleet-scatter-title" }, svg).textContent =
      `Predicted against published 0–100 km/h for the ${known.length} cars with a published time`;
    if (!known.length) return;
    const lo = Math.floor(Math.min(...values)), hi = Math.ceil(Math.max(...values));
    const s = (v) => pad + ((v - lo) / Math.max(hi - lo, 1)) * (size - 2 * pad);
    // Both axes in whole seconds, a light grid at each.
    for (const v of ticks(lo, hi)) {
      el("line", { x1: s(v), x2: s(v), y1: size - s(lo), y2: size - s(hi), stroke: "#dde2e8" }, svg);
      el("line", { x1: s(lo), x2: s(hi), y1: size - s(v), y2: size - s(v), stroke: "#dde2e8" }, svg);
      el("text", { x: s(v), y: size - pad + 14, "text-anchor": "middle", "font-size": 10, class: "tick" }, svg).textContent = `${v}`;
      el("text", { x: pad - 4, y: size - s(v) + 3, "text-anchor": "end", "font-size": 10, class: "tick" }, svg).textContent = `${v}`;
    }
    el("line", { x1: s(lo), y1: size - s(lo), x2: s(hi), y2: size - s(hi), stroke: "#5a6270", "stroke-dasharray": "4 3" }, svg);
    el("text", { x: size / 2, y: size - 6, "text-anchor": "middle", "font-size": 11 }, svg).textContent = "published (s)";
    el("text", { x: 12, y: size / 2, "font-size": 11, transform: `rotate(-90 12 ${size / 2})`, "text-anchor": "middle" }, svg).textContent = "predicted (s)";
    for (const c of known) el("circle", { cx: s(c.published), cy: size - s(c.t), r: 3.5, fill: "#1f5fbf", class: "point" }, svg);
  }

  function table(cars) {
    const f = (v) => (v === null ? "–" : v.toFixed(2));
    const rows = cars.map((c) => `<tr><td>${c.id.replace(/[<&>]/g, "")}</td><td>${f(c.t)}</td><td>${f(c.low)}</td><td>${f(c.high)}</td><td>${f(c.published)}</td></tr>`);
    $("fleet-table").innerHTML = `<table><thead><tr><th>car</th><th>predicted 0–100 (s)</th><th>80 % low (s)</th><th>80 % high (s)</th><th>published (s)</th></tr></thead><tbody>${rows.join("")}</tbody></table>`;
  }

  function show(cars) {
    cars.sort((a, b) => a.t - b.t);
    dots(cars);
    scatter(cars);
    table(cars);
    window.__fleet = { drawn: window.__fleet.drawn + 1, cars };
  }

  async function fromTable(csv) {
    status("Predicting the fleet…");
    const post = (path) => fetch(path, { method: "POST", headers: { "content-type": "text/csv" }, body: csv });
    const res = await post("/v1/fleet/predictions");
    const text = await res.text();
    if (!res.ok) return status(`The table was refused: ${JSON.parse(text).detail}`, true);
    const published = new Map(records(csv).map((r) => [Object.values(r)[0], number(r.t0_100_s)]));
    const cars = records(text).filter((r) => r.t0_100_s !== "").map((r) => ({
      id: r.id, t: number(r.t0_100_s), low: number(r.t0_100_s_low), high: number(r.t0_100_s_high),
      published: published.get(r.id) ?? null,
    }));
    link("fleet-csv-out", new Blob([text], { type: "text/csv" }));
    const sumo = await post("/v1/fleet/sumo-vtypes");
    if (sumo.ok) link("fleet-sumo-out", await sumo.blob());
    else $("fleet-sumo-out").hidden = true;
    show(cars);
    status(`${cars.length} cars predicted.`);
  }

  async function fromCatalogue(ids) {
    status(`Predicting ${ids.length} catalogue cars…`);
    const list = window.__catalogue ?? new Map();
    const cars = await Promise.all(ids.map(async (id) => {
      const res = await fetch("/v1/trajectories/summary", {
        method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify({ vehicle: { id } }),
      });
      const s = (await res.json()).summary ?? {};
      return { id, t: s.time_to_100_kmh_s ?? null, low: s.time_to_100_kmh_s_low ?? null,
        high: s.time_to_100_kmh_s_high ?? null, published: list.get(id)?.published_t0_100_s ?? null };
    }));
    const rows = ["id,t0_100_s,t0_100_s_low,t0_100_s_high,published_t0_100_s",
      ...cars.map((c) => [c.id, c.t, c.low, c.high, c.published].map((v) => v ?? "").join(","))];
    link("fleet-csv-out", new Blob([rows.join("\n") + "\n"], { type: "text/csv" }));
    $("fleet-sumo-out").hidden = true; // a distribution needs the cars' specification table
    show(cars.filter((c) => c.t !== null));
    status(`${cars.length} catalogue cars predicted (the SUMO distribution needs a specification table).`);
  }

  async function run() {
    const picked = [...$("fleet-pick").selectedOptions].map((o) => o.value);
    const csv = $("fleet-csv").value.trim();
    try {
      if (csv) await fromTable(csv + "\n");
      else if (picked.length) await fromCatalogue(picked.slice(0, MAX_PICKED));
      else status("Paste or upload a fleet table, or pick catalogue cars.", true);
    } catch (e) {
      status(`The service could not be reached: ${e}`, true);
    }
  }

  $("fleet-file").addEventListener("change", async () => {
    const f = $("fleet-file").files[0];
    if (f) $("fleet-csv").value = await f.text();
  });
  $("fleet-run").addEventListener("click", run);
  narrow($("fleet-search"), () => $("fleet-pick").options);
  fetch("/v1/vehicles").then((r) => r.json()).then((list) => {
    window.__catalogue = new Map(list.vehicles.map((v) => [v.id, v]));
    for (const v of list.vehicles.filter((v) => v.physics === "extended")) {
      const o = document.createElement("option");
      o.value = v.id;
      o.textContent = `${v.name} (${v.powertrain})`;
      $("fleet-pick").append(o);
    }
  });
})();
