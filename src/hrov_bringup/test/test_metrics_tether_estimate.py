"""tether_force_estimate (metrics_tether, issue 15) on synthetic series, no bag and no ROS master:
RMS error against the cable force of the previous tick, the delay of the 50 N crossing, and what
counts as a false alarm (the estimate above 50 N while the cable pulls less than 40 N; a new one
only after the re-arm rule)."""
import os
import sys
import types

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), 'src'))
from hrov_bringup import bagdata, metrics_tether as mt  # noqa: E402

DT = 0.05


def _run(t, fx_cable, fx_est, with_cable=True):
    td = mt.TetherData.__new__(mt.TetherData)
    rows = [[ti, 1.0, f, 0, 0, abs(f), 0, 0, 0, 0, 0] for ti, f in zip(t, fx_cable)] if with_cable else []
    td.state = bagdata._stack(rows, ('connected', 'fx', 'fy', 'fz', 'tension', 'lowest_depth', 'span', 'fn', 'fe',
                                     'fd'))
    td.has_tether = with_cable
    td.estimate = bagdata._stack([[ti, f, 0, 0, 0, 4.0, 4.0, 4.0] for ti, f in zip(t, fx_est)],
                                 ('fx', 'fy', 'fz', 'mz', 'var_fx', 'var_fy', 'var_fz'))
    td.has_estimate = True
    td.alert_requests = []
    return types.SimpleNamespace(data={'tether': td})


def test_rms_delay_and_an_early_crossing_is_not_false():
    t = np.arange(0, 100, DT)
    cable = -np.clip(t - 20.0, 0, None)          # 1 N/s ramp from t = 20 s: -50 N at t = 70 s
    est = np.concatenate([[0.0], cable[:-1]])    # the estimate of tick k is the force of tick k - 1
    est = est + 1.0                              # a 1 N bias: RMS error 1 N
    est[np.abs(t - 30.0) < 1e-9] = -55.0         # one spike while the cable pulls 10 N: false alarm
    est[(t > 66.0) & (t < 66.2)] = -51.0         # crossing at 46 N: early, not false
    r = mt.force_estimate(_run(t, cable, est), {'threshold_N': 50.0, 'skip_s': 2.0, 'false_alarms_max': 0}, {})
    assert r['false_alarms'] == 1, r
    assert not r['pass']
    assert r['t_measured_above_s'] is not None and abs(r['t_measured_above_s'] - 70.05) < 1e-6, r
    assert abs(r['delay_s'] - (30.0 - 70.05)) < 1e-6, r  # first crossing of the estimate: the spike
    assert abs(r['sigma_fx_N'] - 2.0) < 1e-9


def test_rms_is_against_the_previous_tick_and_rearm_rule():
    t = np.arange(0, 60, DT)
    cable = 10.0 * np.sin(0.5 * t)
    est = np.concatenate([[0.0], cable[:-1]])
    r = mt.force_estimate(_run(t, cable, est), {'threshold_N': 50.0}, {})
    assert r['value'] < 1e-9 and r['false_alarms'] == 0 and r['pass'], r
    # No cable (tether_effect_free): the reference is 0. Two crossings 1 s apart with the estimate
    # not below 40 N for 5 s in between are one alarm; a third after 6 s below is a second one.
    est = np.zeros_like(t)
    for a, b in ((10.0, 10.5), (11.5, 12.0), (18.5, 19.0)):
        est[(t >= a) & (t < b)] = 60.0
    est[(t >= 10.5) & (t < 11.5)] = 45.0
    r = mt.force_estimate(_run(t, cable, est, with_cable=False), {'threshold_N': 50.0, 'false_alarms_max': 2}, {})
    assert r['false_alarms'] == 2 and r['pass'] and r['t_measured_above_s'] is None, r
    assert abs(r['false_alarms_per_hour'] - 2 / ((t[-1] - 2.0) / 3600.0)) < 1e-3  # rounded to 3 decimals
