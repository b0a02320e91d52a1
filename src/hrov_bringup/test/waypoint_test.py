#!/usr/bin/python3
"""rostest: a waypoint sent from the topside is reached (ground truth within the radius);
before it, a waypoint and a mission with absurd numbers are rejected whole, the operator sees
the rejection naming the field, its value and its bound, and no task starts."""
import sys
import unittest

import rospy
import rostest
from hrov_msgs.msg import Mission, TaskStatus, Waypoint
from std_msgs.msg import String

from closed_loop_common import Vehicle, horizontal, wait_for_subscriber


class WaypointTest(unittest.TestCase):
    def test_waypoint_reached(self):
        v = Vehicle()
        pub = rospy.Publisher('/topside/cmd/waypoint', Waypoint, queue_size=1)
        mpub = rospy.Publisher('/topside/cmd/mission', Mission, queue_size=1)
        errors = []

        def on_error(m):
            with v.cv:
                errors.append(m.data)
                v.cv.notify_all()
        rospy.Subscriber('/topside/control/errors', String, on_error, queue_size=10)
        wait_for_subscriber(pub)
        wait_for_subscriber(mpub)
        v.wait(lambda: v.mode is not None and v.truth is not None, 60, what='vehicle up')
        # Absurd numbers (issue 14): rejected whole, visible topside, no task started.
        bad = Waypoint(name='wp_absurd', north=1.0e308, east=1.0e308, depth=8.0, speed=0.5, radius=1.0)
        bad.header.stamp = rospy.Time.now()
        pub.publish(bad)
        v.wait(lambda: any('north = 1e+308 is outside [-5000, 5000] m' in e for e in errors), 30,
               what='waypoint rejection on /topside/control/errors')
        mpub.publish(Mission(name='ms_absurd', text='LAWNMOWER 0 0 0 1e308 1e308 3 LEFT\n'))
        v.wait(lambda: any("mission 'ms_absurd'" in e and 'leg_m = 1e+308' in e for e in errors), 30,
               what='mission rejection on /topside/control/errors')
        self.assertFalse([t for t in v.tasks if t.name in ('wp_absurd', 'ms_absurd')], 'a rejected task started')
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
