"""Success criteria of scenarios on the core series of a run (RunData), the kinds of the core
capability (analysis.CAPABILITIES; the other capabilities' kinds are in metrics_*.py).

Each criterion in a scenario file: {name, kind, bound | expected, ...}; every kind returns
{value, bound or expected, pass, detail}.
  waypoint_error   max horizontal distance (truth) to the waypoint when each waypoint task
                   ended (TaskStatus done), m <= bound
  depth_hold       in the autonomous modes (co-control included), once the depth has settled within settle_m
                   (default 0.1 m) of a depth reference, the max |depth - reference| (truth)
                   until that reference changes or autonomy ends; m <= bound
  mode_sequence    the sequence of modes (consecutive duplicates merged) == expected
  script_status    the scripted operator's result == expected (e.g. done)
  cross_track_rms  RMS distance (truth) from the recorded mission path, after skip_s seconds
                   of the path task, m <= bound
  max_speed        max |u| (truth), m/s <= bound
"""
import math

import numpy as np
from hrov_msgs.msg import TaskStatus

DONE = TaskStatus.STATE_DONE
WAYPOINT = TaskStatus.TYPE_WAYPOINT
PATH = TaskStatus.TYPE_PATH
RUNNING = TaskStatus.STATE_RUNNING


def _interp(t_src, v_src, t):
    if len(t_src) == 0:
        return np.full(len(t), np.nan)
    return np.interp(t, t_src, v_src)


def waypoint_error(run, c, ctx):
    ends, last = [], {}
    for (t, name, typ, state, tn, te, td, dist, *_rest) in run.tasks:
        prev = last.get(name)
        if typ == WAYPOINT and state == DONE and prev != DONE:
            n = _interp(run.truth.t, run.truth.north, [t])[0]
            e = _interp(run.truth.t, run.truth.east, [t])[0]
            ends.append({'task': name, 't': round(t, 2), 'error_m': round(math.hypot(n - tn, e - te), 3)})
        last[name] = state
    if not ends:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no waypoint task was completed'}
    v = max(x['error_m'] for x in ends)
    return {'value': v, 'bound': c['bound'], 'pass': v <= c['bound'], 'detail': ends}


def depth_hold(run, c, ctx):
    s = run.selected
    if len(s.t) == 0:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no selected references'}
    modes = run.mode_at(s.t)
    depth = _interp(run.truth.t, run.truth.depth, s.t)
    worst, acquired, ref = 0.0, False, None
    holds = 0
    for i in range(len(s.t)):
        auto = modes[i] in ('AUV-T', 'AUV-UNT', 'CO-T', 'CO-UNT')  # co-control: depth held unless the operator's
        if not auto or not s.depth_valid[i]:
            acquired, ref = False, None
            continue
        if ref is None or abs(s.depth[i] - ref) > 0.01:
            ref, acquired = s.depth[i], False
        err = abs(depth[i] - ref)
        if not acquired and err < c.get('settle_m', 0.1):
            acquired = True
            holds += 1
        if acquired:
            worst = max(worst, err)
    return {'value': round(worst, 4), 'bound': c['bound'], 'pass': holds > 0 and worst <= c['bound'],
            'detail': '%d depth references held' % holds}


def mode_sequence(run, c, ctx):
    seq = run.mode_sequence()
    return {'value': seq, 'expected': c['expected'], 'pass': seq == c['expected'], 'detail': ''}


def script_status(run, c, ctx):
    st = ctx.get('script_status')
    return {'value': st, 'expected': c['expected'], 'pass': st == c['expected'], 'detail': ctx.get('script_detail', '')}


def _dist_to_polyline(pts, poly):
    best = np.full(len(pts), np.inf)
    for a, b in zip(poly[:-1], poly[1:]):
        ab = b - a
        l2 = float(ab @ ab)
        if l2 < 1e-12:
            d = np.linalg.norm(pts - a, axis=1)
        else:
            u = np.clip(((pts - a) @ ab) / l2, 0.0, 1.0)
            d = np.linalg.norm(pts - (a + u[:, None] * ab), axis=1)
        best = np.minimum(best, d)
    return best


def cross_track_rms(run, c, ctx):
    if not run.path:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no mission path recorded'}
    poly = np.array([(p[0], p[1]) for p in run.path[-1]])
    runs = [(t, st) for (t, name, typ, st, *_r) in run.tasks if typ == PATH]
    if not runs:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no path task'}
    t0 = min(t for t, st in runs if st == RUNNING) + c.get('skip_s', 0.0)
    done = [t for t, st in runs if st == DONE]
    t1 = min(done) if done else run.truth.t[-1]
    m = (run.truth.t >= t0) & (run.truth.t <= t1)
    pts = np.stack([run.truth.north[m], run.truth.east[m]], axis=1)
    if len(pts) == 0:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no samples in the path task'}
    d = _dist_to_polyline(pts, poly)
    v = float(np.sqrt(np.mean(d ** 2)))
    return {'value': round(v, 4), 'bound': c['bound'], 'pass': v <= c['bound'] and bool(done),
            'detail': 'max %.3f m over %.0f s%s' % (d.max(), t1 - t0, '' if done else ' (path not completed)')}


def max_speed(run, c, ctx):
    v = float(np.max(np.abs(run.truth.u))) if len(run.truth.u) else None
    return {'value': v, 'bound': c['bound'], 'pass': v is not None and v <= c['bound'], 'detail': ''}


CRITERIA = {
    'waypoint_error': waypoint_error,
    'depth_hold': depth_hold,
    'mode_sequence': mode_sequence,
    'script_status': script_status,
    'cross_track_rms': cross_track_rms,
    'max_speed': max_speed,
}

