#!/usr/bin/python3
"""Opens ridelab's report.html in headless Chromium (Debian's chromium) as a reader would:
no console errors, and the figures rendered (screenshots of figure regions are not blank).

    report_in_chromium.py RIDELAB_BINARY
Exit 0 on success; prints what failed otherwise. Uses only the Python standard library.
"""
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import xml.etree.ElementTree
import zlib

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--hide-scrollbars"]


def chromium():
    for name in ("chromium", "chromium-browser"):
        path = shutil.which(name)
        if path:
            return path
    return None


def decode_png(data):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width, height, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, ctype = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and ctype in (2, 6), "unsupported PNG format"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    bpp = 3 if ctype == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - bpp] if i >= bpp else 0
            b = prev[i]
            c = prev[i - bpp] if i >= bpp else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * bpp:x * bpp + 3]) for x in range(width)])
        prev = line
    return width, height, rows


def main():
    binary = os.path.abspath(sys.argv[1])
    browser = chromium()
    if browser is None:
        print("FAILED: chromium is not installed (Debian: apt-get install chromium)")
        return 1
    work = tempfile.mkdtemp(prefix="ridelab_browser_")
    failures = []
    try:
        out = os.path.join(work, "paper")
        subprocess.run([binary, "reproduce", "--out", out], check=True, stdout=subprocess.DEVNULL)
        report = os.path.join(out, "report.html")
        # 0. every figure's SVG is well-formed XML
        figures = os.path.join(out, "figures")
        svgs = [f for f in sorted(os.listdir(figures)) if f.endswith(".svg")]
        if len(svgs) < 16:
            failures.append("%d SVG figures, expected 16" % len(svgs))
        for f in svgs:
            try:
                root = xml.etree.ElementTree.parse(os.path.join(figures, f)).getroot()
                if not root.tag.endswith("svg"):
                    failures.append(f + ": root element is " + root.tag)
            except xml.etree.ElementTree.ParseError as e:
                failures.append(f + ": not well-formed SVG: " + str(e))
        profile = os.path.join(work, "profile")
        # 1. console: Chromium logs every console message to stderr with --enable-logging
        log = subprocess.run([browser, *CHROMIUM_FLAGS, "--user-data-dir=" + profile,
                              "--enable-logging=stderr", "--v=0", "--dump-dom", "file://" + report],
                             capture_output=True, text=True, timeout=120)
        if log.returncode != 0:
            failures.append("chromium failed to load the report: " + log.stderr[-500:])
        console = [l for l in log.stderr.splitlines() if "CONSOLE" in l or "Uncaught" in l]
        if console:
            failures.append("console messages: " + " | ".join(console[:5]))
        if log.stdout.count("<svg") < 14:
            failures.append("the DOM holds %d inline SVG figures, expected at least 14" % log.stdout.count("<svg"))
        # 2. figures rendered: one tall screenshot of the whole page at half scale; every
        #    figure draws saturated colours (gnuplot's lines, the surfaces' palette), text and
        #    tables do not. Count the bands of the page that hold such pixels.
        shot = os.path.join(work, "report.png")
        subprocess.run([browser, *CHROMIUM_FLAGS, "--user-data-dir=" + profile,
                        "--force-device-scale-factor=0.5", "--window-size=1100,16000",
                        "--screenshot=" + shot, "file://" + report],
                       capture_output=True, timeout=180)
        if not os.path.exists(shot):
            failures.append("no screenshot")
        else:
            w, h, rows = decode_png(open(shot, "rb").read())
            band, coloured_bands, text_pixels = 100, 0, 0
            for top in range(0, h, band):
                region = [px for row in rows[top:top + band:2] for px in row[::2]]
                coloured = sum(1 for r, g, b in region if max(r, g, b) - min(r, g, b) > 80)
                coloured_bands += coloured >= 20
                if top == 0:
                    text_pixels = sum(1 for r, g, b in region if r + g + b < 300)
            print("report_in_chromium: %dx%d screenshot, %d bands with figure colours, %d dark pixels "
                  "in the title band" % (w, h, coloured_bands, text_pixels))
            if text_pixels < 50:
                failures.append("the top of the page is blank")
            if coloured_bands < 25:  # 16 figures span about 37 bands; a report without them 9
                failures.append("only %d bands of the page show figure colours; the figures did not "
                                "render" % coloured_bands)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    for f in failures:
        print("FAILED:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
