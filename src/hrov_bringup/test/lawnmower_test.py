#!/usr/bin/python3
"""rostest: lawnmower path following at 0.3 m/s without current keeps the cross-track RMS
(ground truth against the mission path) below 0.5 m."""
import math
import sys
import unittest

import numpy as np
import rospy
import rostest
from hrov_msgs.msg import Mission, TaskStatus
from nav_msgs.msg import Path

from closed_loop_common import Vehicle, wait_for_subscriber

MISSION = """# lawnmower at 0.3 m/s, 3 legs of 30 m, 10 m apart
SPEED 0.3
DEPTH 6
LAWNMOWER 5 0 0 30 10 3 RIGHT
"""


def dist_to_polyline(p, poly):
    best = float('inf')
    for a, b in zip(poly[:-1], poly[1:]):
        ab = b - a
        u = np.clip(np.dot(p - a, ab) / max(np.dot(ab, ab), 1e-12), 0, 1)
        best = min(best, float(np.linalg.norm(p - (a + u * ab))))
    return best


class LawnmowerTest(unittest.TestCase):
    def test_cross_track_rms(self):
        v = Vehicle()
        paths = []
        rospy.Subscriber('/hrov/control/path', Path, paths.append, queue_size=5)
        pub = rospy.Publisher('/topside/cmd/mission', Mission, queue_size=1)
        wait_for_subscriber(pub)
        v.wait(lambda: v.mode is not None and v.truth is not None, 60, what='vehicle up')
        m = Mission(name='lawnmower_test', text=MISSION)
        m.header.stamp = rospy.Time.now()
        pub.publish(m)
        v.wait(lambda: v.task is not None and v.task.name == 'lawnmower_test' and v.task.state == TaskStatus.STATE_DONE,
               900, what='lawnmower done')
        # The mission's own samples, taken under the lock: the ground truth keeps arriving while
        # the test computes, and samples after the task is done (the vehicle at rest) would
        # otherwise enter the speed median (a test race, seen under load: median 0.001 m/s).
        with v.cv:
            tasks = [t for t in v.tasks if t.name == 'lawnmower_test']
            truth = list(v.truth_log)
        starts = [t.header.stamp.to_sec() for t in tasks]
        t_start = min(starts) + 30.0  # skip the approach to the first leg
        t_done = min(t.header.stamp.to_sec() for t in tasks if t.state == TaskStatus.STATE_DONE)
        window = [s for s in truth if t_start <= s.header.stamp.to_sec() <= t_done]
        # The path the vehicle was given (latched, ENU) in NED.
        self.assertTrue(paths, 'no mission path published')
        poly = np.array([(p.pose.position.y, p.pose.position.x) for p in paths[-1].poses])
        self.assertGreater(len(poly), 20)
        d = [dist_to_polyline(np.array([s.north, s.east]), poly) for s in window]
        self.assertGreater(len(d), 1000)
        rms = math.sqrt(sum(x * x for x in d) / len(d))
        rospy.loginfo('lawnmower cross-track RMS %.3f m (max %.3f m, %d samples)', rms, max(d), len(d))
        self.assertLess(rms, 0.5)
        speeds = [s.u for s in window]
        self.assertAlmostEqual(float(np.median(speeds)), 0.3, delta=0.03)


if __name__ == '__main__':
    rospy.init_node('lawnmower_test')
    rostest.rosrun('hrov_bringup', 'lawnmower_test', LawnmowerTest, sys.argv)
