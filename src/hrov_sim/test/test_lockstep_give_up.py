"""The simulator gives up, naming who is missing, when a lockstep participant never answers
(a nodelet that failed to load, a crashed operator), instead of crawling at one tick per
lockstep_timeout_s for ever. Runs the simulator nodelet (nodelet standalone, the process
sim.launch use_nodelets:=false starts) against its own roscore on a free port."""
import os
import signal
import subprocess
import time

import pytest

from hrov_bringup import ros_testing


@pytest.fixture
def master(tmp_path):
    with ros_testing.private_master(tmp_path / 'log') as env:
        yield env


def test_gives_up_naming_the_missing_participant(master, tmp_path):
    world = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'worlds', 'open_water.yaml')
    subprocess.run(['rosparam', 'set', '/use_sim_time', 'true'], env=master, check=True)
    # a list parameter cannot be given as _name:=value to a roscpp node: set it beforehand
    subprocess.run(['rosparam', 'set', '/sim/lockstep_participants', '[ghost]'], env=master, check=True)
    args = ['rosrun', 'nodelet', 'nodelet', 'standalone', 'hrov_sim/SimNodelet', '__name:=sim', '_world_file:=' + world, '_rtf:=0', '_lockstep_timeout_s:=0.2',
            '_startup_timeout_s:=1.0', '_lockstep_give_up_misses:=5']
    t0 = time.time()
    p = subprocess.Popen(args, env=master, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                         universal_newlines=True, start_new_session=True)
    try:
        out, _ = p.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
        raise AssertionError('the simulator did not give up within 60 s:\n' + out[-2000:])
    assert 'giving up' in out, out[-2000:]
    assert 'ghost' in out and 'thruster command' in out, out[-2000:]
    # five misses of 0.2 s after a 1 s start-up wait (and the 1 s settling): well under 60 s
    assert time.time() - t0 < 60
