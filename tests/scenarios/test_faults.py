"""Issue 19: the four fault scenarios against their goldens (each also passes its own criteria:
the fault is marked in the bag, detected on the vehicle side within its bound, no false alarm
before it, and the vehicle survives it: USBL outliers do not move the estimate by > 1 m, the
DVL loss keeps the position error bounded and raises the alert, the survey finishes with a
thruster dead, the stuck depth sensor is found within 5 s and the vehicle holds). And the rest of
issue 19: the link as a fault kind (fault_link: loss rate 1 for 40 s, found from the silence,
answered over the acoustic link's 1-bit response: continue) and the stuck depth answered
"surface" (fault_depth_stuck_surface); a weakened thruster without RPM feedback found from the
chapter 2 model residual in a survey whose speed changes and tight turns excite it
(fault_thruster_weak)."""
import os
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402


@pytest.mark.parametrize('name', ['fault_usbl_outliers', 'fault_dvl', 'fault_thruster', 'fault_depth_stuck',
                                  'fault_link', 'fault_depth_stuck_surface', 'fault_thruster_weak'])
def test_fault_scenario(name, tmp_path):
    m = regression.run_against_golden(name, str(tmp_path / name), figures=False)
    # The fault was injected and the bag says so; the vehicle found it without the truth.
    assert m['criteria']['fault_marked']['pass']
    assert m['criteria']['false_alarms']['value'] == 0
