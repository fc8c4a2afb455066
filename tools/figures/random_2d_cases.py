#!/usr/bin/python3
"""Seeded random Trajectory_2D cases for `skuba-traj 2d --batch` (one line each:
sx,sy,sth,svx,svy,sw,gx,gy,gth,gvx,gvy,gw,ax,ay,vx,vy).

  random_2d_cases.py --n N --seed S --final bench|fast

Limits 3/2 m/s^2 and 2.5/1.6 m/s (forward/sideways, as the ControlModule's defaults);
start and goal uniform over +-4 m x +-3 m, start velocity up to 1.5/1.0 m/s per axis.
Final velocity: `bench` like bench_ai_control's set (up to 0.8/0.5 m/s per axis), `fast`
a speed of 0.8-1.5 m/s in a random direction (scaled into the velocity ellipse if needed).
"""
import argparse
import math
import random


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=10000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--final", choices=["bench", "fast"], default="bench")
    a = ap.parse_args()
    rng = random.Random(a.seed)
    u = lambda: rng.uniform(-1.0, 1.0)  # noqa: E731
    for _ in range(a.n):
        sx, sy, gx, gy = 4 * u(), 3 * u(), 4 * u(), 3 * u()
        svx, svy = 1.5 * u(), 1.0 * u()
        sth, gth, sw = 3 * u(), 3 * u(), 2 * u()
        if a.final == "bench":
            gvx, gvy = 0.8 * u(), 0.5 * u()
        else:
            speed, ang = rng.uniform(0.8, 1.5), rng.uniform(-math.pi, math.pi)
            gvx, gvy = speed * math.cos(ang), speed * math.sin(ang)
            e = math.hypot(gvx / 2.5, gvy / 1.6)
            if e > 0.99:
                gvx, gvy = gvx * 0.99 / e, gvy * 0.99 / e
        print(",".join("%.6f" % x for x in (sx, sy, sth, svx, svy, sw, gx, gy, gth, gvx, gvy, 0.0,
                                            3.0, 2.0, 2.5, 1.6)))


if __name__ == "__main__":
    main()
