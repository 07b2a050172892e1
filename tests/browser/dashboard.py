"""Browser test of the dashboard: headless Chromium (Debian's chromium and chromium-driver)
loads the page from a running service, picks a vehicle, runs a trajectory and a comparison,
and checks that the charts drew (canvas with content, the expected number of series), that an
invalid field shows the API's error next to it, that a shared URL reloads the same view, and
that the page logged no console error. Keeps screenshots under target/browser/.

    python tests/browser/dashboard.py BASE_URL [SCREENSHOT_DIR]
"""

import os
import sys
import tempfile
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select, WebDriverWait

BASE = sys.argv[1].rstrip("/")
OUT = sys.argv[2] if len(sys.argv) > 2 else "target/browser"
os.makedirs(OUT, exist_ok=True)
passed = failed = 0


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
    return webdriver.Chrome(service=Service(os.environ.get("CHROMEDRIVER", "/usr/bin/chromedriver")), options=opts)


def wait(d, js, timeout=20):
    return WebDriverWait(d, timeout).until(lambda d: d.execute_script(f"return {js}"))


# Per panel: data series (uPlot's series[0] is x) and painted pixels of the canvas.
PANELS_JS = """return window.__charts.panels.map(u => {
  const c = u.ctx.canvas, g = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let painted = 0; for (let i = 3; i < g.length; i += 4) if (g[i] > 0) painted++;
  return {series: u.series.length - 1, painted, points: u.data[0].length};
});"""

d = browser()
try:
    d.get(BASE + "/")
    wait(d, "document.querySelectorAll('#vehicle option').length > 13")
    check("catalogue listed", len(d.find_elements(By.CSS_SELECTOR, "#vehicle option")) == 14)
    Select(d.find_element(By.ID, "vehicle")).select_by_value("dodge-intrepid-1995")
    wait(d, "document.getElementById('mass_kg').value === '2040'")
    check("parameters pre-filled", d.find_element(By.ID, "power_kw").get_attribute("value") == "120.1")

    # A trajectory: five panels, each with the friction- and power-limited parts.
    d.find_element(By.ID, "run").click()
    wait(d, "window.__charts.view === 'trajectory' && window.__charts.panels.length === 5")
    panels = d.execute_script(PANELS_JS)
    check("five panels", len(panels) == 5, panels)
    check("two series per panel (active limit)", all(p["series"] == 2 for p in panels), panels)
    check("canvases drew", all(p["painted"] > 2000 and p["points"] > 100 for p in panels), panels)
    summary = d.find_element(By.ID, "summary").text
    # docs/model.md §9: the Intrepid's flat-road equilibrium speed at C_h = 1 is 192.8 km/h.
    check("summary shows the equilibrium speed", "192.76" in summary, summary)
    check("summary shows 0-100 km/h", "0–100 km/h (s)" in summary, summary)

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
    check("comparison canvases drew", all(p["painted"] > 2000 for p in panels), panels)
    rows = d.find_elements(By.CSS_SELECTOR, "#tables tbody tr")
    check("parameter and fit tables", len(rows) == 10, len(rows))
    check("the polynomial's domain is reported", "not above −0.5" in d.find_element(By.ID, "tables").text)
    d.save_screenshot(os.path.join(OUT, "comparison.png"))

    # The URL keeps the scenario: reloading it shows the same comparison.
    url = d.current_url
    check("scenario in the URL", "view=comparison" in url and "grade_kind=smart_road" in url, url)
    d.get(url)
    wait(d, "window.__charts.view === 'comparison' && window.__charts.panels.length === 5", 30)
    check("shared URL reloads the view", d.find_element(By.ID, "grade_kind").get_attribute("value") == "smart_road")

    # An invalid field: the API's error next to it.
    m = d.find_element(By.ID, "mass_kg")
    m.clear()
    m.send_keys("-5")
    d.find_element(By.ID, "run").click()
    wait(d, "document.getElementById('mass_kg').getAttribute('aria-invalid') === 'true'")
    err = d.execute_script("return document.getElementById('mass_kg').parentElement.querySelector('.error').textContent")
    check("API error next to the field", "must be a finite number in [10, 100000]" in err, err)
    d.save_screenshot(os.path.join(OUT, "invalid-field.png"))

    # No console error: the one network error allowed is the deliberate 422 above.
    logs = [e for e in d.get_log("browser") if e["level"] == "SEVERE"]
    unexpected = [e for e in logs if not (e.get("source") == "network" and "422" in e["message"])]
    check("no console error", not unexpected, unexpected)
finally:
    d.quit()

print(f"browser: {passed} passed, {failed} failed")
sys.exit(1 if failed else 0)
