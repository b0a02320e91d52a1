"""tether_emergency (thesis section 7.3.3, Fig. 7.18-7.19): the tension emergency fires at the
first tick with |Fx| > 50 N, the scripted operator disconnects, AUV-T -> AUV-UNT, the cable force
is exactly zero from then on and the path is completed; metrics against the golden file."""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'tether_emergency'


def test_golden(tmp_path):
    with open(regression.golden_path(NAME)) as f:
        golden = json.load(f)
    rc, m, out = regression.run(NAME, str(tmp_path / 'run'))
    assert rc == 0, 'scenario failed its criteria:\n' + out[-2000:]
    bad = regression.compare(m, golden)
    assert not bad, 'out of tolerance against %s:\n  ' % regression.golden_path(NAME) + '\n  '.join(bad)
    # Independent of the golden values: the force that raised the alert is above the threshold and
    # the alert came at the first tick above it.
    fired = m['criteria']['emergency_fired']
    assert abs(fired['fx_N']) > 50.0
    assert fired['value'] == fired['t_first_above_s']
