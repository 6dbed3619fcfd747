#!/usr/bin/env python3
"""Foosball ball labels of moritzschaefer/kickercam -> eval-prediction CSVs (t,x,y).

Source: github.com/moritzschaefer/kickercam, dataset/v2.h265.csv, v3, v4 at commit 7557a124
(see sources.txt): manual labels of the ball in 1280 x 720 videos from a camera above the
table, 120 frames/s. Input columns: frame number first, the ball's pixel column and row last;
-1 or blank = no label.
Output: t = frame / --fps, re-based to 0 at each piece's start (s); x, y in metres by one
uniform scale chosen so that the labelled x extent of each file equals --field-length (default
1.18 m: a 1.20 m field less about a ball radius at both ends). y is the image row flipped (rows
grow downwards). Approximate: a top-down camera without lens distortion is assumed.
The recorder dropped a few frames: a jump then looks like one fast step.
Pieces are cut at missing labels, at rest, and (mode segments) at heading/speed jumps (kicks,
rod contacts, walls). Output names: <video>_<r|s><NNNN>.csv, NNNN counting over all inputs.
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pieces import moving_runs, segments, split_gaps, write_track  # noqa: E402


def load_labels(path):
    pts = []
    with open(path, newline='') as f:
        for r in list(csv.reader(f))[1:]:
            try:
                frame, u, v = int(float(r[0])), float(r[-2]), float(r[-1])
            except (ValueError, IndexError):
                continue
            if u < 0 or v < 0:
                continue
            pts.append((frame, u, v))
    return pts


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('inputs', nargs='+')
    ap.add_argument('--out', required=True)
    ap.add_argument('--fps', type=float, default=120.0)
    ap.add_argument('--field-length', type=float, default=1.18, help='m; the labelled x extent')
    ap.add_argument('--min-dur', type=float, default=0.25, help='s; shorter pieces are dropped')
    ap.add_argument('--mode', choices=['runs', 'segments'], default='segments')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    n = 0
    for path in a.inputs:
        base = os.path.basename(path).split('.')[0]
        pts = load_labels(path)
        us = [p[1] for p in pts]
        scale = a.field_length / (max(us) - min(us))
        track = [(f / a.fps, u * scale, -v * scale) for f, u, v in pts]
        for run in split_gaps(track, 1.5 / a.fps):
            for mr in moving_runs(run, 0.15):
                for seg in ([mr] if a.mode == 'runs' else segments(mr, 3, 20.0, 0.4, 0.3)):
                    if len(seg) < 3 or seg[-1][0] - seg[0][0] < a.min_dur:
                        continue
                    fn = os.path.join(a.out, '%s_%s%04d.csv' % (base, a.mode[0], n))
                    n += 1
                    t0 = seg[0][0]
                    write_track(fn, 'source: moritzschaefer/kickercam %s frames %d-%d; scale %.6f m per pixel'
                                % (os.path.basename(path), round(t0 * a.fps), round(seg[-1][0] * a.fps), scale),
                                't,x,y', [(t - t0, x, y) for t, x, y in seg], '%.5f,%.5f,%.5f')
    print('%s: %d pieces in %s' % (os.path.basename(__file__), n, a.out))


if __name__ == '__main__':
    main()
