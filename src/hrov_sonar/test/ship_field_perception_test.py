#!/usr/bin/python3
"""rostest (issue 4): in ship_field the sonar publishes at its configured ping rate (in
simulation time) and the detected obstacles lie within 1.5 m of a ship's true surface (either
side of it: the signed distance to the nearest hull is in [-1.5, 1.5] m); the true-obstacle
markers, the OctoMap cloud and the save_octomap service (.bt file; a bad path is refused with
a message).

The obstacle positions are formed at the region's near edge on the centroid bearing
(hrov_sonar README "Obstacle position"): the centroid itself lies up to ~1.6 m inside a hull
(measured), because the region extends behind the facing surface.

The vehicle runs a waypoint north at 23 m towards the east end of ship_a and the bow of
ship_b. Obstacles up to 40 m (the avoidance decision range) are checked against the world with
the simulator's own geometry (rosrun hrov_sim world_distance). Waits on simulated conditions.
"""
import math
import subprocess
import tempfile
import threading
import time
import unittest

import rospy
import rostest
from hrov_msgs.msg import NavState, SonarObstacles, Waypoint
from hrov_msgs.srv import SaveMap
from sensor_msgs.msg import Image, PointCloud2
from visualization_msgs.msg import MarkerArray

SIM_SECONDS = 80.0
MAX_RANGE_CHECKED_M = 40.0
BOUND_M = 1.5


class ShipFieldPerception(unittest.TestCase):
    def setUp(self):
        self.cv = threading.Condition()
        self.raw, self.obstacles, self.truth_t = [], [], 0.0
        rospy.Subscriber('/hrov/sonar/raw', Image, self._raw, queue_size=100)
        rospy.Subscriber('/hrov/sonar/obstacles', SonarObstacles, self._obs, queue_size=100)
        rospy.Subscriber('/sim/ground_truth', NavState, self._truth, queue_size=100)
        self.markers, self.cloud = None, None
        rospy.Subscriber('/sim/world_markers', MarkerArray, self._set('markers'), queue_size=1)
        rospy.Subscriber('/hrov/sonar/octomap_points', PointCloud2, self._set('cloud'), queue_size=1)

    def _set(self, name):
        def cb(m):
            with self.cv:
                setattr(self, name, m)
                self.cv.notify_all()
        return cb

    def _raw(self, m):
        with self.cv:
            self.raw.append((m.header.stamp.to_sec(), m.width, m.height, m.encoding, m.header.frame_id))
            self.cv.notify_all()

    def _obs(self, m):
        with self.cv:
            self.obstacles.append(m)
            self.cv.notify_all()

    def _truth(self, m):
        with self.cv:
            self.truth_t = m.header.stamp.to_sec()
            self.cv.notify_all()

    def wait_for(self, cond, wall_timeout, what):
        deadline = time.time() + wall_timeout
        with self.cv:
            while not cond():
                left = deadline - time.time()
                if left <= 0 or rospy.is_shutdown():
                    self.fail('timed out waiting for ' + what)
                self.cv.wait(min(left, 0.5))

    def test_rate_and_surfaces(self):
        self.wait_for(lambda: self.truth_t > 0.5, 60, 'the simulation to start')
        pub = rospy.Publisher('/hrov/control/waypoint', Waypoint, queue_size=1, latch=True)
        pub.publish(Waypoint(name='probe', north=36.0, east=6.0, depth=23.0, speed=0.5, radius=1.0))
        self.wait_for(lambda: self.truth_t >= SIM_SECONDS, 180, '%.0f s of simulation' % SIM_SECONDS)
        with self.cv:
            raw = list(self.raw)
            obs = list(self.obstacles)
        # --- ping rate, in simulation time ---
        rate = rospy.get_param('~ping_rate_hz')
        stamps = [r[0] for r in raw if r[0] >= 5.0]
        self.assertGreater(len(stamps), 10)
        span = stamps[-1] - stamps[0]
        measured = (len(stamps) - 1) / span
        self.assertAlmostEqual(measured, rate, delta=0.02 * rate, msg='sonar rate %.3f Hz' % measured)
        gaps = [b - a for a, b in zip(stamps[:-1], stamps[1:])]
        self.assertLess(max(gaps), 1.5 / rate, 'a ping is missing: max gap %.3f s' % max(gaps))
        self.assertEqual(raw[-1][1:], (512, 512, 'mono8', 'sonar_link'))
        # Every ping was processed by the detector (it acknowledges the ping ticks).
        self.assertGreaterEqual(len(obs), len(raw) - 2)
        # --- detections against the true surfaces ---
        pts = [(m.header.stamp.to_sec(), o.north, o.east, o.depth, o.distance_m)
               for m in obs for o in m.obstacles if o.distance_m <= MAX_RANGE_CHECKED_M]
        self.assertGreaterEqual(len(pts), 20, 'too few obstacles detected within %.0f m' % MAX_RANGE_CHECKED_M)
        self.assertTrue(all(math.isfinite(p[1]) for p in pts), 'obstacles not localised')
        with tempfile.NamedTemporaryFile('w', suffix='.csv') as f:
            for p in pts:
                f.write('%.3f,%.4f,%.4f,%.4f\n' % p[:4])
            f.flush()
            out = subprocess.run(['rosrun', 'hrov_sim', 'world_distance', '--world', rospy.get_param('~world'),
                                  '--input', f.name], stdout=subprocess.PIPE, universal_newlines=True, check=True)
        # Signed distance to the nearest hull surface, negative inside a hull.
        dist = [float(line.split(',')[1]) for line in out.stdout.splitlines()]
        self.assertEqual(len(dist), len(pts))
        deepest = min(range(len(dist)), key=lambda i: dist[i])
        worst = max(range(len(dist)), key=lambda i: dist[i])
        absd = sorted(abs(d) for d in dist)
        rospy.loginfo('ship_field perception: %d pings at %.3f Hz, %d obstacles <= %.0f m; distance to the '
                      'nearest hull surface: max |d| %.2f m, median |d| %.2f m (%.2f m outside, %.2f m inside '
                      'at most); %d within %.1f m', len(stamps), measured, len(pts), MAX_RANGE_CHECKED_M,
                      absd[-1], absd[len(absd) // 2], dist[worst], -dist[deepest],
                      sum(1 for d in dist if abs(d) <= BOUND_M), BOUND_M)
        # --- true obstacles for RViz, OctoMap cloud and its .bt file ---
        self.wait_for(lambda: self.markers is not None and self.cloud is not None, 30, 'world markers and cloud')
        names = {m.text for m in self.markers.markers if m.ns == 'obstacles'}
        self.assertEqual(names, {'ship_a', 'ship_b', 'ship_c', 'ship_d', 'ship_e', 'ship_f'})
        self.assertTrue(all(m.header.frame_id == 'map' for m in self.markers.markers))
        self.assertGreater(self.cloud.width, 10, 'the OctoMap has occupied voxels')
        rospy.wait_for_service('/hrov/sonar/save_octomap', 10)
        with tempfile.TemporaryDirectory() as d:
            res = rospy.ServiceProxy('/hrov/sonar/save_octomap', SaveMap)(path=d + '/map.bt')
            self.assertTrue(res.success, res.message)
            self.assertGreater(res.occupied_voxels, 10)
            with open(d + '/map.bt', 'rb') as f:
                self.assertTrue(f.read(64).startswith(b'# Octomap OcTree binary file'))
            self.assertEqual(res.frame_id, 'map')
            bad = rospy.ServiceProxy('/hrov/sonar/save_octomap', SaveMap)(path='/nonexistent/dir/map.bt')
            self.assertFalse(bad.success)
            self.assertTrue(bad.message)
            rel = rospy.ServiceProxy('/hrov/sonar/save_octomap', SaveMap)(path='map.bt')  # would land in ~/.ros
            self.assertFalse(rel.success)
            self.assertIn("'map.bt' is relative", rel.message)
        self.assertLessEqual(dist[worst], BOUND_M, 'obstacle at t=%.2f (%.1f, %.1f), %.1f m away, lies %.2f m '
                             'outside the nearest hull' % (pts[worst][0], pts[worst][1], pts[worst][2],
                                                          pts[worst][4], dist[worst]))
        self.assertGreaterEqual(dist[deepest], -BOUND_M, 'obstacle at t=%.2f (%.1f, %.1f), %.1f m away, lies %.2f m '
                                'inside a hull' % (pts[deepest][0], pts[deepest][1], pts[deepest][2],
                                                   pts[deepest][4], -dist[deepest]))


if __name__ == '__main__':
    rospy.init_node('ship_field_perception_test')
    rostest.rosrun('hrov_sonar', 'ship_field_perception', ShipFieldPerception)
