#!/usr/bin/env python3
"""Save-rate curves against ball speed from `goalkeeper bench planner --json` files.

Usage: plot_bench.py OUT.svg BENCH.json [BENCH.json ...]

One panel per file (a preset: ideal, realistic, hard), one line per planner (seed,
kalman, sighted, oracle, none) through the middle of each speed band, with its 95 % interval as
a whisker. Bands with no ball on target are left out. Pure Python 3 (standard library),
so the figure can be remade on any machine that runs the bench; the SVG is plain text
and diffs in review.
"""
import json
import sys

COLOURS = {"seed": "#d62728", "kalman": "#1f77b4", "sighted": "#9467bd", "oracle": "#2ca02c", "none": "#7f7f7f"}
W, H = 360, 260          # one panel, px
ML, MR, MT, MB = 48, 12, 30, 40


def panel(bench, x0):
    """SVG elements of one preset's panel, its left edge at x0 px."""
    planners = bench["planners"]
    bands = next(iter(planners.values()))["bands"]
    v_min = min(b["min_speed"] for b in bands)
    v_max = max(b["max_speed"] for b in bands)
    pw, ph = W - ML - MR, H - MT - MB

    def sx(v):
        return x0 + ML + (v - v_min) / (v_max - v_min) * pw

    def sy(rate):
        return MT + (1.0 - rate) * ph

    out = []
    title = "%s (%s shots, seed %s, sensor %s)" % (bench.get("preset", "?"), bench["shots"], bench["seed"],
                                                     bench.get("sensor", "?"))
    out.append('<text x="%.1f" y="18" font-size="12" text-anchor="middle">%s</text>' % (x0 + ML + pw / 2, title))
    for k in range(0, 11, 2):  # save-rate grid every 20 %
        y = sy(k / 10)
        out.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="#ddd"/>' % (sx(v_min), y, sx(v_max), y))
        out.append('<text x="%.1f" y="%.1f" font-size="10" text-anchor="end">%d</text>' % (sx(v_min) - 4, y + 3, k * 10))
    v = v_min
    while v <= v_max + 1e-9:
        out.append('<text x="%.1f" y="%.1f" font-size="10" text-anchor="middle">%g</text>' % (sx(v), MT + ph + 14, v))
        v += 1.0
    out.append('<text x="%.1f" y="%.1f" font-size="11" text-anchor="middle">ball speed, m/s</text>'
               % (x0 + ML + pw / 2, H - 6))
    out.append('<text x="%.1f" y="%.1f" font-size="11" text-anchor="middle" transform="rotate(-90 %.1f %.1f)">'
               'saved, %% of balls on target</text>' % (x0 + 12, MT + ph / 2, x0 + 12, MT + ph / 2))
    out.append('<rect x="%.1f" y="%d" width="%d" height="%d" fill="none" stroke="#444"/>' % (sx(v_min), MT, pw, ph))
    for i, (name, p) in enumerate(planners.items()):
        colour = COLOURS.get(name, "#000")
        pts = []
        for b in p["bands"]:
            if b["on_target"] <= 0:
                continue
            x = sx((b["min_speed"] + b["max_speed"]) / 2)
            lo, hi = b["save_rate_ci95"]
            out.append('<line x1="%.1f" y1="%.1f" x2="%.1f" y2="%.1f" stroke="%s" stroke-width="1"/>'
                       % (x + (i - (len(planners) - 1) / 2) * 2, sy(lo), x + (i - (len(planners) - 1) / 2) * 2, sy(hi), colour))
            pts.append("%.1f,%.1f" % (x, sy(b["save_rate"])))
        if pts:
            out.append('<polyline points="%s" fill="none" stroke="%s" stroke-width="2"/>' % (" ".join(pts), colour))
        out.append('<text x="%.1f" y="%.1f" font-size="10" fill="%s">%s %.1f %%</text>'
                   % (sx(v_min) + 6, MT + ph - 8 - 12 * (len(planners) - 1 - i), colour, name, 100 * p["save_rate"]))
    return out


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    benches = []
    for path in argv[2:]:
        try:
            with open(path) as f:
                bench = json.load(f)
            if not bench.get("planners"):
                raise ValueError("no planners in it")
        except (OSError, ValueError, KeyError) as e:
            sys.stderr.write("plot_bench.py: %s: %s\n" % (path, e))
            return 2
        benches.append(bench)
    body = []
    for k, bench in enumerate(benches):
        body += panel(bench, k * W)
    svg = ('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" font-family="sans-serif">\n'
           '<rect width="100%%" height="100%%" fill="white"/>\n%s\n</svg>\n' % (W * len(benches), H, "\n".join(body)))
    with open(argv[1], "w") as f:
        f.write(svg)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
