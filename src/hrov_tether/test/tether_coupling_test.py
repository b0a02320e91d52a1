#!/usr/bin/python3
"""rostest: the cable force reaches the vehicle every tick and is exactly zero once disconnected
(bench service and operational mode AUV-T -> AUV-UNT)."""
import json
import math
import subprocess
import threading
import time
import unittest

import rospy
import rostest
from hrov_msgs.msg import ModeRequest, NavState, OperationalMode, TetherState, Wrench6
from std_msgs.msg import Bool
from std_srvs.srv import SetBool


class TetherCoupling(unittest.TestCase):
    def setUp(self):
        self.lock = threading.RLock()
        self.wrenches, self.states, self.ticks = [], [], []
        self.connected = None
        self.mode = None
        rospy.Subscriber('/sim/external_wrench', Wrench6, self._on(self.wrenches))
        rospy.Subscriber('/hrov/tether/state', TetherState, self._on(self.states))
        rospy.Subscriber('/sim/ground_truth', NavState, self._on(self.ticks))
        rospy.Subscriber('/hrov/tether/connected', Bool, lambda m: setattr(self, 'connected', m.data))
        rospy.Subscriber('/hrov/mode', OperationalMode, lambda m: setattr(self, 'mode', m.name))
        self.req = rospy.Publisher('/hrov/mode_request', ModeRequest, queue_size=1, latch=True)

    def _on(self, store):
        def cb(m):
            with self.lock:
                store.append(m)
        return cb

    def wait(self, cond, timeout, what):
        end = time.time() + timeout
        while time.time() < end and not rospy.is_shutdown():
            with self.lock:
                if cond():
                    return
            time.sleep(0.02)
        self.fail('timed out (%.0f s wall) waiting for %s' % (timeout, what))

    def first_state(self, connected, after_t):
        """Stamp of the first tether state at or after after_t with that connection, or None."""
        with self.lock:
            ts = [st.header.stamp.to_sec() for st in self.states
                  if st.connected == connected and st.header.stamp.to_sec() >= after_t]
        return min(ts) if ts else None

    def count_after(self, store, t):
        return sum(1 for m in store if m.header.stamp.to_sec() > t)

    def test_force_then_disconnect(self):
        self.wait(lambda: len(self.wrenches) >= 40, 60, '40 external wrench messages')
        with self.lock:
            w = list(self.wrenches)
            st = {s.header.stamp.to_sec(): s for s in self.states}
            tick_stamps = set(round(m.header.stamp.to_sec(), 6) for m in self.ticks)
        # One wrench per tick, stamped with the tick, finite and not zero while connected.
        for m in w[1:30]:
            self.assertIn(round(m.header.stamp.to_sec(), 6), tick_stamps)
            self.assertTrue(all(math.isfinite(x) for x in m.tau))
            f = math.sqrt(sum(x * x for x in m.tau[:3]))
            self.assertGreater(f, 0.1, 'cable force on the vehicle at t = %.2f' % m.header.stamp.to_sec())
            s = st.get(m.header.stamp.to_sec())
            if s is not None:
                self.assertTrue(s.connected)
                self.assertAlmostEqual(s.tension, f, places=9)
            # Moment (5.24) = r_c x F with r_c = [-0.228, 0, 0]: K = 0, M = 0.228 Fz, N = -0.228 Fy.
            self.assertAlmostEqual(m.tau[3], 0.0, places=12)
            self.assertAlmostEqual(m.tau[4], 0.228 * m.tau[2], places=9)
            self.assertAlmostEqual(m.tau[5], -0.228 * m.tau[1], places=9)
        # Tick 0 carries the static equilibrium of the initial geometry (no start spike): the same
        # force as the offline solver for the ship at (0, 0, 0) and the vehicle at (40, 0, 10).
        out = subprocess.check_output(['rosrun', 'hrov_tether', 'tether_static', '--anchor', '0,0,0',
                                       '--vehicle', '40,0,10', '--yaw', '0', '--json'], universal_newlines=True)
        ref = json.loads(out)['vehicle_force_body_N']
        self.assertEqual(w[0].header.stamp.to_sec(), 0.0)
        for i in range(3):
            self.assertAlmostEqual(w[0].tau[i], ref[i], delta=1e-4)

        # Bench service: disconnect -> exactly zero; reconnect -> force again.
        rospy.wait_for_service('/hrov/tether/set_connected', 10)
        sc = rospy.ServiceProxy('/hrov/tether/set_connected', SetBool)
        self.assertTrue(sc(False).success)
        self.wait(lambda: self.connected is False, 30, 'connected == false after the service call')
        # The first tick whose state says disconnected (state and wrench of a tick are published
        # together, but on different connections: the latched flag can overtake the wrench).
        self.wait(lambda: self.first_state(False, 0.0) is not None, 30, 'a disconnected tether state')
        t_off = self.first_state(False, 0.0)
        self.wait(lambda: self.count_after(self.wrenches, t_off) >= 20, 30, '20 ticks after the disconnect')
        with self.lock:
            after = [m for m in self.wrenches if m.header.stamp.to_sec() >= t_off]
        for m in after:
            self.assertEqual(list(m.tau), [0.0] * 6)
        self.assertTrue(sc(True).success)
        self.wait(lambda: self.connected is True, 30, 'connected == true after the service call')
        self.wait(lambda: self.first_state(True, t_off) is not None, 30, 'a connected tether state')
        t_on = self.first_state(True, t_off)
        self.wait(lambda: self.count_after(self.wrenches, t_on) >= 5, 30, 'ticks after the reconnection')
        with self.lock:
            last = self.wrenches[-1]
        self.assertGreater(math.sqrt(sum(x * x for x in last.tau[:3])), 0.1)

        # Operational mode AUV-T -> AUV-UNT: the cable is released, the force is exactly zero.
        self.wait(lambda: self.mode == 'AUV-T', 10, 'mode AUV-T')
        self.req.publish(ModeRequest(request_id=7, mode=OperationalMode.AUV_UNT))
        self.wait(lambda: self.mode == 'AUV-UNT', 30, 'mode AUV-UNT')
        self.wait(lambda: self.connected is False, 30, 'connected == false after AUV-UNT')
        self.wait(lambda: self.first_state(False, t_on) is not None, 30, 'a released tether state')
        t_rel = self.first_state(False, t_on)
        self.wait(lambda: self.count_after(self.wrenches, t_rel) >= 40, 30, '40 ticks after the release')
        with self.lock:
            after = [m for m in self.wrenches if m.header.stamp.to_sec() >= t_rel]
            states = [s for s in self.states if s.header.stamp.to_sec() >= t_rel]
        for m in after:
            self.assertEqual(list(m.tau), [0.0] * 6)
        for s in states:
            self.assertFalse(s.connected)
            self.assertEqual(s.tension, 0.0)


if __name__ == '__main__':
    rospy.init_node('tether_coupling_test')
    rostest.rosrun('hrov_tether', 'tether_coupling', TetherCoupling)
