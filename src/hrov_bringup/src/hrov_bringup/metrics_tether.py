"""Success criteria of the tether scenarios (hrov_tether, thesis section 5.5 / 7.3.3), from the bag.

Importing this module registers its kinds into metrics.CRITERIA (metrics.load_extensions() does
it). They read the tether topics of the bag (record them: /hrov/tether/state, /sim/external_wrench,
/hrov/tether/shape, /hrov/fsm/alert_request) through tether_data(run). Every kind returns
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
"""
import numpy as np

from . import bagdata, metrics

STATE_TOPIC = '/hrov/tether/state'
WRENCH_TOPIC = '/sim/external_wrench'
SHAPE_TOPIC = '/hrov/tether/shape'
ALERT_REQ_TOPIC = '/hrov/fsm/alert_request'
TETHER_TOPICS = (STATE_TOPIC, WRENCH_TOPIC, SHAPE_TOPIC, ALERT_REQ_TOPIC)
TYPE_TETHER_FORCE = 1
PATH = 2
DONE = 3
RUNNING = 1




class TetherData:
    """The tether topics of a bag as numpy arrays."""

    def __init__(self, bag_path):
        import rosbag
        st, wr, self.shapes, self.alert_requests, self.detector = [], [], [], [], []
        with rosbag.Bag(bag_path) as bag:
            for topic, m, _ in bag.read_messages(topics=list(TETHER_TOPICS)):
                t = m.header.stamp.to_sec()
                if topic == STATE_TOPIC:
                    st.append([t, 1.0 if m.connected else 0.0, m.force_body.x, m.force_body.y, m.force_body.z,
                               m.tension, m.lowest_depth, m.span, m.force_ned.x, m.force_ned.y, m.force_ned.z])
                    self.detector.append(m.detector_state)
                elif topic == WRENCH_TOPIC:
                    wr.append([t] + list(m.tau))
                elif topic == SHAPE_TOPIC:
                    self.shapes.append((t, np.array([(p.pose.position.x, p.pose.position.y, p.pose.position.z)
                                                     for p in m.poses])))
                elif topic == ALERT_REQ_TOPIC:
                    self.alert_requests.append((t, m.type, m.value, m.text))
        fields = ('connected', 'fx', 'fy', 'fz', 'tension', 'lowest_depth', 'span', 'fn', 'fe', 'fd')
        self.state = bagdata._stack(st, fields)
        self.wrench = np.array(wr) if wr else np.zeros((0, 7))
        self.has_tether = len(st) > 0

    def tether_alerts(self):
        return [a for a in self.alert_requests if a[1] == TYPE_TETHER_FORCE]


def tether_data(run):
    td = getattr(run, '_tether_data', None)
    if td is None:
        path = getattr(run, 'bag_path', None)
        if path is None:
            raise RuntimeError('metrics_tether: the run has no bag_path (RunData must be built after importing '
                               'hrov_bringup.metrics_tether, or set run.bag_path)')
        td = TetherData(path)
        run._tether_data = td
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


KINDS = {
    'tether_emergency_fired': emergency_fired,
    'tether_vehicle_stopped': vehicle_stopped,
    'tether_force_zero_after_disconnect': force_zero_after_disconnect,
    'tether_path_completed': path_completed,
    'tether_connected_fraction': connected_fraction,
    'tether_max_tension': max_tension,
    'tether_alert_count': alert_count,
}
metrics.CRITERIA.update(KINDS)
