#!/usr/bin/python3
"""rostest: in ROV mode a joystick that falls silent stops the vehicle (the references
selection drops the stale source within its timeout and holds; surge decays to ~0)."""
import sys
import unittest

import rospy
import rostest
from hrov_msgs.msg import ModeRequest, References

from closed_loop_common import Vehicle, wait_for_subscriber


class StaleJoystickTest(unittest.TestCase):
    def test_stale_joystick_stops(self):
        v = Vehicle()
        mode_pub = rospy.Publisher('/topside/cmd/mode_request', ModeRequest, queue_size=1)
        joy_pub = rospy.Publisher('/topside/cmd/joystick', References, queue_size=10)
        wait_for_subscriber(mode_pub)
        wait_for_subscriber(joy_pub)
        v.wait(lambda: v.mode is not None and v.truth is not None, 60, what='vehicle up')
        mode_pub.publish(ModeRequest(request_id=1, mode=4))  # ROV-T
        v.wait(lambda: v.mode.name == 'ROV-T', 20, what='ROV-T')
        # Drive forward with the joystick for 15 s of simulated time, at 5 Hz.
        t0 = rospy.get_time()
        next_t = t0
        while rospy.get_time() - t0 < 15.0:
            if rospy.get_time() >= next_t:
                r = References(source=References.SOURCE_JOYSTICK, surge=0.4, surge_valid=True, sway_valid=True,
                               heave_valid=True, yaw_rate_valid=True)
                r.header.stamp = rospy.Time.now()
                joy_pub.publish(r)
                next_t += 0.2
            rospy.sleep(0.02)
        self.assertGreater(v.truth.u, 0.3, 'the joystick did not drive the vehicle')
        self.assertEqual(v.source.source_name, 'joystick')
        t_last = rospy.get_time()
        # Silence: within the 1 s source timeout (+ a tick) the selection falls back to stop.
        v.wait(lambda: v.source is not None and v.source.source_name == 'stop', 3.0, what='stop source')
        self.assertLess(v.source.header.stamp.to_sec() - t_last, 1.5)
        v.wait(lambda: abs(v.truth.u) < 0.05, 15.0, what='surge below 0.05 m/s')


if __name__ == '__main__':
    rospy.init_node('stale_joystick_test')
    rostest.rosrun('hrov_bringup', 'stale_joystick_test', StaleJoystickTest, sys.argv)
