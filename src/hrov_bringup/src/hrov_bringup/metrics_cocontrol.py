"""Success criteria of co-control (issue 21: some DOF by the operator, the rest autonomous).
Its kinds are in CRITERIA (the co-control capability of analysis.CAPABILITIES; it needs only the
core series). The window of each criterion is the time the vehicle spent in the modes `modes`
(default [CO-T, CO-UNT]; /hrov/mode names), from its first entry to its last exit.

  position_hold             max horizontal distance (truth) from the position at the start of
                            the window, m <= bound
  heading_follows_joystick  the vehicle's yaw rate (truth r) against the operator's yaw-rate
                            command as the vehicle received it (/hrov/refs/joystick, held
                            between messages), skipping settle_s (default 3 s) after each
                            change of the command; value = RMS error, deg/s <= bound. The detail
                            gives the max error, the heading range commanded (integral of the
                            command from the window's start) against the one done (unwrapped
                            truth heading) and the largest difference of the two, deg.
"""
import numpy as np

CO_MODES = ('CO-T', 'CO-UNT')


def _window(run, c):
    modes = tuple(c.get('modes', CO_MODES))
    inside = [(t, name in modes) for t, name, _ in run.modes]
    t0 = next((t for t, on in inside if on), None)
    if t0 is None:
        return None
    t1 = run.truth.t[-1] if len(run.truth.t) else t0
    for i, (t, on) in enumerate(inside):
        if t > t0 and not on and all(not o for _, o in inside[i:]):
            t1 = t
            break
    return t0, t1


def _fail(c, why):
    return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': why}


def position_hold(run, c, ctx):
    w = _window(run, c)
    if w is None:
        return _fail(c, 'the vehicle was never in %s' % '/'.join(c.get('modes', CO_MODES)))
    tr = run.truth
    m = (tr.t >= w[0]) & (tr.t <= w[1])
    if not m.any():
        return _fail(c, 'no ground truth in the window')
    n0 = float(np.interp(w[0], tr.t, tr.north))
    e0 = float(np.interp(w[0], tr.t, tr.east))
    d = np.hypot(tr.north[m] - n0, tr.east[m] - e0)
    v = round(float(d.max()), 3)
    return {'value': v, 'bound': c['bound'], 'pass': v <= c['bound'],
            'detail': 'held at (%.2f, %.2f) for %.1f s; RMS %.3f m' % (n0, e0, w[1] - w[0], float(np.sqrt(np.mean(d ** 2))))}


def heading_follows_joystick(run, c, ctx):
    w = _window(run, c)
    if w is None:
        return _fail(c, 'the vehicle was never in %s' % '/'.join(c.get('modes', CO_MODES)))
    j = run.joystick
    jm = (j.t <= w[1]) & (j.yaw_rate_valid > 0.5)
    if not jm.any():
        return _fail(c, 'no yaw-rate command from the joystick in the window')
    jt, jr = j.t[jm], j.yaw_rate[jm]
    tr = run.truth
    m = (tr.t >= w[0]) & (tr.t <= w[1])
    t = tr.t[m]
    idx = np.searchsorted(jt, t, side='right') - 1
    fresh = idx >= 0
    cmd = np.where(fresh, jr[np.clip(idx, 0, None)], 0.0)
    # the command as held on the vehicle: a stale joystick (older than 1 s) is no command
    age = np.where(fresh, t - jt[np.clip(idx, 0, None)], np.inf)
    cmd = np.where(age <= c.get('timeout_s', 1.0), cmd, 0.0)
    settle = c.get('settle_s', 3.0)
    change_t = [t[0]] + [t[i] for i in range(1, len(t)) if abs(cmd[i] - cmd[i - 1]) > 1e-6]
    last_change = np.array(change_t)[np.searchsorted(change_t, t, side='right') - 1]
    use = t - last_change >= settle
    if not use.any():
        return _fail(c, 'no settled sample (settle_s %.1f)' % settle)
    err = np.degrees(tr.r[m] - cmd)[use]
    v = round(float(np.sqrt(np.mean(err ** 2))), 3)
    dt = np.diff(t)
    commanded = np.degrees(np.concatenate([[0.0], np.cumsum(cmd[:-1] * dt)]))
    done = np.degrees(np.unwrap(tr.yaw[m]) - np.unwrap(tr.yaw[m])[0])
    return {'value': v, 'bound': c['bound'], 'pass': v <= c['bound'],
            'detail': {'max_error_deg_s': round(float(np.abs(err).max()), 3),
                       'commanded_heading_range_deg': [round(float(commanded.min()), 1), round(float(commanded.max()), 1)],
                       'heading_range_deg': [round(float(done.min()), 1), round(float(done.max()), 1)],
                       'max_heading_lag_deg': round(float(np.abs(done - commanded).max()), 2),
                       'settled_samples': int(use.sum())}}


CRITERIA = {
    'position_hold': position_hold,
    'heading_follows_joystick': heading_follows_joystick,
}
