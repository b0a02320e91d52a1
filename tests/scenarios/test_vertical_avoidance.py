"""The vertical obstacle avoidance scenarios (issue 21; src/hrov_bringup/scenarios/NAME.yaml):
avoid_vertical_keel (under an ice wall's keel), avoid_vertical_over (over a low wreck) and
under_ice_vertical (the dive under the iceberg decided by the avoidance, not scripted). Each
reaches its goal with no collision and at least the clearance bound from the true geometry,
passing the expected way with no emergency; metrics against its golden file. The console fed
from the run's bag (as its snapshots are: /hrov/avoidance/vertical through the wired link's
uplink map) shows the decision and its logbook records the decision with its costs, the pass
with its proven clearance and the end of the pass."""
import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402


@pytest.mark.parametrize('name, way', [('avoid_vertical_keel', 'under'), ('avoid_vertical_over', 'over'),
                                       ('under_ice_vertical', 'under')])
def test_golden(tmp_path, name, way):
    m = regression.run_against_golden(name, str(tmp_path / 'run'))
    # Independent of the golden values.
    c = m['criteria']
    assert c['min_true_distance_m']['value'] >= c['min_true_distance_m']['bound']
    assert c['goal_reached']['detail']['time_to_goal_s'] is not None
    t = c['vertical_used']['detail']
    other = 'over' if way == 'under' else 'under'
    assert t['vertical_' + way] > 0 and t['vertical_' + other] == 0, t
    from hrov_operator import console_snapshot
    model = console_snapshot.model_at(str(tmp_path / 'run' / 'run.bag'), m['sim_duration_s'] + 1.0)
    lines = [text for _t, cat, text in model.logbook if cat == 'AVOID']
    decided = [x for x in lines if x.startswith('vertical avoidance: %s (cost around' % way)]
    assert decided, lines
    assert not any(x.startswith('vertical avoidance: %s (cost' % other) for x in lines), lines
    passing = [x for x in lines if x.startswith('vertical avoidance: %s, pass, clearance' % way)]
    assert passing, lines
    # The clearance the fan proved: at least the 3 m keel margin less the 0.5 m depth tolerance
    # (the margin is added to the probe depth, and the vehicle sees the way free anywhere within
    # the tolerance of it: 2.8 m measured in under_ice_vertical).
    for x in passing:
        assert float(x.split('clearance ')[1].split(' m')[0]) >= 3.0 - 0.5, x
    assert any("passed: the mission's depth resumes" in x for x in lines), lines
    assert model.vertical is not None and model.vertical['decision'] in ('none', 'around')   # over at the end
    assert not [e for e in model.logbook if e[1] == 'ERROR' and 'vertical' in e[2]]
