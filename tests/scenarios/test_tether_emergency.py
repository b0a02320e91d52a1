"""tether_emergency (thesis section 7.3.3, Fig. 7.18-7.19): the tension emergency fires at the
first tick with |Fx| > 50 N, the scripted operator disconnects, AUV-T -> AUV-UNT, the cable force
is exactly zero from then on and the path is completed; metrics against the golden file."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'tether_emergency'


def test_golden(tmp_path):
    m = regression.run_against_golden(NAME, str(tmp_path / 'run'))
    # Independent of the golden values: the force that raised the alert is above the threshold and
    # the alert came at the first tick above it.
    fired = m['criteria']['emergency_fired']
    assert abs(fired['fx_N']) > 50.0
    assert fired['value'] == fired['t_first_above_s']
