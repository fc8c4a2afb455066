#!/usr/bin/python3
"""The viewer's and the report's figures for the docs: a screenshot of skuba-view's page at a
moment of a log, and of skuba-report's page for the same log (docs/viewer.md says how they
were made).

  viewer/figures.py --bin build/native/bin --log LOG [--summary FILE] [--t SECONDS]
                    [--chromium /usr/bin/chromium] --out docs/figures
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "viewer"))
from cdp import Browser  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True, help="directory with skuba-view and skuba-report")
    ap.add_argument("--log", required=True)
    ap.add_argument("--summary")
    ap.add_argument("--t", type=float, default=None, help="moment to show, s from the log's start (default: middle)")
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    view = subprocess.Popen([os.path.join(a.bin, "skuba-view"), "--log", a.log, "--port", "0", "--quiet"],
                            stdout=subprocess.PIPE, text=True)
    browser = Browser(a.chromium, 1400, 820)
    try:
        port = re.search(r":(\d+)/", view.stdout.readline()).group(1)
        browser.navigate(f"http://127.0.0.1:{port}/")

        def state():
            try:
                return json.loads(browser.evaluate("document.getElementById('state').textContent"))
            except (ValueError, RuntimeError):
                return {}

        deadline = time.monotonic() + 30
        while state().get("mode") != "log" and time.monotonic() < deadline:
            time.sleep(0.1)
        duration = browser.evaluate("Number(document.getElementById('slider').max)")
        t = a.t if a.t is not None else duration / 2
        browser.evaluate(f"window.skubaView.send('seek {t}')")
        while abs(state().get("t", -1) - t) > 1e-3 and time.monotonic() < deadline:
            time.sleep(0.1)
        time.sleep(0.3)
        browser.screenshot(os.path.join(a.out, "viewer.png"))
        with tempfile.TemporaryDirectory() as tmp:
            cmd = [os.path.join(a.bin, "skuba-report"), a.log] + ([a.summary] if a.summary else []) + ["--out", tmp]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
            browser.call("Emulation.setDeviceMetricsOverride", width=1300, height=1600, deviceScaleFactor=1,
                         mobile=False)
            browser.navigate("file://" + os.path.join(tmp, "index.html"))
            time.sleep(1.5)
            browser.screenshot(os.path.join(a.out, "report.png"))
        print(f"figures: {os.path.join(a.out, 'viewer.png')}, {os.path.join(a.out, 'report.png')}")
    finally:
        browser.close()
        view.terminate()
        view.wait()
    return 0


if __name__ == "__main__":
    sys.exit(main())
