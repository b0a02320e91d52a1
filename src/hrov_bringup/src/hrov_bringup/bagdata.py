"""The core of a run's bag as plain numpy arrays: ground truth, navigation, references, thrusters,
modes, logbook, tasks, alerts, scenario events, mission path, support ship (RunData), collected
in the one pass of bagreader.read by CoreCollector."""
import numpy as np
from hrov_msgs.msg import OperationalMode

from . import bagreader

# /hrov/mode names of the operational modes (OperationalMode.name carries them in the bag).
MODE_NAMES = {OperationalMode.AUV_UNT: 'AUV-UNT', OperationalMode.ROV_UNT: 'ROV-UNT',
              OperationalMode.AUV_T: 'AUV-T', OperationalMode.ROV_T: 'ROV-T'}
NAV_FIELDS = ('north', 'east', 'depth', 'yaw', 'u', 'v', 'w', 'r')
REF_FIELDS = ('surge', 'sway', 'heave', 'depth', 'yaw', 'yaw_rate')
REF_COLUMNS = ['source'] + [x for f in REF_FIELDS for x in (f, f + '_valid')]
REF_TOPICS = {'/hrov/refs/selected': 'selected', '/hrov/refs/mission': 'mission', '/hrov/refs/joystick': 'joystick'}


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


def _stamp(m):
    return m.header.stamp.to_sec() if hasattr(m, 'header') else 0.0


# Series no criterion or figure uses (58 000 messages of a 12-minute run): RunData reads them
# from the bag on first access only (RunData.__getattr__).
EXTRA_TOPICS = ('/hrov/refs/mission', '/sim/thrusters/applied', '/hrov/control/wrench', '/sim/current')
EXTRAS = ('mission', 'applied', 'wrench', 'current')


class CoreCollector:
    """The topics every scenario records; RunData takes their lists. extras: also the
    EXTRA_TOPICS (else RunData reads them when first asked for)."""
    BASE_TOPICS = ('/sim/ground_truth', '/hrov/nav/state', '/hrov/refs/selected', '/hrov/refs/joystick',
                   '/hrov/thrusters/command', '/hrov/mode', '/hrov/logbook', '/hrov/control/task_status',
                   '/hrov/alerts', '/topside/scenario', '/hrov/control/path', '/sim/ship')

    def __init__(self, extras=False):
        self.extras = extras
        self.topics = self.BASE_TOPICS + (EXTRA_TOPICS if extras else ())
        self.truth, self.nav, self.cmd, self.applied, self.wrench, self.current = [], [], [], [], [], []
        self.refs = {k: [] for k in REF_TOPICS.values()}
        self.modes, self.logbook, self.tasks, self.alerts, self.events, self.path = [], [], [], [], [], []
        self.mode_events = []   # (t, 'mode' | 'alert', text): the snapshot times (see event_times)
        self._last_mode = None
        self.ship = (0.0, 0.0)

    def add(self, topic, m, bag_t):
        t = _stamp(m)
        if topic == '/sim/ground_truth':
            self.truth.append([t] + [getattr(m, f) for f in NAV_FIELDS])
        elif topic == '/hrov/nav/state':
            self.nav.append([t] + [getattr(m, f) for f in NAV_FIELDS])
        elif topic in REF_TOPICS:
            row = [t, m.source]
            for f in REF_FIELDS:
                row += [getattr(m, f), 1.0 if getattr(m, f + '_valid') else 0.0]
            self.refs[REF_TOPICS[topic]].append(row)
        elif topic == '/hrov/thrusters/command':
            self.cmd.append([t] + list(m.rpm))
        elif topic == '/sim/thrusters/applied':
            self.applied.append([t] + list(m.rpm))
        elif topic == '/hrov/control/wrench':
            self.wrench.append([t] + list(m.tau))
        elif topic == '/sim/current':
            self.current.append([t, m.vector.x, m.vector.y, m.vector.z])
        elif topic == '/hrov/mode':
            self.modes.append((t, m.name, bool(m.stopped)))
            if m.name != self._last_mode:
                self.mode_events.append((t if t > 0 else bag_t.to_sec(), 'mode', m.name))
                self._last_mode = m.name
        elif topic == '/hrov/logbook':
            self.logbook.append((t, m.category, m.text))
        elif topic == '/hrov/control/task_status':
            self.tasks.append((t, m.name, m.type, m.state, m.target_north, m.target_east, m.target_depth,
                               m.distance_to_target, m.cross_track_error, m.along_track_error))
        elif topic == '/hrov/alerts':
            self.alerts.append((t, m.id, m.type, m.text, m.value))
            self.mode_events.append((t if t > 0 else bag_t.to_sec(), 'alert', m.text))
        elif topic == '/topside/scenario':
            self.events.append((t, m.event, m.detail))
        elif topic == '/hrov/control/path':
            # ENU -> NED
            self.path.append([(p.pose.position.y, p.pose.position.x, -p.pose.position.z) for p in m.poses])
        elif topic == '/sim/ship':
            self.ship = (m.point.x, m.point.y)


class RunData:
    """The core series of a run. RunData(bag) reads the bag (core topics only);
    analysis.load(bag) reads it once for every capability and keeps their data in .data.
    mission, applied, wrench and current (EXTRAS) are read from the bag when first used unless
    the collector had extras."""

    def __init__(self, bag_path, collector=None, topics=None):
        self.bag_path = bag_path
        if collector is None:
            collector = CoreCollector()
            topics = bagreader.read(bag_path, [collector])
        self.topics = dict(topics or {})
        self.data = {}   # capability name -> its collected data (analysis.load)
        c = collector
        self.truth = _stack(c.truth, NAV_FIELDS)
        self.nav = _stack(c.nav, NAV_FIELDS)
        self.selected = _stack(c.refs['selected'], REF_COLUMNS)
        self.joystick = _stack(c.refs['joystick'], REF_COLUMNS)
        self.cmd = np.array(c.cmd) if c.cmd else np.zeros((0, 9))
        if c.extras:
            self._take_extras(c)
        self.modes = sorted(c.modes, key=lambda x: x[0])
        self.logbook = sorted(c.logbook, key=lambda x: x[0])
        self.tasks, self.alerts, self.events, self.path, self.ship = c.tasks, c.alerts, c.events, c.path, c.ship
        self._event_times = sorted(c.mode_events)

    def _take_extras(self, c):
        self.mission = _stack(c.refs['mission'], REF_COLUMNS)
        self.applied = np.array(c.applied) if c.applied else np.zeros((0, 9))
        self.wrench = np.array(c.wrench) if c.wrench else np.zeros((0, 7))
        self.current = np.array(c.current) if c.current else np.zeros((0, 4))

    def __getattr__(self, name):
        # only called for a missing attribute: the extras not read yet
        if name in EXTRAS and 'bag_path' in self.__dict__:
            col = CoreCollector(extras=True)
            col.topics = EXTRA_TOPICS
            bagreader.read(self.bag_path, [col])
            self._take_extras(col)
            return self.__dict__[name]
        raise AttributeError(name)

    def event_times(self):
        """Times worth a snapshot: every mode change and every alert, sorted, with the kind:
        [(t, 'mode'|'alert', text)] (the header stamp, else the record time; as
        hrov_operator.snapshots.event_times reads them)."""
        return list(self._event_times)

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
