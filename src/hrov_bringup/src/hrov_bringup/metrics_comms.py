"""Success criteria of the acoustic virtual tether (issue 6, thesis sections 4.1, 7.3.2).
Its kinds are in CRITERIA (the comms capability of analysis.CAPABILITIES); the link topics are
collected by CommsCollector in the one pass over the bag.

  frames_within_budget  every frame handed to a modem (LinkStats SENT, both directions) is at
                        most its budget_bytes; value = number of frames over budget (pass: 0)
  frames_rejected       frames refused by a decoder (LinkStats REJECTED, both ends):
                        count <= bound (default 0); FAILED deliveries are in the detail
  command_latency       `command` (mission | waypoint | mode_request): for every command the
                        operator published on /topside/cmd/COMMAND, the time until the vehicle
                        side published it (/hrov/control/mission, /hrov/control/waypoint,
                        /hrov/mode_request; header stamps, simulation time); value = the
                        largest, s <= bound. Fails if a command never arrived.
  joystick_latency      for every change of the operator's joystick references
                        (/topside/cmd/joystick), the time until /hrov/refs/joystick carried the
                        new values (within tol, default 0.02 m/s / 0.2 deg/s); value = the
                        largest, s <= bound. Changes superseded before arriving are skipped
                        (counted in the detail).
  images_received       compressed images received by the topside (/topside/link/image) of
                        `source` (sonar | camera | any, default any): count >= min_count
                        (default 1), every one with bits > 0
  link_loss_stop        a modem blackout `window: [t0, t1]` (the config's blackouts_s) while
                        the vehicle is in ROV-UNT: the last operator frame the vehicle received
                        before t0 (t_rx); the vehicle's joystick re-publication must end at most
                        timeout_s (default 5) + tolerance_s (default 0.25) after t_rx; then the
                        selected references are STOP within source_timeout_s (default 1) +
                        tolerance_s, and the horizontal speed (truth) at t1 is <= stop_speed_m_s
                        (default 0.1). value = re-publication end - t_rx, s.
  link_recovery         after a blackout `window: [t0, t1]`: the first frame received in each
                        direction after t1, and the joystick references flowing again when the
                        operator is still driving; value = the later of the two first frames
                        - t1, s <= bound (default 7, two frame periods + airtime).
  task_cross_track_rms  as metrics' cross_track_rms, but for the path task named `task` and the
                        path published when that task started (cross_track_rms takes the last
                        path of the run, which a later waypoint task replaces): RMS distance
                        (truth) from the path after skip_s seconds of the task, m <= bound;
                        fails if the task did not complete.

Where the data come from: run.data['comms'] (analysis.load), else the bag run.bag_path read now.
"""
import math

import numpy as np
from hrov_msgs.msg import LinkStats, References, TaskStatus

from . import bagreader, metrics

SENT, RECEIVED, REJECTED, DELIVERED, FAILED = (LinkStats.SENT, LinkStats.RECEIVED, LinkStats.REJECTED,
                                               LinkStats.DELIVERED, LinkStats.FAILED)
O2V, V2O = LinkStats.OPERATOR_TO_VEHICLE, LinkStats.VEHICLE_TO_OPERATOR
SOURCE_STOP = References.SOURCE_STOP
COMMAND_TOPICS = {
    'mission': ('/topside/cmd/mission', '/hrov/control/mission'),
    'waypoint': ('/topside/cmd/waypoint', '/hrov/control/waypoint'),
    'mode_request': ('/topside/cmd/mode_request', '/hrov/mode_request'),
}
IMAGE_REQUEST_TOPIC = '/topside/cmd/image_request'
TOPICS = ['/topside/link/stats', '/hrov/comms/link_stats', '/topside/link/image', '/topside/cmd/joystick',
          '/hrov/refs/joystick', '/hrov/refs/selected', '/hrov/control/path'] + [t for p in COMMAND_TOPICS.values() for t in p]
_COMMAND_OF = {t: (k, i) for k, p in COMMAND_TOPICS.items() for i, t in enumerate(p)}


class CommsCollector:
    """Collects the virtual-tether topics (bagreader collector); finish() gives the CommsData."""
    topics = tuple(TOPICS) + (IMAGE_REQUEST_TOPIC,)

    def __init__(self):
        # frames: (t, end, direction, event, instant, sequence, frame_bytes, budget_bytes,
        #          groups, group_bits, reason); end = 'topside' | 'vehicle'
        self.frames = []
        self.images = []       # (t, kind, bits, sequence, ratio, roi, data)
        self.commands = {k: ([], []) for k in COMMAND_TOPICS}   # (topside stamps, vehicle stamps)
        self.joy_cmd = []      # (t, surge, sway, heave, yaw_rate)
        self.joy_veh = []
        self.selected = []     # (t, source, surge, sway, heave, yaw_rate)
        self.paths = []        # (t, [(north, east), ...]) NED
        self.requests = []     # (t, source, compression_ratio, roi_enabled, roi_shift): the operator's image requests

    def add(self, topic, m, bt):
        t = m.header.stamp.to_sec()
        if topic == '/hrov/control/path':
            # ENU -> NED; an unstamped path takes the bag time
            self.paths.append((t if t > 0 else bt.to_sec(), [(p.pose.position.y, p.pose.position.x) for p in m.poses]))
        elif topic in ('/topside/link/stats', '/hrov/comms/link_stats'):
            self.frames.append((t, 'topside' if topic.startswith('/topside') else 'vehicle', m.direction,
                                m.event, bool(m.instant), m.sequence, m.frame_bytes, m.budget_bytes,
                                list(m.groups), list(m.group_bits), m.reason))
        elif topic == '/topside/link/image':
            self.images.append((t, m.kind, m.bits, m.sequence, m.ratio, bool(m.roi), bytes(m.data)))
        elif topic in ('/topside/cmd/joystick', '/hrov/refs/joystick'):
            row = (t, m.surge if m.surge_valid else 0.0, m.sway if m.sway_valid else 0.0,
                   m.heave if m.heave_valid else 0.0, m.yaw_rate if m.yaw_rate_valid else 0.0)
            (self.joy_cmd if topic.startswith('/topside') else self.joy_veh).append(row)
        elif topic == '/hrov/refs/selected':
            self.selected.append((t, m.source, m.surge, m.sway, m.heave, m.yaw_rate))
        elif topic == IMAGE_REQUEST_TOPIC:
            self.requests.append((t, m.source, m.compression_ratio, bool(m.roi_enabled), m.roi_shift))
        elif topic in _COMMAND_OF:
            k, i = _COMMAND_OF[topic]
            self.commands[k][i].append(t)

    def finish(self, _run=None):
        return CommsData(self)


class CommsData:
    """The virtual-tether topics of a run's bag, as plain lists (from a CommsCollector)."""

    def __init__(self, col):
        self.frames, self.images, self.commands = col.frames, col.images, col.commands
        self.joy_cmd, self.joy_veh, self.selected, self.paths = col.joy_cmd, col.joy_veh, col.selected, col.paths
        self.requests = col.requests
        for k in self.commands:
            self.commands[k][0].sort()
            self.commands[k][1].sort()
        self.frames.sort(key=lambda f: f[0])

    def events(self, event, direction=None, end=None):
        return [f for f in self.frames if f[3] == event and (direction is None or f[2] == direction)
                and (end is None or f[1] == end)]


def data(run, ctx=None):
    """The run's CommsData: collected in analysis.load's pass, else (a RunData read alone) read now."""
    d = run.data.get('comms')
    if d is None:
        col = CommsCollector()
        bagreader.read(run.bag_path, [col])
        d = run.data['comms'] = col.finish(run)
    return d


def frames_within_budget(run, c, ctx):
    d = data(run, ctx)
    sent = d.events(SENT)
    over = [f for f in sent if f[7] > 0 and f[6] > f[7]]
    per = {}
    for name, dr in (('operator_to_vehicle', O2V), ('vehicle_to_operator', V2O)):
        fs = [f for f in sent if f[2] == dr]
        per[name] = {'sent': len(fs), 'max_bytes': max((f[6] for f in fs), default=0),
                     'median_bytes': float(np.median([f[6] for f in fs])) if fs else 0.0,
                     'budget_bytes': max((f[7] for f in fs), default=0),
                     'instant': sum(1 for f in fs if f[4])}
    ok = bool(sent) and not over
    return {'value': len(over), 'bound': 0, 'pass': ok,
            'detail': per if sent else 'no frame was sent (is the acoustic link running?)'}


def frames_rejected(run, c, ctx):
    d = data(run, ctx)
    rej = d.events(REJECTED)
    failed = d.events(FAILED)
    reasons = {}
    for f in rej:
        reasons[f[10].split(':')[0]] = reasons.get(f[10].split(':')[0], 0) + 1
    b = c.get('bound', 0)
    return {'value': len(rej), 'bound': b, 'pass': len(rej) <= b,
            'detail': {'rejected_by_reason': reasons, 'failed_deliveries': len(failed),
                       'received': len(d.events(RECEIVED))}}


def command_latency(run, c, ctx):
    d = data(run, ctx)
    what = c.get('command')
    if what not in COMMAND_TOPICS:
        raise ValueError('command_latency: command must be one of %s, got %r' % (', '.join(COMMAND_TOPICS), what))
    src, dst = d.commands[what]
    if not src:
        return {'value': None, 'bound': c['bound'], 'pass': False,
                'detail': 'no %s command on %s' % (what, COMMAND_TOPICS[what][0])}
    lat, missing = [], 0
    for i, t in enumerate(src):
        t_next = src[i + 1] if i + 1 < len(src) else math.inf
        arr = [x for x in dst if t <= x]
        if not arr or arr[0] >= t_next + c['bound']:
            missing += 1
            continue
        lat.append(arr[0] - t)
    if not lat:
        return {'value': None, 'bound': c['bound'], 'pass': False,
                'detail': 'no %s command reached %s' % (what, COMMAND_TOPICS[what][1])}
    v = round(max(lat), 3)
    return {'value': v, 'bound': c['bound'], 'pass': v <= c['bound'] and missing == 0,
            'detail': {'commands': len(src), 'arrived': len(lat), 'latencies_s': [round(x, 3) for x in lat]}}


def joystick_latency(run, c, ctx):
    d = data(run, ctx)
    if not d.joy_cmd:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no operator joystick references'}
    tol = np.array([c.get('tol_m_s', 0.02)] * 3 + [math.radians(c.get('tol_deg_s', 0.2))])
    changes = []
    prev = None
    for row in d.joy_cmd:
        v = np.array(row[1:])
        if prev is None or np.any(np.abs(v - prev) > tol):
            changes.append((row[0], v))
        prev = v
    veh = np.array(d.joy_veh) if d.joy_veh else np.zeros((0, 5))
    lat, superseded = [], 0
    for i, (t, v) in enumerate(changes):
        t_next = changes[i + 1][0] if i + 1 < len(changes) else math.inf
        hit = [r[0] for r in veh if r[0] >= t and np.all(np.abs(r[1:] - v) <= tol)]
        if hit and hit[0] < t_next + c['bound']:
            lat.append(hit[0] - t)
        else:
            superseded += 1
    if not lat:
        return {'value': None, 'bound': c['bound'], 'pass': False,
                'detail': 'no joystick reference change reached /hrov/refs/joystick'}
    v = round(max(lat), 3)
    return {'value': v, 'bound': c['bound'], 'pass': v <= c['bound'],
            'detail': {'changes': len(changes), 'arrived': len(lat), 'not_arrived': superseded,
                       'median_s': round(float(np.median(lat)), 3)}}


def images_received(run, c, ctx):
    d = data(run, ctx)
    want = {'sonar': [0], 'camera': [1], 'any': [0, 1]}[c.get('source', 'any')]
    ims = [i for i in d.images if i[1] in want]
    n = c.get('min_count', 1)
    ok = len(ims) >= n and all(i[2] > 0 for i in ims)
    bits = [i[2] for i in ims]
    return {'value': len(ims), 'bound': n, 'pass': ok,
            'detail': {'bits_min': min(bits, default=0), 'bits_median': float(np.median(bits)) if bits else 0.0,
                       'bits_max': max(bits, default=0)}}


def _speed_at(run, t):
    tr = run.truth
    if len(tr.t) == 0:
        return math.nan
    return float(math.hypot(np.interp(t, tr.t, tr.u), np.interp(t, tr.t, tr.v)))


def link_loss_stop(run, c, ctx):
    d = data(run, ctx)
    t0, t1 = c['window']
    tol = c.get('tolerance_s', 0.25)
    timeout = c.get('timeout_s', 5.0)
    src_to = c.get('source_timeout_s', 1.0)
    rx = [f[0] for f in d.events(RECEIVED, O2V, 'vehicle') if f[0] < t0]
    inside = [f[0] for f in d.events(RECEIVED) if t0 <= f[0] < t1]
    if not rx:
        return {'value': None, 'bound': timeout, 'pass': False, 'detail': 'no operator frame before the blackout'}
    t_rx = rx[-1]
    mode = run.mode_at(np.array([t_rx]))[0]
    joy = [r[0] for r in d.joy_veh if t_rx <= r[0] < t1]
    if not joy:
        return {'value': None, 'bound': timeout, 'pass': False,
                'detail': 'no joystick references re-published after the last frame (%.2f s)' % t_rx}
    t_end = joy[-1]
    stop = [s[0] for s in d.selected if t_end < s[0] < t1 and s[1] == SOURCE_STOP]
    t_stop = stop[0] if stop else None
    speed_before = _speed_at(run, t_rx)
    speed_t1 = _speed_at(run, t1)
    v = round(t_end - t_rx, 3)
    ok = (mode == 'ROV-UNT' and not inside and v <= timeout + tol and t_stop is not None
          and t_stop - t_end <= src_to + tol and speed_t1 <= c.get('stop_speed_m_s', 0.1))
    return {'value': v, 'bound': timeout + tol, 'pass': bool(ok),
            'detail': {'mode': mode, 'last_frame_s': round(t_rx, 3), 'republish_end_s': round(t_end, 3),
                       'stop_selected_s': None if t_stop is None else round(t_stop, 3),
                       'frames_inside_blackout': len(inside), 'speed_at_last_frame_m_s': round(speed_before, 4),
                       'speed_at_blackout_end_m_s': round(speed_t1, 4)}}


def link_recovery(run, c, ctx):
    d = data(run, ctx)
    t0, t1 = c['window']
    b = c.get('bound', 7.0)
    first = {}
    for name, dr, end in (('operator_to_vehicle', O2V, 'vehicle'), ('vehicle_to_operator', V2O, 'topside')):
        after = [f[0] for f in d.events(RECEIVED, dr, end) if f[0] >= t1]
        first[name] = round(after[0] - t1, 3) if after else None
    joy_after = [r[0] for r in d.joy_veh if r[0] >= t1]
    cmd_after = [r[0] for r in d.joy_cmd if r[0] >= t1]
    resumed = round(joy_after[0] - t1, 3) if joy_after else None
    if None in first.values():
        return {'value': None, 'bound': b, 'pass': False, 'detail': {'first_frame_after_s': first}}
    v = max(first.values())
    ok = v <= b and (not cmd_after or resumed is not None)
    return {'value': v, 'bound': b, 'pass': bool(ok),
            'detail': {'first_frame_after_s': first, 'joystick_resumed_after_s': resumed,
                       'frames_received_after': len([f for f in d.events(RECEIVED) if f[0] >= t1])}}


def task_cross_track_rms(run, c, ctx):
    d = data(run, ctx)
    name = c['task']
    rows = [(t, st) for (t, n, typ, st, *_r) in run.tasks if n == name and typ == TaskStatus.TYPE_PATH]
    start = [t for t, st in rows if st == TaskStatus.STATE_RUNNING]
    if not start:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'path task %r never ran' % name}
    t_start = start[0]
    done = [t for t, st in rows if st == TaskStatus.STATE_DONE and t > t_start]
    before = [p for p in d.paths if p[0] <= t_start + 0.5 and len(p[1]) >= 2]
    after = [p for p in d.paths if p[0] > t_start + 0.5 and len(p[1]) >= 2]
    path = before[-1] if before else (after[0] if after else None)
    if path is None:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no mission path recorded'}
    t0 = t_start + c.get('skip_s', 0.0)
    t1 = done[0] if done else run.truth.t[-1]
    m = (run.truth.t >= t0) & (run.truth.t <= t1)
    pts = np.stack([run.truth.north[m], run.truth.east[m]], axis=1)
    if len(pts) == 0:
        return {'value': None, 'bound': c['bound'], 'pass': False, 'detail': 'no samples in the task'}
    dist = metrics._dist_to_polyline(pts, np.array(path[1]))
    v = round(float(np.sqrt(np.mean(dist ** 2))), 4)
    return {'value': v, 'bound': c['bound'], 'pass': v <= c['bound'] and bool(done),
            'detail': 'max %.3f m over %.0f s%s' % (dist.max(), t1 - t0, '' if done else ' (task not completed)')}


CRITERIA = {
    'task_cross_track_rms': task_cross_track_rms,
    'frames_within_budget': frames_within_budget,
    'frames_rejected': frames_rejected,
    'command_latency': command_latency,
    'joystick_latency': joystick_latency,
    'images_received': images_received,
    'link_loss_stop': link_loss_stop,
    'link_recovery': link_recovery,
}
