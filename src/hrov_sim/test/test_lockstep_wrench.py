"""The simulator applies the tether's wrench of tick t from t on, in every run: the tether's
acknowledgement of a tick counts only once its /sim/external_wrench stamped with that tick has
arrived (~lockstep_wrench_participant, default "tether"). The wrench and the acknowledgement
travel on two connections; before, the acknowledgement could win and the wrench be applied a
tick late, and two tethered runs with the same seed parted at 1e-8 m at a random tick.

A peer process plays the vehicle and the tether: for every /sim/ground_truth it sends the
thruster command and the acknowledgement of that tick, and the wrench only when told to.
Without the wrench the simulator must stop at the first tick and give up naming it; with it,
it must run to max_sim_time_s. Runs the simulator nodelet standalone against its own roscore
on a free port."""
import os
import subprocess
import sys

import pytest

from hrov_bringup import ros_testing

PEER = r'''
import sys
import rospy
from hrov_msgs.msg import NavState, StepAck, ThrusterRpm, Wrench6
send_wrench = sys.argv[1] == "1"
rospy.init_node("tether_peer")
cmd = rospy.Publisher("/hrov/thrusters/command", ThrusterRpm, queue_size=10, tcp_nodelay=True)
ack = rospy.Publisher("/sim/step_ack", StepAck, queue_size=10, tcp_nodelay=True)
wrench = rospy.Publisher("/sim/external_wrench", Wrench6, queue_size=10, tcp_nodelay=True)
def on_truth(m):
    if send_wrench:
        w = Wrench6()
        w.header.stamp = m.header.stamp
        w.tau = [0.0] * 6
        wrench.publish(w)
    c = ThrusterRpm()
    c.header.stamp = m.header.stamp
    c.rpm = [0.0] * 8
    cmd.publish(c)
    a = StepAck()
    a.header.stamp = m.header.stamp
    a.participant = "tether"
    ack.publish(a)
rospy.Subscriber("/sim/ground_truth", NavState, on_truth, queue_size=10, tcp_nodelay=True)
rospy.spin()
'''


@pytest.fixture
def master(tmp_path):
    with ros_testing.private_master(tmp_path / 'log') as env:
        subprocess.run(['rosparam', 'set', '/use_sim_time', 'true'], env=env, check=True)
        # a list parameter cannot be given as _name:=value to a roscpp node: set it beforehand
        subprocess.run(['rosparam', 'set', '/sim/lockstep_participants', '[tether]'], env=env,
                       check=True)
        yield env


def run_sim(master, tmp_path, send_wrench):
    world = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), 'worlds',
                         'open_water.yaml')
    log = tmp_path / ('sim_%d.log' % send_wrench)
    peer = subprocess.Popen(['/usr/bin/python3', '-c', PEER, '1' if send_wrench else '0'], env=master,
                            stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT,
                            start_new_session=True)
    with open(log, 'w') as out:
        sim = subprocess.Popen(['stdbuf', '-oL', '-eL', 'rosrun', 'nodelet', 'nodelet', 'standalone', 'hrov_sim/SimNodelet',
                                '__name:=sim', '_world_file:=' + world, '_rtf:=0',
                                '_lockstep_timeout_s:=1.0', '_startup_timeout_s:=20.0',
                                '_lockstep_give_up_misses:=5', '_max_sim_time_s:=2.0'],
                               env=master, stdout=out, stderr=subprocess.STDOUT,
                               universal_newlines=True, start_new_session=True)
    text = lambda: log.read_text()  # noqa: E731
    try:
        ros_testing.wait_for(lambda: 'giving up' in text() or 'reached max_sim_time_s' in text(),
                             90, 'the simulator to give up or reach max_sim_time_s',
                             details=lambda: text()[-2000:])
    finally:
        ros_testing.stop_process(sim)
        ros_testing.stop_process(peer)
    return text()


def test_without_the_wrench_the_tick_is_not_done(master, tmp_path):
    out = run_sim(master, tmp_path, send_wrench=False)
    assert 'giving up' in out, out[-2000:]
    assert "tether's external wrench" in out, out[-2000:]
    assert 'reached max_sim_time_s' not in out, out[-2000:]


def test_with_the_wrench_the_simulation_runs(master, tmp_path):
    out = run_sim(master, tmp_path, send_wrench=True)
    assert 'reached max_sim_time_s = 2.0' in out, out[-2000:]
    assert 'giving up' not in out and 'not answered' not in out, out[-2000:]


if __name__ == '__main__':
    sys.exit(pytest.main([__file__, '-q']))
