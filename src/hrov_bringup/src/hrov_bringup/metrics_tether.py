"""Success criteria of the tether scenarios (hrov_tether, thesis section 5.5 / 7.3.3), from the bag.

Its kinds are in CRITERIA (the tether capability of analysis.CAPABILITIES). They read the tether
topics of the bag (record them: /hrov/tether/state, /sim/external_wrench, /hrov/tether/shape,
/hrov/fsm/alert_request), collected by TetherCollector, through tether_data(run). Every kind returns
{value, bound or expected, pass, detail} and possibly more numeric keys for the goldens.

  tether_emergency_fired   the tether alert was requested at the first tick with |Fx body| >
                           threshold_N (default 50) while connected, and never before; value = that
                           time (s); keys fx_N (the force then), t_alert_s (the mode machine's alert)
  tether_vehicle_stopped   after the alert, |u| (truth) < bound (m/s) within within_s seconds;
                           value = time from the alert to the stop (s)
  tether_force_zero_after_disconnect
                           once the cable is disconnected (TetherState.connected false) every
                           /sim/external_wrench is exactly zero, and the disconnection follows the
                           mode change to an untethered mode within within_s (default 0.5 s);
                           value = max |tau|
                           after (must be 0); keys t_disconnect_s, t_untethered_mode_s
  tether_path_completed    a path task (mission) reached done; value true/false == expected
  tether_connected_fraction fraction of ticks with the cable connected >= bound
  tether_max_tension       max |F| at the vehicle (N) <= bound
  tether_alert_count       number of tether alert requests == expected
  tether_force_estimate    the sensorless estimate (/hrov/tether/force_estimate, issue 15) against
                           the cable force at the vehicle (the ANCF wrench of the previous tick,
                           the one applied over the interval the estimate ends; 0 without a cable):
                           value = RMS error of Fx (N); keys rms_force_N (3-D force), max_err_fx_N,
                           sigma_fx_N (mean 1-sigma of Fx), t_measured_above_s / t_estimate_above_s
                           (first |Fx| > threshold_N, default 50), delay_s (estimate - measured),
                           false_alarms (upward crossings of the estimate above threshold_N while
                           the cable force is below rearm_fraction x threshold_N, 40 N: an
                           estimate crossing at 40-50 N is early, not false; a new one only after the estimate was
                           below rearm_fraction (0.8) x threshold for rearm_hold_s (5 s), the
                           detector's re-arm rule), hours, false_alarms_per_hour. Optional bounds
                           rms_bound_N, delay_bound_s, false_alarms_max; pass = all given hold
                           and the estimate is in the bag.

With source: estimated, tether_emergency_fired checks that the alert came at the first tick after
the first estimate above the threshold (the emergency reads the estimate of the previous tick).
"""
import numpy as np
from hrov_msgs.msg import Alert, TaskStatus

from . import bagdata, bagreader

STATE_TOPIC = '/hrov/tether/state'
WRENCH_TOPIC = '/sim/external_wrench'
SHAPE_TOPIC = '/hrov/tether/shape'
ALERT_REQ_TOPIC = '/hrov/fsm/alert_request'
ESTIMATE_TOPIC = '/hrov/tether/force_estimate'
TETHER_TOPICS = (STATE_TOPIC, WRENCH_TOPIC, SHAPE_TOPIC, ALERT_REQ_TOPIC, ESTIMATE_TOPIC)
TYPE_TETHER_FORCE = Alert.TYPE_TETHER_FORCE
PATH = TaskStatus.TYPE_PATH
DONE = TaskStatus.STATE_DONE
RUNNING = TaskStatus.STATE_RUNNING


class TetherCollector:
    """Collects the tether topics (bagreader collector); finish() gives the TetherData."""
    topics = TETHER_TOPICS

    def __init__(self):
        self.st, self.wr, self.est, self.shapes, self.alert_requests, self.detector = [], [], [], [], [], []

    def add(self, topic, m, _bag_t):
        t = m.header.stamp.to_sec()
        if topic == STATE_TOPIC:
            self.st.append([t, 1.0 if m.connected else 0.0, m.force_body.x, m.force_body.y, m.force_body.z,
                            m.tension, m.lowest_depth, m.span, m.force_ned.x, m.force_ned.y, m.force_ned.z])
            self.detector.append(m.detector_state)
        elif topic == WRENCH_TOPIC:
            self.wr.append([t] + list(m.tau))
        elif topic == SHAPE_TOPIC:
            self.shapes.append((t, np.array([(p.pose.position.x, p.pose.position.y, p.pose.position.z)
                                             for p in m.poses])))
        elif topic == ALERT_REQ_TOPIC:
            self.alert_requests.append((t, m.type, m.value, m.text))
        elif topic == ESTIMATE_TOPIC:
            f, c = m.wrench.force, m.covariance
            self.est.append([t, f.x, f.y, f.z, m.wrench.torque.z, c[0], c[7], c[14]])

    def finish(self, _run=None):
        return TetherData(self)


class TetherData:
    """The tether topics of a bag as numpy arrays (from a TetherCollector)."""

    def __init__(self, col):
        self.shapes, self.alert_requests, self.detector = col.shapes, col.alert_requests, col.detector
        fields = ('connected', 'fx', 'fy', 'fz', 'tension', 'lowest_depth', 'span', 'fn', 'fe', 'fd')
        self.state = bagdata._stack(col.st, fields)
        self.wrench = np.array(col.wr) if col.wr else np.zeros((0, 7))
        self.has_tether = len(col.st) > 0
        self.estimate = bagdata._stack(col.est, ('fx', 'fy', 'fz', 'mz', 'var_fx', 'var_fy', 'var_fz'))
        self.has_estimate = len(col.est) > 0

    def reference_at(self, t):
        """The cable force in {B} (N x 3) applied just before each time t: the TetherState of the
        newest tick stamped before t (zero before the first, and without a cable)."""
        t = np.asarray(t, dtype=float)
        if not self.has_tether:
            return np.zeros((len(t), 3))
        s = self.state
        i = np.searchsorted(s.t, t - 1e-6, side='left') - 1
        f = np.column_stack([s.fx, s.fy, s.fz])
        out = np.where((i >= 0)[:, None], f[np.maximum(i, 0)], 0.0)
        return out

    def tether_alerts(self):
        return [a for a in self.alert_requests if a[1] == TYPE_TETHER_FORCE]


def tether_data(run):
    """The run's TetherData: collected in analysis.load's pass, else (a RunData read alone) read now."""
    td = run.data.get('tether')
    if td is None:
        col = TetherCollector()
        bagreader.read(run.bag_path, [col])
        td = run.data['tether'] = col.finish(run)
    return td


def _no_data(c, key='bound'):
    return {'value': None, key: c.get(key), 'pass': False,
            'detail': 'no %s in the bag (record it; tether:=true?)' % STATE_TOPIC}


def emergency_fired(run, c, ctx):
    td = tether_data(run)
    thr = float(c.get('threshold_N', 50.0))
    if not td.has_tether:
        return _no_data(c, 'threshold_N')
    s = td.state
    above = np.nonzero((np.abs(s.fx) > thr) & (s.connected > 0.5))[0]
    alerts = td.tether_alerts()
    out = {'value': None, 'threshold_N': thr, 'pass': False, 'fx_N': None, 't_alert_s': None, 't_first_above_s': None}
    if len(above):
        out['t_first_above_s'] = round(float(s.t[above[0]]), 3)
    fsm = [a for a in run.alerts if a[2] == TYPE_TETHER_FORCE]
    if fsm:
        out['t_alert_s'] = round(float(fsm[0][0]), 3)
    if not alerts:
        out['detail'] = 'no tether alert was requested' + (
            ' although |Fx| > %.0f N at t = %.2f s' % (thr, s.t[above[0]]) if len(above) else '')
        return out
    t_req, _, fx, _ = alerts[0]
    out['value'] = round(float(t_req), 3)
    out['fx_N'] = round(float(fx), 3)
    if c.get('source', 'measured') == 'estimated':
        e = td.estimate
        est_above = np.nonzero(np.abs(e.fx) > thr)[0] if td.has_estimate else []
        if len(est_above) == 0:
            return dict(out, detail='alert at t = %.2f s but the estimate was never above %.0f N' % (t_req, thr))
        t_e = float(e.t[est_above[0]])
        out['t_estimate_above_s'] = round(t_e, 3)
        nxt = s.t[s.t > t_e + 1e-6]  # the emergency reads the estimate at the next tick
        ok = len(nxt) > 0 and abs(nxt[0] - t_req) < 1e-6 and abs(fx) > thr and bool(fsm)
        out['pass'] = bool(ok)
        out['detail'] = ('alert requested at t = %.2f s with the estimated Fx = %.2f N (first estimate above %.0f N '
                         'at %.2f s; cable force first above it at %s s; mode machine alert at %s s)' % (
                             t_req, fx, thr, t_e, out['t_first_above_s'], out['t_alert_s']))
        return out
    ok = len(above) > 0 and abs(s.t[above[0]] - t_req) < 1e-6 and abs(fx) > thr and bool(fsm)
    out['pass'] = ok
    out['detail'] = ('alert requested at t = %.2f s with Fx = %.2f N (first tick above %.0f N: %s; mode machine '
                     'alert at %s s; %d tether alert request(s))' % (
                         t_req, fx, thr, out['t_first_above_s'], out['t_alert_s'], len(alerts)))
    return out


def vehicle_stopped(run, c, ctx):
    td = tether_data(run)
    alerts = td.tether_alerts()
    out = {'value': None, 'bound': c['bound'], 'pass': False, 'detail': ''}
    if not alerts:
        out['detail'] = 'no tether alert'
        return out
    t0 = alerts[0][0]
    tr = run.truth
    m = (tr.t >= t0) & (tr.t <= t0 + c.get('within_s', 10.0))
    idx = np.nonzero(m & (np.abs(tr.u) < c['bound']))[0]
    if len(idx) == 0:
        out['detail'] = '|u| never below %.2f m/s within %.1f s of the alert' % (c['bound'], c.get('within_s', 10.0))
        return out
    out['value'] = round(float(tr.t[idx[0]] - t0), 3)
    out['pass'] = True
    out['detail'] = 'surge at the alert %.3f m/s, below %.2f m/s %.2f s later' % (
        float(np.interp(t0, tr.t, tr.u)), c['bound'], out['value'])
    return out


def force_zero_after_disconnect(run, c, ctx):
    td = tether_data(run)
    out = {'value': None, 'pass': False, 't_disconnect_s': None, 't_untethered_mode_s': None, 'detail': ''}
    if not td.has_tether:
        return dict(out, detail='no %s in the bag' % STATE_TOPIC)
    s = td.state
    off = np.nonzero(s.connected < 0.5)[0]
    unt = [t for (t, name, _) in run.modes if name in ('AUV-UNT', 'ROV-UNT')]
    if unt:
        out['t_untethered_mode_s'] = round(float(unt[0]), 3)
    if len(off) == 0:
        return dict(out, detail='the cable was never disconnected')
    t_off = float(s.t[off[0]])
    out['t_disconnect_s'] = round(t_off, 3)
    still = bool(np.all(s.connected[off[0]:] < 0.5))
    w = td.wrench
    after = w[w[:, 0] >= t_off] if len(w) else w
    if len(after) == 0:
        return dict(out, detail='no /sim/external_wrench after the disconnection')
    mx = float(np.max(np.abs(after[:, 1:])))
    out['value'] = mx
    # The mode message crosses threads: the cable is released at the first tick after the tether
    # node has seen the new mode, a few ticks at most.
    follows = bool(unt) and 0.0 <= t_off - unt[0] <= c.get('within_s', 0.5) + 1e-6
    out['pass'] = mx == 0.0 and still and follows
    out['detail'] = '%d wrenches after t = %.2f s, max |tau| = %g; untethered mode at %s s%s' % (
        len(after), t_off, mx, out['t_untethered_mode_s'], '' if still else '; reconnected later')
    return out


def path_completed(run, c, ctx):
    done = [(t, name) for (t, name, typ, st, *_r) in run.tasks if typ == PATH and st == DONE]
    v = bool(done)
    return {'value': v, 'expected': c.get('expected', True), 'pass': v == c.get('expected', True),
            'detail': ('path %r done at t = %.2f s' % (done[0][1], done[0][0])) if done else 'no path task done'}


def connected_fraction(run, c, ctx):
    td = tether_data(run)
    if not td.has_tether:
        return _no_data(c)
    v = float(np.mean(td.state.connected > 0.5))
    return {'value': round(v, 4), 'bound': c['bound'], 'pass': v >= c['bound'],
            'detail': '%d ticks' % len(td.state.t)}


def max_tension(run, c, ctx):
    td = tether_data(run)
    if not td.has_tether:
        return _no_data(c)
    i = int(np.argmax(td.state.tension))
    v = float(td.state.tension[i])
    return {'value': round(v, 3), 'bound': c['bound'], 'pass': v <= c['bound'],
            'detail': 'at t = %.2f s; max |Fx body| %.2f N; mean |F| %.2f N' % (
                td.state.t[i], float(np.max(np.abs(td.state.fx))), float(np.mean(td.state.tension)))}


def alert_count(run, c, ctx):
    td = tether_data(run)
    n = len(td.tether_alerts())
    return {'value': n, 'expected': c['expected'], 'pass': n == c['expected'] and td.has_tether,
            'detail': '' if td.has_tether else 'no tether state in the bag'}


def _episodes(t, x, thr, rearm_fraction, hold_s):
    """Start times of the runs of |x| > thr, a new one only after |x| stayed below
    rearm_fraction * thr for hold_s (the emergency detector's re-arm rule)."""
    starts, armed, below_since = [], True, None
    for ti, xi in zip(t, np.abs(x)):
        if armed and xi > thr:
            starts.append(ti)
            armed, below_since = False, None
        elif not armed:
            if xi < rearm_fraction * thr:
                below_since = ti if below_since is None else below_since
                if ti - below_since >= hold_s:
                    armed = True
            else:
                below_since = None
    return starts


def force_estimate(run, c, ctx):
    td = tether_data(run)
    thr = float(c.get('threshold_N', 50.0))
    out = {'value': None, 'pass': False, 'threshold_N': thr, 'rms_force_N': None, 'max_err_fx_N': None,
           'sigma_fx_N': None, 't_measured_above_s': None, 't_estimate_above_s': None, 'delay_s': None,
           'false_alarms': None, 'hours': None, 'false_alarms_per_hour': None}
    if not td.has_estimate:
        return dict(out, detail='no %s in the bag (launch_args force_observer: true, record it)' % ESTIMATE_TOPIC)
    e = td.estimate
    # Skip the start (the filter converges from d = 0 with its initial sigma).
    m = e.t >= float(c.get('skip_s', 2.0))
    t, est = e.t[m], np.column_stack([e.fx, e.fy, e.fz])[m]
    ref = td.reference_at(t)
    err = est - ref
    out['value'] = round(float(np.sqrt(np.mean(err[:, 0] ** 2))), 3)
    out['rms_force_N'] = round(float(np.sqrt(np.mean(np.sum(err ** 2, axis=1)))), 3)
    out['max_err_fx_N'] = round(float(np.max(np.abs(err[:, 0]))), 3)
    out['sigma_fx_N'] = round(float(np.mean(np.sqrt(np.maximum(e.var_fx[m], 0.0)))), 3)
    ea = np.nonzero(np.abs(est[:, 0]) > thr)[0]
    if td.has_tether:  # the tick at which the cable force itself is first above (what the load cell sees)
        st = td.state
        ma = np.nonzero((np.abs(st.fx) > thr) & (st.connected > 0.5))[0]
        if len(ma):
            out['t_measured_above_s'] = round(float(st.t[ma[0]]), 3)
    if len(ea):
        out['t_estimate_above_s'] = round(float(t[ea[0]]), 3)
    if out['t_measured_above_s'] is not None and len(ea):
        out['delay_s'] = round(out['t_estimate_above_s'] - out['t_measured_above_s'], 3)
    rearm = float(c.get('rearm_fraction', 0.8))
    starts = _episodes(t, est[:, 0], thr, rearm, float(c.get('rearm_hold_s', 5.0)))
    ref_at = {ti: abs(r) for ti, r in zip(t, ref[:, 0])}
    # False alarm: the cable is not even near the threshold (below the re-arm level, 40 N); an
    # estimate that crosses while the cable pulls 40-50 N is an early alarm (negative delay_s).
    false = [s0 for s0 in starts if ref_at[s0] < rearm * thr]
    hours = float(t[-1] - t[0]) / 3600.0 if len(t) > 1 else 0.0
    out['false_alarms'] = len(false)
    out['hours'] = round(hours, 4)
    out['false_alarms_per_hour'] = round(len(false) / hours, 3) if hours > 0 else None
    ok = True
    checks = []
    if 'rms_bound_N' in c:
        ok &= out['value'] <= c['rms_bound_N']
        checks.append('RMS %.2f <= %.2f N' % (out['value'], c['rms_bound_N']))
    if 'delay_bound_s' in c:
        ok &= out['delay_s'] is not None and abs(out['delay_s']) <= c['delay_bound_s']
        checks.append('|delay| %s <= %.2f s' % (out['delay_s'], c['delay_bound_s']))
    if 'false_alarms_max' in c:
        ok &= len(false) <= c['false_alarms_max']
        checks.append('false alarms %d <= %d' % (len(false), c['false_alarms_max']))
    out['pass'] = bool(ok)
    out['detail'] = ('Fx RMS error %.2f N (3-D %.2f N, max %.2f N, mean sigma %.2f N) over %.0f s; %s N crossing: '
                     'measured %s s, estimate %s s (delay %s s); %d false alarm(s) (%s per hour)%s' % (
                         out['value'], out['rms_force_N'], out['max_err_fx_N'], out['sigma_fx_N'], hours * 3600.0,
                         '%.0f' % thr, out['t_measured_above_s'], out['t_estimate_above_s'], out['delay_s'],
                         len(false), out['false_alarms_per_hour'], ('; ' + ', '.join(checks)) if checks else ''))
    return out


CRITERIA = {
    'tether_emergency_fired': emergency_fired,
    'tether_vehicle_stopped': vehicle_stopped,
    'tether_force_zero_after_disconnect': force_zero_after_disconnect,
    'tether_path_completed': path_completed,
    'tether_connected_fraction': connected_fraction,
    'tether_max_tension': max_tension,
    'tether_alert_count': alert_count,
    'tether_force_estimate': force_estimate,
}
