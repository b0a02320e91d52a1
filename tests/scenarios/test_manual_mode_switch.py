"""manual_mode_switch (thesis section 7.3.1): metrics against the golden file, and the same
seed twice gives the same metrics within the regression tolerances."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import regression  # noqa: E402

NAME = 'manual_mode_switch'


def test_golden_and_repeatability(tmp_path):
    regression.run_twice_against_golden(NAME, tmp_path)
