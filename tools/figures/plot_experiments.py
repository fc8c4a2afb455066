#!/usr/bin/python3
"""Figures of the paper's experiments (docs/experiments.md), drawn with matplotlib.

  plot_experiments.py table2 --bin build/native/bin --out docs/figures
      runs `skuba-experiment table2` and draws Figs. 8-11 and the table's CSV:
      fig8_motor_speed_torque.svg, fig9_motor_speed_velocity.svg,
      fig10_paths_torque.svg, fig11_paths_velocity.svg, table2.csv
  plot_experiments.py modified-kinematics --bin build/native/bin --out docs/figures
      runs `skuba-experiment modified-kinematics` and draws Figs. 13-14:
      fig13_modified_kinematics_carpet0.svg, fig14_modified_kinematics_carpet2.svg,
      modified_kinematics.csv

Run with Debian's /usr/bin/python3 (python3-matplotlib)."""
import argparse
import csv
import os
import subprocess
import sys
import tempfile

import matplotlib

matplotlib.use("Agg")
matplotlib.rcParams["svg.hashsalt"] = "skuba"  # reproducible SVG ids
import matplotlib.pyplot as plt  # noqa: E402

CARPETS = ["carpet 0 (\u03bc1, low pile)", "carpet 1 (\u03bc2)", "carpet 2 (\u03bc3, high pile)"]
COLOURS = ["tab:blue", "tab:orange", "tab:green"]
CONTROLLERS = {"velocity": "velocity PI", "torque_eq11": "torque PI, eq. 11", "torque_exact": "torque PI, exact eq. 8"}


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


FORMAT = "svg"


def save(fig, path):
    if FORMAT != "svg":
        path = path[: -len(".svg")] + "." + FORMAT
        fig.savefig(path, dpi=70)
    else:
        fig.savefig(path, metadata={"Date": None, "Creator": None})
    plt.close(fig)
    print("wrote", path)


def run(cmd):
    print("+", " ".join(cmd), file=sys.stderr)
    subprocess.run(cmd, check=True)


def group(rows, *keys):
    out = {}
    for r in rows:
        out.setdefault(tuple(r[k] for k in keys), []).append(r)
    return out


def motor_figure(traces, controllers, title, path, case="1", motor=0):
    g = group(traces, "case", "carpet", "controller")
    fig, axes = plt.subplots(2, len(controllers), figsize=(6.0 * len(controllers), 6.5), sharex=True, squeeze=False)
    for col, ctl in enumerate(controllers):
        top, bottom = axes[0][col], axes[1][col]
        for carpet in range(3):
            rows = g.get((case, str(carpet), ctl), [])
            t = [float(r["t_s"]) for r in rows]
            w = [float(r["wheel%d_rad_s" % motor]) for r in rows]
            s = [float(r["set%d_rad_s" % motor]) for r in rows]
            if carpet == 0:
                top.plot(t, s, color="black", lw=1.0, ls="--", label="set-point")
            top.plot(t, w, color=COLOURS[carpet], lw=1.2, label=CARPETS[carpet])
            bottom.plot(t, [a - b for a, b in zip(w, s)], color=COLOURS[carpet], lw=1.0)
        top.set_title("%s, Table 2 case %s, motor %d" % (CONTROLLERS[ctl], case, motor + 1))
        top.set_ylabel("angular velocity (rad/s)")
        bottom.set_ylabel("speed - set-point (rad/s)")
        bottom.set_xlabel("time (s)")
        top.grid(alpha=0.3)
        bottom.grid(alpha=0.3)
        top.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, path)


def path_figure(traces, controllers, title, path):
    g = group(traces, "case", "carpet", "controller")
    fig, axes = plt.subplots(len(controllers), 4, figsize=(16, 3.6 * len(controllers)), squeeze=False)
    for row, ctl in enumerate(controllers):
        for col, case in enumerate(["1", "2", "3", "4"]):
            ax = axes[row][col]
            for carpet in range(3):
                rows = g.get((case, str(carpet), ctl), [])
                ax.plot([float(r["along_m"]) for r in rows], [1000.0 * float(r["across_m"]) for r in rows],
                        color=COLOURS[carpet], lw=1.2, label=CARPETS[carpet])
            ax.axhline(0.0, color="black", lw=0.8, ls="--")
            ax.set_title("%s, case %s" % (CONTROLLERS[ctl], case), fontsize=10)
            ax.set_xlabel("along the ideal path (m)")
            ax.set_ylabel("left of it (mm)")
            ax.grid(alpha=0.3)
            if col == 0:
                ax.legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    save(fig, path)


def table2(args):
    with tempfile.TemporaryDirectory() as tmp:
        traces_path = os.path.join(tmp, "traces.csv")
        table_path = os.path.join(args.out, "table2.csv")
        run([os.path.join(args.bin, "skuba-experiment"), "table2", "--csv", table_path, "--traces", traces_path])
        traces = read_csv(traces_path)
    motor_figure(traces, ["torque_eq11", "torque_exact"],
                 "Fig. 8: one motor's angular velocity with the torque controller on three carpets",
                 os.path.join(args.out, "fig8_motor_speed_torque.svg"))
    motor_figure(traces, ["velocity"],
                 "Fig. 9: the same motor with the velocity controller",
                 os.path.join(args.out, "fig9_motor_speed_velocity.svg"))
    path_figure(traces, ["torque_eq11", "torque_exact"],
                "Fig. 10: robot paths with the torque controller on three carpets (open loop, lateral scale magnified)",
                os.path.join(args.out, "fig10_paths_torque.svg"))
    path_figure(traces, ["velocity"],
                "Fig. 11: robot paths with the velocity controller on three carpets",
                os.path.join(args.out, "fig11_paths_velocity.svg"))


def modified_kinematics(args):
    with tempfile.TemporaryDirectory() as tmp:
        traces_path = os.path.join(tmp, "traces.csv")
        table_path = os.path.join(args.out, "modified_kinematics.csv")
        run([os.path.join(args.bin, "skuba-experiment"), "modified-kinematics", "--csv", table_path,
             "--traces", traces_path])
        traces = read_csv(traces_path)
        summary = {r["carpet"]: r for r in read_csv(table_path)}
    g = group(traces, "carpet", "corrected")
    for carpet, fig_no in (("0", 13), ("2", 14)):
        fig, (ax, ax_err) = plt.subplots(1, 2, figsize=(13, 5.2))
        before, after = g[(carpet, "0")], g[(carpet, "1")]
        ax.plot([float(r["ideal_x_m"]) for r in before], [float(r["ideal_y_m"]) for r in before], color="black",
                ls="--", lw=1.2, label="ideal (commanded)")
        for rows, colour, label in ((before, "tab:red", "nominal kinematics"),
                                    (after, "tab:blue", "modified kinematics (E\u207b\u00b9)")):
            ax.plot([float(r["x_m"]) for r in rows], [float(r["y_m"]) for r in rows], color=colour, lw=1.2,
                    label=label)
            err = [1000.0 * ((float(r["x_m"]) - float(r["ideal_x_m"])) ** 2 +
                             (float(r["y_m"]) - float(r["ideal_y_m"])) ** 2) ** 0.5 for r in rows]
            ax_err.plot([float(r["t_s"]) for r in rows], err, color=colour, lw=1.2, label=label)
        s = summary[carpet]
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_title("paths, %s" % CARPETS[int(carpet)])
        ax_err.set_xlabel("time (s)")
        ax_err.set_ylabel("distance from the ideal path (mm)")
        ax_err.grid(alpha=0.3)
        ax_err.legend(fontsize=8)
        ax_err.set_title("final error %.0f -> %.0f mm, RMS %.0f -> %.0f mm" % (
            1000 * float(s["before_final_m"]), 1000 * float(s["after_final_m"]),
            1000 * float(s["before_rms_m"]), 1000 * float(s["after_rms_m"])))
        fig.suptitle("Fig. %d: open-loop test path before and after the calibration, %s" % (
            fig_no, CARPETS[int(carpet)]))
        fig.tight_layout()
        save(fig, os.path.join(args.out, "fig%d_modified_kinematics_carpet%s.svg" % (fig_no, carpet)))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("experiment", choices=["table2", "modified-kinematics"])
    ap.add_argument("--bin", default="build/native/bin", help="where skuba-experiment is")
    ap.add_argument("--out", default="docs/figures", help="output directory")
    ap.add_argument("--format", default="svg", choices=["svg", "png"], help="svg (docs) or png (preview)")
    args = ap.parse_args()
    global FORMAT
    FORMAT = args.format
    os.makedirs(args.out, exist_ok=True)
    if args.experiment == "table2":
        table2(args)
    else:
        modified_kinematics(args)


if __name__ == "__main__":
    main()
