#!/usr/bin/python3
"""The mode machine killed with SIGKILL (see mode_watch.test): the references selection,
a process of its own, stops the vehicle and raises the alert and a logbook entry. Also:
joystick references stamped in the future are counted as rejections on /hrov/refs/status."""
import os
import signal
import threading
import time
import unittest
import xmlrpc.client

import rosgraph
import rospy
import rostest
from hrov_msgs.msg import Alert, LogEntry, ModeConfirmation, ModeRequest, OperationalMode, References, SelectionStatus

TIMEOUT_S = 2.0  # mode_heartbeat_timeout_s in mode_watch.test


class ModeWatch(unittest.TestCase):
    def setUp(self):
        self.cv = threading.Condition()
        self.mode, self.selected, self.alerts, self.log = None, [], [], []
        rospy.Subscriber('/hrov/mode', OperationalMode, self._set('mode'))
        rospy.Subscriber('/hrov/refs/selected', References, self._add(self.selected))
        rospy.Subscriber('/hrov/alerts', Alert, self._add(self.alerts))
        rospy.Subscriber('/hrov/logbook', LogEntry, self._add(self.log))
        self.confirmations = []
        rospy.Subscriber('/hrov/mode_confirmation', ModeConfirmation, self._add(self.confirmations))
        self.request = rospy.Publisher('/hrov/mode_request', ModeRequest, queue_size=1)
        self.status = []
        rospy.Subscriber('/hrov/refs/status', SelectionStatus, self._add(self.status))
        self.joystick = rospy.Publisher('/hrov/refs/joystick', References, queue_size=10)
        self.mission = rospy.Publisher('/hrov/refs/mission', References, queue_size=10)
        self.stop_ticks = threading.Event()
        self.ticker = threading.Thread(target=self._tick, daemon=True)
        self.ticker.start()

    def tearDown(self):
        self.stop_ticks.set()
        self.ticker.join(2.0)

    def _tick(self):
        # What hrov_control does once per control tick (20 Hz): a mission reference set.
        while not self.stop_ticks.is_set() and not rospy.is_shutdown():
            r = References()
            r.header.stamp = rospy.Time.now()
            r.source = References.SOURCE_MISSION
            r.surge, r.surge_valid = 0.4, True
            r.depth, r.depth_valid = 5.0, True
            self.mission.publish(r)
            time.sleep(0.05)

    def _set(self, name):
        def cb(m):
            with self.cv:
                setattr(self, name, m)
                self.cv.notify_all()
        return cb

    def _add(self, lst):
        def cb(m):
            with self.cv:
                lst.append(m)
                self.cv.notify_all()
        return cb

    def wait(self, cond, timeout, what):
        end = time.time() + timeout
        with self.cv:
            while not cond():
                left = end - time.time()
                self.assertGreater(left, 0, 'timed out after %.0f s waiting for %s' % (timeout, what))
                self.cv.wait(min(left, 0.2))

    def last_source(self):
        return self.selected[-1].source if self.selected else None

    def test_future_joystick_stamp_is_a_counted_rejection(self):
        # (runs first: unittest sorts by name, and the other test kills the mode machine)
        self.wait(lambda: self.last_source() == References.SOURCE_MISSION, 30, 'the mission references selected')
        r = References()
        r.surge, r.surge_valid = 0.2, True
        end = time.time() + 10
        rejected = lambda: [s for s in self.status if s.rejected >= 1 and 'in the future' in s.last_rejection]  # noqa: E731
        while not rejected() and time.time() < end:  # published until the subscription is connected
            r.header.stamp = rospy.Time.now() + rospy.Duration(100.0)
            self.joystick.publish(r)
            with self.cv:
                self.cv.wait(0.3)
        self.wait(rejected, 1, 'a rejection of the future-stamped joystick set on /hrov/refs/status')
        self.assertIn('joystick', rejected()[0].last_rejection)

    def test_killed_mode_machine_stops_the_vehicle(self):
        self.wait(lambda: self.mode is not None, 30, '/hrov/mode from hrov_fsm')
        self.wait(lambda: self.last_source() == References.SOURCE_MISSION, 30, 'the mission references selected')
        # Alive and beating: well past the timeout, still the mission and no alert.
        n0 = len(self.selected)
        self.wait(lambda: len(self.selected) >= n0 + int(2.5 * TIMEOUT_S / 0.05), 30, 'ticks for 2.5 timeouts')
        with self.cv:
            self.assertEqual(self.last_source(), References.SOURCE_MISSION)
            self.assertFalse([a for a in self.alerts if 'mode machine' in a.text])

        master = rosgraph.Master('/mode_watch_test')
        code, _, pid = xmlrpc.client.ServerProxy(master.lookupNode('/fsm')).getPid('/mode_watch_test')
        self.assertEqual(code, 1)
        self.assertNotEqual(pid, os.getpid())
        os.kill(pid, signal.SIGKILL)
        t_kill = time.time()

        self.wait(lambda: self.last_source() == References.SOURCE_STOP, 10 * TIMEOUT_S, 'STOP references')
        t_stop = time.time() - t_kill
        self.assertLess(t_stop, TIMEOUT_S + 2.0)
        with self.cv:
            s = self.selected[-1]
            self.assertTrue(s.surge_valid and s.surge == 0.0)
            self.assertTrue(s.sway_valid and s.sway == 0.0)
        self.wait(lambda: [a for a in self.alerts if 'mode machine lost' in a.text], 5, 'the alert')
        self.wait(lambda: [e for e in self.log if 'mode machine lost' in e.text], 5, 'the logbook entry')
        with self.cv:
            a = [a for a in self.alerts if 'mode machine lost' in a.text][0]
            self.assertTrue(a.stops_vehicle)
            self.assertGreater(a.value, TIMEOUT_S)
            e = [e for e in self.log if 'mode machine lost' in e.text][0]
            self.assertEqual(e.category, LogEntry.ALARM)
        # The hold lasts while the mission references keep coming.
        n1 = len(self.selected)
        self.wait(lambda: len(self.selected) >= n1 + 20, 10, 'ticks after the stop')
        with self.cv:
            self.assertTrue(all(m.source == References.SOURCE_STOP for m in self.selected[n1:]))
        # A mode request is refused with the reason, not left unanswered.
        refusals = lambda: [c for c in self.confirmations if c.request_id == 77 and not c.accepted]  # noqa: E731
        end = time.time() + 10
        while not refusals() and time.time() < end:  # published until the subscription is connected
            self.request.publish(ModeRequest(request_id=77, mode=OperationalMode.ROV_T))
            with self.cv:
                self.cv.wait(0.3)
        self.wait(refusals, 1, 'the refusal of mode request 77')
        self.assertIn('mode machine lost', refusals()[0].reason)
        print('mode_watch: STOP %.2f s after SIGKILL (timeout %.1f s)' % (t_stop, TIMEOUT_S))


if __name__ == '__main__':
    rospy.init_node('mode_watch_test')
    rostest.rosrun('hrov_fsm', 'mode_watch', ModeWatch)
