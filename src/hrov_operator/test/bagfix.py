"""Small synthetic run bags for the tests (written with rosbag, no master needed)."""
import math

import rosbag
import rospy
from geometry_msgs.msg import PointStamped
from hrov_msgs.msg import Alert, LogEntry, NavState, OperationalMode, TaskStatus


def nav(t, north, east, depth, yaw, u=0.3):
    s = NavState()
    s.header.stamp = rospy.Time.from_sec(t)
    s.header.frame_id = 'map_ned'
    s.north, s.east, s.depth, s.yaw, s.u, s.altitude = north, east, depth, yaw, u, 5.0
    return s


def write_run_bag(path, pose=(20.0, 10.0, 5.0, 0.0), alert=True):
    """0..10 s: the vehicle moves north from (0, 0) to `pose` (north, east, depth, yaw) in AUV-T;
    at 6 s an obstacle emergency alert holds it; a waypoint task runs towards (30, 10)."""
    n1, e1, d1, yaw = pose
    with rosbag.Bag(path, 'w') as b:
        def w(topic, msg, t):
            b.write(topic, msg, rospy.Time.from_sec(max(t, 1e-9)))
        m = OperationalMode()
        m.mode, m.name = 3, 'AUV-T'
        w('/hrov/mode', m, 0.0)
        sh = PointStamped()
        sh.header.frame_id = 'map_ned'
        w('/sim/ship', sh, 0.0)
        for i in range(101):
            t = 0.1 * i
            f = i / 100.0
            s = nav(t, n1 * f, e1 * f, d1 * f, yaw)
            w('/hrov/nav/state', s, t)
            w('/sim/ground_truth', s, t)
            if i % 10 == 0:
                ts = TaskStatus()
                ts.header.stamp = rospy.Time.from_sec(t)
                ts.type, ts.state, ts.name = 1, 1, 'wp'
                ts.target_north, ts.target_east, ts.target_depth = 30.0, 10.0, 5.0
                ts.distance_to_target = math.hypot(30.0 - n1 * f, 10.0 - e1 * f)
                w('/hrov/control/task_status', ts, t)
        le = LogEntry()
        le.header.stamp = rospy.Time.from_sec(0.5)
        le.category, le.text = 3, "task 'wp' started"
        w('/hrov/logbook', le, 0.5)
        if alert:
            a = Alert()
            a.header.stamp = rospy.Time.from_sec(6.0)
            a.id, a.type, a.text = 1, Alert.TYPE_OBSTACLE_EMERGENCY, 'obstacle at 8.0 m'
            a.options, a.stops_vehicle, a.value = ['switch_to_rov', 'continue'], True, 8.0
            w('/hrov/alerts', a, 6.0)
            m2 = OperationalMode()
            m2.header.stamp = rospy.Time.from_sec(6.0)
            m2.mode, m2.name, m2.stopped, m2.pending_alert = 3, 'AUV-T', True, 1
            w('/hrov/mode', m2, 6.0)
    return path
