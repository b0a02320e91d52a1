#!/usr/bin/python3
"""rostest (recorder.test): the recorder writes a message at its header stamp, a /tf message at
its first transform's stamp (it has no top-level header), the stop event
too (the manager's clock may lag the operator's: the event of under_ice was stored 0.25 s
before its stamp, and the bag failed validation), compresses with lz4, and closes the bag
(renamed from .active) on the stop topic. The stop event is published only once the recorder's
~status service counts the /a message as received: the two topics come over two connections,
and the recorder may read them in either order (a CI run failed this test once; its output
did not say which assertion, and this order race is the one found by reading the test)."""
import os
import sys
import time
import unittest

import rosbag
import rospy
import rostest
from geometry_msgs.msg import PointStamped, TransformStamped
from hrov_msgs.msg import ScenarioEvent
from hrov_msgs.srv import RecorderStatus
from rosgraph_msgs.msg import Clock
from tf2_msgs.msg import TFMessage


def wait_wall(cond, what, timeout=30.0):
    t0 = time.time()
    while not cond():
        if time.time() - t0 > timeout:
            raise AssertionError('%s not within %.0f s' % (what, timeout))
        time.sleep(0.05)  # polling a connection count / a file: the condition is checked each round


class RecorderTest(unittest.TestCase):
    def test_stamps_compression_and_close(self):
        bag = rospy.get_param('~bag')
        clock = rospy.Publisher('/clock', Clock, queue_size=1, latch=True)
        a = rospy.Publisher('/a', PointStamped, queue_size=10)
        tf = rospy.Publisher('/tf', TFMessage, queue_size=10)
        stop = rospy.Publisher('/topside/scenario', ScenarioEvent, queue_size=10)
        clock.publish(Clock(clock=rospy.Time(10, 0)))
        wait_wall(lambda: all(p.get_num_connections() > 0 for p in (a, tf, stop)), 'the recorder subscribed')
        wait_wall(lambda: rospy.Time.now() == rospy.Time(10, 0), 'simulated time 10 s here')
        p = PointStamped()
        p.header.stamp, p.header.frame_id = rospy.Time(9, 500000000), 'map'
        a.publish(p)
        tr = TransformStamped()
        tr.header.stamp, tr.header.frame_id, tr.child_frame_id = rospy.Time(9, 750000000), 'odom', 'base_link'
        tr.transform.rotation.w = 1.0
        tf.publish(TFMessage(transforms=[tr]))
        rospy.wait_for_service('/recorder/status', timeout=30.0)
        status = rospy.ServiceProxy('/recorder/status', RecorderStatus)

        def received(topic):
            r = status()
            self.assertTrue(r.open, 'the bag closed before the stop event')
            return r.received[list(r.topics).index(topic)]
        wait_wall(lambda: received('/a') == 1 and received('/tf') == 1, 'the /a and /tf messages at the recorder')
        self.assertEqual(received('/topside/scenario'), 0)
        e = ScenarioEvent(event='done')
        e.header.stamp = rospy.Time(10, 250000000)   # the operator is a few ticks ahead
        stop.publish(e)
        wait_wall(lambda: os.path.exists(bag) and not os.path.exists(bag + '.active'), 'the bag closed')
        try:
            with rosbag.Bag(bag) as b:
                self.assertEqual(b.get_compression_info().compression, 'lz4')
                got = [(topic, t.to_sec()) for topic, _, t in b.read_messages()]
        finally:
            os.remove(bag)
        self.assertIn(('/a', 9.5), got)
        self.assertIn(('/tf', 9.75), got)
        events = [t for topic, t in got if topic == '/topside/scenario']
        self.assertEqual(len(events), 1, 'the stop event stored %d times: %s' % (len(events), events))
        self.assertAlmostEqual(events[0], 10.25, delta=1e-9, msg='stop event stored at %s, stamped 10.25' % events)


if __name__ == '__main__':
    rospy.init_node('recorder_test')
    rostest.rosrun('hrov_bringup', 'recorder_test', RecorderTest, sys.argv)
