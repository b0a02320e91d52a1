"""Helpers shared by the closed-loop rostests: wait on simulated conditions, never on sleeps."""
import math
import threading

import rospy
from hrov_msgs.msg import NavState, OperationalMode, SelectionStatus, TaskStatus


class Vehicle:
    """Latest ground truth, mode, task status and selection source, with a condition variable."""

    def __init__(self):
        self.cv = threading.Condition()
        self.truth = None
        self.truth_log = []
        self.mode = None
        self.task = None
        self.tasks = []
        self.source = None
        rospy.Subscriber('/sim/ground_truth', NavState, self._truth, queue_size=1000)
        rospy.Subscriber('/hrov/mode', OperationalMode, self._set('mode'), queue_size=10)
        rospy.Subscriber('/hrov/control/task_status', TaskStatus, self._task, queue_size=100)
        rospy.Subscriber('/hrov/refs/status', SelectionStatus, self._set('source'), queue_size=10)

    def _set(self, name):
        def cb(m):
            with self.cv:
                setattr(self, name, m)
                self.cv.notify_all()
        return cb

    def _truth(self, m):
        with self.cv:
            self.truth = m
            self.truth_log.append(m)
            self.cv.notify_all()

    def _task(self, m):
        with self.cv:
            self.task = m
            self.tasks.append(m)
            self.cv.notify_all()

    def wait(self, cond, sim_timeout, wall_timeout=300.0, what='condition'):
        """Waits until cond() holds; fails after sim_timeout simulated or wall_timeout wall seconds."""
        import time
        wall0 = time.time()
        t0 = None
        with self.cv:
            while not rospy.is_shutdown():
                if cond():
                    return
                now = rospy.get_time()
                if t0 is None and now > 0:
                    t0 = now
                if t0 is not None and now - t0 > sim_timeout:
                    raise AssertionError('%s not reached within %.0f s of simulated time' % (what, sim_timeout))
                if time.time() - wall0 > wall_timeout:
                    raise AssertionError('%s not reached within %.0f s of wall time' % (what, wall_timeout))
                self.cv.wait(0.1)
        raise AssertionError('shut down while waiting for %s' % what)


def wait_for_subscriber(pub, timeout=30.0):
    import time
    t0 = time.time()
    while pub.get_num_connections() == 0:
        if time.time() - t0 > timeout:
            raise AssertionError('nobody subscribes to %s' % pub.resolved_name)
        time.sleep(0.05)


def horizontal(a, n, e):
    return math.hypot(a.north - n, a.east - e)
