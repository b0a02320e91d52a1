"""manual_mode_switch (thesis section 7.3.1): metrics against the golden file, and the same
seed twice gives the same metrics within the regression tolerances; the run's lockstep profile
(tick_profile.json) has every tick, and the mode machine answered each one last (it
acknowledges a tick only after the other participants and the thruster command)."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'manual_mode_switch'


def test_golden_and_repeatability(tmp_path):
    m1, _m2 = regression.run_twice_against_golden(NAME, tmp_path)
    with open(str(tmp_path / 'a' / 'tick_profile.json')) as f:
        profile = json.load(f)
    rows = {r['name']: r for r in profile['rows']}
    ticks = round(m1['sim_duration_s'] / 0.05)
    assert abs(profile['ticks'] - ticks) <= 2, (profile['ticks'], ticks)
    for name in ('thruster command', 'scripted_operator', 'fsm', 'wait', 'sim step'):
        assert name in rows, 'no row %r in %s' % (name, sorted(rows))
    assert rows['fsm']['last'] == profile['ticks'], rows['fsm']
    assert 0 < rows['thruster command']['median_ms'] <= rows['fsm']['median_ms'] <= rows['wait']['median_ms']
