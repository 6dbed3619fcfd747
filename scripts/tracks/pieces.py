"""Shared helpers for the track converters: cut a sampled 2-D path into pieces.

A path is a list of tuples (t, x, y, ...) with t in seconds, strictly increasing, and x, y in
metres (any further columns ride along). Velocities are finite differences over k samples.
Pure Python 3 standard library.
"""
import math


def split_gaps(path, max_gap):
    """Cut where consecutive samples are more than max_gap seconds apart."""
    runs, cur = [], []
    for q in path:
        if cur and q[0] - cur[-1][0] > max_gap:
            runs.append(cur)
            cur = []
        cur.append(q)
    if cur:
        runs.append(cur)
    return runs


def vel(path, a, b):
    dt = path[b][0] - path[a][0]
    return ((path[b][1] - path[a][1]) / dt, (path[b][2] - path[a][2]) / dt)


def moving_runs(run, vmin, k=3):
    """Cut a run where the object is (nearly) at rest: speed over +-k samples below vmin (m/s)."""
    out, cur = [], []
    for i in range(len(run)):
        a, b = max(0, i - k), min(len(run) - 1, i + k)
        if b == a:
            continue
        if math.hypot(*vel(run, a, b)) >= vmin:
            cur.append(run[i])
        elif cur:
            out.append(cur)
            cur = []
    if cur:
        out.append(cur)
    return out


def events(run, k, ang_deg, dv_abs, dv_rel):
    """Samples where the velocity over the k samples before and after differ: heading by more
    than ang_deg degrees, or speed by more than max(dv_abs m/s, dv_rel * speed before)."""
    ev = [False] * len(run)
    for i in range(k, len(run) - k):
        vb, vf = vel(run, i - k, i), vel(run, i, i + k)
        sb, sf = math.hypot(*vb), math.hypot(*vf)
        if sb < 1e-6 or sf < 1e-6:
            ev[i] = True
            continue
        c = max(-1.0, min(1.0, (vb[0] * vf[0] + vb[1] * vf[1]) / (sb * sf)))
        if math.degrees(math.acos(c)) > ang_deg or abs(sf - sb) > max(dv_abs, dv_rel * sb):
            ev[i] = True
    return ev


def segments(run, k, ang_deg, dv_abs, dv_rel):
    """Straight single-phase pieces: the run minus +-k samples around every event."""
    ev = events(run, k, ang_deg, dv_abs, dv_rel)
    bad = [False] * len(run)
    for i, e in enumerate(ev):
        if e:
            for j in range(max(0, i - k), min(len(run), i + k + 1)):
                bad[j] = True
    segs, cur = [], []
    for i, q in enumerate(run):
        if bad[i]:
            if cur:
                segs.append(cur)
                cur = []
        else:
            cur.append(q)
    if cur:
        segs.append(cur)
    return segs


def write_track(path, comment, header, rows, fmt):
    """One eval-prediction CSV: '# comment' line(s), the header, rows formatted with fmt."""
    with open(path, 'w') as f:
        for line in comment.splitlines():
            f.write('# %s\n' % line)
        f.write(header + '\n')
        for r in rows:
            f.write(fmt % tuple(r) + '\n')
