#!/usr/bin/python3
"""`ridelab fis view` in a real browser (ctest Browser.FisView*): headless Chromium driven by
Selenium (Debian's chromium-driver and python3-selenium).

  check_fis_view.py --ridelab build/ridelab --work DIR

For data/paper.fis (Mamdani, 50 rules), data/gain-schedule.fis (3 outputs), a Sugeno and a
gaussmf FIS of the golden set, and paper.fis with --centroid exact: values typed into the input
boxes and sliders moved with the arrow keys; the crisp outputs the page shows are compared with
`ridelab fis eval` on the same inputs, digit for digit. The rule viewer's fired rules are those
`fis eval --rules` marks, and the page loads nothing from the network.
"""
import argparse
import json
import os
import random
import re
import shutil
import subprocess
import sys
import time

from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.common.keys import Keys
from selenium.webdriver.support.ui import WebDriverWait


def fail(msg):
    print("FAIL: " + msg, file=sys.stderr)
    sys.exit(1)


def fis_eval(a, fis, rows, extra=()):
    text = "".join(" ".join(r) + "\n" for r in rows)
    r = subprocess.run([a.ridelab, "fis", "eval", fis, *extra], input=text, capture_output=True,
                       text=True)
    if r.returncode != 0:
        fail("fis eval: " + r.stderr)
    return [line.split() for line in r.stdout.splitlines()]


def fired_rules(a, fis, row, extra=()):
    r = subprocess.run([a.ridelab, "fis", "eval", fis, "--rules", "--format", "json", *extra],
                       input=" ".join(row) + "\n", capture_output=True, text=True)
    if r.returncode != 0:
        fail("fis eval --rules: " + r.stderr)
    rules = json.loads(r.stdout)[0]["rules"]
    return sorted(k["rule"] for k in rules if k["strength"] > 0)


def browser():
    o = webdriver.ChromeOptions()
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1400,1000"):
        o.add_argument(arg)
    o.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    o.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    service = Service(executable_path=shutil.which("chromedriver") or "/usr/bin/chromedriver")
    return webdriver.Chrome(options=o, service=service)


def open_view(d, path):
    d.get("file://" + os.path.abspath(path))
    WebDriverWait(d, 60).until(
        lambda d: d.find_element(By.ID, "fis-view").get_attribute("data-ready") == "true")


def outputs(d, n):
    return [d.find_element(By.ID, "fis-view-out-%d" % j).text for j in range(n)]


def type_inputs(d, row):
    for i, v in enumerate(row):
        box = d.find_element(By.ID, "fis-view-in-%d" % i)
        box.clear()
        box.send_keys(v + Keys.ENTER)


def check(a, d, fis, label, extra=(), seed=1):
    out = os.path.join(a.work, label)
    r = subprocess.run([a.ridelab, "fis", "view", fis, "--out", out, *extra], capture_output=True,
                       text=True)
    if r.returncode != 0 or r.stdout.strip() != out + "/view.html":
        fail("fis view %s: exit %d\n%s%s" % (fis, r.returncode, r.stdout, r.stderr))
    html = open(os.path.join(out, "view.html"), encoding="utf-8").read()
    # no network: no resource from elsewhere (the SVG namespace is a name, not a fetch)
    for m in re.finditer(r"""(?:src|href)\s*=\s*["']?(https?:|//)""", html):
        fail("%s: view.html loads %s" % (label, html[m.start():m.start() + 80]))
    if "<link" in html or "@import" in html or "fonts.googleapis" in html:
        fail(label + ": view.html links an external resource")
    open_view(d, os.path.join(out, "view.html"))
    names = [e.text for e in d.find_elements(By.CSS_SELECTOR, ".fis-input label")]
    n_in = len(names)
    n_out = len(d.find_elements(By.CSS_SELECTOR, ".fis-output output"))
    ranges = []
    for i in range(n_in):
        s = d.find_element(By.ID, "fis-view-slider-%d" % i)
        ranges.append((float(s.get_attribute("min")), float(s.get_attribute("max"))))
    rnd = random.Random(seed)
    rows = [["%.6g" % rnd.uniform(lo, hi) for lo, hi in ranges] for _ in range(8)]
    rows.append(["%.17g" % lo for lo, hi in ranges])          # the ends
    rows.append(["%.17g" % (hi * 1.5 + 1) for lo, hi in ranges])  # beyond: clamped as eval does
    want = fis_eval(a, fis, rows, extra)
    for row, expect in zip(rows, want):
        type_inputs(d, row)
        got = outputs(d, n_out)
        if got != expect:
            fail("%s: at %s the page shows %s, fis eval prints %s" % (label, row, got, expect))
    # the sliders: arrow keys move them; the page's values go to fis eval as the page shows them
    moved = 0
    for i in range(n_in):
        s = d.find_element(By.ID, "fis-view-slider-%d" % i)
        s.click()
        for _ in range(7):
            s.send_keys(Keys.ARROW_RIGHT)
        moved += 1
    row = [d.find_element(By.ID, "fis-view-in-%d" % i).get_attribute("value") for i in range(n_in)]
    got = outputs(d, n_out)
    expect = fis_eval(a, fis, [row], extra)[0]
    if got != expect:
        fail("%s: after moving the sliders to %s the page shows %s, fis eval prints %s" %
             (label, row, got, expect))
    # the rule viewer (drawn at the next frame): one row per rule, the fired ones those fis eval
    # --rules reports
    d.execute_async_script("requestAnimationFrame(() => requestAnimationFrame(arguments[0]))")
    groups = d.find_elements(By.CSS_SELECTOR, "svg.rules g.rule")
    fired = sorted(int(g.get_attribute("data-rule")) for g in groups
                   if "fired" in g.get_attribute("class").split())
    expect_fired = fired_rules(a, fis, row, extra)
    if fired != expect_fired:
        fail("%s: the rule viewer marks %s fired, fis eval --rules %s" % (label, fired,
                                                                         expect_fired))
    # the surface is drawn (non-blank canvas)
    blank = d.execute_script(
        "const c = document.getElementById('fis-view-surface-0');"
        "const p = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;"
        "let n = 0; for (let k = 3; k < p.length; k += 4) if (p[k]) ++n; return n;")
    if blank < 10000:
        fail("%s: the surface canvas is (nearly) blank: %d pixels drawn" % (label, blank))
    errors = [e for e in d.get_log("browser") if e.get("level") == "SEVERE"]
    if errors:
        fail("%s: the browser's console has errors: %s" % (label, errors))
    return len(rows) + 1, len(groups), len(fired)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ridelab", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    d = browser()
    try:
        t0 = time.time()
        report = []
        for fis, label, extra in [
                ("data/paper.fis", "paper", ()),
                ("data/paper.fis", "paper-exact", ("--centroid", "exact")),
                ("data/gain-schedule.fis", "gain-schedule", ()),
                ("tests/golden/fis/octave_sugeno_tip_calculator.fis", "sugeno", ()),
                ("tests/golden/fis/random_16.fis", "gaussmf", ()),
        ]:
            n, rules, fired = check(a, d, fis, label, extra)
            report.append("%s: %d points, %d rules (%d fired at the last)" % (label, n, rules,
                                                                            fired))
        # report.html carries a viewer per fuzzy controller: the paper's fuzzy controller's is
        # paper.fis in physical units (unit scales), so its outputs are fis eval's
        rep = os.path.join(a.work, "reproduce")
        r = subprocess.run([a.ridelab, "reproduce", "--no-figures", "--out", rep],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail("reproduce: " + r.stderr)
        d.get("file://" + os.path.abspath(os.path.join(rep, "report.html")))
        sections = d.find_elements(By.CSS_SELECTOR, "section.fis-view")
        if len(sections) != 1:
            fail("report.html of the paper has %d viewers, expected 1 (its fuzzy controller)" %
                 len(sections))
        vid = sections[0].get_attribute("id")
        WebDriverWait(d, 60).until(
            lambda d: d.find_element(By.ID, vid).get_attribute("data-ready") == "true")
        rows = [["0.05", "0.3", "0.02"], ["-0.02", "0.7", "-0.05"]]
        want = fis_eval(a, "data/paper.fis", rows)
        for row, expect in zip(rows, want):
            for i, v in enumerate(row):
                box = d.find_element(By.ID, "%s-in-%d" % (vid, i))
                box.clear()
                box.send_keys(v + Keys.ENTER)
            got = d.find_element(By.ID, vid + "-out-0").text
            if [got] != expect:
                fail("report.html's viewer at %s shows %s, fis eval prints %s" % (row, got, expect))
        report.append("report.html's viewer of the paper's fuzzy controller: %d points" % len(rows))
        print("fis view in headless Chromium: %s; every crisp output digit for digit as fis eval "
              "(%.1f s)" % ("; ".join(report), time.time() - t0))
    finally:
        d.quit()
    shutil.rmtree(a.work, ignore_errors=True)


if __name__ == "__main__":
    main()
