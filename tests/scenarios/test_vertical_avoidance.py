"""The vertical obstacle avoidance scenarios (issue 21; src/hrov_bringup/scenarios/NAME.yaml):
avoid_vertical_keel (under an ice wall's keel), avoid_vertical_over (over a low wreck) and
under_ice_vertical (the dive under the iceberg decided by the avoidance, not scripted). Each
reaches its goal with no collision and at least the clearance bound from the true geometry,
passing the expected way with no emergency; metrics against its golden file."""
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
