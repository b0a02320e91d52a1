"""Fault injection on the virtual tether: a 10 s modem blackout (hrov_comms/config/
acoustic_blackout.yaml, [30, 40] s) while the vehicle is driven in ROV-UNT. The vehicle must
stop re-publishing the joystick 5 s after the last frame it received, select STOP and slow
down, and the link must deliver frames again after the blackout. Golden metrics, and a run
without the blackout as the control (same script: the vehicle keeps moving)."""
import json
import os
import sys

import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'virtual_tether_blackout'


def test_blackout_stops_and_recovers(tmp_path):
    with open(regression.golden_path(NAME)) as f:
        golden = json.load(f)
    rc, m, out = regression.run(NAME, str(tmp_path / 'a'))
    assert rc == 0, 'scenario failed its criteria:\n' + out[-2000:]
    bad = regression.compare(m, golden)
    assert not bad, 'out of tolerance against %s:\n  ' % regression.golden_path(NAME) + '\n  '.join(bad)


def test_no_blackout_control(tmp_path):
    """Same scenario with the default modem (no blackout): the stop criterion must fail -- the
    vehicle keeps its joystick references and its speed through [30, 40] s."""
    from hrov_bringup import scenario
    sc_path = os.path.join(scenario.scenarios_dir(), NAME + '.yaml')
    with open(sc_path) as f:
        doc = yaml.safe_load(f)
    doc['launch_args'] = {'acoustic': True}
    doc['operator_script'] = os.path.join(scenario.scenarios_dir(), doc['operator_script'])
    p = tmp_path / 'control.yaml'
    p.write_text(yaml.safe_dump(doc))
    rc, m, out = regression.run(str(p), str(tmp_path / 'c'))
    assert rc == 1, 'the control run without a blackout should fail the stop criterion:\n' + out[-2000:]
    c = m['criteria']
    assert not c['stops_after_link_loss']['pass']
    assert c['stops_after_link_loss']['detail']['frames_inside_blackout'] > 0
    assert c['stops_after_link_loss']['detail']['speed_at_blackout_end_m_s'] > 0.2
    assert c['frames_rejected']['pass'] and c['operator_script']['pass']
