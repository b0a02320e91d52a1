"""Teleoperation, ROS-free: the Linux joystick API, the Joy -> references mapping and the
keyboard teleop's key handling. The nodes are scripts/joystick, scripts/joy_teleop and
scripts/keyboard_teleop.

Linux joystick API (linux/joystick.h): a read of /dev/input/jsN returns struct js_event
    __u32 time (ms), __s16 value, __u8 type, __u8 number   -> 8 bytes, little-endian here
type 0x01 button, 0x02 axis, | 0x80 for the initial state the driver sends on open.
Axes are reported like the ROS joy driver does: value / 32767 with the sign flipped, so stick
forward and stick left are +1.

Mapping (config/joy_logitech.yaml documents every key): each reference is scale * axis after a
deadzone (|a| <= deadzone -> 0; beyond it rescaled so the output is continuous and reaches 1),
clamped to the limits of the virtual-tether fields (Table A.2: +-0.5 m/s, +-32 deg/s). Nothing
moves unless the dead-man button is held: on release one all-zero command is sent and then
nothing, so the references selection falls back to STOP (hold depth and heading) once the
joystick references go stale.
"""
import math
import struct

import yaml

JS_EVENT = struct.Struct('<IhBB')
JS_BUTTON, JS_AXIS, JS_INIT = 0x01, 0x02, 0x80
DOFS = ('surge', 'sway', 'heave', 'yaw_rate')
# Table A.2 joystick command limits (hrov_comms/config/schema.yaml): m/s, m/s, m/s, rad/s
LIMITS = {'surge': 0.5, 'sway': 0.5, 'heave': 0.5, 'yaw_rate': math.radians(32.0)}

# Logitech F310/F710 in XInput mode (xpad driver): axes 0 left X, 1 left Y, 2 LT, 3 right X,
# 4 right Y, 5 RT, 6/7 d-pad; buttons 0 A, 1 B, 2 X, 3 Y, 4 LB, 5 RB, 6 Back, 7 Start.
LOGITECH_DEFAULT = {
    'deadman_button': 4,      # LB held = drive
    'deadzone': 0.1,
    'rate_hz': 10.0,
    'stale_s': 0.5,
    'axes': {
        # stick forward (+) = surge ahead; stick left (+) = sway to port = negative sway (FRD)
        'surge': {'axis': 1, 'scale': 0.5},
        'sway': {'axis': 0, 'scale': -0.5},
        # right stick up (+) = ascend = negative heave (positive down)
        'heave': {'axis': 4, 'scale': -0.3},
        # right stick left (+) = turn to port = negative yaw rate (NED, clockwise positive)
        'yaw_rate': {'axis': 3, 'scale': -math.radians(30.0)},
    },
}


class TeleopError(ValueError):
    pass


# ----------------------------------------------------------------------------- js_event
def parse_js_events(data):
    """bytes (a multiple of 8) -> [(time_ms, value, type, number)]."""
    if len(data) % JS_EVENT.size:
        raise TeleopError('js_event stream of %d bytes is not a multiple of %d' % (len(data), JS_EVENT.size))
    return [JS_EVENT.unpack_from(data, i) for i in range(0, len(data), JS_EVENT.size)]


def pack_js_event(time_ms, value, typ, number):
    return JS_EVENT.pack(time_ms & 0xFFFFFFFF, value, typ, number)


class JoystickState:
    """Axes in [-1, 1] (ROS joy convention) and buttons {0, 1}, grown as events name them."""

    def __init__(self, n_axes=0, n_buttons=0):
        self.axes = [0.0] * n_axes
        self.buttons = [0] * n_buttons
        self.time_ms = 0

    def apply(self, event):
        """Applies one (time, value, type, number); returns True when the state changed."""
        t, value, typ, number = event
        self.time_ms = t
        kind = typ & ~JS_INIT
        if kind == JS_AXIS:
            while len(self.axes) <= number:
                self.axes.append(0.0)
            v = max(-1.0, min(1.0, -value / 32767.0))
            changed = self.axes[number] != v
            self.axes[number] = v
            return changed
        if kind == JS_BUTTON:
            while len(self.buttons) <= number:
                self.buttons.append(0)
            v = 1 if value else 0
            changed = self.buttons[number] != v
            self.buttons[number] = v
            return changed
        return False


# ----------------------------------------------------------------------------- mapping
def _num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def load_mapping(doc=None):
    """Validated mapping from a dict or a YAML path (None: the Logitech default). Unknown keys
    and bad values are refused with every problem listed."""
    if doc is None:
        doc = LOGITECH_DEFAULT
    elif isinstance(doc, str):
        try:
            with open(doc) as f:
                doc = yaml.safe_load(f)
        except (OSError, yaml.YAMLError) as exc:
            raise TeleopError('cannot read joystick mapping %s: %s' % (doc, exc))
    errs = []
    if not isinstance(doc, dict):
        raise TeleopError('joystick mapping must be a mapping')
    out = {'deadman_button': LOGITECH_DEFAULT['deadman_button'], 'deadzone': LOGITECH_DEFAULT['deadzone'],
           'rate_hz': LOGITECH_DEFAULT['rate_hz'], 'stale_s': LOGITECH_DEFAULT['stale_s'], 'axes': {}}
    for k, v in doc.items():
        if k not in out:
            errs.append('unknown key %r' % k)
    if 'deadman_button' in doc:
        b = doc['deadman_button']
        if b is not None and not (isinstance(b, int) and not isinstance(b, bool) and b >= 0):
            errs.append('deadman_button must be a button index >= 0 or null (no dead-man)')
        out['deadman_button'] = b
    if 'deadzone' in doc:
        if not _num(doc['deadzone']) or not 0 <= doc['deadzone'] < 1:
            errs.append('deadzone must be in [0, 1)')
        out['deadzone'] = doc['deadzone']
    for k in ('rate_hz', 'stale_s'):
        if k in doc:
            if not _num(doc[k]) or doc[k] <= 0:
                errs.append('%s must be > 0' % k)
            out[k] = doc[k]
    axes = doc.get('axes', LOGITECH_DEFAULT['axes'])
    if not isinstance(axes, dict):
        errs.append('axes must be a mapping of %s' % ', '.join(DOFS))
        axes = {}
    for dof, spec in axes.items():
        if dof not in DOFS:
            errs.append('axes: unknown degree of freedom %r (%s)' % (dof, ', '.join(DOFS)))
            continue
        if not isinstance(spec, dict) or set(spec) - {'axis', 'scale'} or 'axis' not in spec:
            errs.append('axes.%s needs axis (index) and optional scale only' % dof)
            continue
        a = spec['axis']
        if not (isinstance(a, int) and not isinstance(a, bool) and a >= 0):
            errs.append('axes.%s.axis must be an index >= 0' % dof)
        s = spec.get('scale', 1.0)
        if not _num(s):
            errs.append('axes.%s.scale must be a finite number' % dof)
        out['axes'][dof] = {'axis': a, 'scale': s}
    if errs:
        raise TeleopError('joystick mapping rejected:\n  ' + '\n  '.join(errs))
    return out


def deadzone(a, dz):
    """|a| <= dz -> 0; else (|a| - dz) / (1 - dz) with the sign of a (continuous, reaches 1)."""
    if abs(a) <= dz:
        return 0.0
    return math.copysign((min(1.0, abs(a)) - dz) / (1.0 - dz), a)


def joy_to_refs(axes, buttons, mapping):
    """Axes/buttons -> {'surge','sway','heave','yaw_rate'} (SI) or None when the dead-man is
    released. Missing axes count as 0; every output is clamped to LIMITS."""
    b = mapping['deadman_button']
    if b is not None and (b >= len(buttons) or not buttons[b]):
        return None
    out = {}
    for dof in DOFS:
        spec = mapping['axes'].get(dof)
        v = 0.0
        if spec is not None and spec['axis'] < len(axes):
            a = axes[spec['axis']]
            v = deadzone(a if _num(a) else 0.0, mapping['deadzone']) * spec['scale']
        out[dof] = max(-LIMITS[dof], min(LIMITS[dof], v))
    return out


class JoyTeleop:
    """State machine of the mapping node: feed Joy (axes, buttons, time) and ask what to send
    at each tick: a dict of references, 'zero' once after a dead-man release or a stale joystick,
    or None (send nothing)."""

    def __init__(self, mapping):
        self.mapping = mapping
        self.axes, self.buttons, self.t = [], [], None
        self.active = False

    def joy(self, axes, buttons, t):
        self.axes, self.buttons, self.t = list(axes), list(buttons), t

    def tick(self, now):
        fresh = self.t is not None and now - self.t <= self.mapping['stale_s']
        refs = joy_to_refs(self.axes, self.buttons, self.mapping) if fresh else None
        if refs is not None:
            self.active = True
            return refs
        if self.active:
            self.active = False
            return {d: 0.0 for d in DOFS}
        return None


# ----------------------------------------------------------------------------- keyboard
KEY_HELP = """keyboard teleop (hold nothing: each key press steps the command)
  w / s   surge +/-  (step %.2f m/s)        a / d   sway port / starboard
  r / f   up / down  (heave step %.2f m/s)  q / e   yaw rate port / starboard (step %.0f deg/s)
  space   all zero (stop)                   x       quit (sends zero first)
commands stay while the teleop runs and are sent at %g Hz; they are clamped to Table A.2's limits"""


class KeyboardTeleop:
    def __init__(self, step_speed=0.05, step_heave=0.05, step_yaw_deg=5.0):
        if not all(_num(v) and v > 0 for v in (step_speed, step_heave, step_yaw_deg)):
            raise TeleopError('keyboard steps must be > 0')
        self.cmd = {d: 0.0 for d in DOFS}
        self.steps = {'surge': step_speed, 'sway': step_speed, 'heave': step_heave,
                      'yaw_rate': math.radians(step_yaw_deg)}
        self.quit = False

    KEYS = {'w': ('surge', 1), 's': ('surge', -1), 'd': ('sway', 1), 'a': ('sway', -1),
            'f': ('heave', 1), 'r': ('heave', -1), 'e': ('yaw_rate', 1), 'q': ('yaw_rate', -1)}

    def key(self, ch):
        """One key; returns True when the command changed. Unknown keys are ignored."""
        ch = ch.lower()
        before = dict(self.cmd)
        if ch in self.KEYS:
            dof, sign = self.KEYS[ch]
            v = round((self.cmd[dof] + sign * self.steps[dof]) / self.steps[dof]) * self.steps[dof]
            self.cmd[dof] = max(-LIMITS[dof], min(LIMITS[dof], v))
        elif ch == ' ':
            self.cmd = {d: 0.0 for d in DOFS}
        elif ch in ('x', '\x03', '\x04'):
            self.cmd = {d: 0.0 for d in DOFS}
            self.quit = True
        return self.cmd != before

    def status(self):
        c = self.cmd
        return 'surge %+.2f  sway %+.2f  heave %+.2f m/s  yaw rate %+.0f deg/s' % (
            c['surge'], c['sway'], c['heave'], math.degrees(c['yaw_rate']))


def references_msg(refs, stamp=None):
    """hrov_msgs/References (SOURCE_JOYSTICK) with the four speed references valid."""
    from hrov_msgs.msg import References
    r = References()
    if stamp is not None:
        r.header.stamp = stamp
    r.header.frame_id = 'map_ned'  # as every References producer: see hrov_comms msg_conversion.h
    r.source = References.SOURCE_JOYSTICK
    r.surge, r.surge_valid = float(refs['surge']), True
    r.sway, r.sway_valid = float(refs['sway']), True
    r.heave, r.heave_valid = float(refs['heave']), True
    r.yaw_rate, r.yaw_rate_valid = float(refs['yaw_rate']), True
    return r
