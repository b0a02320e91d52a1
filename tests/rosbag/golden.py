"""Records of the replay outputs (rounded), and their comparison with a golden file.

Golden file (tests/rosbag/golden/NAME.json), written by refresh_goldens.py:
  pings   one per detection output (/hrov/sonar/obstacles): t (stamp, s), status, threshold,
          count, closest (m, null = none), obstacles [[distance m, bearing rad, bearing_min,
          bearing_max, north m, east m, area px], ...] (sorted by distance, as published)
  ticks   one per avoidance decision (/hrov/avoidance/status): t, method, section, active,
          yaw_rate_ref (rad/s), surge_ref (m/s), yaw_ref_valid, yaw_ref (rad), closest (m),
          vetoed, unbounded, num_obstacles, emergency_request
  refs    /hrov/refs/avoidance: t, surge, yaw_rate (null when not valid), yaw (null when not valid)
  alerts  /hrov/fsm/alert_request: t, type, value
  per_ping  the decision of the first tick after each ping (the one that uses its obstacles):
          t_ping, method, section, yaw_rate_ref (a digest of `ticks`)
"""
import math

# Absolute tolerances of the comparison (the replay is deterministic: two replays give identical
# files; these only absorb last-digit changes such as a compiler's floating-point reordering).
TOL = {
    'distance': 0.02, 'bearing': 1e-3, 'position': 0.02, 'closest': 0.02, 'yaw_rate_ref': 1e-3, 'surge_ref': 1e-3,
    'yaw_ref': 1e-3, 'surge': 1e-3, 'yaw_rate': 1e-3, 'yaw': 1e-3, 'value': 0.02, 't': 1e-6,
}
OBSTACLE_FIELDS = ('distance', 'bearing', 'bearing_min', 'bearing_max', 'north', 'east', 'area')
OBSTACLE_TOL = (TOL['distance'], TOL['bearing'], TOL['bearing'], TOL['bearing'], TOL['position'], TOL['position'], 0)


def _r(v, nd):
    if v is None or not math.isfinite(v):
        return None
    return round(float(v), nd)


def ping_record(m):
    return {
        '_nsec': m.header.stamp.to_nsec(), 't': round(m.header.stamp.to_sec(), 3), 'status': m.status,
        'threshold': int(m.threshold), 'count': len(m.obstacles), 'closest': _r(m.closest_distance_m, 3),
        'obstacles': [[_r(o.distance_m, 3), _r(o.bearing_rad, 4), _r(o.bearing_min_rad, 4), _r(o.bearing_max_rad, 4),
                       _r(o.north, 3), _r(o.east, 3), int(o.area_px)] for o in m.obstacles],
    }


def tick_record(m):
    return {
        '_nsec': m.header.stamp.to_nsec(), 't': round(m.header.stamp.to_sec(), 3), 'method': m.method,
        'section': int(m.section), 'active': bool(m.active), 'yaw_rate_ref': _r(m.yaw_rate_ref, 5),
        'surge_ref': _r(m.surge_ref, 4), 'yaw_ref_valid': bool(m.yaw_ref_valid), 'yaw_ref': _r(m.yaw_ref, 4),
        'closest': _r(m.closest_distance_m, 3), 'vetoed': bool(m.vetoed), 'unbounded': bool(m.unbounded),
        'num_obstacles': int(m.num_obstacles), 'emergency_request': bool(m.emergency_request),
    }


def refs_record(m):
    return {'t': round(m.header.stamp.to_sec(), 3), 'surge': _r(m.surge, 4),
            'yaw_rate': _r(m.yaw_rate, 5) if m.yaw_rate_valid else None, 'yaw': _r(m.yaw, 4) if m.yaw_valid else None}


def alert_record(m):
    return {'t': round(m.header.stamp.to_sec(), 3), 'type': int(m.type), 'value': _r(m.value, 3)}


def per_ping(pings, ticks):
    out = []
    j = 0
    for p in pings:
        while j < len(ticks) and ticks[j]['t'] <= p['t'] + 1e-6:
            j += 1
        if j < len(ticks):
            k = ticks[j]
            out.append({'t_ping': p['t'], 't_tick': k['t'], 'method': k['method'], 'section': k['section'],
                        'yaw_rate_ref': k['yaw_rate_ref']})
    return out


def assemble(pings, ticks, refs, alerts):
    strip = lambda lst: [dict((k, v) for k, v in d.items() if not k.startswith('_')) for d in lst]  # noqa: E731
    pings = sorted(strip(pings), key=lambda d: d['t'])
    ticks = sorted(strip(ticks), key=lambda d: d['t'])
    return {'pings': pings, 'ticks': ticks, 'refs': sorted(refs, key=lambda d: d['t']),
            'alerts': sorted(alerts, key=lambda d: d['t']), 'per_ping': per_ping(pings, ticks)}


def _num_diff(a, b, tol):
    if a is None or b is None:
        return a is not b
    return abs(a - b) > tol


def compare(golden, got, max_report=15):
    """Differences between a golden and a replay, as readable strings (empty: they agree)."""
    diffs = []

    def add(s):
        diffs.append(s)

    for key in ('pings', 'ticks', 'refs', 'alerts'):
        g, r = golden.get(key, []), got.get(key, [])
        if len(g) != len(r):
            add('%s: %d in the golden, %d in the replay' % (key, len(g), len(r)))
        for i, (a, b) in enumerate(zip(g, r)):
            where = '%s[%d] (t=%s)' % (key, i, a.get('t'))
            for f in sorted(set(a) | set(b)):
                va, vb = a.get(f), b.get(f)
                if f == 'obstacles':
                    if len(va) != len(vb):
                        add('%s: %d obstacles in the golden, %d in the replay' % (where, len(va), len(vb)))
                        continue
                    for k, (oa, ob) in enumerate(zip(va, vb)):
                        for name, x, y, tol in zip(OBSTACLE_FIELDS, oa, ob, OBSTACLE_TOL):
                            if _num_diff(x, y, tol):
                                add('%s obstacle %d %s: golden %s, replay %s' % (where, k, name, x, y))
                elif isinstance(va, bool) or isinstance(vb, bool) or isinstance(va, str) or isinstance(vb, str) \
                        or f in ('section', 'count', 'threshold', 'num_obstacles', 'type'):
                    if va != vb:
                        add('%s %s: golden %r, replay %r' % (where, f, va, vb))
                elif _num_diff(va, vb, TOL.get(f, 1e-6)):
                    add('%s %s: golden %s, replay %s (tolerance %g)' % (where, f, va, vb, TOL.get(f, 1e-6)))
    if len(diffs) > max_report:
        n = len(diffs)
        diffs = diffs[:max_report] + ['... %d more differences' % (n - max_report)]
    return diffs


def live_agreement(live_pings, live_ticks, pings, ticks):
    """How far the replay agrees with what the live run published (not a golden: the live
    OctoMap had the whole run before the window, the replay's starts empty)."""
    lp = dict((p['_nsec'], p) for p in live_pings)
    lt = dict((t['_nsec'], t) for t in live_ticks)
    same_ping = sum(1 for p in pings if p['_nsec'] in lp and
                    [o[:4] for o in lp[p['_nsec']]['obstacles']] == [o[:4] for o in p['obstacles']])
    same_tick = sum(1 for t in ticks if t['_nsec'] in lt and lt[t['_nsec']]['method'] == t['method'] and
                    lt[t['_nsec']]['section'] == t['section'] and
                    not _num_diff(lt[t['_nsec']]['yaw_rate_ref'], t['yaw_rate_ref'], TOL['yaw_rate_ref']))
    return {'live_pings': len(live_pings), 'pings_same_obstacles': same_ping,
            'live_ticks': len(live_ticks), 'ticks_same_decision': same_tick}
