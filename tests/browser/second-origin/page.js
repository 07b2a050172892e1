// A web dashboard elsewhere: it reads the catalogue and runs a scenario on the service named
// in ?api=, across origins (the service started with --cors-origins naming this page's).
const api = new URLSearchParams(location.search).get("api");
(async () => {
  try {
    const list = await (await fetch(`${api}/v1/vehicles?powertrain=bev&limit=3`)).json();
    const id = list.vehicles[0].id;
    // A JSON body: the browser sends a CORS preflight first.
    const res = await fetch(`${api}/v1/trajectories/summary`, {
      method: "POST", headers: { "content-type": "application/json" },
      body: JSON.stringify({ vehicle: { id } }),
    });
    const run = await res.json();
    for (const v of list.vehicles) {
      const li = document.createElement("li");
      li.textContent = v.id;
      document.getElementById("cars").append(li);
    }
    document.getElementById("state").textContent =
      `ok ${list.count} ${id} ${run.summary.time_to_100_kmh_s.toFixed(2)}`;
  } catch (e) {
    document.getElementById("state").textContent = `error ${e}`;
  }
})();
