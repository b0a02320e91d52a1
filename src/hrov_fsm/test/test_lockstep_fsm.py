"""The mode machine is a lockstep participant (hrov_fsm/FsmNodelet, ~lockstep_participant,
~lockstep_after; set by hrov_bringup's sim.launch): it acknowledges tick t only once the
participants named in ~lockstep_after have acknowledged t and the vehicle's thruster command of
t is in, i.e. once every request of tick t has reached it, and a mode it publishes for tick t is
stamped t. Before, the mode machine was outside the lockstep and the stop of a tether emergency
was applied at t in one run and t + 0.05 s in another (`tether_emergency`, "task 'survey'
paused" at 130.25 or 130.30 s).

A peer process plays the simulator's clock, the tether and the control: it publishes tick t, a
stopping alert request stamped t, and then, one at a time with a pause of 1 s of wall time
between them, the tether's acknowledgement and the thruster command of t. The mode machine must
acknowledge t only after both, and its mode must be the stop, stamped t. A mode machine naming
itself in ~lockstep_after (it would wait for itself) must refuse to start. Runs the nodelet
standalone against its own roscore on a free port."""
import json
import subprocess
import sys

import pytest

from hrov_bringup import ros_testing

PEER = r'''
import json
import time
import rospy
from rosgraph_msgs.msg import Clock
from hrov_msgs.msg import Alert, OperationalMode, StepAck, ThrusterRpm
rospy.init_node("lockstep_peer")
clock = rospy.Publisher("/clock", Clock, queue_size=10, tcp_nodelay=True)
ack = rospy.Publisher("/sim/step_ack", StepAck, queue_size=10, tcp_nodelay=True)
cmd = rospy.Publisher("/hrov/thrusters/command", ThrusterRpm, queue_size=10, tcp_nodelay=True)
alert = rospy.Publisher("/hrov/fsm/alert_request", Alert, queue_size=10, tcp_nodelay=True)
fsm_acks, modes = [], []
start = time.time()
def on_ack(a):
    if a.participant == "fsm":
        fsm_acks.append((round(a.header.stamp.to_sec(), 3), time.time() - start))
def on_mode(m):
    modes.append((round(m.header.stamp.to_sec(), 3), m.stopped, m.pending_alert))
rospy.Subscriber("/sim/step_ack", StepAck, on_ack, queue_size=100, tcp_nodelay=True)
rospy.Subscriber("/hrov/mode", OperationalMode, on_mode, queue_size=100, tcp_nodelay=True)
def wait(cond, s):
    end = time.time() + s
    while time.time() < end and not cond():
        time.sleep(0.01)
    return cond()
def publish_clock(t):
    c = Clock()
    c.clock = rospy.Time.from_sec(t)
    clock.publish(c)
def stamp_of(t):
    return rospy.Time.from_sec(t)
# connected both ways (the mode machine subscribes to the first three, publishes the acks)
ok = wait(lambda: min(p.get_num_connections() for p in (clock, ack, cmd, alert)) > 0, 30)
ok = ok and wait(lambda: modes, 30)  # the initial mode (latched)
if not ok:
    print("RESULT " + json.dumps({"error": "no connection to the mode machine"}))
    raise SystemExit(0)
time.sleep(0.5)
out = {}
def acked(t):
    return any(abs(s - t) < 1e-6 for s, _ in fsm_acks)
# tick 1.0: the tether's alert, then its acknowledgement, then the thruster command
publish_clock(1.0)
a = Alert()
a.header.stamp = stamp_of(1.0)
a.type = Alert.TYPE_TETHER_FORCE
a.text = "test: tether force"
a.options = ["disconnect", "dismiss"]
a.stops_vehicle = True
a.value = 51.0
alert.publish(a)
out["acked_before_tether"] = wait(lambda: acked(1.0), 1.0)
s = StepAck()
s.header.stamp = stamp_of(1.0)
s.participant = "tether"
ack.publish(s)
out["acked_before_command"] = wait(lambda: acked(1.0), 1.0)
c = ThrusterRpm()
c.header.stamp = stamp_of(1.0)
c.rpm = [0.0] * 8
cmd.publish(c)
out["acked_after_both"] = wait(lambda: acked(1.0), 5.0)
wait(lambda: any(m[1] for m in modes), 2.0)
out["stop_modes"] = [m for m in modes if m[1]]
# tick 1.05: the command first, then the acknowledgement (either order)
publish_clock(1.05)
c.header.stamp = stamp_of(1.05)
cmd.publish(c)
out["acked_105_before_tether"] = wait(lambda: acked(1.05), 1.0)
s.header.stamp = stamp_of(1.05)
ack.publish(s)
out["acked_105_after_both"] = wait(lambda: acked(1.05), 5.0)
out["fsm_acks"] = sorted(set(s for s, _ in fsm_acks))
print("RESULT " + json.dumps(out))
'''


@pytest.fixture
def master(tmp_path):
    with ros_testing.private_master(tmp_path / 'log') as env:
        subprocess.run(['rosparam', 'set', '/use_sim_time', 'true'], env=env, check=True)
        yield env


def start_fsm(env, log, after):
    # a list parameter cannot be given as _name:=value to a roscpp node: set it beforehand
    subprocess.run(['rosparam', 'set', '/fsm/lockstep_after', json.dumps(after)], env=env,
                   check=True)
    return subprocess.Popen(['stdbuf', '-oL', '-eL', 'rosrun', 'nodelet', 'nodelet', 'standalone',
                             'hrov_fsm/FsmNodelet', '__name:=fsm', '_lockstep_participant:=fsm',
                             '_initial_mode:=AUV-T'],
                            env=env, stdout=log, stderr=subprocess.STDOUT,
                            universal_newlines=True, start_new_session=True)


def test_the_ack_of_a_tick_follows_the_others_and_the_stop(master, tmp_path):
    log_path = tmp_path / 'fsm.log'
    with open(log_path, 'w') as log:
        fsm = start_fsm(master, log, ['tether'])
        try:
            peer = subprocess.run(['/usr/bin/python3', '-c', PEER], env=master, timeout=120,
                                  stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                  universal_newlines=True)
        finally:
            ros_testing.stop_process(fsm)
    lines = [l for l in peer.stdout.splitlines() if l.startswith('RESULT ')]
    assert lines, peer.stdout[-3000:] + log_path.read_text()[-2000:]
    r = json.loads(lines[-1][len('RESULT '):])
    assert 'error' not in r, r
    details = (r, log_path.read_text()[-2000:])
    assert not r['acked_before_tether'], details   # the tether had not acknowledged 1.0
    assert not r['acked_before_command'], details  # nor the control commanded it
    assert r['acked_after_both'], details
    # the stop answering the alert of tick 1.0 is stamped 1.0 (applied from 1.05 on)
    assert [m[0] for m in r['stop_modes']] == [1.0], details
    assert r['stop_modes'][0][2] != 0, details  # the alert is pending
    assert not r['acked_105_before_tether'], details
    assert r['acked_105_after_both'], details
    assert r['fsm_acks'] == [1.0, 1.05], details  # once each, nothing else


def test_a_mode_machine_waiting_for_itself_does_not_start(master, tmp_path):
    log_path = tmp_path / 'fsm_self.log'
    with open(log_path, 'w') as log:
        fsm = start_fsm(master, log, ['tether', 'fsm'])
        try:
            ros_testing.wait_for(lambda: 'would wait for itself' in log_path.read_text(), 30,
                                 'the mode machine to refuse ~lockstep_after',
                                 details=lambda: log_path.read_text()[-2000:])
        finally:
            ros_testing.stop_process(fsm)


if __name__ == '__main__':
    sys.exit(pytest.main([__file__, '-q']))
