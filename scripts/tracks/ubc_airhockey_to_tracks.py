#!/usr/bin/env python3
"""Air-hockey puck logs of HudsonNock/Air-Hockey-Sim -> eval-prediction CSVs (t,x,y).

Source: github.com/HudsonNock/Air-Hockey-Sim, new_data/*.csv and old_data/puck_data_2.csv at
commit 741b632d, data/position-mar-1[24]-*.csv at commit 0896e198 (see sources.txt).
Input columns: x,y,dt[,obstructed,visable] (or Px,Py): puck centre in the table frame, metres
(table 2.362 x 1.144 m, origin at a corner, per the repository's Collect_Puck_Data.py), dt =
host time since the previous frame, seconds (~120 Hz; a blank first dt counts as 0).
Output: t = cumulative dt re-based to 0 at each piece's start (s), x, y unchanged (m).
Rows with visable == 0 are dropped (the logger repeats the last position there), rows with
obstructed == 1 are kept unless --drop-obstructed, repeated t are dropped.

Modes:
  runs      continuous visible stretches (gap <= --max-gap) while the puck moves: each file
            contains wall bounces and mallet hits.
  segments  straight single-phase pieces between bounces/hits.
Output names: <input base>_<r|s><NNN>.csv, NNN counting over all inputs in the order given.
"""
import argparse
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pieces import moving_runs, segments, split_gaps, write_track  # noqa: E402


def present(r, key):
    return r.get(key) not in (None, '')


def load(path, drop_obstructed):
    t, out = 0.0, []
    with open(path, newline='') as f:
        for r in csv.DictReader(f):
            t += float(r['dt']) if present(r, 'dt') else 0.0
            if present(r, 'visable') and float(r['visable']) < 0.5:
                continue
            if drop_obstructed and present(r, 'obstructed') and float(r['obstructed']) > 0.5:
                continue
            x = float(r.get('x', r.get('Px')))
            y = float(r.get('y', r.get('Py')))
            if out and t <= out[-1][0]:  # eval-prediction needs strictly increasing t
                continue
            out.append((t, x, y))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('inputs', nargs='+')
    ap.add_argument('--out', required=True)
    ap.add_argument('--mode', choices=['runs', 'segments'], default='segments')
    ap.add_argument('--max-gap', type=float, default=0.030, help='s; a longer gap ends a run')
    ap.add_argument('--vmin', type=float, default=0.15, help='m/s; slower is "at rest"')
    ap.add_argument('--min-dur', type=float, default=0.30, help='s; shorter pieces are dropped')
    ap.add_argument('--angle', type=float, default=15.0, help='deg; heading change that marks a bounce/hit')
    ap.add_argument('--dv-abs', type=float, default=0.3, help='m/s; speed change that marks a hit')
    ap.add_argument('--dv-rel', type=float, default=0.25, help='relative speed change that marks a hit')
    ap.add_argument('--drop-obstructed', action='store_true')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    n = 0
    for path in a.inputs:
        base = os.path.splitext(os.path.basename(path))[0]
        pieces = []
        for run in split_gaps(load(path, a.drop_obstructed), a.max_gap):
            for mr in moving_runs(run, a.vmin):
                pieces += [mr] if a.mode == 'runs' else segments(mr, 3, a.angle, a.dv_abs, a.dv_rel)
        for s in pieces:
            if len(s) < 3 or s[-1][0] - s[0][0] < a.min_dur:
                continue
            fn = os.path.join(a.out, '%s_%s%03d.csv' % (base, a.mode[0], n))
            n += 1
            t0 = s[0][0]
            write_track(fn, 'source: HudsonNock/Air-Hockey-Sim %s; t re-based to the piece start; x,y in m (table frame)'
                        % os.path.basename(path), 't,x,y', [(t - t0, x, y) for t, x, y in s], '%.4f,%.5f,%.5f')
    print('%s: %d pieces in %s' % (os.path.basename(__file__), n, a.out))


if __name__ == '__main__':
    main()
