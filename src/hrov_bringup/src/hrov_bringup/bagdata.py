"""Reads a scenario bag into plain numpy arrays (one place that knows the topic names)."""
import numpy as np
import rosbag

MODE_NAMES = {1: 'AUV-UNT', 2: 'ROV-UNT', 3: 'AUV-T', 4: 'ROV-T'}
NAV_FIELDS = ('north', 'east', 'depth', 'yaw', 'u', 'v', 'w', 'r')
REF_FIELDS = ('surge', 'sway', 'heave', 'depth', 'yaw', 'yaw_rate')


class Series(dict):
    """dict of equal-length numpy arrays, with 't' the header stamps (s)."""

    def __getattr__(self, k):
        try:
            return self[k]
        except KeyError:
            raise AttributeError(k)


def _stack(rows, fields):
    s = Series()
    if not rows:
        s['t'] = np.zeros(0)
        for f in fields:
            s[f] = np.zeros(0)
        return s
    arr = np.array(rows, dtype=float)
    s['t'] = arr[:, 0]
    for i, f in enumerate(fields):
        s[f] = arr[:, i + 1]
    return s


class RunData:
    def __init__(self, bag_path):
        self.bag_path = bag_path  # the capability modules (metrics_*, plots_*) read their own topics
        truth, nav, sel, mis, joy = [], [], [], [], []
        cmd, applied, wrench, current = [], [], [], []
        self.modes, self.logbook, self.tasks, self.alerts, self.events = [], [], [], [], []
        self.path = []
        self.ship = (0.0, 0.0)
        self.topics = {}
        with rosbag.Bag(bag_path) as bag:
            info = bag.get_type_and_topic_info().topics
            self.topics = {k: v.message_count for k, v in info.items()}
            for topic, m, _ in bag.read_messages():
                t = m.header.stamp.to_sec() if hasattr(m, 'header') else 0.0
                if topic == '/sim/ground_truth':
                    truth.append([t] + [getattr(m, f) for f in NAV_FIELDS])
                elif topic == '/hrov/nav/state':
                    nav.append([t] + [getattr(m, f) for f in NAV_FIELDS])
                elif topic in ('/hrov/refs/selected', '/hrov/refs/mission', '/hrov/refs/joystick'):
                    row = [t, m.source]
                    for f in REF_FIELDS:
                        row += [getattr(m, f), 1.0 if getattr(m, f + '_valid') else 0.0]
                    {'/hrov/refs/selected': sel, '/hrov/refs/mission': mis, '/hrov/refs/joystick': joy}[topic].append(row)
                elif topic == '/hrov/thrusters/command':
                    cmd.append([t] + list(m.rpm))
                elif topic == '/sim/thrusters/applied':
                    applied.append([t] + list(m.rpm))
                elif topic == '/hrov/control/wrench':
                    wrench.append([t] + list(m.tau))
                elif topic == '/sim/current':
                    current.append([t, m.vector.x, m.vector.y, m.vector.z])
                elif topic == '/hrov/mode':
                    self.modes.append((t, m.name, bool(m.stopped)))
                elif topic == '/hrov/logbook':
                    self.logbook.append((t, m.category, m.text))
                elif topic == '/hrov/control/task_status':
                    self.tasks.append((t, m.name, m.type, m.state, m.target_north, m.target_east, m.target_depth,
                                       m.distance_to_target, m.cross_track_error, m.along_track_error))
                elif topic == '/hrov/alerts':
                    self.alerts.append((t, m.id, m.type, m.text, m.value))
                elif topic == '/topside/scenario':
                    self.events.append((t, m.event, m.detail))
                elif topic == '/hrov/control/path':
                    # ENU -> NED
                    self.path.append([(p.pose.position.y, p.pose.position.x, -p.pose.position.z) for p in m.poses])
                elif topic == '/sim/ship':
                    self.ship = (m.point.x, m.point.y)
        self.truth = _stack(truth, NAV_FIELDS)
        self.nav = _stack(nav, NAV_FIELDS)
        rf = ['source'] + [x for f in REF_FIELDS for x in (f, f + '_valid')]
        self.selected = _stack(sel, rf)
        self.mission = _stack(mis, rf)
        self.joystick = _stack(joy, rf)
        self.cmd = np.array(cmd) if cmd else np.zeros((0, 9))
        self.applied = np.array(applied) if applied else np.zeros((0, 9))
        self.wrench = np.array(wrench) if wrench else np.zeros((0, 7))
        self.current = np.array(current) if current else np.zeros((0, 4))
        self.modes.sort(key=lambda x: x[0])
        self.logbook.sort(key=lambda x: x[0])

    def mode_at(self, times):
        """Mode name at each time (the last /hrov/mode message at or before it)."""
        if not self.modes:
            return np.array(['?'] * len(times))
        mt = np.array([m[0] for m in self.modes])
        names = np.array([m[1] for m in self.modes])
        idx = np.searchsorted(mt, times, side='right') - 1
        idx[idx < 0] = 0
        return names[idx]

    def mode_sequence(self):
        seq = []
        for _, name, _ in self.modes:
            if not seq or seq[-1] != name:
                seq.append(name)
        return seq
