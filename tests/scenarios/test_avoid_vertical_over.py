"""avoid_vertical_over (issue 21, vertical obstacle avoidance): see src/hrov_bringup/scenarios/avoid_vertical_over.yaml. The goal is
reached with no collision, at least the clearance bound from the true geometry, the vertical
avoidance passing (over) without any
emergency; metrics against the golden file."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'avoid_vertical_over'


def test_golden(tmp_path):
    m = regression.run_against_golden(NAME, str(tmp_path / 'run'))
    # Independent of the golden values.
    c = m['criteria']
    assert c['min_true_distance_m']['value'] >= c['min_true_distance_m']['bound']
    assert c['goal_reached']['detail']['time_to_goal_s'] is not None
    t = c['vertical_used']['detail']
    assert t['vertical_over'] > 0 and t['vertical_under'] == 0, t
