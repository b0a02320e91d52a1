"""tether_effect and tether_effect_free (thesis section 7.3.3, Fig. 7.14-7.17): the same
lawnmower with and without the cable's forces; metrics of both against their golden files,
and the cable's effect on the cross-track error shows (with > without)."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402


def _run(name, tmp_path):
    return regression.run_against_golden(name, str(tmp_path / name))


def test_golden_with_and_without_cable(tmp_path):
    with_cable = _run('tether_effect', tmp_path)
    free = _run('tether_effect_free', tmp_path)
    cte_t = with_cable['criteria']['path_cross_track_rms_m']['value']
    cte_f = free['criteria']['path_cross_track_rms_m']['value']
    # Independent of the golden values: the cable disturbs the path following.
    assert cte_t > cte_f, (cte_t, cte_f)
    assert with_cable['criteria']['max_tension_N']['value'] > 0
