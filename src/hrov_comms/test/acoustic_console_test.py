#!/usr/bin/python3
"""Console topics over the acoustic link (see acoustic_console.test)."""
import threading
import time
import unittest

import numpy as np
import rospy
import rostest
from hrov_msgs.msg import ImageRequest, LinkImage, LinkStats, OperationalMode
from sensor_msgs.msg import Image
from std_msgs.msg import Bool, Float64


class AcousticConsole(unittest.TestCase):
    def setUp(self):
        self.cv = threading.Condition()
        self.mode = None
        self.sonar, self.camera, self.link_images, self.avoid, self.stats = [], [], [], [], []
        self.obstacle = []
        rospy.Subscriber('/topside/mode', OperationalMode, self._set_mode)
        rospy.Subscriber('/topside/sonar/image', Image, self._add(self.sonar))
        rospy.Subscriber('/topside/camera/image', Image, self._add(self.camera))
        rospy.Subscriber('/topside/link/image', LinkImage, self._add(self.link_images))
        rospy.Subscriber('/hrov/avoidance/enable', Bool, self._add(self.avoid))
        rospy.Subscriber('/hrov/comms/link_stats', LinkStats, self._add(self.stats))
        rospy.Subscriber('/topside/link/stats', LinkStats, self._add(self.stats))
        rospy.Subscriber('/topside/obstacle_distance', Float64, self._add(self.obstacle))
        self.req_pub = rospy.Publisher('/topside/cmd/image_request', ImageRequest, queue_size=1, latch=True)
        self.avoid_pub = rospy.Publisher('/topside/cmd/avoidance_enable', Bool, queue_size=1, latch=True)
        self.sonar_pub = rospy.Publisher('/hrov/sonar/display', Image, queue_size=1, latch=True)
        self.cam_pub = rospy.Publisher('/hrov/camera/image', Image, queue_size=1, latch=True)

    def _set_mode(self, m):
        with self.cv:
            self.mode = m
            self.cv.notify_all()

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
                self.assertGreater(left, 0, 'timed out waiting for ' + what)
                self.cv.wait(min(left, 0.2))

    def test_image_request_and_avoidance(self):
        self.wait(lambda: self.mode is not None, 60, '/topside/mode from the acoustic link')
        # synthetic sensors: a bright arc in the sonar fan, a textured 768 x 492 camera frame
        img = np.zeros((504, 600, 3), np.uint8)
        yy, xx = np.mgrid[0:504, 0:600]
        r = np.hypot(xx - 300, yy - 504)
        img[(r > 200) & (r < 215) & (np.abs(xx - 300) < 90)] = (40, 200, 250)
        self.sonar_pub.publish(Image(height=504, width=600, encoding='bgr8', step=1800, data=img.tobytes()))
        cy, cx = np.mgrid[0:492, 0:768]
        cam = (128 + 60 * np.sin(cx / 17.0) * np.cos(cy / 23.0)).astype(np.uint8)
        cam = np.dstack([cam, cam, cam])
        self.cam_pub.publish(Image(height=492, width=768, encoding='bgr8', step=768 * 3, data=cam.tobytes()))
        # the gateway's default request is sonar: a decoded VQ fan arrives
        self.wait(lambda: any(i.width == 600 and i.height == 504 for i in self.sonar), 60, '/topside/sonar/image')
        s = self.sonar[-1]
        dec = np.frombuffer(bytes(s.data), np.uint8).reshape(504, 600, 3)
        arc = (r > 203) & (r < 212) & (np.abs(xx - 300) < 80)
        self.assertGreater(dec[arc].mean(), 60, 'the bright arc is not in the decoded sonar image')
        self.assertLess(dec[r < 150].mean(), 5, 'dark fan area decoded bright')
        # the console asks for the camera at 1:300 with a ROI, and turns avoidance on
        req = ImageRequest(source=ImageRequest.CAMERA, compression_ratio=300.0, roi_enabled=True,
                           x0=300, y0=150, x1=460, y1=300, roi_shift=4)
        req.header.stamp = rospy.Time.now()
        t_req = rospy.get_time()
        self.req_pub.publish(req)
        self.avoid_pub.publish(Bool(data=True))
        self.wait(lambda: len(self.camera) > 0, 60, '/topside/camera/image after the camera request')
        c = self.camera[-1]
        self.assertEqual((c.width, c.height, c.encoding), (768, 492, 'mono8'))
        # The gateway publishes the link image before the decoded one, but on another
        # connection: it may reach this process second (failed 1 run in 4 on 2026-12-25).
        self.wait(lambda: any(i.kind == LinkImage.CAMERA_DEBT for i in self.link_images), 10,
                  '/topside/link/image (camera) with the decoded camera image')
        li = [i for i in self.link_images if i.kind == LinkImage.CAMERA_DEBT]
        self.assertTrue(li)
        self.assertEqual(li[-1].ratio, 300)
        self.assertTrue(li[-1].roi)
        self.assertLessEqual(len(li[-1].data), 768 * 492 // 300)
        print('camera image after %.2f s sim: %d bytes' % (c.header.stamp.to_sec() - t_req, len(li[-1].data)))
        self.wait(lambda: any(b.data for b in self.avoid), 30, '/hrov/avoidance/enable = true from the frames')
        # the flag is in every operator frame but published only when it changes
        n = len(self.avoid)
        t0 = rospy.get_time()
        self.wait(lambda: rospy.get_time() > t0 + 7.0, 60, 'two more operator frames')
        self.assertEqual(len(self.avoid), n)
        sent = [x for x in self.stats if x.event == LinkStats.SENT]
        self.assertTrue(all(x.frame_bytes <= x.budget_bytes for x in sent))
        self.assertEqual([x for x in self.stats if x.event == LinkStats.REJECTED], [])

    def test_obstacle_distance_reaches_the_console(self):
        """Table A.3 obstacle_distance -> /topside/obstacle_distance (the console's obstacle row):
        the detector's distance while it reports one, +inf once it does not."""
        self.wait(lambda: self.mode is not None, 60, '/topside/mode from the acoustic link')
        pub = rospy.Publisher('/hrov/sonar/closest_distance', Float64, queue_size=10)
        timer = rospy.Timer(rospy.Duration(0.2), lambda _: pub.publish(Float64(data=7.5)))
        try:
            self.wait(lambda: any(abs(o.data - 7.5) < 0.01 for o in self.obstacle), 60,
                      '/topside/obstacle_distance = 7.5 m')
        finally:
            timer.shutdown()
        self.wait(lambda: self.obstacle and self.obstacle[-1].data == float('inf'), 60,
                  '/topside/obstacle_distance = +inf once the detector is silent')


if __name__ == '__main__':
    rospy.init_node('acoustic_console_test')
    rostest.rosrun('hrov_comms', 'acoustic_console', AcousticConsole)
