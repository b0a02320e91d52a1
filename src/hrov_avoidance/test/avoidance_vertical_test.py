#!/usr/bin/python3
"""rostest: the avoidance nodelet with the vertical avoidance on (config/avoidance_vertical.yaml).

A wall filling the fan 35 m ahead of the vehicle at 20 m, its altimeter reading 0 m (the
navigation state of avoidance_nodelet_test: under is infeasible by the seabed margin): the status
reports vertical_over and the references carry a depth shallower than the vehicle's by at least
the keel margin, the heading towards the target and the closing surge (the wall is beyond the
20 m standoff); a narrow obstacle (a free section) keeps the thesis's BK-fuzzy method. The
operator's report on hrov/avoidance/vertical (JSON, latched, on each change only) names the
decision, the phase and the three costs (under infeasible: null), and does not repeat itself.
"""
import json
import math
import os
import sys

import rospy
import rostest
from hrov_msgs.msg import OperationalMode, SonarObstacle, SonarObstacles
from std_msgs.msg import String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from avoidance_nodelet_test import AvoidanceNodeletTest  # noqa: E402


class AvoidanceVerticalTest(AvoidanceNodeletTest):
    test_reactions = None
    test_tick_uses_its_own_navigation_state = None

    def setUp(self):
        super().setUp()
        self.vertical = []
        rospy.Subscriber('/hrov/avoidance/vertical', String, lambda m: self._add(self.vertical, json.loads(m.data)))

    def wall(self, dist):
        msg = SonarObstacles()
        msg.header.stamp = rospy.Time.from_sec(self.t)
        msg.status = 'ok'
        o = SonarObstacle(distance_m=dist, bearing_rad=0.0, bearing_min_rad=-math.radians(30),
                          bearing_max_rad=math.radians(30), north=dist, east=0.0, depth=20.0)
        msg.obstacles.append(o)
        msg.closest_distance_m = dist
        self.obst.publish(msg)

    def test_wall_is_passed_over_and_a_free_section_keeps_bk(self):
        self.set_task()
        self.set_mode(OperationalMode.AUV_T, 'AUV-T')
        self.tick(2, need_status=False)
        # A narrow obstacle: BK-fuzzy, no vertical manoeuvre.
        self.obstacles(30.0, 5.0)
        self.tick_until(lambda: self.status[-1].method == 'bk_fuzzy', 'BK-fuzzy with a free section')
        self.assertFalse(any(r.depth_valid for r in self.refs))
        self.obstacles(None, 0.0)
        self.tick(130)  # the encounter ends (no obstacle for > 5 s)
        self.wall(35.0)
        self.tick_until(lambda: self.status[-1].method == 'vertical_over', 'vertical_over')
        self.tick(2)
        with self.lock:
            r = self.refs[-1]
        self.assertTrue(r.depth_valid and r.yaw_valid and r.surge_valid)
        self.assertLess(r.depth, 20.0 - 3.0)
        self.assertAlmostEqual(r.yaw, 0.0, places=6)  # towards the target (100, 0)
        self.assertAlmostEqual(r.surge, 0.3, places=6)  # closing to the 20 m standoff
        self.wait(lambda: any(v['decision'] == 'over' for v in self.vertical), 5.0, 'the vertical report')
        self.tick(10)
        with self.lock:
            reports = list(self.vertical)
        d = [v for v in reports if v['decided']]
        self.assertEqual(len(d), 1, reports)   # one decision, no report per tick
        d = d[0]
        self.assertEqual((d['decision'], d['phase'], d['active']), ('over', 'heave', True))
        self.assertIsNone(d['cost_under'])     # the seabed margin (altitude 0 m)
        self.assertLess(d['cost_over'], d['cost_around'])
        self.assertAlmostEqual(d['range_m'], 35.0, delta=1.0)
        self.assertLess(d['depth_ref_m'], 20.0 - 3.0)
        self.assertIsNone(d['clearance_m'])    # nothing proven while probing
        self.assertIn('over', d['note'])
        self.assertLessEqual(len(reports), 3, reports)


if __name__ == '__main__':
    rospy.init_node('avoidance_vertical_test')
    rostest.rosrun('hrov_avoidance', 'avoidance_vertical', AvoidanceVerticalTest)
