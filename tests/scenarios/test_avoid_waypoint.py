"""avoid_waypoint (thesis section 7.3.4, Fig. 7.20-7.21): the waypoint beyond six ship hulls
is reached with obstacle avoidance, no emergency, never closer than 1 m to a hull (true
geometry); metrics against the golden file."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'avoid_waypoint'


def test_golden(tmp_path):
    m = regression.run_against_golden(NAME, str(tmp_path / 'run'))
    # Independent of the golden values: the avoidance methods acted.
    t = m['criteria']['avoidance_used']['detail']
    assert t['bk_fuzzy'] > 0 and t['gradual'] > 0, t
