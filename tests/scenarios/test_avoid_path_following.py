"""avoid_path_following (thesis section 7.3.4, Fig. 7.22-7.23): a lawnmower through ship
hulls with obstacle avoidance; the path end is reached, no emergency, never closer than 1 m to
a hull (true geometry); metrics against the golden file."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'avoid_path_following'


def test_golden(tmp_path):
    m = regression.run_against_golden(NAME, str(tmp_path / 'run'), figures=False)
    t = m['criteria']['avoidance_used']['detail']
    assert t['bk_fuzzy'] > 0, t
