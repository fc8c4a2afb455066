#!/usr/bin/env python3
"""Headless Chromium against skuba-view replaying a log made here (make_test_log): the page
must draw the robots and the ball where the log has them at every seeked time (backwards and
forwards, by the slider, by frame steps and by playing), count hostile commands without
stopping, and its screenshot must show each team's colour where its robots are.

  test_viewer_browser.py --view BIN --make-log BIN --chromium BIN --out DIR [--figure PNG]
  test_viewer_browser.py ... --live URL --logplayer BIN
      live mode instead: skuba-view on the LCM bus at URL while lcm-logplayer replays the
      log onto it; every drawn frame must be one moment of the known paths.
"""
import argparse
import json
import math
import os
import re
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cdp import Browser  # noqa: E402

TRUTH_PERIOD_S = 0.01  # make_test_log: ground truth every 10 ms
EVENT_TIMES_S = [3.0, 3.9, 4.5]  # make_test_log's game events


# The paths make_test_log.cpp writes (t in s from the log's start).
def robots_at(t):
    return {
        ("blue", 0): (-3.0 + 1.0 * t, 1.0, 0.5 * t),
        ("blue", 1): (-2.0, -1.5 + 0.5 * t, math.pi / 2),
        ("yellow", 0): (3.0 - 1.0 * t, -1.0, math.pi),
        ("yellow", 3): (2.0, 2.0 - 0.5 * t, -math.pi / 2),
    }


def ball_at(t):
    z = 0.0215 + 0.5 * math.sin(math.pi * (t - 4.0)) if 4.0 <= t <= 5.0 else 0.0215
    return (-1.0 + 0.5 * t, -0.5 + 0.2 * t, z)


def sample_time(t):
    """The ground-truth sample shown at t: the latest at or before it."""
    return math.floor(t / TRUTH_PERIOD_S + 1e-6) * TRUTH_PERIOD_S


failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def angle_diff(a, b):
    return abs(math.remainder(a - b, 2 * math.pi))


def check_state(state, t_expected, label):
    ts = sample_time(t_expected)
    check(abs(state["t"] - t_expected) < 1e-6, f"{label}: page time {state['t']} != {t_expected}")
    check(state["source"] == "ground_truth", f"{label}: drawn from {state['source']}, not ground truth")
    want = robots_at(ts)
    got = {(r["team"], r["id"]): r for r in state["robots"]}
    check(set(got) == set(want), f"{label}: robots {sorted(got)} != {sorted(want)}")
    for k, (x, y, th) in want.items():
        if k in got:
            r = got[k]
            check(abs(r["x"] - x) < 1e-6 and abs(r["y"] - y) < 1e-6,
                  f"{label}: {k} at ({r['x']}, {r['y']}), log has ({x}, {y}) at {ts:.2f} s")
            check(angle_diff(r["theta"], th) < 1e-6, f"{label}: {k} heading {r['theta']} != {th}")
    bx, by, bz = ball_at(ts)
    b = state["ball"]
    check(b is not None and abs(b["x"] - bx) < 1e-6 and abs(b["y"] - by) < 1e-6 and abs(b["z"] - bz) < 1e-6,
          f"{label}: ball {b} != ({bx}, {by}, {bz})")


def live_test(args, log):
    view = subprocess.Popen([args.view, "--lcm-url", args.live, "--port", "0"], stdout=subprocess.PIPE, text=True)
    player = browser = None
    try:
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", view.stdout.readline())
        if not m:
            raise RuntimeError("skuba-view did not say where it serves")
        player = subprocess.Popen(["sh", "-c", f'while "{args.logplayer}" --lcm-url="{args.live}" "{log}"; do :; done'],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        browser = Browser(args.chromium)
        browser.navigate(f"http://127.0.0.1:{m.group(1)}/")
        seen = 0
        deadline = time.monotonic() + 60
        last_t = None
        while seen < 20 and time.monotonic() < deadline:
            try:
                st = json.loads(browser.evaluate("document.getElementById('state').textContent"))
            except (json.JSONDecodeError, RuntimeError):
                st = {}
            if st.get("mode") == "live" and st.get("source") == "ground_truth" and st["t"] != last_t:
                last_t = st["t"]
                b0 = next(r for r in st["robots"] if (r["team"], r["id"]) == ("blue", 0))
                t = round((b0["x"] + 3.0) / TRUTH_PERIOD_S) * TRUTH_PERIOD_S  # blue 0 runs x = -3 + t
                check_state(dict(st, t=t), t, f"live frame {seen}")
                seen += 1
            time.sleep(0.1)
        check(seen >= 20, f"live: only {seen} frames drawn from the bus")
        check(view.poll() is None, "skuba-view exited")
    finally:
        if browser:
            browser.close()
        if player:
            os.kill(player.pid, 15)
            player.wait()
        view.terminate()
        out, _ = view.communicate(timeout=10)
        print(out.strip())
    if failures:
        print(f"{len(failures)} failure(s)")
        return 1
    print("viewer live test: all checks passed")
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--view", required=True)
    ap.add_argument("--make-log", required=True)
    ap.add_argument("--chromium", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--figure", help="also save the screenshot here (docs/figures/viewer.png)")
    ap.add_argument("--live", metavar="URL", help="test live mode on this LCM URL")
    ap.add_argument("--logplayer", default="lcm-logplayer")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    log = os.path.join(args.out, "viewer_test.lcmlog")
    subprocess.run([args.make_log, log], check=True, stdout=subprocess.DEVNULL)
    if args.live:
        return live_test(args, log)

    view = subprocess.Popen([args.view, "--log", log, "--port", "0"], stdout=subprocess.PIPE, text=True)
    browser = None
    try:
        line = view.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        if not m:
            raise RuntimeError("skuba-view did not say where it serves: %r" % line)
        port = int(m.group(1))
        base = f"http://127.0.0.1:{port}/"

        # Hostile HTTP: paths out of the web root, unknown files, bytes that are not HTTP.
        for path in ["../../etc/passwd", "%2e%2e/%2e%2e/etc/passwd", "nothing.html", "index.html?x=<script>"]:
            try:
                code = urllib.request.urlopen(base + path, timeout=10).status
            except urllib.error.HTTPError as e:
                code = e.code
            check(code in (404, 200) and not (code == 200 and "passwd" in path), f"GET {path}: {code}")
        with socket.create_connection(("127.0.0.1", port), timeout=10) as s:
            s.sendall(b"\x00\xff\xfe not http at all\r\n\r\n")
            try:
                s.recv(100)
            except OSError:
                pass

        browser = Browser(args.chromium)
        browser.navigate(base)

        def state():
            text = browser.evaluate("document.getElementById('state').textContent")
            return json.loads(text)

        def wait_for(pred, what, timeout=30.0):
            deadline = time.monotonic() + timeout
            last = None
            while time.monotonic() < deadline:
                try:
                    last = state()
                    if pred(last):
                        return last
                except (json.JSONDecodeError, RuntimeError):
                    pass
                time.sleep(0.05)
            raise RuntimeError(f"timed out waiting for {what}; last state {last}")

        s0 = wait_for(lambda s: s.get("mode") == "log" and s.get("source") == "ground_truth", "the first frame")
        check_state(s0, 0.0, "start")

        def seek_by_slider(t):
            before = state()["frame"]
            browser.evaluate(f"(() => {{ const s = document.getElementById('slider'); s.value = '{t}';"
                             " s.dispatchEvent(new Event('change')); })()")
            return wait_for(lambda s: s["frame"] > before and abs(s["t"] - t) < 1e-6, f"seek to {t}")

        def click(button_id, t_expected):
            before = state()["frame"]
            browser.evaluate(f"document.getElementById('{button_id}').click()")
            return wait_for(lambda s: s["frame"] > before and abs(s["t"] - t_expected) < 1e-6,
                            f"{button_id} to {t_expected}")

        # Seeks forwards, backwards, into the chip (ball in the air), between two samples.
        for t in [2.0, 1.0, 4.5, 0.337, 5.99, 3.95]:
            st = seek_by_slider(t)
            check_state(st, t, f"seek {t}")
            want = sum(1 for e in EVENT_TIMES_S if e <= t)
            check(st.get("events") == want, f"seek {t}: {st.get('events')} game events listed, log has {want}")
        st = seek_by_slider(0.337)
        check_state(click("step-fwd", 0.34), 0.34, "step forward")
        check_state(click("step-back", 0.33), 0.33, "step back")
        check_state(click("step-back", 0.32), 0.32, "step back again")

        # Playing at 4x from 1 s: time runs, positions stay those of the sample at or before it.
        seek_by_slider(1.0)
        browser.evaluate("document.getElementById('speed').value = '4';"
                         "document.getElementById('speed').dispatchEvent(new Event('change'));"
                         "document.getElementById('play').click()")
        st = wait_for(lambda s: s["playing"] and s["t"] > 1.5, "playback")
        browser.evaluate("document.getElementById('play').click()")
        st = wait_for(lambda s: not s["playing"], "pause")
        check(st["speed"] == 4, f"speed {st['speed']} != 4")
        check_state(st, st["t"], "after playing")

        # Referee state and the log's hostile content counted.
        st = seek_by_slider(3.5)
        check(st.get("referee", {}).get("blue") == 1, f"score at 3.5 s: {st.get('referee')}")
        stats = st["stats"]
        check(stats.get("log_bad_regions") == 1, f"log bad regions {stats.get('log_bad_regions')} != 1")
        check(stats.get("undecodable", 0) >= 1 and stats.get("unknown_type", 0) >= 1, f"log stats {stats}")

        # Hostile commands: counted, the stream goes on; an oversized one closes only that
        # connection, and the page reconnects.
        browser.evaluate("['seek banana', 'speed 1e9', 'step 0.5', 'play now', '\\u0000\\u00ff', 'seek NaN']"
                         ".forEach((c) => window.skubaView.send(c)); window.skubaView.send('state')")
        st = wait_for(lambda s: s["stats"]["bad_commands"] >= 6, "bad commands counted")
        browser.evaluate("window.skubaView.send('x'.repeat(100000))")
        time.sleep(0.2)
        st = wait_for(lambda s: s["stats"]["bad_commands"] >= 7, "the oversized command counted after reconnect")
        check(view.poll() is None, "skuba-view exited on hostile input")

        # Screenshot at 2 s: each robot's disc in its team's colour at its drawn place.
        st = seek_by_slider(2.0)
        check_state(st, 2.0, "screenshot")
        shot = os.path.join(args.out, "viewer.png")
        browser.screenshot(shot)
        if args.figure:
            browser.screenshot(args.figure)
        import matplotlib.image  # Debian's matplotlib (reads PNG)
        img = matplotlib.image.imread(shot)
        h, w = img.shape[0], img.shape[1]
        colours = {"blue": (0x1F, 0x5E, 0xFF), "yellow": (0xFF, 0xD0, 0x00)}
        rad_px = 0.09 * st["view"]["scale"]
        v = st["view"]
        for r in st["robots"]:
            # where the field position must land: canvas centre + (field - view centre) * scale, y up
            cx = v["left"] + v["width"] / 2 + (r["x"] - v["cx"]) * v["scale"]
            cy = v["top"] + v["height"] / 2 - (r["y"] - v["cy"]) * v["scale"]
            check(abs(cx - (r["px"] + v["left"])) < 0.5 and abs(cy - (r["py"] + v["top"])) < 0.5,
                  f"screenshot: {r['team']} {r['id']} drawn at ({r['px']}, {r['py']}), expected ({cx}, {cy})")
            hits = {"blue": 0, "yellow": 0}
            n = 0
            for i in range(-6, 7):
                for j in range(-6, 7):
                    dx, dy = i / 6 * 0.7 * rad_px, j / 6 * 0.7 * rad_px
                    if dx * dx + dy * dy > (0.7 * rad_px) ** 2:
                        continue
                    x, y = int(round(cx + dx)), int(round(cy + dy))
                    if not (0 <= x < w and 0 <= y < h):
                        continue
                    px = [float(c) * 255 for c in img[y, x][:3]]
                    n += 1
                    for team, c in colours.items():
                        if sum((a - b) ** 2 for a, b in zip(px, c)) < 60 ** 2:
                            hits[team] += 1
            other = "yellow" if r["team"] == "blue" else "blue"
            check(n > 0 and hits[r["team"]] >= 0.5 * n and hits[other] == 0,
                  f"screenshot: {r['team']} {r['id']} at px ({cx:.0f}, {cy:.0f}): {hits} of {n} samples")
        print(f"screenshot: {shot}")

        # Zoom about the cursor keeps the field point under it; drag pans; double-click refits.
        fitted = st["view"]
        px, py = fitted["left"] + 300, fitted["top"] + 200
        fx = fitted["cx"] + (300 - fitted["width"] / 2) / fitted["scale"]
        fy = fitted["cy"] - (200 - fitted["height"] / 2) / fitted["scale"]
        before = state()["frame"]
        browser.evaluate(f"document.getElementById('field').dispatchEvent(new WheelEvent('wheel', "
                         f"{{deltaY: -300, clientX: {px}, clientY: {py}, bubbles: true, cancelable: true}}))")
        z = wait_for(lambda s: s["frame"] > before, "zoom")["view"]
        check(z["scale"] > 1.5 * fitted["scale"], f"zoom: scale {fitted['scale']} -> {z['scale']}")
        gx = z["cx"] + (300 - z["width"] / 2) / z["scale"]
        gy = z["cy"] - (200 - z["height"] / 2) / z["scale"]
        check(abs(gx - fx) < 1e-6 and abs(gy - fy) < 1e-6, f"zoom moved the point under the cursor: {fx, fy} -> {gx, gy}")
        before = state()["frame"]
        browser.evaluate(f"(() => {{ const c = document.getElementById('field');"
                         f" c.dispatchEvent(new MouseEvent('mousedown', {{clientX: {px}, clientY: {py}, bubbles: true}}));"
                         f" window.dispatchEvent(new MouseEvent('mousemove', {{clientX: {px + 100}, clientY: {py + 50}}}));"
                         f" window.dispatchEvent(new MouseEvent('mouseup', {{}})); }})()")
        d = wait_for(lambda s: s["frame"] > before, "pan")["view"]
        check(abs((z["cx"] - d["cx"]) - 100 / z["scale"]) < 1e-6 and abs((d["cy"] - z["cy"]) - 50 / z["scale"]) < 1e-6,
              f"pan by (100, 50) px moved the view centre by ({z['cx'] - d['cx']}, {d['cy'] - z['cy']}) m")
        before = state()["frame"]
        browser.evaluate("document.getElementById('field').dispatchEvent(new MouseEvent('dblclick', {bubbles: true}))")
        f2 = wait_for(lambda s: s["frame"] > before, "fit")["view"]
        check(abs(f2["scale"] - fitted["scale"]) < 1e-9 and f2["cx"] == 0 and f2["cy"] == 0, f"fit: {f2} != {fitted}")
    finally:
        if browser:
            browser.close()
        view.terminate()
        try:
            out, _ = view.communicate(timeout=10)
            print(out.strip())
        except subprocess.TimeoutExpired:
            view.kill()
            failures.append("skuba-view did not stop on SIGTERM")
    check(view.returncode == 0, f"skuba-view exit code {view.returncode}")
    if failures:
        print(f"{len(failures)} failure(s)")
        return 1
    print("viewer browser test: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
