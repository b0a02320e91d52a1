#!/usr/bin/python3
"""rostest (conventions.test): the ROS conventions of a run with every capability on (tether,
acoustic link, perception, avoidance; tethered, so the wired link relays).

- Every display of every shipped .rviz file (hrov_* packages) listens on a topic that is
  published, with the type the display reads; every frame the displays name exists in tf.
- The frame tree is REP-105 as mavros has it: map -> odom -> base_link, map_ned a static child
  of map, base_link_frd a static child of base_link.
- The thruster messages carry their frame (base_link_frd).
- config/wired_link.yaml's throttle applies: /topside/nav/state at 2 Hz of simulation time,
  /hrov/nav/state at 20 Hz.
- The console's tension and obstacle rows get data: /topside/tether/tension and
  /topside/obstacle_distance are published.
Every wait is bounded (simulated and wall time), none is a sleep standing in for a condition.
"""
import os
import sys
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
import yaml
from hrov_bringup.rviz_config import requirements as rviz_requirements, shipped_rviz_files
from hrov_msgs.msg import NavState, ThrusterRpm
from std_msgs.msg import Float64

STARTUP_TIMEOUT_S = 150.0  # wall: the whole stack up and /hrov/nav/state flowing
WALL_TIMEOUT_S = 30.0     # wall, each condition once the stack is up


class Recorder:
    """Messages of a few topics with their header stamps, under one condition variable."""

    def __init__(self):
        self.cv = threading.Condition()
        self.msgs = {}

    def listen(self, topic, mtype):
        self.msgs[topic] = []

        def cb(m):
            with self.cv:
                self.msgs[topic].append(m)
                self.cv.notify_all()
        rospy.Subscriber(topic, mtype, cb, queue_size=1000, tcp_nodelay=True)

    def wait(self, cond, what, wall_timeout=WALL_TIMEOUT_S):
        t0 = time.time()
        with self.cv:
            while not rospy.is_shutdown():
                if cond():
                    return
                if time.time() - t0 > wall_timeout:
                    raise AssertionError('%s not reached within %.0f s of wall time' % (what, wall_timeout))
                self.cv.wait(0.1)
        raise AssertionError('shut down while waiting for %s' % what)


REC = Recorder()


def wait_wall(cond, what, timeout=WALL_TIMEOUT_S, poll=0.1):
    t0 = time.time()
    while not cond():
        if time.time() - t0 > timeout:
            raise AssertionError('%s not reached within %.0f s of wall time' % (what, timeout))
        time.sleep(poll)  # polling the master / tf buffer: the condition is checked each round


class ConventionsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tf_buffer = tf2_ros.Buffer(cache_time=rospy.Duration(60))
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        REC.wait(lambda: len(REC.msgs['/hrov/nav/state']) > 1, 'the stack up (/hrov/nav/state)', STARTUP_TIMEOUT_S)

    def test_rviz_displays_are_published(self):
        files = shipped_rviz_files()
        self.assertTrue(files, 'no .rviz file found in the hrov_* packages')
        needed = []
        for f in files:
            topics, _, _ = rviz_requirements(f)
            needed += [(os.path.basename(f), name, topic, mtype) for name, topic, mtype in topics]
        master_pubs = {}

        def all_published():
            master_pubs.clear()
            master_pubs.update(dict(rospy.get_published_topics()))
            return all(master_pubs.get(t) == ty for _, _, t, ty in needed)
        try:
            wait_wall(all_published, 'every RViz display topic published', poll=0.5)
        except AssertionError:
            missing = ['%s: display %r listens on %s (%s); published: %s' % (f, n, t, ty, master_pubs.get(t, 'no'))
                       for f, n, t, ty in needed if master_pubs.get(t) != ty]
            self.fail('RViz displays without a publisher:\n  ' + '\n  '.join(missing))

    def test_rviz_frames_exist(self):
        for f in shipped_rviz_files():
            _, fixed, frames = rviz_requirements(f)
            for fr in frames:
                wait_wall(lambda: self.tf_buffer.can_transform(fixed, fr, rospy.Time(0)),
                          '%s: tf from %s to frame %s' % (os.path.basename(f), fixed, fr))

    def test_frame_tree_rep105(self):
        expected = {'odom': 'map', 'map_ned': 'map', 'base_link': 'odom', 'base_link_frd': 'base_link'}
        tree = {}

        def complete():
            tree.clear()
            tree.update(yaml.safe_load(self.tf_buffer.all_frames_as_yaml()) or {})
            return all(c in tree for c in expected)
        try:
            wait_wall(complete, 'the frames ' + ', '.join(sorted(expected)))
        except AssertionError as e:
            self.fail('%s; tf has %s' % (e, {c: v.get('parent') for c, v in tree.items()}))
        parents = {c: tree[c]['parent'] for c in expected}
        self.assertEqual(parents, expected, 'frame tree (child: parent) is not REP-105 map -> odom -> base_link')

    def test_thruster_messages_have_a_frame(self):
        REC.wait(lambda: REC.msgs['/hrov/thrusters/command'] and REC.msgs['/sim/thrusters/applied'],
                 'thruster messages')
        for topic in ('/hrov/thrusters/command', '/sim/thrusters/applied'):
            self.assertEqual(REC.msgs[topic][-1].header.frame_id, 'base_link_frd', topic)

    def test_wired_link_throttle(self):
        # 12 s of simulated time on /hrov/nav/state (20 Hz) after the first relayed message.
        def span(topic):
            m = REC.msgs[topic]
            return m[-1].header.stamp.to_sec() - m[0].header.stamp.to_sec() if len(m) > 1 else 0.0
        REC.wait(lambda: span('/topside/nav/state') >= 12.0, '12 s of /topside/nav/state')
        for topic, hz in (('/topside/nav/state', 2.0), ('/hrov/nav/state', 20.0)):
            with REC.cv:
                m = list(REC.msgs[topic])
            rate = (len(m) - 1) / span_of(m)
            self.assertAlmostEqual(rate, hz, delta=0.1 * hz,
                                   msg='%s at %.2f Hz of simulation time (%d messages in %.1f s), expected %.1f Hz'
                                   % (topic, rate, len(m), span_of(m), hz))

    def test_topside_tension_and_obstacle(self):
        for topic in ('/topside/tether/tension', '/topside/obstacle_distance'):
            REC.wait(lambda: REC.msgs[topic], 'a message on ' + topic)
        self.assertGreater(REC.msgs['/topside/tether/tension'][-1].data, 0.0, 'tether tension')
        self.assertGreater(REC.msgs['/topside/obstacle_distance'][-1].data, 0.0, 'obstacle distance')


def span_of(m):
    return m[-1].header.stamp.to_sec() - m[0].header.stamp.to_sec()


if __name__ == '__main__':
    rospy.init_node('conventions_test')
    for t, ty in (('/topside/nav/state', NavState), ('/hrov/nav/state', NavState),
                  ('/hrov/thrusters/command', ThrusterRpm), ('/sim/thrusters/applied', ThrusterRpm),
                  ('/topside/tether/tension', Float64), ('/topside/obstacle_distance', Float64)):
        REC.listen(t, ty)
    rostest.rosrun('hrov_bringup', 'conventions_test', ConventionsTest, sys.argv)
