#!/usr/bin/env python3
"""One object slide of epfl-lasa/air_hockey -> an eval-prediction CSV (t,x,y,z).

Source: github.com/epfl-lasa/air_hockey, data/airhockey_ekf/june/clean/hit_5-IIWA_7.csv at
commit c335b19d (see sources.txt): a box hit by a KUKA IIWA arm sliding on a table, tracked at
~190 Hz. Input columns: time (Unix time, s, 1 ms resolution), z_o, y_o, x_o (the object's
position, metres, in the motion-capture frame: x_o, z_o span the table plane, y_o is height),
then end-effector columns and the hitting flux, which are not read.
Output: the rows with --t0 <= time < --t1 (default: the 0.99 s from just before the hit until
the box has stopped), t = time - t0 (s), x = x_o, y = z_o (table plane), z = y_o (height of
the marker frame, ~0.31 m), metres, unchanged. Repeated times are dropped.
"""
import argparse
import csv
import os
import sys
from decimal import Decimal

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pieces import write_track  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('input')
    ap.add_argument('--out', required=True, help='output CSV file')
    ap.add_argument('--t0', default='1718117937.708', help='Unix time, s: first row kept, t = 0')
    ap.add_argument('--t1', default='1718117938.700', help='Unix time, s: rows from here on are dropped')
    a = ap.parse_args()
    t0, t1 = Decimal(a.t0), Decimal(a.t1)
    rows = []
    with open(a.input, newline='') as f:
        for r in csv.DictReader(f):
            t = Decimal(r['time'])  # exact: 1.7e9 s in a double would round the milliseconds
            if t < t0 or t >= t1:
                continue
            if rows and t - t0 <= rows[-1][0]:
                continue
            rows.append((t - t0, float(r['x_o']), float(r['z_o']), float(r['y_o'])))
    if len(rows) < 3:
        sys.exit('%s: fewer than 3 rows in [%s, %s) of %s' % (os.path.basename(__file__), a.t0, a.t1, a.input))
    d = os.path.dirname(a.out)
    if d:
        os.makedirs(d, exist_ok=True)
    write_track(a.out, 'source: epfl-lasa/air_hockey %s (time %s to %s s); x = x_o, y = z_o (table plane), z = y_o (height), m'
                % (os.path.basename(a.input), a.t0, a.t1),
                't,x,y,z', [(float(t), x, y, z) for t, x, y, z in rows], '%.3f,%.8f,%.8f,%.8f')
    print('%s: %d rows in %s' % (os.path.basename(__file__), len(rows), a.out))


if __name__ == '__main__':
    main()
