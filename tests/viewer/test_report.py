#!/usr/bin/env python3
"""skuba-report on the short test log (with and without a summary) writes every plot as a
non-empty, non-blank PNG referenced from index.html; on a log with no usable channel and a
broken summary it still writes the page, saying "no data"; a missing log is exit status 1.

  test_report.py --report BIN --make-log BIN --out DIR
"""
import argparse
import os
import re
import subprocess
import sys

PLOTS = ["timeline", "ball_heatmap", "tracks", "possession", "distance_speed", "fouls", "radio", "faults"]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def check_page(out, expect_plots):
    page = open(os.path.join(out, "index.html")).read()
    imgs = re.findall(r'<img src="([^"]+)"', page)
    for name in expect_plots:
        png = os.path.join(out, name + ".png")
        check(name + ".png" in imgs, f"{out}: index.html does not show {name}.png")
        check(os.path.exists(png) and os.path.getsize(png) > 2000, f"{png}: missing or empty")
        if os.path.exists(png):
            import matplotlib.image
            img = matplotlib.image.imread(png)
            check(img.std() > 0.01, f"{png}: blank")
    return page


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--report", required=True)
    ap.add_argument("--make-log", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    log, summary = os.path.join(a.out, "match.lcmlog"), os.path.join(a.out, "summary.json")
    subprocess.run([a.make_log, log, "--summary", summary], check=True, stdout=subprocess.DEVNULL)

    full = os.path.join(a.out, "with_summary")
    r = subprocess.run([a.report, log, summary, "--out", full], capture_output=True, text=True)
    check(r.returncode == 0, f"report with summary: exit {r.returncode}: {r.stderr}")
    page = check_page(full, PLOTS)
    check("no data" not in page, "report with summary: a plot says no data")
    check("blue 1 : 0 yellow" in page, "report: the score of the last referee message is missing")
    # make_test_log: every 10th feedback frame lost; each feedback frame acknowledges the command
    # sent 4 ms before it
    for robot in ("blue 0", "blue 1", "yellow 0", "yellow 3"):
        row = re.search(rf"<tr><td>{robot}</td><td>(\d+)</td><td>(\d+)</td><td>([\d.]+) %</td><td>([\d.]+) ms", page)
        check(row is not None, f"report: no radio row for {robot}")
        if row:
            check(abs(float(row.group(3)) - 10.0) < 0.5, f"report: {robot} misses {row.group(3)} % of feedback, log 10 %")
            check(float(row.group(4)) == 4.0, f"report: {robot} latency {row.group(4)} ms, log 4 ms")

    bare = os.path.join(a.out, "log_only")
    r = subprocess.run([a.report, log, "--out", bare], capture_output=True, text=True)
    check(r.returncode == 0, f"report without summary: exit {r.returncode}: {r.stderr}")
    check_page(bare, [p for p in PLOTS if p != "fouls"])  # fouls come from the summary or game events

    # A log of garbage and a summary that is not JSON: the page says no data, nothing fails.
    junk_log, junk_summary = os.path.join(a.out, "junk.lcmlog"), os.path.join(a.out, "junk.json")
    with open(junk_log, "wb") as f:
        f.write(bytes(range(256)) * 64 + b"\xed\xa1\xda\x01" + b"\xff" * 40)
    with open(junk_summary, "w") as f:
        f.write("{not json")
    empty = os.path.join(a.out, "junk")
    r = subprocess.run([a.report, junk_log, junk_summary, "--out", empty], capture_output=True, text=True)
    check(r.returncode == 0, f"report on junk: exit {r.returncode}: {r.stderr}")
    page = open(os.path.join(empty, "index.html")).read()
    check(page.count("no data") == len(PLOTS) + 1, f"junk: {page.count('no data')} 'no data', want one per plot and the radio table")

    r = subprocess.run([a.report, os.path.join(a.out, "nonexistent.lcmlog"), "--out", empty], capture_output=True)
    check(r.returncode == 1, f"missing log: exit {r.returncode}, want 1")
    r = subprocess.run([a.report, log], capture_output=True)
    check(r.returncode == 2, f"no --out: exit {r.returncode}, want 2")
    if failures:
        print(f"{len(failures)} failure(s)")
        return 1
    print("report test: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
