#!/usr/bin/env python3
"""Renders CSV columns as line plots into one SVG, without plotting libraries.

  plot_svg.py --title T --x COL --y COL[:label] [--y ...] [--panel] in.csv out.svg

With --panel each y column gets its own panel (stacked, shared x axis)."""
import argparse
import csv


def nice_ticks(lo, hi, n=5):
    if hi <= lo:
        hi = lo + 1.0
    raw = (hi - lo) / n
    mag = 10 ** len(str(int(raw))) / 10 if raw >= 1 else 10 ** -len(str(int(1 / raw)))
    step = min((m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw), default=raw)
    start = step * int(lo / step)
    ticks = []
    t = start
    while t <= hi + 1e-9:
        if t >= lo - 1e-9:
            ticks.append(round(t, 10))
        t += step
    return ticks


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--title", default="")
    ap.add_argument("--x", required=True)
    ap.add_argument("--y", action="append", required=True)
    ap.add_argument("--panel", action="store_true")
    ap.add_argument("csv")
    ap.add_argument("svg")
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    xs = [float(r[a.x]) for r in rows]
    series = []
    for spec in a.y:
        col, _, label = spec.partition(":")
        series.append((label or col, [float(r[col]) for r in rows]))
    colors = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd"]
    W, ph, ml, mr, mt, mb = 760, 170, 70, 20, 40, 40
    panels = series if a.panel else [None]
    H = mt + mb + ph * len(panels) + 20 * (len(panels) - 1)
    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif" '
           'font-size="12">' % (W, H), '<rect width="100%" height="100%" fill="white"/>',
           '<text x="%d" y="22" font-size="15">%s</text>' % (ml, a.title)]
    x0, x1 = min(xs), max(xs)
    for pi, panel in enumerate(panels):
        top = mt + pi * (ph + 20)
        group = [panel] if panel else series
        ylo = min(min(v) for _, v in group)
        yhi = max(max(v) for _, v in group)
        ylo, yhi = min(ylo, 0.0), yhi + 0.05 * (yhi - ylo or 1.0)
        X = lambda x: ml + (x - x0) / (x1 - x0) * (W - ml - mr)
        Y = lambda y: top + ph - (y - ylo) / (yhi - ylo) * ph
        out.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="#888"/>'
                   % (ml, top, W - ml - mr, ph))
        for t in nice_ticks(ylo, yhi):
            out.append('<line x1="%d" x2="%d" y1="%.1f" y2="%.1f" stroke="#eee"/>' % (ml, W - mr, Y(t), Y(t)))
            out.append('<text x="%d" y="%.1f" text-anchor="end">%g</text>' % (ml - 5, Y(t) + 4, t))
        if pi == len(panels) - 1:
            for t in nice_ticks(x0, x1):
                out.append('<text x="%.1f" y="%d" text-anchor="middle">%g</text>' % (X(t), top + ph + 16, t))
            out.append('<text x="%d" y="%d" text-anchor="middle">%s</text>' % ((W + ml) / 2, top + ph + 34, a.x))
        for si, (label, ys) in enumerate(group):
            c = colors[(series.index((label, ys))) % len(colors)]
            pts = " ".join("%.1f,%.1f" % (X(x), Y(y)) for x, y in zip(xs, ys))
            out.append('<polyline fill="none" stroke="%s" stroke-width="1.3" points="%s"/>' % (c, pts))
            out.append('<text x="%d" y="%d" fill="%s">%s</text>' % (ml + 8 + 170 * si, top + 14, c, label))
    out.append("</svg>")
    open(a.svg, "w").write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
