"""The simulator gives up, naming who is missing, when a lockstep participant never answers
(a nodelet that failed to load, a crashed operator), instead of crawling at one tick per
lockstep_timeout_s for ever. Runs the simulator nodelet (nodelet standalone, the process
sim.launch use_nodelets:=false starts) against its own roscore on a free port."""
import os
import signal
import socket
import subprocess
import time

import pytest


def _free_port():
    s = socket.socket()
    s.bind(('127.0.0.1', 0))
    p = s.getsockname()[1]
    s.close()
    return p


def _wait_master(env, timeout=30.0):
    t0 = time.time()
    while time.time() - t0 < timeout:
        if subprocess.run(['rostopic', 'list'], env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL).returncode == 0:
            return
        time.sleep(0.2)
    raise AssertionError('roscore did not come up')


@pytest.fixture
def master(tmp_path):
    port = _free_port()
    env = dict(os.environ, ROS_MASTER_URI='http://127.0.0.1:%d' % port, ROS_LOG_DIR=str(tmp_path / 'log'),
               PATH='/usr/bin:' + os.environ.get('PATH', ''))
    core = subprocess.Popen(['roscore', '-p', str(port)], env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        _wait_master(env)
        yield env
    finally:
        os.killpg(core.pid, signal.SIGINT)
        try:
            core.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(core.pid, signal.SIGKILL)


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
