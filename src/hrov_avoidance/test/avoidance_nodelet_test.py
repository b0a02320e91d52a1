#!/usr/bin/python3
"""rostest: the avoidance nodelet reacts to synthetic sonar obstacles.

Feeds navigation state, mode, task status and hrov_msgs/SonarObstacles, drives the ticks with
thruster commands, and checks: no references without an obstacle; BK-fuzzy references
(SOURCE_AVOIDANCE, surge 0.3 m/s, yaw rate away from the obstacle) with an obstacle at 30 m;
reactive references and no emergency for an obstacle at 8 m but off the path (outside the
emergency corridor) once the reactive method acts; the obstacle emergency (TYPE_OBSTACLE_EMERGENCY, stops the vehicle, empty options) within
10 m in the path in AUV-T; the proximity alert (TYPE_PROXIMITY, not stopping) in ROV-T; every tick is
acknowledged on /sim/step_ack; the operator flag switches avoidance off.
"""
import math
import threading
import unittest

import rospy
import rostest
from hrov_msgs.msg import (Alert, AvoidanceStatus, NavState, OperationalMode, References, SonarObstacle,
                           SonarObstacles, StepAck, TaskStatus, ThrusterRpm)
from std_msgs.msg import Bool


class AvoidanceNodeletTest(unittest.TestCase):
    def setUp(self):
        self.lock = threading.Lock()
        self.refs, self.status, self.alerts, self.acks = [], [], [], []
        rospy.Subscriber('/hrov/refs/avoidance', References, lambda m: self._add(self.refs, m))
        rospy.Subscriber('/hrov/avoidance/status', AvoidanceStatus, lambda m: self._add(self.status, m))
        rospy.Subscriber('/hrov/fsm/alert_request', Alert, lambda m: self._add(self.alerts, m))
        rospy.Subscriber('/sim/step_ack', StepAck, lambda m: self._add(self.acks, m))
        self.nav = rospy.Publisher('/hrov/nav/state', NavState, queue_size=10)
        self.mode = rospy.Publisher('/hrov/mode', OperationalMode, queue_size=10, latch=True)
        self.task = rospy.Publisher('/hrov/control/task_status', TaskStatus, queue_size=10, latch=True)
        self.obst = rospy.Publisher('/hrov/sonar/obstacles', SonarObstacles, queue_size=10)
        self.cmd = rospy.Publisher('/hrov/thrusters/command', ThrusterRpm, queue_size=10)
        self.enable = rospy.Publisher('/hrov/avoidance/enable', Bool, queue_size=10, latch=True)
        self.t = 1.0
        self.wait(lambda: self.cmd.get_num_connections() > 0 and self.obst.get_num_connections() > 0
                  and self.nav.get_num_connections() > 0, 20.0, 'nodelet subscribed')

    def _add(self, lst, m):
        with self.lock:
            lst.append(m)

    def wait(self, cond, timeout, what):
        end = rospy.get_time() + timeout
        while not rospy.is_shutdown() and rospy.get_time() < end:
            with self.lock:
                if cond():
                    return
            rospy.sleep(0.01)
        self.fail('timed out waiting for: %s' % what)

    def set_mode(self, mode, name):
        m = OperationalMode(mode=mode, name=name)
        self.mode.publish(m)

    def set_task(self):
        ts = TaskStatus(type=TaskStatus.TYPE_WAYPOINT, state=TaskStatus.STATE_RUNNING, name='goal',
                        target_north=100.0, target_east=0.0, target_depth=20.0)
        self.task.publish(ts)

    def obstacles(self, dist, bearing_deg):
        msg = SonarObstacles()
        msg.header.stamp = rospy.Time.from_sec(self.t)
        msg.status = 'ok'
        if dist is not None:
            b = math.radians(bearing_deg)
            o = SonarObstacle(distance_m=dist, bearing_rad=b, bearing_min_rad=b - 0.03, bearing_max_rad=b + 0.03,
                              north=dist * math.cos(b), east=dist * math.sin(b), depth=20.0)
            msg.obstacles.append(o)
            msg.closest_distance_m = dist
        else:
            msg.closest_distance_m = float('inf')
        self.obst.publish(msg)

    def tick_until(self, cond, what, max_ticks=40):
        """Ticks until cond() holds (messages of other connections may need a tick to arrive)."""
        for _ in range(max_ticks):
            self.tick(1)
            with self.lock:
                if cond():
                    return
        self.fail('no %s within %d ticks' % (what, max_ticks))

    def tick(self, n=1, need_status=True):
        """n ticks of 50 ms: navigation state at the origin heading north, then the thruster command;
        waits for the tick's acknowledgement and status."""
        for _ in range(n):
            self.t += 0.05
            stamp = rospy.Time.from_sec(self.t)
            nav = NavState(north=0.0, east=0.0, depth=20.0, yaw=0.0)
            nav.header.stamp = stamp
            self.nav.publish(nav)
            c = ThrusterRpm()
            c.header.stamp = stamp
            c.rpm = [0.0] * 8
            self.cmd.publish(c)
            t = self.t
            self.wait(lambda: any(abs(a.header.stamp.to_sec() - t) < 1e-6 for a in self.acks), 5.0,
                      'ack of tick %.2f' % t)
            if need_status:
                self.wait(lambda: any(abs(m.header.stamp.to_sec() - t) < 1e-6 for m in self.status), 5.0,
                          'status of tick %.2f' % t)

    def last_status(self):
        with self.lock:
            return self.status[-1] if self.status else None

    def test_reactions(self):
        self.enable.publish(Bool(data=True))
        self.set_task()
        # ROV-T: an obstacle within 10 m raises the proximity alert only, no references.
        self.set_mode(OperationalMode.ROV_T, 'ROV-T')
        self.tick(2, need_status=False)
        self.tick_until(lambda: not self.status[-1].autonomous, 'ROV mode')
        self.obstacles(8.0, 0.0)
        self.tick_until(lambda: any(a.type == Alert.TYPE_PROXIMITY for a in self.alerts), 'proximity alert')
        prox = [a for a in self.alerts if a.type == Alert.TYPE_PROXIMITY][0]
        self.assertFalse(prox.stops_vehicle)
        self.assertEqual(list(prox.options), [])
        self.assertEqual(len(self.refs), 0, 'no avoidance references in ROV mode')

        # AUV-T, nothing detected: no references, method none.
        self.set_mode(OperationalMode.AUV_T, 'AUV-T')
        self.obstacles(None, 0.0)
        self.tick_until(lambda: self.status[-1].autonomous and self.status[-1].num_obstacles == 0, 'AUV mode, clear')
        self.tick(2)
        self.assertEqual(self.last_status().method, 'none')
        self.assertEqual(len(self.refs), 0)

        # An obstacle 30 m ahead, 5 deg to starboard: BK-fuzzy turns to port at 0.3 m/s.
        self.obstacles(30.0, 5.0)
        self.tick_until(lambda: self.status[-1].method == 'bk_fuzzy', 'BK-fuzzy method')
        self.wait(lambda: len(self.refs) > 0 and abs(self.refs[-1].header.stamp.to_sec() - self.t) < 1e-6, 5.0,
                  'avoidance references of the tick')
        r = self.refs[-1]
        self.assertEqual(r.source, References.SOURCE_AVOIDANCE)
        self.assertTrue(r.surge_valid and r.yaw_rate_valid)
        self.assertAlmostEqual(r.surge, 0.3, places=6)
        self.assertLess(r.yaw_rate, 0.0, 'turns to port, away from the obstacle')
        self.assertAlmostEqual(abs(r.header.stamp.to_sec() - self.t), 0.0, places=6)
        st = self.last_status()
        self.assertEqual(st.method, 'bk_fuzzy')
        self.assertGreaterEqual(st.section, 1)
        self.assertLess(st.section, 5)
        self.assertAlmostEqual(st.closest_distance_m, 30.0, places=3)

        # Reactive at 15 m, then 8 m away but 25 deg to port (3.4 m off the path, outside the
        # 2.5 m emergency corridor): no emergency, the reactive method turns away (to starboard).
        self.obstacles(15.0, -25.0)
        self.tick_until(lambda: self.status[-1].method == 'reactive', 'reactive method at 15 m')
        self.obstacles(8.0, -25.0)
        self.tick_until(lambda: abs(self.status[-1].closest_distance_m - 8.0) < 0.01, 'obstacle at 8 m')
        self.tick(2)
        self.assertEqual(self.last_status().method, 'reactive')
        self.assertEqual([a for a in self.alerts if a.type == Alert.TYPE_OBSTACLE_EMERGENCY], [])
        self.assertTrue(self.last_status().emergency_armed)
        self.assertGreater(self.refs[-1].yaw_rate, 0.0)

        # Within 10 m in AUV-T and in the path: the emergency (stops the vehicle; the FSM fills the
        # options).
        self.obstacles(8.0, -3.0)
        self.tick_until(lambda: any(a.type == Alert.TYPE_OBSTACLE_EMERGENCY for a in self.alerts), 'emergency')
        self.wait(lambda: abs(self.refs[-1].header.stamp.to_sec() - self.t) < 1e-6, 5.0, 'references of the tick')
        em = [a for a in self.alerts if a.type == Alert.TYPE_OBSTACLE_EMERGENCY]
        self.assertEqual(len(em), 1)
        self.assertTrue(em[0].stops_vehicle)
        self.assertEqual(list(em[0].options), [])
        self.assertAlmostEqual(em[0].value, 8.0, places=3)
        self.assertEqual(self.last_status().method, 'emergency')
        self.assertEqual(self.refs[-1].surge, 0.0)
        # It does not fire again on the following pings (re-arm rule).
        self.obstacles(7.5, -3.0)
        self.tick(4)
        self.assertEqual(len([a for a in self.alerts if a.type == Alert.TYPE_OBSTACLE_EMERGENCY]), 1)

        # The operator flag switches avoidance off: no more references.
        self.enable.publish(Bool(data=False))
        self.tick_until(lambda: not self.status[-1].enabled, 'avoidance disabled')
        self.tick(1)
        n = len(self.refs)
        self.tick(3)
        self.assertEqual(len(self.refs), n)
        self.assertFalse(self.last_status().enabled)

    def test_tick_uses_its_own_navigation_state(self):
        """A thruster command that arrives before the navigation state of its tick (separate
        connections, e.g. a replayed bag) is decided with that state, once it arrives; without
        it, after nav_wait_s with the latest one."""
        self.t = 1000.0   # after test_reactions' ticks (one decision per tick, increasing stamps)
        self.enable.publish(Bool(data=True))
        self.set_mode(OperationalMode.AUV_T, 'AUV-T')
        self.set_task()
        self.tick(2, need_status=False)
        self.tick_until(lambda: self.status[-1].enabled and self.status[-1].autonomous, 'enabled, AUV mode')

        def ahead(north):     # obstacle 30 m north of the origin, stamped now
            msg = SonarObstacles()
            msg.header.stamp = rospy.Time.from_sec(self.t)
            msg.status = 'ok'
            msg.obstacles.append(SonarObstacle(distance_m=30.0 - north, bearing_rad=0.0, bearing_min_rad=-0.03,
                                               bearing_max_rad=0.03, north=30.0, east=0.0, depth=20.0))
            msg.closest_distance_m = 30.0 - north
            self.obst.publish(msg)

        ahead(0.0)
        self.tick_until(lambda: abs(self.status[-1].closest_distance_m - 30.0) < 0.01, 'obstacle at 30 m')
        # Tick t: the command first; the navigation state (10 m further north) 0.2 s later.
        self.t += 0.05
        t = self.t
        stamp = rospy.Time.from_sec(t)
        c = ThrusterRpm(rpm=[0.0] * 8)
        c.header.stamp = stamp
        self.cmd.publish(c)
        rospy.sleep(0.2)   # room for a wrong, early decision (on the previous pose) to show
        nav = NavState(north=10.0, east=0.0, depth=20.0, yaw=0.0)
        nav.header.stamp = stamp
        self.nav.publish(nav)
        self.wait(lambda: any(abs(m.header.stamp.to_sec() - t) < 1e-6 for m in self.status), 5.0, 'status of tick %.2f' % t)
        with self.lock:
            st = [m for m in self.status if abs(m.header.stamp.to_sec() - t) < 1e-6]
        self.assertEqual(len(st), 1)
        self.assertAlmostEqual(st[0].closest_distance_m, 20.0, places=2, msg='decided on the pose of its own tick')
        # A tick whose navigation state never comes: decided after nav_wait_s on the latest pose.
        self.t += 0.05
        t2 = self.t
        c2 = ThrusterRpm(rpm=[0.0] * 8)
        c2.header.stamp = rospy.Time.from_sec(t2)
        self.cmd.publish(c2)
        self.wait(lambda: any(abs(m.header.stamp.to_sec() - t2) < 1e-6 for m in self.status), 5.0,
                  'status of tick %.2f without its navigation state' % t2)
        self.wait(lambda: any(abs(a.header.stamp.to_sec() - t2) < 1e-6 for a in self.acks), 5.0, 'ack of tick %.2f' % t2)
        with self.lock:
            st2 = [m for m in self.status if abs(m.header.stamp.to_sec() - t2) < 1e-6][0]
        self.assertAlmostEqual(st2.closest_distance_m, 20.0, places=2)


if __name__ == '__main__':
    rospy.init_node('avoidance_nodelet_test')
    rostest.rosrun('hrov_avoidance', 'avoidance_nodelet', AvoidanceNodeletTest)
