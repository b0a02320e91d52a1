"""scripted_operator ~reaction_s bounds (bundle mode, [0, 5] s): a value outside them stops the
operator at start with the field, its value and the bound, in its log and its result file."""
import json
import os
import subprocess
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, '..', '..', 'hrov_bringup', 'src'))
from hrov_bringup.ros_testing import private_master  # noqa: E402

SCRIPT = os.path.join(HERE, '..', '..', 'hrov_bringup', 'scenarios', 'manual_mode_switch_operator.yaml')


@pytest.fixture(scope='module')
def master(tmp_path_factory):
    with private_master(tmp_path_factory.mktemp("ros_logs")) as env:
        yield env


@pytest.mark.parametrize('value', ['-0.1', '5.01', '7'])
def test_reaction_outside_bounds_is_refused(master, tmp_path, value):
    result = tmp_path / 'result.json'
    name = 'op_reaction_%d' % (abs(hash(value)) % 100000)
    r = subprocess.run(['rosrun', 'hrov_operator', 'scripted_operator', '__name:=' + name, '_script:=' + SCRIPT,
                        '_result:=' + str(result), '_reaction_s:=' + value], env=master,
                       stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=60)
    expected = '~reaction_s = %r is outside [0, 5] s' % float(value)
    assert expected in r.stdout, r.stdout[-2000:]
    assert r.returncode != 0, r.stdout[-2000:]
    res = json.loads(result.read_text())
    assert res['status'] == 'failed' and expected in res['detail'], res
