"""Browser test of the dashboard: headless Chromium (Debian's chromium and chromium-driver)
loads the page from a running service and checks that the default scenario is drawn on first
load without a click, that a changed field is re-run and drawn without a click, that a stale
answer never overwrites a newer one, that every panel has a legend and units, that the
comparison draws the dynamics model on top, that the SUMO vType downloads, that an invalid
field shows the API's error next to it, that a shared URL reloads the same view, and that the
page logged no console error; that the summary pairs each value with its label, legends name
series only and no view shows an empty panel; at 390 px, that the answer comes before the
folded inputs. After every view, a screenshot (target/browser/) and axe-core: no serious or
critical violation.

Last, a page on another origin (tests/browser/second-origin/, served on a port of its own)
uses a second service started with `--cors-origins` naming it: it lists the electric cars and
runs a scenario (a CORS preflight); the same page against BASE_URL, which allows no origin,
is refused by the browser.

    python tests/browser/dashboard.py BASE_URL [SCREENSHOT_DIR [BINARY]]
"""

import json
import functools
import http.server
import os
import subprocess
import threading
import time
import urllib.request
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import Select, WebDriverWait

BASE = sys.argv[1].rstrip("/")
OUT = sys.argv[2] if len(sys.argv) > 2 else "target/browser"
os.makedirs(OUT, exist_ok=True)
passed = failed = 0


# axe-core (npm, installed by the test command into target/npm-axe), run in the page.
AXE = os.environ.get("AXE_JS", os.path.join("target", "npm-axe", "node_modules", "axe-core", "axe.min.js"))
AXE_RUN = """const done = arguments[arguments.length - 1];
axe.run(document, {resultTypes: ['violations']})
  .then(r => done(r.violations.filter(v => v.impact === 'serious' || v.impact === 'critical')
    .map(v => ({id: v.id, impact: v.impact, help: v.help, nodes: v.nodes.map(n => n.target.join(' ')).slice(0, 3)}))))
  .catch(e => done([{id: 'axe-error', help: String(e)}]));"""


class QuietHandler(http.server.SimpleHTTPRequestHandler):
    """Serves the second origin's page without a log line per request."""

    def log_message(self, *args):
        pass


def shot(d, name):
    """A view done: its screenshot saved, and axe-core finding no serious or critical violation."""
    d.save_screenshot(os.path.join(OUT, f"{name}.png"))
    with open(AXE) as f:
        d.execute_script(f.read())
    violations = d.execute_async_script(AXE_RUN)
    check(f"axe: no serious or critical violation ({name})", not violations, violations)


def check(name, ok, detail=""):
    global passed, failed
    if ok:
        passed += 1
    else:
        failed += 1
        print(f"FAIL {name}: {detail}", file=sys.stderr)


def browser():
    opts = webdriver.ChromeOptions()
    for a in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              "--disable-dev-shm-usage", f"--user-data-dir={tempfile.mkdtemp()}", "--window-size=1400,2000"]:
        opts.add_argument(a)
    opts.binary_location = os.environ.get("CHROMIUM", "/usr/bin/chromium")
    opts.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    d = webdriver.Chrome(service=Service(os.environ.get("CHROMEDRIVER", "/usr/bin/chromedriver")), options=opts)
    d.set_script_timeout(60)  # axe-core's run
    return d


def wait(d, js, timeout=20):
    return WebDriverWait(d, timeout).until(lambda d: d.execute_script(f"return {js}"))


# Per panel: data series (uPlot's series[0] is x) and painted pixels of the canvas.
PANELS_JS = """return window.__charts.panels.map(u => {
  const c = u.ctx.canvas, g = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let painted = 0; for (let i = 3; i < g.length; i += 4) if (g[i] > 0) painted++;
  return {series: u.series.length - 1, painted, points: u.data[0].length};
});"""

# Per panel: legend entries in the DOM, the caption, and the axis labels uPlot paints.
LEGENDS_JS = """return [...document.querySelectorAll('#charts figure')].map((f, i) => ({
  legend: f.querySelectorAll('.u-legend .u-series').length, caption: f.querySelector('figcaption').textContent,
  axes: window.__charts.panels[i].axes.map(a => a.label)}));"""

d = browser()
try:
    # First load: the default scenario (the paper's Intrepid on a flat road) drawn, no click.
    d.get(BASE + "/")
    wait(d, "window.__charts.drawn >= 1 && window.__charts.view === 'trajectory'")
    check("catalogue listed: Table 1 and today's cars, grouped",
          len(d.find_elements(By.CSS_SELECTOR, "#vehicle option")) == 14 + 76 + 114
          and len(d.find_elements(By.CSS_SELECTOR, "#vehicle optgroup")) == 3)
    check("parameters pre-filled", d.find_element(By.ID, "power_kw").get_attribute("value") == "120.1")
    d.find_element(By.ID, "vehicle-search").send_keys("hyundai IONIQ")
    found = d.execute_script("return [...document.querySelectorAll('#vehicle optgroup option')].filter(o => !o.hidden).map(o => o.value)")
    check("the search narrows the picker to the four Hyundai IONIQs (any case, every word)",
          len(found) == 4 and all(v.startswith("hyundai-ioniq-") for v in found), found)
    d.find_element(By.ID, "vehicle-search").clear()
    d.execute_script("document.getElementById('vehicle-search').dispatchEvent(new Event('input'))")
    panels = d.execute_script(PANELS_JS)
    check("five panels on first load", len(panels) == 5, panels)
    check("two series per panel (active limit)", all(p["series"] == 2 for p in panels), panels)
    check("canvases drew on first load", all(p["painted"] > 2000 and p["points"] > 100 for p in panels), panels)
    legends = d.execute_script(LEGENDS_JS)
    # One entry per series drawn (the friction- and power-limited parts), none for the x axis.
    check("a legend on every panel", all(f["legend"] == 2 for f in legends), legends)
    shown_legend = d.execute_script("return [...document.querySelectorAll('#charts .u-legend')].map(l => l.innerText)")
    check("legends name the series only (no empty entry, no ': --')",
          all("--" not in t and t.strip() for t in shown_legend), shown_legend)
    markers = d.execute_script("""return [...document.querySelectorAll('#charts .u-legend .u-marker')].map((m) => {
      const s = getComputedStyle(m), r = m.getBoundingClientRect();
      return r.height <= 4 && r.width >= 10 && parseFloat(s.borderBottomWidth) >= 2 && s.borderBottomColor !== 'rgba(0, 0, 0, 0)'; })""")
    check("each legend marker is its series' stroke (a short line, not an empty box)",
          markers and all(markers), markers)
    check("units on every panel", all("(" in f["caption"] and all("(" in a for a in f["axes"]) and len(f["axes"]) == 2
                                      for f in legends), legends)
    check("status says up to date", "up to date" in d.find_element(By.ID, "status").text)
    summary = d.find_element(By.ID, "summary").text
    # docs/model.md §9: the Intrepid's flat-road equilibrium speed at C_h = 1 is 192.8 km/h.
    check("summary shows the equilibrium speed", "192.76" in summary, summary)
    pairs = d.execute_script("""return [...document.querySelectorAll('#summary dl > div')].map(g => {
      const t = g.querySelector('dt').getBoundingClientRect(), v = g.querySelector('dd').getBoundingClientRect();
      return {label: g.querySelector('dt').textContent, under: v.top >= t.bottom - 1 && Math.abs(v.left - t.left) < 1};
    })""")
    check("summary: every value under its own label", len(pairs) >= 10 and all(p["under"] for p in pairs), pairs)
    check("summary shows 0-100 km/h", "0–100 km/h (s)" in summary, summary)
    shot(d, "first-load")

    # A changed mass is re-run and drawn without a click: the drawn answer is for 1500 kg, and
    # a lighter car reaches 100 km/h sooner than the 2040 kg one.
    drawn = d.execute_script("return window.__charts.drawn")
    before = d.execute_script("return document.querySelectorAll('#summary dd')[4].textContent")
    m = d.find_element(By.ID, "mass_kg")
    m.clear()
    m.send_keys("1500")
    wait(d, f"window.__charts.drawn > {drawn} && window.__charts.scenario.vehicle.mass_kg === 1500")
    after = d.execute_script("return document.querySelectorAll('#summary dd')[4].textContent")
    check("changed mass drawn without a click", float(after) < float(before), (before, after))
    check("redrawn panels", all(p["painted"] > 2000 for p in d.execute_script(PANELS_JS)))

    # Stale answers: a slow comparison started first, a trajectory right after; only the
    # trajectory (the newer request) may be drawn, whichever answer arrives last.
    drawn = d.execute_script("return window.__charts.drawn")
    d.execute_script("run('comparison'); run('trajectory');")
    time.sleep(1.5)
    wait(d, "document.getElementById('status').dataset.state === 'ready'")
    state = d.execute_script("return [window.__charts.view, window.__charts.drawn]")
    check("a stale answer never overwrites a newer one", state == ["trajectory", drawn + 1], (state, drawn))
    m.clear()
    m.send_keys("2040")
    wait(d, "window.__charts.scenario.vehicle.mass_kg === undefined")  # back to the catalogue's

    # Overlay: keep this run, change the grade, run again: four series.
    d.find_element(By.ID, "pin").click()
    g = d.find_element(By.ID, "grade_percent")
    g.clear()
    g.send_keys("4")
    d.find_element(By.ID, "run").click()
    wait(d, "window.__charts.panels.length === 5 && window.__charts.panels[0].series.length === 5")
    check("overlay of two scenarios", all(p["series"] == 4 for p in d.execute_script(PANELS_JS)))
    d.find_element(By.ID, "clear").click()

    # The comparison view: five models per panel and the fit table.
    Select(d.find_element(By.ID, "grade_kind")).select_by_value("smart_road")
    Select(d.find_element(By.ID, "until_kind")).select_by_value("distance_m")
    u = d.find_element(By.ID, "until_value")
    u.clear()
    u.send_keys("1500")
    d.find_element(By.ID, "compare").click()
    wait(d, "window.__charts.view === 'comparison' && window.__charts.panels.length === 5", 30)
    panels = d.execute_script(PANELS_JS)
    check("five models per panel", all(p["series"] == 5 for p in panels), panels)
    top = d.execute_script("return window.__charts.panels.map(u => { const s = u.series[u.series.length - 1]; "
                           "return [s.label, s.width, u.series.slice(1, -1).every(o => o.width < s.width)]; })")
    check("the dynamics model drawn on top and wider", all(t[0] == "dynamics model" and t[2] for t in top), top)
    check("comparison canvases drew", all(p["painted"] > 2000 for p in panels), panels)
    rows = d.find_elements(By.CSS_SELECTOR, "#tables tbody tr")
    check("parameter and fit tables", len(rows) == 10, len(rows))
    check("the polynomial's domain is reported", "not above −0.5" in d.find_element(By.ID, "tables").text)
    shot(d, "comparison")

    # Car following: the platoon's time-space diagram and speeds, the queue's headways.
    Select(d.find_element(By.ID, "grade_kind")).select_by_value("constant")
    d.find_element(By.ID, "platoon").click()
    wait(d, "window.__charts.view === 'platoon' && (window.__charts.following ?? []).length === 2", 30)
    following = d.execute_script(PANELS_JS.replace("window.__charts.panels", "window.__charts.following"))
    check("platoon: six vehicles in the time-space diagram and the speeds", all(p["series"] == 6 for p in following), following)
    check("platoon charts drew", all(p["painted"] > 2000 for p in following), following)
    check("platoon table", len(d.find_elements(By.CSS_SELECTOR, "#tables tbody tr")) == 5)
    shown = d.execute_script("return [...document.querySelectorAll('#following figure')].filter(f => !f.hidden && f.offsetParent)"
                             ".map(f => f.querySelector('.chart').id)")
    check("platoon view: no empty panel", shown == ["chart-time-space", "chart-platoon-speed"], shown)
    shot(d, "platoon")
    d.find_element(By.ID, "queue").click()
    wait(d, "window.__charts.view === 'queue' && (window.__charts.following ?? []).length === 1", 30)
    q = d.execute_script(PANELS_JS.replace("window.__charts.panels", "window.__charts.following"))
    check("queue: headways by position per grade", q[0]["series"] >= 2 and q[0]["points"] == 12 and q[0]["painted"] > 1000, q)
    check("queue table next to the HCM factor", "HCM factor" in d.find_element(By.ID, "tables").text)
    shot(d, "queue")
    shown = d.execute_script("return [...document.querySelectorAll('#following figure')].filter(f => !f.hidden && f.offsetParent)"
                             ".map(f => f.querySelector('.chart').id)")
    check("queue view: no empty panel, only the headways", shown == ["chart-headways"], shown)
    d.find_element(By.ID, "compare").click()
    wait(d, "window.__charts.view === 'comparison' && !document.getElementById('charts').hidden", 30)
    Select(d.find_element(By.ID, "grade_kind")).select_by_value("smart_road")
    wait(d, "window.__charts.scenario.road.grade.kind === 'smart_road'", 30)

    # The URL keeps the scenario: reloading it shows the same comparison.
    url = d.current_url
    check("scenario in the URL", "view=comparison" in url and "grade_kind=smart_road" in url, url)
    d.get(url)
    wait(d, "window.__charts.view === 'comparison' && window.__charts.panels.length === 5", 30)
    check("shared URL reloads the view", d.find_element(By.ID, "grade_kind").get_attribute("value") == "smart_road")

    # The SUMO vType of what is shown: Smart Road is refused next to the grade field, a
    # constant grade downloads.
    d.find_element(By.ID, "sumo").click()
    wait(d, "document.getElementById('grade_kind').getAttribute('aria-invalid') === 'true'")
    Select(d.find_element(By.ID, "grade_kind")).select_by_value("constant")
    d.find_element(By.ID, "sumo").click()
    wait(d, "(window.__charts.sumo ?? '').includes('<vType')")
    check("SUMO vType downloaded", 'id="dodge-intrepid-1995"' in d.execute_script("return window.__charts.sumo"))

    # The physics switch and the published-specs path: the extended physics on specs, the
    # estimated values listed with their rules, a 0–100 time that differs from the paper's.
    d.find_element(By.ID, "run").click()
    wait(d, "window.__charts.view === 'trajectory'")
    paper_t100 = d.execute_script("return document.querySelectorAll('#summary dd')[4].textContent")
    drawn = d.execute_script("return window.__charts.drawn")
    Select(d.find_element(By.ID, "source")).select_by_value("specs")
    Select(d.find_element(By.ID, "physics")).select_by_value("extended")
    Select(d.find_element(By.ID, "surface")).select_by_value("dry")
    d.find_element(By.ID, "run").click()
    wait(d, f"window.__charts.drawn > {drawn} && window.__charts.scenario.vehicle.physics?.variant === 'extended' && !!window.__charts.scenario.vehicle.specs")
    wait(d, "document.getElementById('summary').textContent.includes('mass_kg (estimated)')")
    summary = d.execute_script("return document.getElementById('summary').textContent")
    check("published specs: estimated values shown", "empty mass + 75 kg" in summary and "Physicsextended" in summary, summary[:300])
    check("extended physics drawn", d.execute_script("return document.querySelectorAll('#summary dd')[4].textContent") != paper_t100)
    shot(d, "extended-specs")
    Select(d.find_element(By.ID, "source")).select_by_value("model")
    Select(d.find_element(By.ID, "physics")).select_by_value("paper")
    Select(d.find_element(By.ID, "surface")).select_by_value("")

    # An invalid field: the API's error next to it.
    m = d.find_element(By.ID, "mass_kg")
    m.clear()
    m.send_keys("-5")
    d.find_element(By.ID, "run").click()
    wait(d, "document.getElementById('mass_kg').getAttribute('aria-invalid') === 'true'")
    err = d.execute_script("return document.getElementById('mass_kg').parentElement.querySelector('.error').textContent")
    check("API error next to the field", "must be a finite number in [10, 100000]" in err, err)
    shot(d, "invalid-field")

    # A catalogue car answers as the API does by its id alone: its own physics in the form,
    # nothing sent but its id (no physics, no μ), and the page's 0–100 km/h time the one
    # POST /v1/trajectories gives for {"vehicle": {"id": …}} on the same road and run.
    combustion = d.execute_script("return [...document.querySelectorAll('#vehicle optgroup')][1].querySelector('option').value")
    for vid, kind, own in [("audi-q4-e-tron-2025-40-rear", "electric", "extended"),
                           (combustion, "combustion", "extended"), ("geo-metro-1996", "Table 1", "paper")]:
        drawn = d.execute_script("return window.__charts.drawn")
        Select(d.find_element(By.ID, "vehicle")).select_by_value(vid)
        wait(d, f"window.__charts.drawn > {drawn} && window.__charts.scenario?.vehicle?.id === {json.dumps(vid)}")
        sent = d.execute_script("return window.__charts.scenario")
        api = d.execute_async_script("""const [sc, done] = arguments;
          fetch('/v1/trajectories', {method: 'POST', headers: {'content-type': 'application/json'},
            body: JSON.stringify({vehicle: {id: sc.vehicle.id}, road: sc.road, driver: sc.driver, simulation: sc.simulation})})
            .then(r => r.json()).then(done, e => done(String(e)));""", sent)
        t100 = api.get("summary", {}).get("time_to_100_kmh_s") if isinstance(api, dict) else None
        page = d.execute_script("return document.querySelectorAll('#summary dd')[4].textContent")
        check(f"a {kind} car: its own physics in the form, only its id sent, the API's 0–100 time",
              sent["vehicle"] == {"id": vid}
              and not ({"friction_coefficient", "surface"} & set(sent["road"]))
              and d.find_element(By.ID, "physics").get_attribute("value") == own
              and t100 is not None and page == f"{t100:.2f}",
              (sent, own, page, t100))

    # No console error: the one network error allowed is the deliberate 422 above.
    logs = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
    unexpected = [e for e in logs if not (e.get("source") == "network" and "422" in e["message"])]
    check("no console error", not unexpected, unexpected)

    # The interactive documentation under the same Content-Security-Policy: it renders the
    # document, and no policy violation (nor any other error) reaches the console.
    d.get(f"{BASE}/docs/")
    wait(d, "document.querySelectorAll('.opblock').length > 10")
    logs = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
    check("/docs renders under the policy, no console error", not logs, logs)

    # The fleet view: eight electric cars of the development table pasted (their limit given),
    # each a dot on its whisker beside the published diamond, the scatter with its seconds on
    # both axes, both downloads;
    # then three catalogue cars picked.
    with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "vehicles", "ev-dev.csv")) as f:
        lines = f.read().splitlines()[:9]
    vmax = lines[0].split(",").index("vmax_kmh")
    fleet_csv = "\n".join([lines[0] + ",top_speed_limit_kmh"] + [l + "," + l.split(",")[vmax] for l in lines[1:]])
    d.get(BASE + "/?view=fleet")
    wait(d, "document.querySelectorAll('#fleet-pick option').length > 100")
    d.execute_script("document.getElementById('fleet-csv').value = arguments[0]", fleet_csv)
    d.find_element(By.ID, "fleet-run").click()
    wait(d, "(window.__fleet?.drawn ?? 0) >= 1 && !document.getElementById('fleet-sumo-out').hidden", 30)
    count = d.execute_script("""const n = (s) => document.querySelectorAll(s).length;
      return {dots: n('#fleet-dots .predicted'), whiskers: n('#fleet-dots .whisker'), published: n('#fleet-dots .published'),
              points: n('#fleet-scatter .point'), rows: n('#fleet-table tbody tr'),
              ticks: n('#fleet-scatter .tick') >= 4 && [...document.querySelectorAll('#fleet-scatter .tick')]
                .every((t) => /^\d+$/.test(t.textContent)),
              csv: document.getElementById('fleet-csv-out').href.startsWith('blob:'),
              sumo: document.getElementById('fleet-sumo-out').href.startsWith('blob:'),
              sorted: window.__fleet.cars.every((c, i, a) => i === 0 || a[i - 1].t <= c.t),
              inside: window.__fleet.cars.every((c) => c.low < c.t && c.t < c.high)}""")
    check("fleet view: eight cars, each with its interval and published time, sorted, both downloads",
          count == {"dots": 8, "whiskers": 8, "published": 8, "points": 8, "rows": 8, "ticks": True, "csv": True,
                    "sumo": True, "sorted": True, "inside": True}, count)
    shot(d, "fleet")
    d.execute_script("document.getElementById('fleet-csv').value = ''")
    picks = d.find_elements(By.CSS_SELECTOR, "#fleet-pick option")
    for o in (picks[0], picks[80], picks[150]):
        d.execute_script("arguments[0].selected = true", o)
    d.find_element(By.ID, "fleet-run").click()
    wait(d, "window.__fleet.drawn >= 2", 30)
    picked = d.execute_script("return window.__fleet.cars.map(c => c.low !== null && c.published !== null)")
    check("fleet view: three catalogue cars, each with its interval and published time", picked == [True] * 3, picked)
    d.find_element(By.ID, "fleet-search").send_keys("IONIQ hyundai")
    found = d.execute_script("return [...document.querySelectorAll('#fleet-pick option')].filter(o => !o.hidden).map(o => o.value)")
    check("the fleet view's search narrows its picker to the four Hyundai IONIQs",
          len(found) == 4 and all(v.startswith("hyundai-ioniq-") for v in found), found)
    shot(d, "fleet-catalogue")

    # A 390 px phone: the answer before the inputs, which fold away (and open by keyboard).
    d.set_window_size(390, 844)
    d.get(BASE + "/")
    wait(d, "window.__charts.drawn >= 1 && window.__charts.view === 'trajectory'")
    layout = d.execute_script("""const top = (id) => document.getElementById(id).getBoundingClientRect().top;
      return {summary: top('summary'), chart: top('charts'), form: top('scenario'),
              open: document.getElementById('inputs').open}""")
    check("phone: the summary and charts come before the inputs, folded",
          layout["summary"] < 400 and layout["chart"] < layout["form"] and not layout["open"], layout)
    wide = "return [document.documentElement.scrollWidth, window.innerWidth]"
    check("phone: the page fits the screen's width (no sideways scroll)",
          d.execute_script(wide)[0] <= d.execute_script(wide)[1], d.execute_script(wide))
    shot(d, "phone-first-load")
    d.get(BASE + "/?view=fleet")
    wait(d, "document.querySelectorAll('#fleet-pick option').length > 100")
    d.execute_script("document.getElementById('fleet-csv').value = arguments[0]", fleet_csv)
    d.find_element(By.ID, "fleet-run").click()
    wait(d, "(window.__fleet?.drawn ?? 0) >= 1", 30)
    check("phone: the fleet view fits the screen's width (its charts and table scroll in their own box)",
          d.execute_script(wide)[0] <= d.execute_script(wide)[1], d.execute_script(wide))
    shot(d, "phone-fleet")
    d.get(BASE + "/")
    wait(d, "window.__charts.drawn >= 1 && window.__charts.view === 'trajectory'")
    toggle = d.find_element(By.CSS_SELECTOR, "#inputs > summary")
    toggle.send_keys(Keys.ENTER)
    check("phone: the inputs open by keyboard", d.execute_script("return document.getElementById('inputs').open"))
    shot(d, "phone-inputs")

    # A dashboard elsewhere: a page on a second origin calls a service that allows it.
    if len(sys.argv) > 3:
        api_port, page_port = 8291, 8292
        origin = f"http://127.0.0.1:{page_port}"
        page_dir = os.path.join(os.path.dirname(os.path.abspath(__file__)), "second-origin")
        handler = functools.partial(QuietHandler, directory=page_dir)
        httpd = http.server.ThreadingHTTPServer(("127.0.0.1", page_port), handler)
        threading.Thread(target=httpd.serve_forever, daemon=True).start()
        api = subprocess.Popen([sys.argv[3], "--bind", f"127.0.0.1:{api_port}", "--cors-origins", origin],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            for _ in range(100):
                try:
                    urllib.request.urlopen(f"http://127.0.0.1:{api_port}/readyz", timeout=1)
                    break
                except OSError:
                    time.sleep(0.1)
            for target, want in ((f"http://127.0.0.1:{api_port}", "ok 114 "), (BASE, "error ")):
                d.get(f"{origin}/index.html?api={target}")
                wait(d, "document.getElementById('state').textContent !== 'loading'", 30)
                state = d.find_element(By.ID, "state").text
                check(f"a page on another origin against {target}: {want.strip()}", state.startswith(want), state)
            shot(d, "second-origin")
        finally:
            api.terminate()
            api.wait()
            httpd.shutdown()
finally:
    d.quit()

print(f"browser: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
