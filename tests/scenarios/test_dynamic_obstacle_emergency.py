"""dynamic_obstacle_emergency (thesis section 7.3.4, Fig. 7.24-7.25): the crossing ship stops
less than 10 m ahead, the obstacle emergency fires once, the scripted operator accepts
(AUV-T -> ROV-T), drives around it and returns to AUV-T, and the path task resumes to its end;
metrics against the golden file, and the same seed twice gives the same metrics."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'dynamic_obstacle_emergency'


def _emergency_within_10_m(m):
    # Independent of the golden values: the emergency fired within 10 m.
    ev = m['criteria']['emergencies']['detail']
    assert len(ev) == 1 and ev[0]['distance_m'] <= 10.0, ev


def test_golden_and_repeatability(tmp_path):
    regression.run_twice_against_golden(NAME, tmp_path, check=_emergency_within_10_m)
