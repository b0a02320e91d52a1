#!/usr/bin/python3
"""rostest: a waypoint sent from the topside is reached (ground truth within the radius)."""
import sys
import unittest

import rospy
import rostest
from hrov_msgs.msg import TaskStatus, Waypoint

from closed_loop_common import Vehicle, horizontal, wait_for_subscriber


class WaypointTest(unittest.TestCase):
    def test_waypoint_reached(self):
        v = Vehicle()
        pub = rospy.Publisher('/topside/cmd/waypoint', Waypoint, queue_size=1)
        wait_for_subscriber(pub)
        v.wait(lambda: v.mode is not None and v.truth is not None, 60, what='vehicle up')
        w = Waypoint(name='wp_test', north=25.0, east=-15.0, depth=8.0, speed=0.5, radius=1.0)
        w.header.stamp = rospy.Time.now()
        pub.publish(w)
        v.wait(lambda: v.task is not None and v.task.name == 'wp_test' and v.task.state == TaskStatus.STATE_DONE,
               400, what='waypoint task done')
        d = horizontal(v.truth, 25.0, -15.0)
        self.assertLess(d, 1.3, 'truth %.2f m from the waypoint at arrival' % d)
        self.assertLess(abs(v.truth.depth - 8.0), 0.6, 'depth %.2f at arrival' % v.truth.depth)
        # The vehicle travelled: it started 29 m away.
        self.assertGreater(horizontal(v.truth_log[0], 25.0, -15.0), 25.0)


if __name__ == '__main__':
    rospy.init_node('waypoint_test')
    rostest.rosrun('hrov_bringup', 'waypoint_test', WaypointTest, sys.argv)
