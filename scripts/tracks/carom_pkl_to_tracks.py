#!/usr/bin/env python3
"""Digitised three-cushion billiards match of erdo100/3cushiontool -> eval-prediction CSVs (t,x,y).

Source: github.com/erdo100/3cushiontool, Scripts/20221225_2_Match_Ersin_Cemal.pkl at commit
d1082e49 (deleted from the repository later; see sources.txt). Balls rolling on billiard cloth.
The pickle is a list of shot records {'shotID', 'balls': {1: {'t','x','y'}, 2: ..., 3: ...}, ...}
whose arrays are numpy float64 arrays; ball 1 white, 2 yellow, 3 red. Units: t in s, irregular
(20-40 ms steps, ~50 Hz); x, y in metres in the table frame (origin at a corner of the 2.84 x
1.42 m cloth, ball centre: 0.031..2.809 x 0.031..1.389).
Reading it needs no numpy: a restricted unpickler knows only numpy's array-reconstruction names
and rebuilds float64 arrays from their raw bytes; any other class in the pickle is refused.
Output: t re-based to 0 at each piece's start (s), x, y unchanged (m).

Modes:
  ball      one CSV per ball per shot while it moves (includes cushion and ball-ball hits).
  segments  split at cushion/ball hits and stops (straight rolling pieces).
Output names: shot<ID>_<ball>_<b|s><k>.csv.
"""
import argparse
import os
import pickle
import struct
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pieces import moving_runs, segments, split_gaps, write_track  # noqa: E402


class _DType:
    def __init__(self, *a):
        self.code = a[0] if a else 'f8'
        self.order = '<'

    def __setstate__(self, st):
        self.order = st[1] if isinstance(st, tuple) and len(st) > 1 and st[1] in '<>|=' else '<'


class _Array:
    def __init__(self, *a):
        self.data = []

    def __setstate__(self, st):
        _, shape, dt, fortran, raw = st
        if isinstance(raw, list):
            self.data = list(raw)
            return
        if dt.code != 'f8':
            raise ValueError('unexpected dtype %r' % dt.code)
        n = len(raw) // 8
        self.data = list(struct.unpack(('>' if dt.order == '>' else '<') + '%dd' % n, raw))


def _reconstruct(cls, shape, typecode):
    return _Array()


def _scalar(dt, raw=None):
    return struct.unpack('<d', raw)[0] if raw and len(raw) == 8 else raw


class _Unpickler(pickle.Unpickler):
    ALLOWED = {('numpy.core.multiarray', '_reconstruct'): _reconstruct,
               ('numpy._core.multiarray', '_reconstruct'): _reconstruct,
               ('numpy', 'ndarray'): _Array, ('numpy', 'dtype'): _DType,
               ('numpy.core.multiarray', 'scalar'): _scalar,
               ('numpy._core.multiarray', 'scalar'): _scalar}

    def find_class(self, mod, name):
        if (mod, name) in self.ALLOWED:
            return self.ALLOWED[(mod, name)]
        raise pickle.UnpicklingError('refusing %s.%s' % (mod, name))


def values(v):
    return v.data if isinstance(v, _Array) else list(v)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument('pkl')
    ap.add_argument('--out', required=True)
    ap.add_argument('--mode', choices=['ball', 'segments'], default='segments')
    ap.add_argument('--min-dur', type=float, default=0.3, help='s; shorter pieces are dropped')
    ap.add_argument('--vmin', type=float, default=0.05, help='m/s; slower is "at rest"')
    ap.add_argument('--max-gap', type=float, default=0.1, help='s; a longer gap ends a run')
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    with open(a.pkl, 'rb') as f:
        shots = _Unpickler(f).load()
    names = {1: 'white', 2: 'yellow', 3: 'red'}
    n = 0
    for s in shots:
        sid = s.get('shotID', n)
        for bid, b in s['balls'].items():
            path = []
            for ti, xi, yi in zip(values(b['t']), values(b['x']), values(b['y'])):
                if path and ti <= path[-1][0]:
                    continue
                path.append((ti, xi, yi))
            pieces = []
            for run in split_gaps(path, a.max_gap):
                for mr in moving_runs(run, a.vmin, k=1):
                    pieces += [mr] if a.mode == 'ball' else segments(mr, 1, 12.0, 0.15, 0.35)
            ball = names.get(bid, bid)
            for k, p in enumerate(pieces):
                if len(p) < 4 or p[-1][0] - p[0][0] < a.min_dur:
                    continue
                fn = os.path.join(a.out, 'shot%03d_%s_%s%d.csv' % (int(sid), ball, a.mode[0], k))
                n += 1
                t0 = p[0][0]
                write_track(fn, 'source: erdo100/3cushiontool 20221225_2_Match_Ersin_Cemal.pkl shot %s ball %s; x,y in m (table frame)'
                            % (sid, ball), 't,x,y', [(t - t0, x, y) for t, x, y in p], '%.4f,%.5f,%.5f')
    print('%s: %d shots, %d pieces in %s' % (os.path.basename(__file__), len(shots), n, a.out))


if __name__ == '__main__':
    main()
