"""dynamic_obstacle_emergency (thesis section 7.3.4, Fig. 7.24-7.25): the crossing ship stops
less than 10 m ahead, the obstacle emergency fires once, the scripted operator accepts
(AUV-T -> ROV-T), drives around it and returns to AUV-T, and the path task resumes to its end;
metrics against the golden file, and the same seed twice gives the same metrics."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'dynamic_obstacle_emergency'


def test_golden_and_repeatability(tmp_path):
    with open(regression.golden_path(NAME)) as f:
        golden = json.load(f)
    rc1, m1, out1 = regression.run(NAME, str(tmp_path / 'a'))
    assert rc1 == 0, 'scenario failed its criteria:\n' + out1[-2000:]
    bad = regression.compare(m1, golden)
    assert not bad, 'out of tolerance against %s:\n  ' % regression.golden_path(NAME) + '\n  '.join(bad)
    # Independent of the golden values: the emergency fired within 10 m.
    ev = m1['criteria']['emergencies']['detail']
    assert len(ev) == 1 and ev[0]['distance_m'] <= 10.0, ev
    rc2, m2, out2 = regression.run(NAME, str(tmp_path / 'b'))
    assert rc2 == 0, out2[-2000:]
    first = {k: dict(v, value=regression.lookup(m1, k)) for k, v in golden.items()}
    bad = regression.compare(m2, first, label='first run')
    assert not bad, 'two runs with the same seed differ:\n  ' + '\n  '.join(bad)
