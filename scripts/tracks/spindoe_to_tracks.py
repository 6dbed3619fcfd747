#!/usr/bin/env python3
"""Table-tennis ball flights of cogsys-tuebingen/spindoe -> eval-prediction CSVs (t,x,y,z).

Source: github.com/cogsys-tuebingen/spindoe, data/trajectories/trajectories.zip at commit
e7046a84 (see sources.txt). Each NNN.csv in the zip has rows 't;x;y;z': t in s (1 ms
resolution, ~145 Hz; repeated t are dropped), x, y, z in metres in the table frame of the
repository's img/table_frame.png (z up, table surface z = 0; the ball centre is ~0.02 m at a
bounce). index.csv (spins) is not read.
Output: t re-based to 0 at each piece's start (s), x, y, z unchanged (m).
--split bounce cuts at each table bounce (a local z minimum below --zb m) and drops the contact
frame, giving ballistic pieces NNN_p0.csv (before the first bounce), NNN_p1.csv, ...
"""
import argparse
import io
import os
import sys
import zipfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pieces import write_track  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('zip')
    ap.add_argument('--out', required=True)
    ap.add_argument('--split', choices=['none', 'bounce'], default='bounce')
    ap.add_argument('--zb', type=float, default=0.06, help='m; a bounce is a local z minimum below this')
    ap.add_argument('--min-rows', type=int, default=10, help='shorter pieces are dropped')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    n = 0
    with zipfile.ZipFile(a.zip) as z:
        for name in sorted(z.namelist()):
            b = os.path.basename(name)
            if not b[:3].isdigit() or not b.endswith('.csv'):
                continue
            P = []
            with z.open(name) as f:
                for line in io.TextIOWrapper(f):
                    if not line.strip():
                        continue
                    t, x, y, zz = map(float, line.split(';'))
                    if P and t <= P[-1][0]:
                        continue
                    P.append((t, x, y, zz))
            cuts = [0]
            if a.split == 'bounce':
                for i in range(1, len(P) - 1):
                    if P[i][3] < a.zb and P[i][3] <= P[i - 1][3] and P[i][3] < P[i + 1][3]:
                        cuts.append(i + 1)
            cuts.append(len(P))
            for k in range(len(cuts) - 1):
                s = P[cuts[k]:cuts[k + 1]]
                if a.split == 'bounce' and k < len(cuts) - 2:
                    s = s[:-1]  # drop the contact frame itself
                if len(s) < a.min_rows:
                    continue
                fn = os.path.join(a.out, '%s_p%d.csv' % (b[:-4], k))
                n += 1
                t0 = s[0][0]
                write_track(fn, 'source: cogsys-tuebingen/spindoe trajectories/%s piece %d; x,y,z in m (table frame, z up)'
                            % (b, k), 't,x,y,z', [(t - t0, x, y, zz) for t, x, y, zz in s], '%.3f,%.3f,%.3f,%.3f')
    print('%s: %d pieces in %s' % (os.path.basename(__file__), n, a.out))


if __name__ == '__main__':
    main()
