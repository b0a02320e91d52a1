"""State and commands of the operator console (thesis 7.1.4, Fig. 7.2; alerts of appendix B).

ROS-free: the model keeps the latest data that came over the link (`ingest(topic, msg)` with
the /topside topic names) and turns operator actions into messages handed to a `publish(topic,
msg)` callable (the ROS adapter in console_ros.py, a list in the tests, nothing when the console
renders a bag). The Qt widgets (console_widget.py) only read the model and call its actions.
Message classes come from hrov_msgs / std_msgs / sensor_msgs (plain Python, no master needed).
"""
import collections
import json
import math
import os
import time

from hrov_msgs.msg import (Alert, AlertResponse, ImageRequest, LogEntry, Mission, ModeRequest,
                           OperationalMode, Waypoint)
from std_msgs.msg import Bool, String

MODE_NAMES = {1: 'AUV-UNT', 2: 'ROV-UNT', 3: 'AUV-T', 4: 'ROV-T'}
MODE_VALUES = {v: k for k, v in MODE_NAMES.items()}
# Cable toggle: the tethered/untethered counterpart with the same autonomy (thesis ch. 3).
CABLE_COUNTERPART = {1: 3, 3: 1, 2: 4, 4: 2}
# Co-control (issue 21): the operator's DOF, OperationalMode.DOF_* bits, in this order.
DOF_BITS = (('surge', OperationalMode.DOF_SURGE), ('sway', OperationalMode.DOF_SWAY),
            ('heave/depth', OperationalMode.DOF_VERTICAL), ('yaw', OperationalMode.DOF_YAW))
DOF_ALL = 15
AUV_OF = {1: 1, 2: 1, 3: 3, 4: 3}   # the AUV mode with the same tether state (co-control is an AUV mode)


def mask_name(mask):
    """'surge+yaw' (hrov_fsm maskName), 'none' for 0."""
    names = [n.split('/')[0] for n, b in DOF_BITS if mask & b]
    return '+'.join(names) if names else 'none'
LOG_CATEGORIES = {1: 'MODE', 2: 'ALARM', 3: 'TASK', 4: 'NOTE', 5: 'OPERATOR', 6: 'SYSTEM'}
ALERT_TITLES = {Alert.TYPE_OTHER: 'Alert', Alert.TYPE_TETHER_FORCE: 'Tether force emergency',
                Alert.TYPE_OBSTACLE_EMERGENCY: 'Obstacle handling emergency',
                Alert.TYPE_PROXIMITY: 'Obstacle proximity alert'}
OPTION_LABELS = {'switch_to_rov': 'Switch to ROV', 'continue': 'Continue', 'disconnect': 'Disconnect cable',
                 'dismiss': 'Dismiss', 'acknowledge': 'Acknowledge'}

# Topics (see hrov_bringup/config/wired_link.yaml). OPTIONAL ones may not exist yet.
SUBSCRIPTIONS = {
    '/topside/nav/state': 'hrov_msgs/NavState',
    '/topside/mode': 'hrov_msgs/OperationalMode',
    '/topside/mode_confirmation': 'hrov_msgs/ModeConfirmation',
    '/topside/alerts': 'hrov_msgs/Alert',
    '/topside/logbook': 'hrov_msgs/LogEntry',
    '/topside/task_status': 'hrov_msgs/TaskStatus',
    '/topside/control/errors': 'std_msgs/String',
    '/topside/refs/status': 'hrov_msgs/SelectionStatus',
}
OPTIONAL = ('/topside/control/path', '/topside/sonar/image', '/topside/camera/image', '/topside/link/stats',
            '/topside/tether/tension', '/topside/obstacle_distance', '/topside/vehicle/autopilot',
            '/topside/avoidance/vertical')
AUTOPILOT_TOPIC = '/topside/vehicle/autopilot'   # hrov_msgs/AutopilotStatus: on the real vehicle only
# The autopilot's heartbeat is lost after this long (hrov_ardusub heartbeat_timeout_s).
AUTOPILOT_HEARTBEAT_TIMEOUT_S = 2.0
COMMANDS = {
    'mode': '/topside/cmd/mode_request', 'waypoint': '/topside/cmd/waypoint', 'mission': '/topside/cmd/mission',
    'task': '/topside/cmd/task_command', 'joystick': '/topside/cmd/joystick', 'answer': '/topside/cmd/alert_response',
    'note': '/topside/cmd/note', 'avoidance': '/topside/cmd/avoidance_enable', 'image': '/topside/cmd/image_request',
}
COMMAND_TYPES = {'mode': ModeRequest, 'waypoint': Waypoint, 'mission': Mission, 'task': String,
                 'answer': AlertResponse, 'note': String, 'avoidance': Bool, 'image': ImageRequest}
# Limits of the virtual-tether fields (hrov_comms/config/schema.yaml, Table A.2). The DEBT
# ratio field carries R / 10 (hrov_comms acoustic.yaml ratio_field_scale), so 1:10 to 1:1000.
RATIO_RANGE = (10, 1000)
ROI_SHIFT_RANGE = (0, 100)
HISTORY_S = 600.0
# The vertical avoidance's decision (hrov_avoidance vertical.h verticalReportJson): std_msgs/String
# of JSON, latched, on each change; relayed by the wired link while the vertical avoidance is on.
VERTICAL_TOPIC = '/topside/avoidance/vertical'
VERTICAL_DECISIONS = ('none', 'around', 'under', 'over')
VERTICAL_PHASES = ('idle', 'heave', 'pass')
VERTICAL_NUMBERS = ('cost_around', 'cost_under', 'cost_over', 'range_m', 'depth_ref_m', 'clearance_m')


def parse_vertical(text):
    """The vertical report as a dict (numbers as floats: null -> inf for a cost, NaN otherwise).
    Raises ConsoleError naming the field and its value when the report is not one."""
    try:
        d = json.loads(text)
    except ValueError as exc:
        raise ConsoleError('vertical avoidance report is not JSON (%s): %r' % (exc, text[:80]))
    if not isinstance(d, dict):
        raise ConsoleError('vertical avoidance report must be a JSON object, got %r' % text[:80])
    out = {}
    for key, allowed in (('decision', VERTICAL_DECISIONS), ('phase', VERTICAL_PHASES)):
        if d.get(key) not in allowed:
            raise ConsoleError('vertical avoidance report: %s = %r, must be one of %s' % (
                key, d.get(key), ', '.join(allowed)))
        out[key] = d[key]
    t = d.get('t')
    if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) or t < 0:
        raise ConsoleError('vertical avoidance report: t = %r, must be a finite time >= 0 s' % (t,))
    out['t'] = float(t)
    for key in VERTICAL_NUMBERS:
        v = d.get(key)
        if v is None:
            out[key] = math.inf if key.startswith('cost_') else math.nan
        elif isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0:
            raise ConsoleError('vertical avoidance report: %s = %r, must be a finite number >= 0 or null' % (key, v))
        else:
            out[key] = float(v)
    out['active'] = bool(d.get('active', False))
    out['decided'] = bool(d.get('decided', False))
    note = d.get('note', '')
    out['note'] = note if isinstance(note, str) else str(note)
    return out


def _cost_text(c):
    return 'infeasible' if not math.isfinite(c) else '%.1f m' % c


class ConsoleError(ValueError):
    pass


def _stamp(msg):
    h = getattr(msg, 'header', None)
    return h.stamp.to_sec() if h is not None else None


def scalar_of(msg, names=('data', 'range', 'distance', 'tension', 'value', 'force')):
    """A magnitude from a message whose type we don't fix: std_msgs/Float*, sensor_msgs/Range,
    geometry_msgs/{Wrench,Vector3}Stamped (norm of the force / vector), or a field named above."""
    for n in names:
        if hasattr(msg, n):
            v = getattr(msg, n)
            if isinstance(v, (int, float)):
                return float(v)
    for path in (('wrench', 'force'), ('vector',), ('force',)):
        o = msg
        for p in path:
            o = getattr(o, p, None)
        if o is not None and all(hasattr(o, c) for c in 'xyz'):
            return math.sqrt(o.x ** 2 + o.y ** 2 + o.z ** 2)
    return None


def numeric_fields(msg, prefix=''):
    """Flat dict of every numeric field of a message (nested messages joined with '.')."""
    out = {}
    for n in getattr(msg, '__slots__', []):
        v = getattr(msg, n)
        if isinstance(v, bool):
            out[prefix + n] = float(v)
        elif isinstance(v, (int, float)):
            out[prefix + n] = float(v)
        elif hasattr(v, '__slots__') and n != 'header':
            out.update(numeric_fields(v, prefix + n + '.'))
    return out


def link_figures(fields):
    """Reads link statistics of a not-yet-fixed message type by field names: payload sent and
    received in the last frame (bits; *_bytes are converted), frames lost, last frame age (s),
    image bits. Returns a dict with the keys it found among sent_bits, received_bits, lost, age_s,
    image_bits."""
    out = {}
    for k, v in fields.items():
        low = k.lower().rsplit('.', 1)[-1]
        scale = 8.0 if 'byte' in low else 1.0
        if 'age' in low:
            out['age_s'] = v
        elif 'lost' in low:
            out['lost'] = v
        elif 'image' in low and ('bit' in low or 'byte' in low):
            out['image_bits'] = v * scale
        elif 'sent' in low and ('bit' in low or 'byte' in low or 'payload' in low):
            out['sent_bits'] = v * scale
        elif ('rec' in low or 'rcv' in low) and ('bit' in low or 'byte' in low or 'payload' in low):
            out['received_bits'] = v * scale
    return out


class ConsoleModel:
    """What the console knows and can do. `publish(topic, msg)` sends a command; `now()` is
    the (simulated) time used for ages; `run_dir` is where the logbook is saved."""

    def __init__(self, publish=None, now=None, run_dir=''):
        self._publish = publish or (lambda topic, msg: None)
        self.now = now or time.time
        self.run_dir = run_dir
        self.nav = None
        self.mode = None
        self.last_confirmation = None
        self.task = None
        self.refs_status = None
        self.errors = []
        self.alerts = collections.OrderedDict()   # id -> Alert
        self.answered = {}                         # id -> option
        self.logbook = []                          # (t, category name, text)
        self.track = collections.deque(maxlen=4000)  # (t, north, east)
        self.path = []                             # [(north, east)] of the mission path
        self.images = {ImageRequest.SONAR: None, ImageRequest.CAMERA: None}
        self.image_source = ImageRequest.SONAR
        self.compression_ratio = 20.0
        self.roi = None                            # (x0, y0, x1, y1) image pixels
        self.roi_shift = 0
        self.avoidance = False
        self.tension = None
        self.obstacle = None
        self.link = {}
        self.tether_connected = None               # from hrov_msgs/TetherState when present
        self.autopilot = None                      # hrov_msgs/AutopilotStatus (real vehicle)
        self.vertical = None                       # the last vertical avoidance report (parse_vertical)
        self.frames_lost = 0
        self.last_frame_t = None                   # now() of the last frame received
        self.payload = collections.deque(maxlen=2000)  # (t, sent_bits, received_bits)
        self.last_rx = {}                          # topic -> receive time (now())
        self.request_id = 0
        self.mission = None                        # (name, text) loaded
        self.sent = []                             # (topic, msg) every command, for the logbook
        self.listeners = []                        # callables(kind) told about changes
        self._log_file = None

    # ------------------------------------------------------------------ incoming
    def ingest(self, topic, msg):
        """One message received on a /topside topic. Unknown topics are ignored."""
        self.last_rx[topic] = self.now()
        kind = None
        if topic == '/topside/nav/state':
            self.nav = msg
            t = _stamp(msg) or self.now()
            if not self.track or t - self.track[-1][0] >= 0.5 or t < self.track[-1][0]:
                self.track.append((t, msg.north, msg.east))
            kind = 'nav'
        elif topic == '/topside/mode':
            self.mode = msg
            kind = 'mode'
        elif topic == '/topside/mode_confirmation':
            self.last_confirmation = msg
            kind = 'mode'
        elif topic == '/topside/alerts':
            if msg.id not in self.alerts:
                self.alerts[msg.id] = msg
                kind = 'alert'
        elif topic == '/topside/logbook':
            self._add_log(_stamp(msg) or self.now(), LOG_CATEGORIES.get(msg.category, str(msg.category)), msg.text)
            kind = 'log'
        elif topic == '/topside/task_status':
            self.task = msg
            kind = 'task'
        elif topic == '/topside/control/errors':
            self.errors.append(msg.data)
            self._add_log(self.now(), 'ERROR', msg.data)
            kind = 'log'
        elif topic == '/topside/refs/status':
            self.refs_status = msg
            kind = 'nav'
        elif topic == '/topside/control/path':
            # nav_msgs/Path in map (ENU) -> NED north/east
            self.path = [(p.pose.position.y, p.pose.position.x) for p in msg.poses]
            kind = 'nav'
        elif topic in ('/topside/sonar/image', '/topside/camera/image'):
            src = ImageRequest.SONAR if 'sonar' in topic else ImageRequest.CAMERA
            self.images[src] = msg
            kind = 'image'
        elif topic == '/topside/link/stats' and hasattr(msg, 'event') and hasattr(msg, 'frame_bytes'):
            self._link_frame(msg)
            kind = 'link'
        elif topic == '/topside/link/stats':
            self.link = link_figures(numeric_fields(msg))
            t = _stamp(msg) or self.now()
            if 'sent_bits' in self.link or 'received_bits' in self.link:
                self.payload.append((t, self.link.get('sent_bits', float('nan')),
                                     self.link.get('received_bits', float('nan'))))
            kind = 'link'
        elif topic == '/topside/tether/tension':
            self.tension = scalar_of(msg)
            if hasattr(msg, 'connected'):      # hrov_msgs/TetherState
                self.tether_connected = bool(msg.connected)
            kind = 'nav'
        elif topic == '/topside/obstacle_distance':
            self.obstacle = scalar_of(msg)
            kind = 'nav'
        elif topic == AUTOPILOT_TOPIC:
            self.autopilot = msg
            kind = 'autopilot'
        elif topic == VERTICAL_TOPIC:
            self._vertical(msg.data)
            kind = 'vertical'
        if kind:
            self._notify(kind)
        return kind

    def _link_frame(self, f):
        """hrov_msgs/LinkStats: one frame event at the topside end of the acoustic link. Sent
        frames (operator -> vehicle) and received ones (vehicle -> operator) feed the payload
        plot with their size in bits; rejected and failed frames count as lost."""
        t = _stamp(f) or self.now()
        bits = 8.0 * f.frame_bytes
        if f.event == 0:       # SENT
            self.payload.append((t, bits, float('nan')))
            self.link['sent_bits'] = bits
        elif f.event == 1:     # RECEIVED
            self.payload.append((t, float('nan'), bits))
            self.link['received_bits'] = bits
            self.last_frame_t = self.now()
            for g, b in zip(f.groups, f.group_bits):
                if g == 'image':
                    self.link['image_bits'] = float(b)
        elif f.event in (2, 4):  # REJECTED, FAILED
            self.frames_lost += 1
        self.link['lost'] = self.frames_lost

    def _vertical(self, text):
        """A vertical avoidance report: kept for the box, and each change of the decision or the
        phase (and each note: a probe given up, the way found free) goes to the logbook. A
        malformed report is logged as an error and the last good one kept."""
        try:
            v = parse_vertical(text)
        except ConsoleError as exc:
            self._add_log(self.now(), 'ERROR', str(exc))
            return
        old = self.vertical
        self.vertical = v
        changed = old is None or (old['decision'], old['phase']) != (v['decision'], v['phase'])
        if not changed and not v['note']:
            return
        if v['decided']:
            text = 'vertical avoidance: %s (cost around %s, under %s, over %s; obstacle at %s)' % (
                v['decision'], _cost_text(v['cost_around']), _cost_text(v['cost_under']),
                _cost_text(v['cost_over']), _fmt_num(v['range_m'], 'm'))
        else:
            text = 'vertical avoidance: %s, %s' % (v['decision'], v['phase'])
            if math.isfinite(v['clearance_m']):
                text += ', clearance %.1f m at %s' % (v['clearance_m'], _fmt_num(v['depth_ref_m'], 'm'))
            if v['note']:
                text += ' (%s)' % v['note']
        self._add_log(v['t'], 'AVOID', text)

    def vertical_view(self):
        """The rows of the console's vertical avoidance box (None before the first report):
        decision (with the phase), the three costs, obstacle range, passage depth, clearance."""
        v = self.vertical
        if v is None:
            return None
        decided = v['decision'] != 'none'
        rows = collections.OrderedDict()
        rows['decision'] = v['decision'] if v['phase'] == 'idle' else '%s (%s)' % (v['decision'], v['phase'])
        rows['cost around'] = _cost_text(v['cost_around']) if decided else '-'
        rows['cost under'] = _cost_text(v['cost_under']) if decided else '-'
        rows['cost over'] = _cost_text(v['cost_over']) if decided else '-'
        rows['obstacle'] = _fmt_num(v['range_m'], 'm')
        rows['passage depth'] = _fmt_num(v['depth_ref_m'], 'm')
        rows['clearance'] = _fmt_num(v['clearance_m'], 'm') if decided and v['phase'] != 'heave' else \
            ('probing' if v['phase'] == 'heave' else '-')
        return rows

    def _notify(self, kind):
        for f in list(self.listeners):
            f(kind)

    # ------------------------------------------------------------------ derived state
    @property
    def mode_value(self):
        return self.mode.mode if self.mode is not None else None

    @property
    def dof_mask(self):
        """The operator's DOF (co-control) as the vehicle reports it; 0 when unknown or none."""
        return self.mode.dof_mask if self.mode is not None else 0

    @property
    def mode_name(self):
        name = MODE_NAMES.get(self.mode_value, 'unknown')
        if self.dof_mask and self.mode_value in (OperationalMode.AUV_T, OperationalMode.AUV_UNT):
            return 'CO-T' if self.mode_value == OperationalMode.AUV_T else 'CO-UNT'
        return name

    def cable_connected(self):
        """The cable is connected in the tethered modes (AUV-T, ROV-T); None when unknown."""
        if self.tether_connected is not None:
            return self.tether_connected
        if self.mode is None:
            return None
        return self.mode.mode in (OperationalMode.AUV_T, OperationalMode.ROV_T)

    def pending_alerts(self):
        """Alerts waiting for an answer: not answered here, and still pending on the vehicle
        (the latched /topside/mode names the alert it is held by)."""
        out = []
        held = self.mode.pending_alert if self.mode is not None else 0
        for a in self.alerts.values():
            if a.id in self.answered or not a.options:
                continue
            if a.stops_vehicle and self.mode is not None and held != a.id:
                continue   # answered elsewhere (e.g. by a mode request equal to an option)
            out.append(a)
        return out

    def age(self, topic):
        """Seconds since the last message on a topic (None: never)."""
        t = self.last_rx.get(topic)
        return None if t is None else max(0.0, self.now() - t)

    def last_frame_age(self):
        """Link health: age of the last frame; from /topside/link/stats when it says so, else
        the age of the newest message of any uplink topic."""
        if self.last_frame_t is not None:
            return max(0.0, self.now() - self.last_frame_t)
        if 'age_s' in self.link:
            extra = self.age('/topside/link/stats') or 0.0
            return self.link['age_s'] + extra
        ages = [self.age(t) for t in self.last_rx]
        ages = [a for a in ages if a is not None]
        return min(ages) if ages else None

    def autopilot_view(self):
        """The autopilot rows of the console (real vehicle; None in simulation): a dict of
        name -> (text, alarm) with armed, flight mode, heartbeat age, battery, motors
        (the passthrough switch) and outputs (why they are neutral). The heartbeat age is the
        node's at publication plus the time since the message arrived here, so a dead link
        shows as a growing age too."""
        a = self.autopilot
        if a is None:
            return None
        age = a.heartbeat_age_s + (self.age(AUTOPILOT_TOPIC) or 0.0)
        hb_bad = not a.heartbeat_alive or not math.isfinite(age) or age > AUTOPILOT_HEARTBEAT_TIMEOUT_S
        hb = 'never' if not math.isfinite(age) else '%.1f s ago' % age
        if not a.heartbeat_alive:
            hb += ' (LOST)'
        mode = a.flight_mode or 'mode %d' % a.custom_mode
        mode_bad = bool(a.flight_mode_wanted) and not a.flight_mode_confirmed
        if mode_bad:
            mode += ' (wanted %s)' % a.flight_mode_wanted
        if math.isfinite(a.battery_voltage) and math.isfinite(a.battery_remaining):
            batt = '%.1f V, %.0f %%' % (a.battery_voltage, 100.0 * a.battery_remaining)
        elif math.isfinite(a.battery_voltage):
            batt = '%.1f V' % a.battery_voltage
        else:
            batt = 'no data'
        motors = a.passthrough or 'no data'
        return collections.OrderedDict([
            ('armed', ('ARMED' if a.armed else 'disarmed', False)),
            ('flight mode', (mode, mode_bad)),
            ('heartbeat', (hb, hb_bad)),
            ('battery', (batt, False)),
            ('motors', (motors if motors != 'idle' else 'ArduSub allocates (wrench mode)', motors == 'failed')),
            ('outputs', (a.neutral_reason and 'neutral: %s' % a.neutral_reason or 'following the command', False)),
        ])

    def speed(self):
        if self.nav is None:
            return None
        return math.hypot(self.nav.u, self.nav.v)

    def image_info(self, source=None):
        """(width, height, compression ratio or None) of the last image of a source, or None."""
        img = self.images[self.image_source if source is None else source]
        if img is None:
            return None
        ratio = None
        if self.link.get('image_bits'):
            ratio = img.width * img.height * 8.0 / self.link['image_bits']
        return img.width, img.height, ratio

    # ------------------------------------------------------------------ commands
    def _send(self, what, msg, log=None):
        self.sent.append((COMMANDS[what], msg))
        self._publish(COMMANDS[what], msg)
        if log:
            self._add_log(self.now(), 'CONSOLE', log)

    def _header(self, msg):
        try:
            import rospy
            msg.header.stamp = rospy.Time.from_sec(max(0.0, self.now()))
        except ImportError:  # pragma: no cover - rospy comes with the messages
            pass
        return msg

    def request_mode(self, mode, dof_mask=0):
        """Operator mode request (name or OperationalMode value); dof_mask: the operator's DOF
        (co-control, AUV modes only; the vehicle refuses it elsewhere, and so does this)."""
        value = MODE_VALUES.get(mode, mode)
        if value not in MODE_NAMES:
            raise ConsoleError('unknown mode %r (one of %s)' % (mode, ', '.join(MODE_VALUES)))
        if not isinstance(dof_mask, int) or isinstance(dof_mask, bool) or not 0 <= dof_mask <= DOF_ALL:
            raise ConsoleError('DOF mask %r outside [0, %d]' % (dof_mask, DOF_ALL))
        if dof_mask and value not in (OperationalMode.AUV_T, OperationalMode.AUV_UNT):
            raise ConsoleError('a DOF mask (%s) applies only to the AUV modes (co-control); %s gives every '
                               'DOF to the operator' % (mask_name(dof_mask), MODE_NAMES[value]))
        self.request_id += 1
        m = self._header(ModeRequest())
        m.request_id = self.request_id
        m.mode = value
        m.dof_mask = dof_mask
        label = MODE_NAMES[value]
        if dof_mask:
            label = '%s [%s]' % ('CO-T' if value == OperationalMode.AUV_T else 'CO-UNT', mask_name(dof_mask))
        self._send('mode', m, 'mode request %s (#%d)' % (label, m.request_id))
        return m

    def set_dof_mask(self, mask):
        """Co-control: the operator takes the DOF of `mask` (OperationalMode.DOF_* bits), the
        vehicle keeps the others; 0 gives them back (plain AUV). A mode request with the AUV
        mode of the current tether state; the logbook records the change."""
        if self.mode is None:
            raise ConsoleError('the current mode is unknown (no /topside/mode yet)')
        old = self.dof_mask
        m = self.request_mode(AUV_OF[self.mode.mode], mask)
        self._add_log(self.now(), 'CONSOLE', 'DOF mask %s -> %s requested (#%d)' % (mask_name(old), mask_name(mask),
                                                                                   m.request_id))
        return m

    def toggle_cable(self):
        """Connect/disconnect: a mode request to the tethered/untethered counterpart (the DOF
        mask is kept: the cable is the only change)."""
        if self.mode is None:
            raise ConsoleError('the current mode is unknown (no /topside/mode yet)')
        mask = self.dof_mask if self.mode.mode in (OperationalMode.AUV_T, OperationalMode.AUV_UNT) else 0
        return self.request_mode(CABLE_COUNTERPART[self.mode.mode], mask)

    def send_waypoint(self, north, east, depth=float('nan'), speed=0.5, radius=1.0, name='waypoint'):
        vals = {'north': north, 'east': east, 'speed': speed, 'radius': radius}
        for k, v in vals.items():
            if not isinstance(v, (int, float)) or not math.isfinite(v):
                raise ConsoleError('waypoint %s must be a finite number, got %r' % (k, v))
        if speed <= 0 or radius <= 0:
            raise ConsoleError('waypoint speed and radius must be > 0')
        if math.isfinite(depth) and depth < 0:
            raise ConsoleError('waypoint depth must be >= 0 (or NaN to keep the current depth)')
        w = self._header(Waypoint())
        w.header.frame_id = 'map_ned'
        w.name, w.north, w.east, w.depth, w.speed, w.radius = name, float(north), float(east), float(depth), \
            float(speed), float(radius)
        self._send('waypoint', w, 'waypoint %s N %.1f E %.1f depth %s' % (name, north, east,
                                                                       '%.1f' % depth if math.isfinite(depth) else 'kept'))
        return w

    def load_mission(self, path):
        try:
            with open(path) as f:
                text = f.read()
        except OSError as exc:
            raise ConsoleError('cannot read mission file %s: %s' % (path, exc))
        if not text.strip():
            raise ConsoleError('mission file %s is empty' % path)
        self.mission = (os.path.basename(path), text)
        return self.start_mission()

    def start_mission(self):
        if self.mission is None:
            raise ConsoleError('no mission loaded (load a mission file first)')
        m = self._header(Mission())
        m.name, m.text = self.mission
        self._send('mission', m, 'mission %s sent (%d lines)' % (m.name, len(m.text.splitlines())))
        return m

    def stop_mission(self):
        s = String(data='abort')
        self._send('task', s, 'task abort')
        return s

    def answer_alert(self, alert_id, option):
        a = self.alerts.get(alert_id)
        if a is None:
            raise ConsoleError('no alert with id %d' % alert_id)
        if option not in a.options:
            raise ConsoleError('alert %d has no option %r (options: %s)' % (alert_id, option, ', '.join(a.options)))
        r = self._header(AlertResponse())
        r.alert_id, r.option = alert_id, option
        self.answered[alert_id] = option
        self._send('answer', r, 'alert %d answered: %s' % (alert_id, option))
        self._notify('alert')
        return r

    def add_note(self, text):
        text = text.strip()
        if not text:
            raise ConsoleError('empty note')
        s = String(data=text)
        self._send('note', s)
        return s

    def set_avoidance(self, on):
        self.avoidance = bool(on)
        b = Bool(data=self.avoidance)
        self._send('avoidance', b, 'obstacle avoidance %s' % ('on' if on else 'off'))
        return b

    def set_image_source(self, source):
        if source not in (ImageRequest.SONAR, ImageRequest.CAMERA):
            raise ConsoleError('image source must be SONAR (0) or CAMERA (1), got %r' % source)
        self.image_source = source
        self.roi = None if source == ImageRequest.SONAR else self.roi
        return self.send_image_request()

    def set_compression(self, ratio):
        if not (RATIO_RANGE[0] <= ratio <= RATIO_RANGE[1]):
            raise ConsoleError('compression ratio must be in [%d, %d], got %r' % (RATIO_RANGE + (ratio,)))
        self.compression_ratio = float(ratio)
        return self.send_image_request()

    def set_roi_shift(self, shift):
        if not (ROI_SHIFT_RANGE[0] <= shift <= ROI_SHIFT_RANGE[1]) or int(shift) != shift:
            raise ConsoleError('ROI shift must be an integer in [%d, %d], got %r' % (ROI_SHIFT_RANGE + (shift,)))
        self.roi_shift = int(shift)
        return self.send_image_request()

    def set_roi(self, x0, y0, x1, y1, width=None, height=None):
        """ROI from two corners in image pixels (any order), clipped to the image when its size
        is given; None clears it. Degenerate (empty) rectangles are refused."""
        xa, xb = sorted((int(round(x0)), int(round(x1))))
        ya, yb = sorted((int(round(y0)), int(round(y1))))
        if width is not None:
            xa, xb = max(0, xa), min(int(width), xb)
        if height is not None:
            ya, yb = max(0, ya), min(int(height), yb)
        if xb - xa < 1 or yb - ya < 1:
            raise ConsoleError('empty ROI (%d,%d)-(%d,%d)' % (xa, ya, xb, yb))
        self.roi = (xa, ya, xb, yb)
        return self.send_image_request()

    def clear_roi(self):
        self.roi = None
        return self.send_image_request()

    def send_image_request(self):
        r = self._header(ImageRequest())
        r.source = self.image_source
        r.compression_ratio = self.compression_ratio
        r.roi_enabled = self.roi is not None
        if self.roi is not None:
            r.x0, r.y0, r.x1, r.y1 = self.roi
        r.roi_shift = self.roi_shift
        self._send('image', r)
        self._notify('image')
        return r

    # ------------------------------------------------------------------ logbook
    def _add_log(self, t, cat, text):
        self.logbook.append((t, cat, text))
        if self.run_dir:
            try:
                if self._log_file is None:
                    os.makedirs(self.run_dir, exist_ok=True)
                    self._log_file = open(os.path.join(self.run_dir, 'console_logbook.txt'), 'a')
                self._log_file.write(format_log_line(t, cat, text) + '\n')
                self._log_file.flush()
            except OSError as exc:
                self.logbook.append((t, 'ERROR', 'cannot write the logbook in %s: %s' % (self.run_dir, exc)))
                self.run_dir = ''
        self._notify('log')

    def save_logbook(self, path):
        with open(path, 'w') as f:
            for t, cat, text in self.logbook:
                f.write(format_log_line(t, cat, text) + '\n')
        return path


def _fmt_num(v, unit):
    return '%.1f %s' % (v, unit) if math.isfinite(v) else '-'


def format_log_line(t, cat, text):
    return '%9.2f s  %-9s %s' % (t, cat, text)
