#!/usr/bin/python3
"""skuba-report: a match report (HTML page with PNG plots) from an LCM log and, optionally,
the match summary JSON of skuba-match (docs/viewer.md, docs/referee.md for the summary).

  skuba-report LOG [SUMMARY] --out DIR [--title TEXT]

Writes DIR/index.html and one PNG per plot. A plot whose channels (or summary keys) are
missing says "no data" instead. Exit status: 0 written, 1 log unreadable, 2 bad usage.
Needs Debian's python3 (matplotlib) and the generated LCM types on PYTHONPATH (the
installed wrapper sets it).
"""
import argparse
import collections
import html
import json
import math
import os
import struct
import sys

import matplotlib
import matplotlib.colors

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

try:
    import skuba  # the generated LCM types
except ImportError:  # pragma: no cover - the wrapper sets PYTHONPATH
    sys.exit("skuba-report: the generated LCM types (package skuba) are not on PYTHONPATH")

# common/field_geometry.hpp defaults (SSL Division B) and common/channels.hpp names.
FIELD = dict(length_m=9.0, width_m=6.0, boundary_width_m=0.3, goal_width_m=1.0, goal_depth_m=0.18,
             defense_depth_m=1.0, defense_width_m=2.0, center_circle_radius_m=0.5, robot_radius_m=0.09,
             ball_radius_m=0.0215)
CH_VISION, CH_TRUTH, CH_REFEREE, CH_EVENTS = "SKUBA_VISION", "SKUBA_GROUND_TRUTH", "SKUBA_REFEREE", "SKUBA_GAME_EVENT"
TEAMS = ("blue", "yellow")
TEAM_COLOURS = {"blue": "#1f5eff", "yellow": "#e0b400"}
# docs/radio_protocol.md fault bits
FAULTS = ["COMMAND_TIMEOUT", "BATTERY_LOW", "OVERCURRENT", "HALL", "ENCODER", "WHEEL_STALL", "TICK_OVERRUN",
          "WATCHDOG", "KICKER_LINK", "KICKER", "DRIBBLER"]
COMMANDS = {0: "HALT", 1: "STOP", 2: "NORMAL_START", 3: "FORCE_START", 4: "KICKOFF_Y", 5: "KICKOFF_B",
            6: "PENALTY_Y", 7: "PENALTY_B", 8: "DIRECT_Y", 9: "DIRECT_B", 10: "INDIRECT_Y", 11: "INDIRECT_B",
            12: "TIMEOUT_Y", 13: "TIMEOUT_B", 16: "PLACEMENT_Y", 17: "PLACEMENT_B"}
POSSESSION_M = 0.09 + 0.0215 + 0.05  # ball centre this close to a robot centre: that robot has the ball
SYNC = 0xEDA1DA01


# ---- reading the log -------------------------------------------------------------------------
def read_log(path, stats):
    """Yields (utime, channel, data) for every event; skips bytes that are no event (counted)."""
    with open(path, "rb") as f:
        buf = f.read()
    pos, n = 0, len(buf)
    sync = struct.pack(">I", SYNC)
    in_bad = False  # one damaged stretch counts once, however many false sync words it holds

    def bad(pos):
        nonlocal in_bad
        if not in_bad:
            stats["bad_regions"] += 1
        in_bad = True
        return buf.find(sync, pos + 1)

    while pos + 28 <= n:
        if buf[pos:pos + 4] != sync:
            pos = bad(pos)
            if pos < 0:
                break
            continue
        _, utime, clen, dlen = struct.unpack_from(">qqii", buf, pos + 4)
        end = pos + 28 + clen + dlen
        if clen <= 0 or clen > 255 or dlen < 0 or end > n:
            if end > n and 0 < clen <= 255 and dlen >= 0:
                stats["truncated"] += 1
                break
            pos = bad(pos)
            if pos < 0:
                break
            continue
        channel = buf[pos + 28:pos + 28 + clen]
        if any(c < 0x20 or c >= 0x7F for c in channel):
            pos = bad(pos)
            if pos < 0:
                break
            continue
        in_bad = False
        channel = channel.decode("ascii")
        yield utime, channel, buf[pos + 28 + clen:end]
        pos = end


def type_table():
    table = {}
    for name in dir(skuba):
        cls = getattr(skuba, name)
        fp = getattr(cls, "_get_packed_fingerprint", None)
        if fp is not None:
            table[fp()] = cls
    return table


class Match:
    """What the plots need, collected in one pass over the log."""

    def __init__(self):
        self.t0 = None
        self.truth = []        # (t, ball (x, y, z), {(team, id): (x, y, vx, vy, faults)})
        self.vision_ball = []  # (t, x, y)
        self.vision_robots = collections.defaultdict(list)  # (team, id) -> [(t, x, y)]
        self.referee = []      # (t, msg)
        self.events = []       # (t, dict)
        self.event_keys = set()
        self.feedback = []     # (t, team, id, ack, faults, battery)
        self.radio_cmd = collections.defaultdict(list)  # (team, id) -> [(t_us, seq)]
        self.radio_fb = collections.Counter()           # (team, id) -> frames
        self.radio_ack = collections.defaultdict(list)  # (team, id) -> [(t_us, acknowledged seq)]
        self.channels = collections.Counter()
        self.stats = collections.Counter()

    def add_event(self, t, e):
        """Each event once: the referee message repeats the events since the game last ran."""
        key = (e.get("utime"), e.get("type"), e.get("by_team"), e.get("by_bot"))
        if key[0] is None or key not in self.event_keys:
            self.event_keys.add(key)
            self.events.append((self.t(e["utime"]) if isinstance(e.get("utime"), int) else t, e))

    def t(self, utime):
        return (utime - self.t0) * 1e-6


def team_name(i):
    return TEAMS[i] if i in (0, 1) else str(i)


def radio(m, utime, data, radio_fp):
    """Counts one radio_frame_t: (time, sequence) per robot for commands, (time, acknowledged
    sequence) for feedback. The per-robot sequence is byte 6 of the on-air frame (a command's
    sequence, a feedback frame's ack sequence; docs/radio_protocol.md); the radio_frame_t
    sequence, which counts the whole channel's frames, stands in when the payload is no frame."""
    if len(data) < 25 or data[:8] != radio_fp:
        return False
    frame_utime, team, rid, direction, seq, length = struct.unpack_from(">qbbbih", data, 8)
    if 7 <= length <= len(data) - 25 and data[25] == 0xA5 and data[26] == 0x5A:
        seq = data[31]
    key = (team_name(team), rid)
    if direction == 0:
        m.radio_cmd[key].append((frame_utime, seq))
    else:
        m.radio_fb[key] += 1
        m.radio_ack[key].append((frame_utime, seq))
    return True


def load(path):
    m = Match()
    types = type_table()
    radio_fp = skuba.radio_frame_t._get_packed_fingerprint()
    input_cls = getattr(skuba, "sim_input_t", None)
    input_fp = input_cls._get_packed_fingerprint() if input_cls else None
    for utime, channel, data in read_log(path, m.stats):
        if m.t0 is None:
            m.t0 = utime
        m.channels[channel] += 1
        fp = data[:8]
        t = m.t(utime)
        if fp == input_fp:  # the simulator's input records: the AIs' radio commands of a compact log
            try:
                rec = skuba.sim_input_t.decode(data)
            except Exception:  # noqa: BLE001
                m.stats["undecodable"] += 1
                continue
            if rec.channel.startswith("SKUBA_RADIO_CMD_"):
                radio(m, rec.utime, bytes(rec.data), radio_fp)
            continue
        if fp == radio_fp:  # fast path: the radio is most of the log
            if not radio(m, utime, data, radio_fp):
                m.stats["undecodable"] += 1
            continue
        cls = types.get(fp)
        if cls is None:
            m.stats["unknown_type"] += 1
            continue
        try:
            msg = cls.decode(data)
        except Exception:  # noqa: BLE001  (hostile bytes: any decode error)
            m.stats["undecodable"] += 1
            continue
        name = cls.__name__
        if name == "ground_truth_t":
            robots = {(team_name(r.team), r.robot_id): (r.x, r.y, r.vx, r.vy, r.fault_flags) for r in msg.robots}
            m.truth.append((t, (msg.ball_x, msg.ball_y, msg.ball_z), robots))
        elif name == "vision_detection_t":
            for b in msg.balls[:1]:
                m.vision_ball.append((t, b.x * 1e-3, b.y * 1e-3))
            for team, robots in (("blue", msg.robots_blue), ("yellow", msg.robots_yellow)):
                for r in robots:
                    m.vision_robots[(team, r.robot_id)].append((t, r.x * 1e-3, r.y * 1e-3))
        elif name == "referee_t":
            m.referee.append((t, msg))
            for e in getattr(msg, "game_events", []) or []:
                m.add_event(t, event_dict(e))
        elif name == "robot_feedback_t":
            m.feedback.append((t, team_name(msg.team), msg.robot_id, msg.ack_sequence, msg.fault_flags,
                               msg.battery_v, utime))
        elif name == "game_event_t" or channel == CH_EVENTS:
            m.add_event(t, event_dict(msg))
    if m.t0 is None:
        m.t0 = 0
    return m


def event_dict(e):
    out = {}
    for k in getattr(e, "__slots__", []):
        v = getattr(e, k, None)
        if isinstance(v, (int, float, str, bool)):
            out[k] = v
    return out


def event_names():
    cls = getattr(skuba, "game_event_t", None)
    return {v: k[5:] for k, v in vars(cls).items() if k.startswith("TYPE_")} if cls else {}


EVENT_NAMES = event_names()


def event_type(e):
    if "type_name" in e:
        return str(e["type_name"])
    if "type" in e:
        return EVENT_NAMES.get(e["type"], str(e["type"]))
    for k in ("kind", "name"):
        if k in e:
            return str(e[k])
    return "event"


def event_team(e):
    v = e.get("by_team", e.get("team"))
    return team_name(v) if isinstance(v, int) else (v or "")


# ---- drawing -----------------------------------------------------------------------------------
def draw_field(ax):
    g = FIELD
    hl, hw, b = g["length_m"] / 2, g["width_m"] / 2, g["boundary_width_m"]
    ax.add_patch(plt.Rectangle((-hl - b, -hw - b), 2 * (hl + b), 2 * (hw + b), color="#15512a", zorder=0))
    ax.add_patch(plt.Rectangle((-hl, -hw), 2 * hl, 2 * hw, fill=False, ec="white", lw=1, zorder=1))
    ax.plot([0, 0], [-hw, hw], color="white", lw=1, zorder=1)
    ax.add_patch(plt.Circle((0, 0), g["center_circle_radius_m"], fill=False, ec="white", lw=1, zorder=1))
    for s in (-1, 1):
        d, w = g["defense_depth_m"], g["defense_width_m"] / 2
        ax.plot([s * hl, s * (hl - d), s * (hl - d), s * hl], [w, w, -w, -w], color="white", lw=1, zorder=1)
        gw, gd = g["goal_width_m"] / 2, g["goal_depth_m"]
        ax.plot([s * hl, s * (hl + gd), s * (hl + gd), s * hl], [gw, gw, -gw, -gw], color="#ccc", lw=2, zorder=1)
    ax.set_xlim(-hl - b, hl + b)
    ax.set_ylim(-hw - b, hw + b)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


class Report:
    def __init__(self, out):
        self.out = out
        self.sections = []

    def figure(self, name, title, fn, needs, wide=False):
        """fn(fig) draws and returns True, or returns False / raises NoData when there is nothing."""
        fig = plt.figure(figsize=(9, 5.2), dpi=100)
        ok = False
        try:
            ok = fn(fig)
        except NoData:
            ok = False
        if ok:
            fig.savefig(os.path.join(self.out, name + ".png"), bbox_inches="tight")
            self.sections.append((title, f'<img src="{name}.png" alt="{html.escape(title)}">', "wide" if wide else True))
        else:
            self.sections.append((title, f'<p class="nodata">no data ({html.escape(needs)})</p>', True))
        plt.close(fig)

    def text(self, title, body_html):
        self.sections.append((title, body_html, False))

    def write(self, title, source):
        parts = [f"<!DOCTYPE html><html lang=en><head><meta charset=utf-8><title>{html.escape(title)}</title>",
                 "<style>body{font:13px system-ui,sans-serif;max-width:1400px;margin:auto;padding:0 1em}"
                 "img{width:100%}table{border-collapse:collapse}td,th{padding:1px 8px;text-align:left;"
                 "vertical-align:top}.nodata{color:#888;font-style:italic}h2{font-size:15px;margin:.6em 0 .2em;"
                 "border-bottom:1px solid #ccc}.plots{display:grid;grid-template-columns:1fr 1fr;gap:0 1.5em}"
                 ".wide{grid-column:1/-1}.wide img{width:auto;max-width:100%}"
                 "</style></head><body>",
                 f"<h1>{html.escape(title)}</h1><p>{html.escape(os.path.basename(source))}</p>"]
        plots = []
        for t, body, is_plot in self.sections:
            if is_plot:
                cls = ' class="wide"' if is_plot == "wide" else ""
                plots.append(f"<section{cls}><h2>{html.escape(t)}</h2>{body}</section>")
            else:
                parts.append(f"<h2>{html.escape(t)}</h2>{body}")
        parts.append('<div class="plots">' + "".join(plots) + "</div></body></html>")
        with open(os.path.join(self.out, "index.html"), "w") as f:
            f.write("\n".join(parts))


class NoData(Exception):
    pass


def finite_velocity(t, x, y):
    dt = np.maximum(np.diff(t), 1e-3)
    return np.concatenate([[0], np.diff(x) / dt]), np.concatenate([[0], np.diff(y) / dt])


def robot_tracks(m):
    """(team, id) -> arrays t, x, y, vx, vy: ground truth if the log has it, else vision."""
    tracks = {}
    if m.truth:
        acc = collections.defaultdict(list)
        for t, _, robots in m.truth:
            for k, (x, y, vx, vy, _) in robots.items():
                acc[k].append((t, x, y, vx, vy))
        for k, rows in acc.items():
            a = np.array(rows)
            vx, vy = a[:, 3], a[:, 4]
            if len(a) > 1 and not np.any(vx) and not np.any(vy):  # a source without velocities
                vx, vy = finite_velocity(a[:, 0], a[:, 1], a[:, 2])
            tracks[k] = (a[:, 0], a[:, 1], a[:, 2], vx, vy)
        return tracks, "ground truth"
    for k, rows in m.vision_robots.items():
        a = np.array(sorted(rows))
        if len(a) < 2:
            continue
        vx, vy = finite_velocity(a[:, 0], a[:, 1], a[:, 2])
        tracks[k] = (a[:, 0], a[:, 1], a[:, 2], vx, vy)
    return tracks, "vision"


def ball_track(m):
    if m.truth:
        return np.array([(t, b[0], b[1]) for t, b, _ in m.truth]), "ground truth"
    if m.vision_ball:
        return np.array(sorted(m.vision_ball)), "vision"
    return np.zeros((0, 3)), "none"


def plot_timeline(m, summary):
    def fn(fig):
        goals = [g for g in ((summary or {}).get("goals") or []) if isinstance(g, dict) and "t_s" in g]
        types = sorted({event_type(e) for _, e in m.events})
        if not m.referee and not goals and not types:
            return False
        fig.set_size_inches(9, 3.2 + 0.18 * len(types))
        gs = fig.add_gridspec(3, 1, height_ratios=[2, 0.5, max(1.0, 0.25 * len(types))], hspace=0.15)
        ax_score = fig.add_subplot(gs[0])
        ax_cmd = fig.add_subplot(gs[1], sharex=ax_score)
        ax_ev = fig.add_subplot(gs[2], sharex=ax_score)
        end = max([t for t, _ in m.referee] + [t for t, _ in m.events] + [g["t_s"] for g in goals] + [1.0])
        if m.referee:
            ts = [t for t, _ in m.referee]
            for team in TEAMS:
                ax_score.step(ts, [getattr(r, team).score for _, r in m.referee], where="post",
                              color=TEAM_COLOURS[team], label=f"{team} score", lw=2)
            # the command as a band: one colour per command, a legend of those that occur
            spans = collections.defaultdict(list)
            start, prev = m.referee[0][0], m.referee[0][1].command
            for t, r in m.referee[1:] + [(end, None)]:
                if r is None or r.command != prev:
                    spans[prev].append((start, t - start))
                    start, prev = t, (r.command if r is not None else None)
            cmap = plt.get_cmap("tab20")
            for i, (cmd, bars) in enumerate(sorted(spans.items())):
                ax_cmd.broken_barh(bars, (0, 1), color=cmap(i % 20), label=COMMANDS.get(cmd, str(cmd)))
            ax_cmd.legend(fontsize=6, ncol=2, loc="center left", bbox_to_anchor=(1.01, 0.5), frameon=False)
            top = max(max(r.blue.score, r.yellow.score) for _, r in m.referee)
            ax_score.set_ylim(-0.2, top + 0.6)
            ax_score.set_yticks(range(0, top + 1))
        for g in goals:
            ax_score.plot([g["t_s"]], [0.1], marker="*", ms=12, color=TEAM_COLOURS.get(g.get("team"), "k"), ls="none")
        ax_cmd.set_yticks([])
        ax_cmd.set_ylabel("command", fontsize=8, rotation=0, ha="right", va="center")
        for i, et in enumerate(types):
            pts = [(t, event_team(e)) for t, e in m.events if event_type(e) == et]
            ax_ev.scatter([p[0] for p in pts], [i] * len(pts), c=[TEAM_COLOURS.get(p[1], "#444") for p in pts],
                          s=30, marker="|")
        ax_ev.set_yticks(range(len(types)))
        ax_ev.set_yticklabels([t.replace("_", " ").lower() for t in types], fontsize=6)
        ax_ev.set_ylim(-0.5, max(0.5, len(types) - 0.5))
        ax_ev.set_xlabel("time (s)")
        ax_ev.grid(alpha=0.3, axis="x")
        if not types:
            ax_ev.text(0.5, 0.5, "no game events", ha="center", va="center", transform=ax_ev.transAxes)
        ax_score.set_ylabel("goals")
        ax_score.legend(loc="upper left", fontsize=8)
        ax_score.grid(alpha=0.3)
        plt.setp(ax_score.get_xticklabels(), visible=False)
        plt.setp(ax_cmd.get_xticklabels(), visible=False)
        return True
    return fn


def plot_heatmap(m):
    def fn(fig):
        ball, src = ball_track(m)
        if len(ball) == 0:
            return False
        ax = fig.add_subplot(111)
        draw_field(ax)
        g = FIELD
        hl, hw, b = g["length_m"] / 2, g["width_m"] / 2, g["boundary_width_m"]
        h, xe, ye = np.histogram2d(ball[:, 1], ball[:, 2], bins=[60, 40], range=[[-hl - b, hl + b], [-hw - b, hw + b]])
        dt = np.median(np.diff(ball[:, 0])) if len(ball) > 1 else 1.0
        h = np.ma.masked_equal(h * dt, 0)
        norm = matplotlib.colors.LogNorm(vmin=max(dt, h.min()), vmax=max(h.max(), dt * 1.01))
        im = ax.imshow(h.T, origin="lower", extent=[xe[0], xe[-1], ye[0], ye[-1]], cmap="YlOrRd", norm=norm,
                       alpha=0.9, zorder=2)
        fig.colorbar(im, ax=ax, label=f"time the ball spent there (s, {src})")
        return True
    return fn


def plot_tracks(m):
    def fn(fig):
        tracks, src = robot_tracks(m)
        if not tracks:
            return False
        axes = [fig.add_subplot(1, 2, i + 1) for i in range(2)]
        cmap = plt.get_cmap("tab20")
        for ax, team in zip(axes, TEAMS):
            draw_field(ax)
            ax.set_title(f"{team} ({src})", fontsize=10)
            for k in sorted(k for k in tracks if k[0] == team):
                t, x, y, _, _ = tracks[k]
                ax.plot(x, y, lw=0.8, color=cmap(k[1] % 20), label=f"{k[1]}", zorder=3)
                ax.plot(x[-1:], y[-1:], "o", color=cmap(k[1] % 20), ms=4, zorder=4)
            if any(k[0] == team for k in tracks):
                ax.legend(fontsize=6, loc="upper right", title="robot", title_fontsize=6)
        return True
    return fn


def possession_series(m):
    """Per ground-truth sample: 0 blue, 1 yellow, -1 nobody has the ball (closest robot centre
    within POSSESSION_M of the ball centre)."""
    out = []
    for t, ball, robots in m.truth:
        best, who = POSSESSION_M, -1
        for (team, _), (x, y, *_rest) in robots.items():
            d = math.hypot(x - ball[0], y - ball[1])
            if d < best:
                best, who = d, TEAMS.index(team) if team in TEAMS else -1
        out.append((t, who))
    return np.array(out) if out else np.zeros((0, 2))


def plot_possession(m, summary):
    def fn(fig):
        series = possession_series(m)
        share = (summary or {}).get("possession")
        if len(series) == 0 and not isinstance(share, dict):
            return False
        ax = fig.add_subplot(111)
        if len(series):
            t = series[:, 0]
            window = max(1.0, (t[-1] - t[0]) / 30)
            edges = np.arange(t[0], t[-1] + window, window)
            idx = np.clip(np.digitize(t, edges) - 1, 0, len(edges) - 1)
            for code, team in enumerate(TEAMS):
                frac = [np.mean(series[idx == i, 1] == code) if np.any(idx == i) else 0 for i in range(len(edges))]
                ax.step(edges, frac, where="post", color=TEAM_COLOURS[team],
                        label=f"{team}: {np.mean(series[:, 1] == code):.0%} of the time", lw=2)
            ax.set_xlabel(f"time (s), windows of {window:.0f} s")
            ax.set_ylabel("share of the window with the ball")
            ax.set_ylim(0, 1.05)
        if isinstance(share, dict):
            txt = ", ".join(f"{k} {v:.0%}" for k, v in share.items() if isinstance(v, (int, float)))
            ax.set_title(f"summary: {txt}", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        return True
    return fn


def plot_distance_speed(m):
    def fn(fig):
        tracks, src = robot_tracks(m)
        if not tracks:
            return False
        keys = sorted(tracks, key=lambda k: (TEAMS.index(k[0]) if k[0] in TEAMS else 9, k[1]))
        ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
        dist, speeds, labels, colours = [], [], [], []
        for k in keys:
            t, x, y, vx, vy = tracks[k]
            dist.append(float(np.sum(np.hypot(np.diff(x), np.diff(y)))))
            speeds.append(np.hypot(vx, vy))
            labels.append(f"{k[0][0].upper()}{k[1]}")
            colours.append(TEAM_COLOURS.get(k[0], "#444"))
        ax1.bar(labels, dist, color=colours)
        ax1.set_ylabel(f"distance travelled (m, {src})")
        bp = ax2.boxplot(speeds, labels=labels, patch_artist=True, showfliers=False)
        for patch, c in zip(bp["boxes"], colours):
            patch.set_facecolor(c)
        ax2.set_ylabel("speed (m/s)")
        for ax in (ax1, ax2):
            ax.tick_params(axis="x", labelsize=7, rotation=90)
            ax.grid(alpha=0.3, axis="y")
        return True
    return fn


def foul_counts(m, summary):
    """{team: {type: n}} from the summary's "fouls" ({type: {team: n}}, the referee's schema,
    or {team: {type: n}}), else from the game events."""
    fouls = (summary or {}).get("fouls")
    out = collections.defaultdict(collections.Counter)
    if isinstance(fouls, dict):
        team_major = all(k in TEAMS or k == "none" for k in fouls)
        for outer, per in fouls.items():
            if isinstance(per, dict):
                for inner, v in per.items():
                    if isinstance(v, (int, float)) and v:
                        team, kind = (outer, inner) if team_major else (inner, outer)
                        out[team][kind] += v
        if out:
            return out, "summary"
    for _, e in m.events:
        out[event_team(e) or "?"][event_type(e)] += 1
    return out, "game events"


def plot_fouls(m, summary):
    def fn(fig):
        counts, src = foul_counts(m, summary)
        types = sorted({k for per in counts.values() for k in per})
        if not types:
            return False
        ax = fig.add_subplot(111)
        teams = [t for t in TEAMS if t in counts] + [t for t in counts if t not in TEAMS]
        w = 0.8 / max(1, len(teams))
        xs = np.arange(len(types))
        for i, team in enumerate(teams):
            ax.bar(xs + i * w, [counts[team][k] for k in types], w, label=team, color=TEAM_COLOURS.get(team, "#777"))
        ax.set_xticks(xs + w * (len(teams) - 1) / 2)
        ax.set_xticklabels([k.replace("_", " ") for k in types], rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(f"count ({src})")
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3, axis="y")
        return True
    return fn


def radio_figures(m):
    """Per robot: command frames sent, feedback frames back, and latencies (s) from a command
    to the first feedback that acknowledges its sequence number (the frame's byte 6, 8 bits)."""
    rows = []
    lat = collections.defaultdict(list)
    by_robot = collections.defaultdict(list)
    if m.radio_ack:  # the feedback frames themselves (full and compact logs)
        for k, acks in m.radio_ack.items():
            by_robot[k] = list(acks)
    else:  # decoded feedback only
        for t, team, rid, ack, _, _, utime in m.feedback:
            by_robot[(team, rid)].append((utime, ack))
    for k, cmds in m.radio_cmd.items():
        sent = len(cmds)
        back = m.radio_fb.get(k, 0)
        rows.append((k, sent, back))
        fbs = sorted(by_robot.get(k, []))
        last_by_seq = {}
        j = 0
        cmds = sorted(cmds)
        for utime, ack in fbs:
            while j < len(cmds) and cmds[j][0] <= utime:
                last_by_seq[cmds[j][1] & 0xFF] = cmds[j][0]
                j += 1
            c = last_by_seq.pop(ack & 0xFF, None)
            if c is not None:
                lat[k].append((utime - c) * 1e-6)
    return rows, lat


def radio_table(m):
    rows, lat = radio_figures(m)
    if not rows:
        return '<p class="nodata">no data (SKUBA_RADIO_CMD_*, SKUBA_RADIO_FB_*)</p>'
    rows.sort(key=lambda r: (TEAMS.index(r[0][0]) if r[0][0] in TEAMS else 9, r[0][1]))
    out = ["<table><tr><th>robot</th><th>command frames</th><th>feedback frames</th><th>feedback missing</th>"
           "<th>median latency</th><th>acknowledged</th></tr>"]
    for k, sent, back in rows:
        missing = 100.0 * (1 - min(back, sent) / sent) if sent else 0.0
        med = f"{1e3 * float(np.median(lat[k])):.1f} ms" if lat.get(k) else "–"
        out.append(f"<tr><td>{html.escape(k[0])} {k[1]}</td><td>{sent}</td><td>{back}</td><td>{missing:.1f} %</td>"
                   f"<td>{med}</td><td>{len(lat.get(k, []))}</td></tr>")
    return "".join(out) + "</table>"


def plot_radio(m):
    def fn(fig):
        rows, lat = radio_figures(m)
        if not rows:
            return False
        rows.sort(key=lambda r: (TEAMS.index(r[0][0]) if r[0][0] in TEAMS else 9, r[0][1]))
        ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
        labels = [f"{k[0][0].upper()}{k[1]}" for k, _, _ in rows]
        loss = [100.0 * (1 - min(back, sent) / sent) if sent else 0 for _, sent, back in rows]
        ax1.bar(labels, loss, color=[TEAM_COLOURS.get(k[0], "#777") for k, _, _ in rows])
        ax1.set_ylabel("feedback frames missing per command frame (%)")
        ax1.tick_params(axis="x", labelsize=7, rotation=90)
        data = [np.array(lat[k]) * 1e3 for k, _, _ in rows]
        if any(len(d) for d in data):
            ax2.boxplot([d if len(d) else [np.nan] for d in data], labels=labels, showfliers=False)
            ax2.set_ylabel("command to acknowledging feedback (ms)")
            ax2.ticklabel_format(axis="y", useOffset=False)
            ax2.set_ylim(bottom=0)
        else:
            ax2.text(0.5, 0.5, "no acknowledged commands\n(needs robot_feedback_t)", ha="center", transform=ax2.transAxes)
        ax2.tick_params(axis="x", labelsize=7, rotation=90)
        for ax in (ax1, ax2):
            ax.grid(alpha=0.3, axis="y")
        return True
    return fn


def fault_samples(m):
    """(t, team, id, flags) from robot feedback, else from the ground truth's firmware flags."""
    if m.feedback:
        return [(t, team, rid, flags) for t, team, rid, _, flags, _, _ in m.feedback], "robot feedback"
    out = []
    for t, _, robots in m.truth:
        for (team, rid), (*_r, flags) in robots.items():
            out.append((t, team, rid, flags))
    return out, "ground truth"


def plot_faults(m):
    def fn(fig):
        samples, src = fault_samples(m)
        if not samples:
            return False
        keys = sorted({(s[1], s[2]) for s in samples}, key=lambda k: (TEAMS.index(k[0]) if k[0] in TEAMS else 9, k[1]))
        row = {k: i for i, k in enumerate(keys)}
        ax1 = fig.add_subplot(1, 3, (1, 2))
        ax2 = fig.add_subplot(1, 3, 3)
        cmap = plt.get_cmap("tab20")
        counts = collections.Counter()
        for bit in range(16):
            pts = [(t, row[(team, rid)]) for t, team, rid, flags in samples if flags & (1 << bit)]
            if pts:
                name = FAULTS[bit] if bit < len(FAULTS) else f"bit {bit}"
                ax1.scatter([p[0] for p in pts], [p[1] + 0.06 * (bit - 5) for p in pts], s=6, color=cmap(bit),
                            label=name, marker="s")
                counts[name] = len(pts)
        ax1.set_yticks(range(len(keys)))
        ax1.set_yticklabels([f"{k[0][0].upper()}{k[1]}" for k in keys], fontsize=7)
        ax1.set_xlabel(f"time (s), {src}")
        ax1.set_ylim(-0.5, len(keys) - 0.5)
        ax1.grid(alpha=0.3)
        if counts:
            ax1.legend(fontsize=6, loc="upper left")
            names = sorted(counts)
            ax2.barh(names, [counts[n] for n in names], color=[cmap(FAULTS.index(n) if n in FAULTS else 15) for n in names])
            ax2.set_xlabel("samples with the fault")
            ax2.tick_params(axis="y", labelsize=7)
        else:
            ax2.text(0.5, 0.5, "no fault reported", ha="center", transform=ax2.transAxes)
            ax2.set_axis_off()
        return True
    return fn


def summary_table(m, summary, log):
    rows = []
    if m.referee:
        last = m.referee[-1][1]
        rows.append(("score (last referee message)", f"blue {last.blue.score} : {last.yellow.score} yellow"))
    for k in ("score", "seed", "halves_played", "simulated_s", "running_s", "real_time_factor", "possession",
              "cards", "placements", "auto_placements", "stalled_s", "shots"):
        if isinstance(summary, dict) and k in summary:
            rows.append((f"summary: {k}", json.dumps(summary[k])))
    duration = (m.truth[-1][0] if m.truth else max([t for t, _ in m.referee], default=0.0))
    rows.append(("log", f"{os.path.basename(log)}: {sum(m.channels.values())} events, {duration:.1f} s"))
    rows.append(("channels", ", ".join(f"{c} ({n})" for c, n in sorted(m.channels.items()))))
    if m.stats:
        rows.append(("skipped", ", ".join(f"{k.replace('_', ' ')} {v}" for k, v in sorted(m.stats.items()))))
    return "<table>" + "".join(f"<tr><th>{html.escape(a)}</th><td>{html.escape(b)}</td></tr>" for a, b in rows) + "</table>"


def main(argv=None):
    ap = argparse.ArgumentParser(prog="skuba-report", description="HTML match report with plots from an LCM log")
    ap.add_argument("log", help="LCM log of the match (skuba-match --log, lcm-logger)")
    ap.add_argument("summary", nargs="?", help="match summary JSON (skuba-match --summary)")
    ap.add_argument("--out", required=True, help="directory for index.html and the plots (created)")
    ap.add_argument("--title", default="Match report")
    a = ap.parse_args(argv)
    summary = None
    if a.summary:
        try:
            with open(a.summary) as f:
                summary = json.load(f)
            if not isinstance(summary, dict):
                print(f"skuba-report: {a.summary}: not a JSON object; ignored", file=sys.stderr)
                summary = None
        except (OSError, ValueError) as e:
            print(f"skuba-report: {a.summary}: {e}; the report goes on without it", file=sys.stderr)
    try:
        m = load(a.log)
    except OSError as e:
        print(f"skuba-report: cannot read the log: {e}", file=sys.stderr)
        return 1
    os.makedirs(a.out, exist_ok=True)
    r = Report(a.out)
    r.text("Summary", summary_table(m, summary, a.log))
    r.figure("timeline", "Score, commands and game events", plot_timeline(m, summary),
             f"{CH_REFEREE}, {CH_EVENTS} or the summary's goals", wide=True)
    r.figure("ball_heatmap", "Where the ball was", plot_heatmap(m), f"{CH_TRUTH} or {CH_VISION}")
    r.figure("tracks", "Each robot's track", plot_tracks(m), f"{CH_TRUTH} or {CH_VISION}")
    r.figure("possession", "Possession over time", plot_possession(m, summary),
             f"{CH_TRUTH} or the summary's possession")
    r.figure("distance_speed", "Distance and speed per robot", plot_distance_speed(m), f"{CH_TRUTH} or {CH_VISION}")
    r.figure("fouls", "Fouls by type", plot_fouls(m, summary), f"the summary's fouls or {CH_EVENTS}")
    r.figure("radio", "Radio loss and latency", plot_radio(m), "SKUBA_RADIO_CMD_*, SKUBA_RADIO_FB_*, SKUBA_FEEDBACK_*")
    r.text("Radio per robot", radio_table(m))
    r.figure("faults", "Firmware faults", plot_faults(m), f"SKUBA_FEEDBACK_* or {CH_TRUTH}")
    r.write(a.title, a.log)
    print(f"skuba-report: {os.path.join(a.out, 'index.html')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
