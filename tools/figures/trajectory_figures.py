#!/usr/bin/python3
"""Draws the trajectory figures of the Skuba 2011 ETDP, section 4 (Figs. 15-19), from the
output of skuba-traj (1d, 2d and plan modes), beside the paper's pseudo-code run literally.

  trajectory_figures.py --skuba-traj PATH --out DIR

Writes DIR/fig15_bang_bang_motion.svg, fig16_bang_bang_cases.svg, fig17_motion_2d.svg,
fig18_velocity_2d.svg, fig19_errt_subgoal.svg and prints the numbers quoted in
docs/experiments.md. Run with Debian's /usr/bin/python3 (matplotlib).

The functions paper_trajectory_1d and paper_trajectory_2d below are the paper's pseudo-code
transcribed literally (PAPER_NOTES.md errata 6 and 7 list what is wrong with it); only the
undeclared names are bound to the inputs (x0 = deltaS, v0 = StartVel, v1 = FinalVel,
a_max = Accmax = AccMax). They exist only to show what the printed algorithm does; the
project's implementation is host_ai/control/trajectory_1d.* and trajectory_2d.*.
"""
import argparse
import csv
import io
import json
import math
import os
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

plt.rcParams["svg.hashsalt"] = "skuba-trajectory-figures"
plt.rcParams["font.size"] = 9

FRAME_RATE = 60.0
OURS = dict(color="#1f77b4", lw=1.8)
PAPER = dict(color="#d62728", lw=1.2, ls="--")


# ---- The paper's pseudo-code, literally (section 4) ---------------------------------------

def paper_trajectory_1d(deltaS, StartVel, FinalVel, Framerate, AccMax, VelMax):
    """Trajectory_1D exactly as printed (erratum 6: wrong in several cases)."""
    x0, v0, v1, a_max, Accmax = deltaS, StartVel, FinalVel, AccMax, AccMax
    if deltaS == 0 and StartVel == FinalVel:
        return 0.0, 0.0
    timeToFinalVel = abs(v0 - v1) / a_max
    distanceToFinalVel = (abs(FinalVel + StartVel) / 2.0) * timeToFinalVel
    if abs(StartVel) > abs(FinalVel):
        timeTemp = (math.sqrt((StartVel ** 2 + FinalVel ** 2) / 2.0 + abs(x0) * a_max) - abs(StartVel)) / a_max
        if timeTemp < 0.0:
            timeTemp = 0
        timeAcc = timeTemp
        timeDec = timeTemp + timeToFinalVel
    elif distanceToFinalVel > abs(deltaS):
        timeTemp = (math.sqrt(StartVel ** 2 + 2 * a_max * abs(StartVel)) - abs(StartVel)) / a_max
        timeAcc = timeTemp
        timeDec = 0.0
    else:
        timeTemp = (math.sqrt((StartVel ** 2 + FinalVel ** 2) / 2.0 + abs(x0) * a_max) - abs(FinalVel)) / a_max
        if timeTemp < 0.0:
            timeTemp = 0
        timeAcc = timeTemp + timeToFinalVel
        timeDec = timeTemp
    trajTime = timeAcc + timeDec
    if timeAcc * Accmax + abs(StartVel) > VelMax:
        trajTime += (VelMax - (AccMax * timeAcc + abs(StartVel))) ** 2 / (AccMax * VelMax)
    if timeAcc < 1 / Framerate and timeDec == 0:
        trajAcc = (FinalVel - StartVel) / Framerate
    elif timeAcc < 1 / Framerate and timeDec > 0:
        trajAcc = (AccMax * timeAcc) + (-AccMax * ((1 / Framerate) - timeAcc))
    else:
        trajAcc = AccMax
    return trajAcc, trajTime


def paper_trajectory_2d(dx, dy, vx, vy, vx1, vy1, Framerate, maxAcc, maxVel):
    """Trajectory_2D as printed, translation only (the rotation part is not drawn)."""
    u = math.pi / 2
    du = -math.pi / 2
    tx = ty = 0.0
    xAcc = yAcc = 0.0
    for _ in range(0, 11):  # "For i = 0 to 10"
        du *= 0.5
        alpha = u + du
        axMax = math.sin(alpha) * maxAcc
        ayMax = math.cos(alpha) * maxAcc
        vxMax = math.sin(alpha) * maxVel
        vyMax = math.cos(alpha) * maxVel
        xAcc, tx = paper_trajectory_1d(dx, vx, vx1, Framerate, axMax, vxMax)
        yAcc, ty = paper_trajectory_1d(dy, vy, vy1, Framerate, ayMax, vyMax)
        if tx - ty <= 0.0:
            u = alpha
    return vx + xAcc / Framerate, vy + yAcc / Framerate, max(tx, ty)


def paper_closed_loop_1d(d, v0, v1, acc, vel, t_end):
    """The paper's controller: each frame Trajectory_1D on the remaining distance, the
    velocity sent is v + trajAcc / Framerate (as in Trajectory_2D's return), followed
    exactly by a point robot (velocity linear within the frame)."""
    dt = 1.0 / FRAME_RATE
    t, x, v = 0.0, 0.0, v0
    rows = [(t, x, v)]
    first_time = paper_trajectory_1d(d, v0, v1, FRAME_RATE, acc, vel)[1]
    while t < t_end - 1e-9:
        a, _ = paper_trajectory_1d(d - x, v, v1, FRAME_RATE, acc, vel)
        v_new = v + a / FRAME_RATE
        x += 0.5 * (v + v_new) * dt
        v = v_new
        t += dt
        rows.append((t, x, v))
    return rows, first_time


def paper_closed_loop_2d(start, goal, acc, vel, t_end):
    dt = 1.0 / FRAME_RATE
    t = 0.0
    x, y, vx, vy = start
    gx, gy, gvx, gvy = goal
    rows = [(t, x, y, vx, vy)]
    first_time = paper_trajectory_2d(gx - x, gy - y, vx, vy, gvx, gvy, FRAME_RATE, acc, vel)[2]
    while t < t_end - 1e-9:
        nvx, nvy, _ = paper_trajectory_2d(gx - x, gy - y, vx, vy, gvx, gvy, FRAME_RATE, acc, vel)
        x += 0.5 * (vx + nvx) * dt
        y += 0.5 * (vy + nvy) * dt
        vx, vy = nvx, nvy
        t += dt
        rows.append((t, x, y, vx, vy))
    return rows, first_time


# ---- skuba-traj ---------------------------------------------------------------------------

def run_tool(tool, args):
    out = subprocess.run([tool] + args, check=True, capture_output=True, text=True).stdout
    meta, body = {}, []
    for line in out.splitlines():
        if line.startswith("# "):
            parts = line[2:].split()
            meta[parts[0]] = parts[1:]
        else:
            body.append(line)
    return meta, body


def ours_1d(tool, d, v0, v1, acc, vel):
    meta, body = run_tool(tool, ["1d", "--distance", repr(d), "--v0", repr(v0), "--v1", repr(v1), "--acc",
                                 repr(acc), "--vel", repr(vel), "--dt", "0.005"])
    rows = [tuple(float(x) for x in r) for r in list(csv.reader(io.StringIO("\n".join(body))))[1:]]
    return rows, float(meta["total_time_s"][0])


def ours_2d(tool, start, goal, acc, vel):
    sx, sy, svx, svy = start
    gx, gy, gvx, gvy = goal
    meta, body = run_tool(tool, ["2d", "--start", "%r,%r,0,%r,%r,0" % (sx, sy, svx, svy), "--goal",
                                 "%r,%r,0,%r,%r,0" % (gx, gy, gvx, gvy), "--acc", acc, "--vel", vel, "--dt", "0.005"])
    rows = [tuple(float(x) for x in r) for r in list(csv.reader(io.StringIO("\n".join(body))))[1:]]
    return rows, float(meta["translation_time_s"][0]), meta["sync"][0]


FORMAT = "svg"


def clip_to(ax, xs, ys, margin):
    """Axis limits around the erratum-fixed curve: the literal version often runs away."""
    ax.set_xlim(min(xs) - margin[0], max(xs) + margin[0])
    ax.set_ylim(min(ys) - margin[1], max(ys) + margin[1])


def save(fig, out_dir, name):
    path = os.path.join(out_dir, name if FORMAT == "svg" else name[:-3] + FORMAT)
    meta = {"Date": None} if FORMAT == "svg" else {"Software": None}
    fig.savefig(path, format=FORMAT, metadata=meta, bbox_inches="tight", dpi=90)
    plt.close(fig)
    print("wrote", path)


# ---- Figures ------------------------------------------------------------------------------

def fig15(tool, out_dir):
    """Bang-bang motion: position and velocity of a rest-to-rest move, two distances."""
    fig, axes = plt.subplots(2, 2, figsize=(9, 5.2), sharex="col")
    print("\nFig. 15: rest-to-rest moves, A = 3 m/s^2, V = 2 m/s")
    print("  D [m] | time ours [s] | paper's trajTime [s] | paper closed loop: pos at our time, overshoot [m]")
    for col, d in enumerate((0.8, 3.0)):
        rows, t_ours = ours_1d(tool, d, 0.0, 0.0, 3.0, 2.0)
        prow, t_paper = paper_closed_loop_1d(d, 0.0, 0.0, 3.0, 2.0, t_ours * 1.6)
        t = [r[0] for r in rows]
        pt = [r[0] for r in prow]
        axes[0][col].plot(t, [r[1] for r in rows], label="erratum-fixed closed form (skuba-traj 1d)", **OURS)
        axes[0][col].plot(pt, [r[1] for r in prow], label="paper's pseudo-code, literally, per 60 Hz frame", **PAPER)
        axes[0][col].axhline(d, color="grey", lw=0.6)
        axes[1][col].plot(t, [r[2] for r in rows], **OURS)
        axes[1][col].plot(pt, [r[2] for r in prow], **PAPER)
        axes[1][col].axhline(2.0, color="grey", lw=0.6, ls=":")
        axes[0][col].set_title("D = %.1f m from rest to rest: %.3f s" % (d, t_ours))
        clip_to(axes[0][col], t, [r[1] for r in rows], (0.05, 0.4 * d))
        clip_to(axes[1][col], t, [r[2] for r in rows], (0.05, 0.5))
        axes[1][col].set_xlabel("t [s]")
        over = max(r[1] for r in prow) - d
        at = min(prow, key=lambda r: abs(r[0] - t_ours))
        print("  %5.1f | %13.3f | %20.3f | %.3f m, %.3f m" % (d, t_ours, t_paper, at[1], over))
    axes[0][0].set_ylabel("position [m]")
    axes[1][0].set_ylabel("velocity [m/s]")
    axes[0][0].legend(loc="lower right", fontsize=7)
    fig.suptitle("Fig. 15: bang-bang motion (A = 3 m/s², V = 2 m/s)\nthe literal pseudo-code hardly brakes "
                 "(its braking 'acceleration' is A·t in m/s, erratum 6) and leaves the plot")
    save(fig, out_dir, "fig15_bang_bang_motion.svg")


CASES_1D = [
    # title, D, v0, v1, A, V
    ("1) v0 < v1: accelerate, then brake to v1", 2.0, 0.0, 1.0, 3.0, 2.0),
    ("2) v0 > v1: decelerate to v1", 2.0, 1.8, 0.5, 3.0, 2.0),
    ("3) too short to reach v1 directly", 0.3, 0.0, 1.5, 3.0, 2.0),
    ("too fast to stop in time", 0.1, 2.0, 0.0, 1.0, 3.0),
    ("start velocity pointing away", 1.0, -1.0, 0.0, 1.0, 2.0),
    ("negative distance", -1.5, 0.0, 0.0, 3.0, 2.0),
]


def fig16(tool, out_dir):
    """The cases of the bang-bang algorithm: velocity against time, fixed and printed."""
    fig, axes = plt.subplots(2, 3, figsize=(11, 5.6))
    print("\nFig. 16: the cases of Trajectory_1D")
    print("  case | time ours [s] | paper's trajTime [s] | paper closed loop at our time: pos [m], vel [m/s]")
    for ax, (title, d, v0, v1, a, v) in zip(axes.flat, CASES_1D):
        rows, t_ours = ours_1d(tool, d, v0, v1, a, v)
        prow, t_paper = paper_closed_loop_1d(d, v0, v1, a, v, max(t_ours * 1.5, 1.0))
        ax.plot([r[0] for r in rows], [r[2] for r in rows], label="erratum-fixed", **OURS)
        ax.plot([r[0] for r in prow], [r[2] for r in prow], label="paper, literally", **PAPER)
        ax.axvline(t_ours, color=OURS["color"], lw=0.6, ls=":")
        ax.axvline(t_paper, color=PAPER["color"], lw=0.6, ls=":")
        ax.axhline(v1, color="grey", lw=0.6)
        ax.set_title("%s\nD=%g m, v0=%g, v1=%g m/s, A=%g, V=%g" % (title, d, v0, v1, a, v), fontsize=8)
        ax.set_xlabel("t [s]")
        clip_to(ax, [r[0] for r in rows], [r[2] for r in rows] + [v1], (0.05, 0.6))
        at = min(prow, key=lambda r: abs(r[0] - t_ours))
        print("  %-42s | %7.3f | %7.3f | %7.3f, %7.3f" % (title, t_ours, t_paper, at[1], at[2]))
    axes[0][0].set_ylabel("velocity [m/s]")
    axes[1][0].set_ylabel("velocity [m/s]")
    axes[0][0].legend(fontsize=7)
    fig.suptitle("Fig. 16: bang-bang algorithm cases; dotted: the time each version reports at t = 0")
    fig.tight_layout()
    save(fig, out_dir, "fig16_bang_bang_cases.svg")


CASES_2D = [
    # title, start (x, y, vx, vy), goal (x, y, vx, vy)
    ("from rest to rest", (-2.0, -1.0, 0.0, 0.0), (1.5, 0.8, 0.0, 0.0)),
    ("moving sideways at the start", (-2.0, 1.0, 0.0, -1.2), (1.0, 0.5, 0.0, 0.0)),
    ("nonzero final velocity", (-1.5, -1.5, 1.0, 0.0), (0.5, 1.0, 0.8, 0.6)),
]


def fig17_18(tool, out_dir):
    fig, axes = plt.subplots(1, len(CASES_2D), figsize=(11, 3.9))
    fig2, axes2 = plt.subplots(2, len(CASES_2D), figsize=(11, 5.2), sharex="col")
    print("\nFigs. 17-18: Trajectory_2D, isotropic A = 3 m/s^2, V = 2 m/s (the paper's single limits)")
    print("  case | time ours [s] (status) | paper's time [s] | paper closed loop at our time: distance to goal [m]")
    for i, (title, start, goal) in enumerate(CASES_2D):
        rows, t_ours, sync = ours_2d(tool, start, goal, "3", "2")
        prow, t_paper = paper_closed_loop_2d(start, goal, 3.0, 2.0, max(t_ours * 1.5, 1.0))
        ax = axes[i]
        ax.plot([r[1] for r in rows], [r[2] for r in rows], label="erratum-fixed (skuba-traj 2d)", **OURS)
        ax.plot([r[1] for r in prow], [r[2] for r in prow], label="paper, literally", **PAPER)
        for k in range(0, len(rows), 50):  # every 0.25 s
            ax.plot(rows[k][1], rows[k][2], ".", color=OURS["color"], ms=4)
        for k in range(0, len(prow), 15):
            ax.plot(prow[k][1], prow[k][2], ".", color=PAPER["color"], ms=3)
        ax.plot(start[0], start[1], "ks", ms=5)
        ax.plot(goal[0], goal[1], "k*", ms=8)
        clip_to(ax, [r[1] for r in rows], [r[2] for r in rows], (0.6, 0.6))
        ax.set_aspect("equal", adjustable="box")
        ax.set_title("%s: %.3f s" % (title, t_ours), fontsize=8)
        ax.set_xlabel("x [m]")
        t = [r[0] for r in rows]
        pt = [r[0] for r in prow]
        a2 = axes2[0][i]
        a2.plot(t, [r[4] for r in rows], label="vx erratum-fixed", **OURS)
        a2.plot(t, [r[5] for r in rows], color="#2ca02c", lw=1.8, label="vy erratum-fixed")
        a2.plot(pt, [r[3] for r in prow], label="vx paper", **PAPER)
        a2.plot(pt, [r[4] for r in prow], color="#ff7f0e", lw=1.2, ls="--", label="vy paper")
        a2.set_title(title, fontsize=8)
        b2 = axes2[1][i]
        b2.plot(t, [math.hypot(r[4], r[5]) for r in rows], label="|v| erratum-fixed", **OURS)
        b2.plot(pt, [math.hypot(r[3], r[4]) for r in prow], label="|v| paper", **PAPER)
        b2.axhline(2.0, color="grey", lw=0.6, ls=":")
        b2.set_xlabel("t [s]")
        for a_ in (a2, b2):
            a_.set_xlim(0, 1.15 * t_ours)
            a_.set_ylim(-2.5, 2.5)
        b2.set_ylim(0, 2.5)
        at = min(prow, key=lambda r: abs(r[0] - t_ours))
        miss = math.hypot(at[1] - goal[0], at[2] - goal[1])
        print("  %-30s | %6.3f (%s) | %6.3f | %.3f" % (title, t_ours, sync, t_paper, miss))
    axes[0].set_ylabel("y [m]")
    axes[0].legend(fontsize=7, loc="upper left")
    fig.suptitle("Fig. 17: robot motion in the plane (dots every 0.25 s; square: start, star: goal)\n"
                 "the literal pseudo-code overshoots out of the plot")
    save(fig, out_dir, "fig17_motion_2d.svg")
    axes2[0][0].set_ylabel("velocity [m/s]")
    axes2[1][0].set_ylabel("speed [m/s]")
    axes2[0][0].legend(fontsize=7)
    fig2.suptitle("Fig. 18: velocity profiles of the moves of Fig. 17 (trapezoids per axis)")
    save(fig2, out_dir, "fig18_velocity_2d.svg")


def draw_field(ax, scene):
    f = scene["field"]
    hx, hy, b = 0.5 * f["length_m"], 0.5 * f["width_m"], f["boundary_width_m"]
    ax.add_patch(plt.Rectangle((-hx - b, -hy - b), 2 * (hx + b), 2 * (hy + b), fill=False, color="grey", lw=0.8))
    ax.add_patch(plt.Rectangle((-hx, -hy), 2 * hx, 2 * hy, fill=False, color="green", lw=0.8))
    for x0, y0, x1, y1 in scene["boxes"]:
        x0, x1 = max(x0, -hx - b), min(x1, hx + b)
        y0, y1 = max(y0, -hy - b), min(y1, hy + b)
        if x1 > x0 and y1 > y0:
            ax.add_patch(plt.Rectangle((x0, y0), x1 - x0, y1 - y0, color="#dddddd", zorder=0))
    keep = scene["clearance_m"]
    for ax0, ay0, bx, by, r in scene["capsules"]:
        ax.add_patch(plt.Circle((ax0, ay0), r, color="#555555", zorder=2))
        ax.add_patch(plt.Circle((ax0, ay0), r + keep, fill=False, color="#999999", lw=0.5, ls="--", zorder=2))
    ax.set_xlim(-hx - b, hx + b)
    ax.set_ylim(-hy - b, hy + b)
    ax.set_aspect("equal")


def fig19(tool, out_dir, seed=28, robots=16):
    out = subprocess.run([tool, "plan", "--seed", str(seed), "--robots", str(robots)], check=True,
                         capture_output=True, text=True).stdout
    scene = json.loads(out)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    print("\nFig. 19: seed %d, %d other robots" % (seed, robots))
    print("  planner | waypoints | first path length [m] | reached | time [s] | driven length [m]")
    titles = {"errt": "ERRT", "subgoal": "Sub-Goal"}
    for ax, p in zip(axes, scene["planners"]):
        draw_field(ax, scene)
        path = p["path"]
        ax.plot([q[0] for q in path], [q[1] for q in path], "o-", color="#ff7f0e", ms=3, lw=1.0,
                label="first plan (%d waypoints)" % len(path), zorder=3)
        fr = p["frames"]
        ax.plot([q[1] for q in fr], [q[2] for q in fr], color=OURS["color"], lw=1.6,
                label="driven at 60 Hz (ControlModule)", zorder=4)
        ax.plot(scene["start"][0], scene["start"][1], "ks", ms=5, zorder=5)
        ax.plot(scene["goal"][0], scene["goal"][1], "k*", ms=9, zorder=5)
        driven = sum(math.hypot(fr[k + 1][1] - fr[k][1], fr[k + 1][2] - fr[k][2]) for k in range(len(fr) - 1))
        ax.set_title("%s: path %.2f m, goal reached in %.2f s" % (titles[p["name"]], p["path_length_m"], p["time_s"]),
                     fontsize=9)
        ax.legend(fontsize=7, loc="lower left")
        print("  %-8s | %d | %.3f | %s | %.3f | %.3f" % (p["name"], len(path), p["path_length_m"], p["reached"],
                                                        p["time_s"], driven))
    fig.suptitle("Fig. 19: (left) trajectory from ERRT, (right) from Sub-Goal; seed %d, %d robots, "
                 "dashed: robot radius + margin kept" % (seed, robots))
    save(fig, out_dir, "fig19_errt_subgoal.svg")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--skuba-traj", required=True, help="the built skuba-traj program")
    ap.add_argument("--out", required=True, help="output directory (docs/figures)")
    ap.add_argument("--format", default="svg", choices=["svg", "png"], help="svg (default, for docs/) or png")
    a = ap.parse_args()
    global FORMAT
    FORMAT = a.format
    os.makedirs(a.out, exist_ok=True)
    fig15(a.skuba_traj, a.out)
    fig16(a.skuba_traj, a.out)
    fig17_18(a.skuba_traj, a.out)
    fig19(a.skuba_traj, a.out)


if __name__ == "__main__":
    main()
