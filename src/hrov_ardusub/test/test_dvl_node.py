#!/usr/bin/env python3
"""dvl_node against a loopback DVL-A50 (a TCP server in this test sending the protocol-format
lines of data/dvl_a50_lines.jsonl): valid reports pass, invalid ones are marked invalid with
NaN velocities (not zero) and an infinite altimeter range, malformed lines are dropped."""
import math
import os
import socket
import sys
import threading
import unittest

import rospy
import rostest
from hrov_msgs.msg import Dvl, DvlReport
from sensor_msgs.msg import Range

LINES = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'data', 'dvl_a50_lines.jsonl')


class FakeDvl(threading.Thread):
    def __init__(self, port):
        super().__init__(daemon=True)
        self.srv = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.srv.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.srv.bind(('127.0.0.1', port))
        self.srv.listen(1)
        self.srv.settimeout(20.0)
        with open(LINES, 'rb') as f:
            self.data = f.read()

    def run(self):
        conn, _ = self.srv.accept()
        with conn:
            conn.sendall(self.data)
            conn.recv(1)  # hold the connection until the client goes (or the test ends)


class DvlNode(unittest.TestCase):
    def test_reports(self):
        dvl, rng, rep = [], [], []
        subs = [rospy.Subscriber('/hrov/sensors/dvl', Dvl, dvl.append),
                rospy.Subscriber('/hrov/sensors/altimeter', Range, rng.append),
                rospy.Subscriber('/hrov/sensors/dvl_report', DvlReport, rep.append)]
        # The node's publishers connected to us before the DVL starts talking.
        end = rospy.get_time() + 10.0
        while rospy.get_time() < end and not all(s.get_num_connections() > 0 for s in subs):
            rospy.sleep(0.05)
        self.assertTrue(all(s.get_num_connections() > 0 for s in subs), 'dvl_node did not connect')
        FakeDvl(rospy.get_param('~port')).start()
        end = rospy.get_time() + 15.0
        while rospy.get_time() < end and (len(dvl) < 4 or len(rng) < 4 or len(rep) < 4):
            rospy.sleep(0.05)
        self.assertEqual(len(dvl), 4, [(d.valid, d.u) for d in dvl])
        self.assertTrue(dvl[0].valid)
        self.assertAlmostEqual(dvl[0].u, 0.2512)
        self.assertAlmostEqual(dvl[0].altitude, 2.41)
        self.assertEqual(dvl[0].header.frame_id, 'base_link_frd')
        self.assertFalse(dvl[1].valid)
        self.assertTrue(math.isnan(dvl[1].u) and math.isnan(dvl[1].v) and math.isnan(dvl[1].w))
        self.assertTrue(math.isinf(rng[1].range))
        self.assertFalse(dvl[2].valid)   # status 1
        self.assertTrue(dvl[3].valid)
        self.assertAlmostEqual(dvl[3].u, 0.31)
        self.assertAlmostEqual(rep[0].fom, 0.0023)
        self.assertAlmostEqual(rep[0].covariance[1], -1.2e-07)


if __name__ == '__main__':
    rospy.init_node('test_dvl_node')
    rostest.rosrun('hrov_ardusub', 'dvl_node', DvlNode, sys.argv)
