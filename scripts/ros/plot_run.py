#!/usr/bin/python3
"""An SVG of a fake-robot run: the map (occupied black, unknown grey), the driven path from the
fake robot's --trace CSV, start, goal, the robot disc at the end and the walkers' tracks."""

import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fake_robot import FREE, OCCUPIED, Map  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--map", required=True)
    ap.add_argument("--trace", required=True)
    ap.add_argument("--goal", required=True)
    ap.add_argument("--radius", type=float, default=0.1)
    ap.add_argument("--moving", action="append", default=[])
    ap.add_argument("--out", required=True)
    ap.add_argument("--px-per-m", type=float, default=0.0, help="0: about 600 px wide")
    args = ap.parse_args()
    m = Map(args.map)
    rows = list(csv.DictReader(open(args.trace)))
    pts = [(float(r["x_m"]), float(r["y_m"])) for r in rows]
    # Crop to the known cells plus a margin (real maps are mostly unknown border).
    known = [(i % m.w, i // m.w) for i in range(m.w * m.h) if m.cells[i] == FREE]
    x0 = min(c[0] for c in known) - 2
    x1 = max(c[0] for c in known) + 3
    y0 = min(c[1] for c in known) - 2
    y1 = max(c[1] for c in known) + 3
    wx0, wy0 = m.ox + x0 * m.res, m.oy + y0 * m.res
    wx1, wy1 = m.ox + x1 * m.res, m.oy + y1 * m.res
    s = args.px_per_m or 600.0 / (wx1 - wx0)
    W, H = (wx1 - wx0) * s, (wy1 - wy0) * s

    def px(x, y):
        return (x - wx0) * s, H - (y - wy0) * s

    out = ['<svg xmlns="http://www.w3.org/2000/svg" width="%.0f" height="%.0f">' % (W, H),
           '<rect width="100%" height="100%" fill="white"/>']
    for cy in range(max(y0, 0), min(y1, m.h)):
        for cx in range(max(x0, 0), min(x1, m.w)):
            st = m.cells[cy * m.w + cx]
            if st == FREE:
                continue
            X, Y = px(m.ox + cx * m.res, m.oy + (cy + 1) * m.res)
            out.append('<rect x="%.1f" y="%.1f" width="%.2f" height="%.2f" fill="%s"/>'
                       % (X, Y, m.res * s + 0.3, m.res * s + 0.3, "#222" if st == OCCUPIED else "#bbb"))
    bx0, by0 = px(m.ox, m.oy + m.h * m.res)
    bx1, by1 = px(m.ox + m.w * m.res, m.oy)
    out.append('<rect x="%.1f" y="%.1f" width="%.1f" height="%.1f" fill="none" stroke="#222"/>'
               % (bx0, by0, bx1 - bx0, by1 - by0))
    for spec in args.moving:
        a, b, c, d, _, r = (float(v) for v in spec.split(","))
        (X0, Y0), (X1, Y1) = px(a, b), px(c, d)
        out.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#e69f00" stroke-width="%.1f" '
                   'stroke-opacity="0.35" stroke-linecap="round"/>' % (X0, Y0, X1, Y1, 2 * r * s))
    if pts:
        out.append('<polyline fill="none" stroke="#0072b2" stroke-width="2" points="%s"/>'
                   % " ".join("%.1f,%.1f" % px(x, y) for x, y in pts[::2]))
        X, Y = px(*pts[0])
        out.append('<circle cx="%.1f" cy="%.1f" r="5" fill="#009e73"/>' % (X, Y))
        X, Y = px(*pts[-1])
        out.append('<circle cx="%.1f" cy="%.1f" r="%.1f" fill="none" stroke="#0072b2"/>' % (X, Y, args.radius * s))
    gx, gy = (float(v) for v in args.goal.split(","))
    X, Y = px(gx, gy)
    out.append('<path d="M%.1f,%.1f L%.1f,%.1f M%.1f,%.1f L%.1f,%.1f" stroke="#d55e00" stroke-width="3"/>'
               % (X - 6, Y - 6, X + 6, Y + 6, X - 6, Y + 6, X + 6, Y - 6))
    out.append("</svg>")
    with open(args.out, "w") as f:
        f.write("\n".join(out) + "\n")


if __name__ == "__main__":
    main()
