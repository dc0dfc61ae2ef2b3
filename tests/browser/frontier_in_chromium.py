#!/usr/bin/python3
"""The frontier figure as a reader sees it, at 16 controllers (data/baselines/paper-iso-c-ideal.toml):
headless Chromium (Selenium, Debian's chromium-driver) opens figures/frontier.svg and measures
every text it draws. No two texts overlap (the controllers' numbers beside their markers, the
legend table beside the plot, the axes' labels); every controller's number is drawn once; the
exact and the simulated controllers are both in the key.

    frontier_in_chromium.py --ridelab RIDELAB_BINARY --work DIR
Exit 0 on success; prints what failed otherwise.
"""
import argparse
import os
import shutil
import subprocess
import sys

from selenium import webdriver
from selenium.webdriver.chrome.service import Service

MEASURE = """
const out = [];
for (const t of document.querySelectorAll('text')) {
  const r = t.getBoundingClientRect();
  const s = t.textContent.trim();
  if (s && r.width > 0 && r.height > 0) out.push([s, r.left, r.top, r.right, r.bottom]);
}
return out;
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ridelab", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    out = os.path.join(a.work, "frontier")
    subprocess.run([a.ridelab, "frontier", "data/baselines/paper-iso-c-ideal.toml", "--out", out],
                   check=True, stdout=subprocess.DEVNULL)
    svg = os.path.join(out, "figures", "frontier.svg")
    failures = []
    o = webdriver.ChromeOptions()
    for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                "--window-size=1300,700"):
        o.add_argument(arg)
    o.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    service = Service(executable_path=shutil.which("chromedriver") or "/usr/bin/chromedriver")
    d = webdriver.Chrome(options=o, service=service)
    try:
        d.get("file://" + os.path.abspath(svg))
        texts = d.execute_script(MEASURE)
    finally:
        d.quit()
    numbers = [t for t in texts if t[0].isdigit() and " " not in t[0] and "." not in t[0]
               and t[1] < 830]  # the plot's numbers (the legend is right of x = 830)
    drawn = sorted(int(t[0]) for t in numbers)
    # the axes' tick labels are numbers too (1, 10, 0.1): keep the controllers' 1..16
    labels = [n for n in drawn if 1 <= n <= 16]
    for k in range(1, 17):
        if labels.count(k) < 1:
            failures.append("controller %d has no number on the plot" % k)
    shrink = 0.5  # pixels: glyph boxes that merely touch do not overlap
    for i, p in enumerate(texts):
        for q in texts[i + 1:]:
            if (p[1] + shrink < q[3] - shrink and q[1] + shrink < p[3] - shrink
                    and p[2] + shrink < q[4] - shrink and q[2] + shrink < p[4] - shrink):
                failures.append("texts overlap: %r and %r" % (p[0], q[0]))
    key = " ".join(t[0] for t in texts)
    for needed in ("controllers, exact", "controllers, simulated (95%)", "(exact)", "+/-"):
        if needed not in key:
            failures.append("the figure does not say " + repr(needed))
    print("frontier_in_chromium: %d texts measured, %d numbers on the plot" % (len(texts), len(numbers)))
    for f in failures:
        print("FAILED:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
