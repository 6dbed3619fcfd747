#!/usr/bin/env bash
# Self-test of the converters on tiny synthetic inputs written here (no third-party data, no
# network): each must write eval-prediction CSVs (header t,x,y[,z], numeric rows, t from 0 and
# strictly increasing). Exit 77 (skipped) without python3. Run by CTest (label tracks).
set -euo pipefail
command -v python3 >/dev/null || { echo "skipped: no python3"; exit 77; }
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
python3 - <<'PY'
import io, math, pickle, struct, sys, types, zipfile

# Air hockey: a puck sliding, bouncing off a wall at t = 0.5 s, 120 Hz.
with open('puck.csv', 'w') as f:
    f.write('x,y,dt,obstructed,visable\n')
    for i in range(120):
        t = i / 120
        x = 0.2 + 1.0 * t
        y = 0.3 + 0.8 * t if t < 0.5 else 0.7 - 0.8 * (t - 0.5)
        f.write('%.5f,%.5f,%s,0,%d\n' % (x, y, '' if i == 0 else '%.6f' % (1 / 120), 0 if i == 60 else 1))
# Foosball labels: frame, ..., pixel column, row; a ball crossing the image, one missing label.
with open('v9.h265.csv', 'w') as f:
    f.write('frame,x,y\n')
    for i in range(100):
        f.write('%d,%s\n' % (i, '-1,-1' if i == 50 else '%.1f,%.1f' % (100 + 8 * i, 300 + 2 * i)))
# Table tennis: a ball bouncing once on the table (z = 0.02 m at the bounce), 1 ms steps.
with zipfile.ZipFile('traj.zip', 'w') as z:
    rows = []
    for i in range(120):
        t = i * 0.007
        zz = 0.3 - 4.9 * t * t if t < 0.24 else 0.02 + 2.0 * (t - 0.24) - 4.9 * (t - 0.24) ** 2
        rows.append('%.3f;%.4f;%.4f;%.4f' % (t, -1.0 + 4 * t, 0.1, max(zz, 0.02)))
    z.writestr('trajectories/000.csv', '\n'.join(rows) + '\n')
    z.writestr('trajectories/index.csv', 'not;a;track\n')
# EPFL slide: Unix times, z_o, y_o, x_o, then columns that are not read.
with open('hit.csv', 'w') as f:
    f.write('time,z_o,y_o,x_o,z_eef,y_eef,x_eef,flux\n')
    for i in range(80):
        f.write('%.3f,%.6f,0.31,%.6f,0,0,0,0\n' % (1718117937.700 + 0.005 * i, 0.36 - 0.001 * i, 0.4 + 0.004 * i))

# Billiards: a pickle as numpy writes it (numpy is faked here; the converter never imports it).
np = types.ModuleType('numpy'); core = types.ModuleType('numpy.core'); ma = types.ModuleType('numpy.core.multiarray')
class dtype:
    def __init__(self, code='f8'): self.code = code
    def __reduce__(self): return (dtype, ('f8', False, True), (3, '<', None, None, None, -1, -1, 0))
    def __setstate__(self, st): pass
class ndarray:
    def __init__(self, values=()): self.values = list(values)
    def __reduce__(self):
        raw = struct.pack('<%dd' % len(self.values), *self.values)
        return (_reconstruct, (ndarray, (0,), b'b'), (1, (len(self.values),), dtype(), False, raw))
    def __setstate__(self, st): pass
def _reconstruct(cls, shape, typecode): return cls()
for obj, mod in ((dtype, 'numpy'), (ndarray, 'numpy'), (_reconstruct, 'numpy.core.multiarray')):
    obj.__module__ = mod
np.dtype, np.ndarray, ma._reconstruct = dtype, ndarray, _reconstruct
sys.modules.update({'numpy': np, 'numpy.core': core, 'numpy.core.multiarray': ma})
t = [0.03 * i for i in range(40)]
ball = lambda x0, vx: {'t': ndarray(t), 'x': ndarray([x0 + vx * ti if ti < 0.6 else x0 + vx * 0.6 - vx * (ti - 0.6) for ti in t]),
                       'y': ndarray([0.5 + 0.3 * ti for ti in t])}
shots = [{'shotID': 7, 'balls': {1: ball(0.5, 1.2), 2: ball(1.5, 0.0), 3: ball(2.0, -0.8)}, 'filename': 'synthetic'}]
with open('match.pkl', 'wb') as f:
    pickle.dump(shots, f, protocol=4)
PY
py() { python3 "$here/$1" "${@:2}" >/dev/null; }
py ubc_airhockey_to_tracks.py puck.csv --mode segments --out out/puck_s
py ubc_airhockey_to_tracks.py puck.csv --mode runs --out out/puck_r
py kickercam_to_tracks.py v9.h265.csv --out out/foos
py spindoe_to_tracks.py traj.zip --out out/tt
py epfl_airhockey_to_tracks.py hit.csv --out out/epfl/hit.csv --t0 1718117937.705 --t1 1718117938.000
py carom_pkl_to_tracks.py match.pkl --mode segments --out out/bill_s
py carom_pkl_to_tracks.py match.pkl --mode ball --out out/bill_b
python3 - out <<'PY'
import glob, os, sys
bad = []
for d in sorted(glob.glob(os.path.join(sys.argv[1], '*'))):
    files = sorted(glob.glob(os.path.join(d, '*.csv')))
    if not files:
        bad.append('%s: no CSV written' % d)
    for fn in files:
        lines = [l.rstrip('\n') for l in open(fn)]
        body = [l for l in lines if not l.startswith('#')]
        head, rows = body[0], [r.split(',') for r in body[1:]]
        if head not in ('t,x,y', 't,x,y,z'):
            bad.append('%s: header %r' % (fn, head)); continue
        if len(rows) < 3 or any(len(r) != len(head.split(',')) for r in rows):
            bad.append('%s: %d rows or a row of the wrong width' % (fn, len(rows))); continue
        v = [[float(c) for c in r] for r in rows]
        t = [r[0] for r in v]
        if t[0] != 0 or any(b <= a for a, b in zip(t, t[1:])):
            bad.append('%s: t does not start at 0 and increase' % fn)
    print('%-8s %d files' % (os.path.basename(d), len(files)))
if bad:
    print('\n'.join(bad)); sys.exit(1)
PY
# The piece boundaries: the bounce splits the slide and the flight, the run keeps it whole.
[[ $(ls out/puck_r | wc -l) -eq 1 && $(ls out/puck_s | wc -l) -eq 2 ]] || { echo "air hockey: expected 1 run and 2 slides"; ls out/puck_r out/puck_s; exit 1; }
[[ -f out/tt/000_p0.csv && -f out/tt/000_p1.csv ]] || { echo "table tennis: expected pieces 000_p0, 000_p1"; ls out/tt; exit 1; }
[[ $(grep -vc '^#' out/epfl/hit.csv) -eq 60 ]] || { echo "epfl: expected 59 rows in [t0, t1)"; exit 1; }
echo "converters: all outputs well formed"
