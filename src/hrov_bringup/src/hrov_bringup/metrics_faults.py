"""Success criteria of the fault scenarios (issue 19). Its kinds are in CRITERIA (the faults
capability of analysis.CAPABILITIES); FaultCollector collects its topics. They read the fault marks of the
simulator (/sim/faults, hrov_msgs/FaultEvent: what was injected, when) and the vehicle's
detections (/hrov/faults/detections, hrov_msgs/FaultDetection: found without the truth).

  fault_marks        the number of injected faults marked started in the bag == expected
  detection_delay    `detect` (a FaultDetection kind, optional `target`): the first active
                     detection at or after the first start mark of `fault` ({kind, target}):
                     value = its delay, s <= bound. Fails when it never comes.
  false_alarms       active detections (any kind but `ignore`, default none) stamped before the
                     first fault start (the healthy part of the run; the whole run without
                     faults): count <= bound (default 0); the detail names them
  nav_error          max horizontal |estimate - truth| in `window` [t0, t1] (default the run),
                     m <= bound
  outlier_effect     USBL fixes more than outlier_m (default 10) from the truth at their stamp
                     (/hrov/sensors/usbl, record it): at least min_outliers of them; value = the
                     largest jump of the estimate against the truth over one tick, within
                     `window`, m <= bound; the detail counts the fixes rejected by the gate
  alert_raised       an alert on /hrov/alerts whose text contains `contains`: value = its time
  depth_held         from settle_s (default 5) after the first `detect` detection to the end of
                     the run: max - min of the true depth, m <= bound
  surfaced           an alert answered "surface" (logbook): value = the time from the answer
                     until the true depth is below surface_m (default 0.5), s <= bound; the
                     detail has the fastest ascent over 1 s (m/s, <= max_rate when given) and
                     the logbook's surfacing entries. Fails when it never gets there.
"""
import math

import numpy as np

from . import bagreader

TOPICS = ('/sim/faults', '/hrov/faults/detections', '/hrov/sensors/usbl')


class FaultCollector:
    """Collects the fault marks, detections and USBL fixes (bagreader collector)."""
    topics = TOPICS

    def __init__(self):
        self.marks, self.detections, self.fixes = [], [], []

    def add(self, topic, m, _bag_t):
        t = m.header.stamp.to_sec()
        if topic == '/sim/faults':
            self.marks.append((t, m.event, m.kind, m.target, m.detail))
        elif topic == '/hrov/faults/detections':
            self.detections.append((t, m.kind, m.target, bool(m.active), m.value, m.bound, m.response))
        else:
            self.fixes.append((t, m.north, m.east))

    def finish(self, _run=None):
        return FaultData(self)


class FaultData:
    def __init__(self, col):
        self.marks, self.detections, self.fixes = sorted(col.marks), sorted(col.detections), col.fixes

    def starts(self):
        return [x for x in self.marks if x[1] == 'start']


def data(run, ctx=None):
    """The run's FaultData: collected in analysis.load's pass, else (a RunData read alone) read now."""
    d = run.data.get('faults')
    if d is None:
        col = FaultCollector()
        bagreader.read(run.bag_path, [col])
        d = run.data['faults'] = col.finish(run)
    return d


def fault_marks(run, c, ctx):
    s = data(run, ctx).starts()
    return {'value': len(s), 'expected': c['expected'], 'pass': len(s) == c['expected'],
            'detail': ['%.2f %s' % (t, d) for t, _, _, _, d in s]}


def detection_delay(run, c, ctx):
    fd = data(run, ctx)
    f = c['fault']
    starts = [t for t, _, k, tg, _ in fd.starts() if k == f['kind'] and tg == f['target']]
    if not starts:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'fault %s %s never started' % (
            f['kind'], f['target'])}
    t0 = starts[0]
    hits = [d for d in fd.detections if d[3] and d[1] == c['detect'] and (not c.get('target') or d[2] == c['target'])
            and d[0] >= t0 - 1e-6]
    if not hits:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'never detected (fault at %.2f s)' % t0}
    d = hits[0]
    v = round(d[0] - t0, 3)
    return {'value': v, 'bound': c['bound'], 'pass': v <= c['bound'],
            'detail': 'fault at %.2f s, %s %s at %.2f s (%.3g, bound %.3g): %s' % (t0, d[1], d[2], d[0], d[4], d[5], d[6])}


def false_alarms(run, c, ctx):
    fd = data(run, ctx)
    s = fd.starts()
    t_end = s[0][0] if s else float('inf')
    ignore = set(c.get('ignore', []))
    bad = [d for d in fd.detections if d[3] and d[0] < t_end - 1e-6 and d[1] not in ignore]
    healthy_s = (min(t_end, float(run.truth.t[-1])) if len(run.truth.t) else 0.0)
    b = c.get('bound', 0)
    return {'value': len(bad), 'bound': b, 'pass': len(bad) <= b,
            'detail': {'healthy_s': round(healthy_s, 2), 'alarms': ['%.2f %s %s' % (d[0], d[1], d[2]) for d in bad[:10]]}}


def _window(run, c):
    w = c.get('window', [0.0, float('inf')])
    return float(w[0]), float(w[1])


def _nav_on_truth(run):
    n, tr = run.nav, run.truth
    tn = n.t
    return tn, n.north, n.east, np.interp(tn, tr.t, tr.north), np.interp(tn, tr.t, tr.east)


def nav_error(run, c, ctx):
    if len(run.nav.t) == 0:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no navigation'}
    t0, t1 = _window(run, c)
    tn, nn, ne, tn_, te_ = _nav_on_truth(run)
    m = (tn >= t0) & (tn <= t1)
    err = np.hypot(nn[m] - tn_[m], ne[m] - te_[m])
    v = round(float(err.max()), 3) if len(err) else None
    return {'value': v, 'bound': c['bound'], 'pass': v is not None and v <= c['bound'],
            'detail': 'mean %.3f m over %d estimates' % (float(err.mean()) if len(err) else 0.0, len(err))}


def outlier_effect(run, c, ctx):
    fd = data(run, ctx)
    tr = run.truth
    thr = c.get('outlier_m', 10.0)
    outliers = [f for f in fd.fixes
                if math.hypot(f[1] - np.interp(f[0], tr.t, tr.north), f[2] - np.interp(f[0], tr.t, tr.east)) > thr]
    rejected = sum(1 for d in fd.detections if d[1] == 'usbl_outlier' and d[3])
    t0, t1 = _window(run, c)
    tn, nn, ne, tn_, te_ = _nav_on_truth(run)
    jump = np.hypot(np.diff(nn) - np.diff(tn_), np.diff(ne) - np.diff(te_))
    m = (tn[1:] >= t0) & (tn[1:] <= t1)
    v = round(float(jump[m].max()), 4) if m.any() else None
    n_min = c.get('min_outliers', 1)
    ok = v is not None and v <= c['bound'] and len(outliers) >= n_min
    return {'value': v, 'bound': c['bound'], 'pass': ok,
            'detail': {'outlier_fixes': len(outliers), 'min_outliers': n_min, 'fixes': len(fd.fixes),
                       'rejected_by_gate': rejected}}


def alert_raised(run, c, ctx):
    hits = [a for a in run.alerts if c['contains'] in a[3]]
    return {'value': round(hits[0][0], 2) if hits else None, 'expected': c['contains'], 'pass': bool(hits),
            'detail': hits[0][3] if hits else 'no alert with %r (alerts: %d)' % (c['contains'], len(run.alerts))}


def depth_held(run, c, ctx):
    fd = data(run, ctx)
    hits = [d for d in fd.detections if d[3] and d[1] == c['detect']]
    if not hits:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no %s detection' % c['detect']}
    t0 = hits[0][0] + c.get('settle_s', 5.0)
    tr = run.truth
    m = tr.t >= t0
    if not m.any():
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'the run ends before %.1f s' % t0}
    d = tr.depth[m]
    v = round(float(d.max() - d.min()), 4)
    return {'value': v, 'bound': c['bound'], 'pass': v <= c['bound'],
            'detail': 'true depth %.2f..%.2f m from %.1f to %.1f s' % (d.min(), d.max(), t0, tr.t[-1])}


def surfaced(run, c, ctx):
    ans = [(t, x) for t, _, x in run.logbook if x.startswith('alert ') and x.endswith('answered: surface')]
    if not ans:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no alert answered "surface"'}
    t0 = ans[0][0]
    tr = run.truth
    lim = c.get('surface_m', 0.5)
    m = (tr.t >= t0) & (tr.depth < lim)
    entries = ['%.2f %s' % (t, x) for t, _, x in run.logbook if 'surfac' in x and t >= t0 - 1e-6]
    after = tr.t >= t0
    rate = None
    if after.sum() > 1:
        ta, da = tr.t[after], tr.depth[after]
        # fastest ascent over 1 s windows (the ramp, not the noise of one tick)
        j = np.searchsorted(ta, ta + 1.0)
        ok = j < len(ta)
        if ok.any():
            rate = round(float(np.max((da[ok] - da[j[ok]]) / (ta[j[ok]] - ta[ok]))), 3)
    if not m.any():
        return {'value': None, 'bound': c['bound'], 'pass': False,
                'detail': {'answered_s': round(t0, 2), 'min_depth_m': round(float(tr.depth[after].min()), 3)
                           if after.any() else None, 'logbook': entries}}
    v = round(float(tr.t[m][0] - t0), 2)
    ok = v <= c['bound'] and (c.get('max_rate') is None or (rate is not None and rate <= c['max_rate']))
    return {'value': v, 'bound': c['bound'], 'pass': ok,
            'detail': {'answered_s': round(t0, 2), 'max_ascent_m_s': rate, 'max_rate': c.get('max_rate'),
                       'logbook': entries}}


CRITERIA = {
    'fault_marks': fault_marks,
    'detection_delay': detection_delay,
    'false_alarms': false_alarms,
    'nav_error': nav_error,
    'outlier_effect': outlier_effect,
    'alert_raised': alert_raised,
    'depth_held': depth_held,
    'surfaced': surfaced,
}
