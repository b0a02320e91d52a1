"""Success criteria of the obstacle-avoidance scenarios (issue 5). Its kinds are in CRITERIA (the
avoidance capability of analysis.CAPABILITIES); AvoidanceCollector collects its topics in the
one pass over the bag.

  goal_reached           min horizontal distance (truth) to `target` -- a target name of the
                         world (e.g. goal) or [north, east] -- m <= radius_m (default 2.5)
  min_obstacle_distance  min true distance from the vehicle to any obstacle surface (static
                         and moving obstacles at the time of each sample; the simulator's own
                         geometry through `rosrun hrov_sim world_distance`), m >= bound
  method_time            seconds spent in each avoidance method (/hrov/avoidance/status, one
                         per tick); passes when the methods listed in `methods` total at least
                         min_total_s (default 0) and every method of `require` (optional) was used
  emergencies            obstacle emergencies raised (/hrov/alerts of TYPE_OBSTACLE_EMERGENCY):
                         count <= bound, or == expected when given

Where the data come from: run.data['avoidance'] (analysis.load; else the bag run.bag_path read now)
for the avoidance topics, and
the world file (ctx['world_path'], else the criterion's `world`: a name of hrov_sim/worlds or a
path) for the true obstacles.
"""
import math
import os
import subprocess
import tempfile

import numpy as np
from hrov_msgs.msg import Alert

from . import bagreader, worlds

TYPE_OBSTACLE_EMERGENCY = Alert.TYPE_OBSTACLE_EMERGENCY
# vertical_over / vertical_under: the vertical avoidance (hrov_avoidance vertical.h) passing over / under.
METHODS = ('none', 'bk_fuzzy', 'reactive', 'unbounded', 'gradual', 'emergency', 'vertical_over', 'vertical_under')
TOPICS = ('/hrov/avoidance/status', '/hrov/sonar/obstacles', '/hrov/fsm/alert_request')


class AvoidanceCollector:
    """Collects the avoidance topics (bagreader collector); finish() gives the AvoidanceData."""
    topics = TOPICS

    def __init__(self):
        self.status_t, self.method, self.closest, self.yaw_rate_ref, self.section = [], [], [], [], []
        self.active = []
        self.detections = []  # (t, north, east, depth, area_px, distance_m)
        self.det_closest = []  # (t, closest_distance_m)
        self.alert_requests = []  # (t, type, value)

    def add(self, topic, m, _bag_t):
        t = m.header.stamp.to_sec()
        if topic == '/hrov/avoidance/status':
            self.status_t.append(t)
            self.method.append(m.method)
            self.closest.append(m.closest_distance_m)
            self.yaw_rate_ref.append(m.yaw_rate_ref if m.active and not m.yaw_ref_valid else float('nan'))
            self.section.append(m.section)
            self.active.append(bool(m.active))
        elif topic == '/hrov/sonar/obstacles':
            self.det_closest.append((t, m.closest_distance_m))
            for o in m.obstacles:
                if math.isfinite(o.north):
                    self.detections.append((t, o.north, o.east, o.depth, o.area_px, o.distance_m))
        else:
            self.alert_requests.append((t, m.type, m.value))

    def finish(self, _run=None):
        return AvoidanceData(self)


class AvoidanceData:
    """The avoidance topics of a run's bag: status per tick, detections per ping."""

    def __init__(self, col):
        self.section, self.active = col.section, col.active
        self.detections, self.det_closest, self.alert_requests = col.detections, col.det_closest, col.alert_requests
        self.status_t = np.array(col.status_t)
        self.method = np.array(col.method)
        self.closest = np.array(col.closest, dtype=float)
        self.yaw_rate_ref = np.array(col.yaw_rate_ref, dtype=float)
        self._true = {}   # world file -> (distances, names) along the run's ground truth

    def true_distances(self, path, truth):
        """world_distances along the ground truth, computed once per world file (the criterion
        min_obstacle_distance and the figure avoidance_methods.png share it)."""
        if path not in self._true:
            self._true[path] = world_distances(path, truth.t, truth.north, truth.east, truth.depth)
        return self._true[path]

    def method_times(self, dt=None):
        """Seconds per method: each status sample lasts until the next one."""
        out = {k: 0.0 for k in METHODS}
        if len(self.status_t) < 2:
            return out
        d = np.diff(self.status_t)
        d = np.append(d, np.median(d))
        for name in METHODS:
            out[name] = round(float(d[self.method == name].sum()), 2)
        return out


def avoidance_data(run, ctx=None):
    """The run's AvoidanceData: collected in analysis.load's pass, else (a RunData read alone) read now."""
    a = run.data.get('avoidance')
    if a is None:
        col = AvoidanceCollector()
        bagreader.read(run.bag_path, [col])
        a = run.data['avoidance'] = col.finish(run)
    return a


def world_path(ctx, c):
    p = ctx.get('world_path') or c.get('world')
    if not p:
        raise RuntimeError('metrics_avoidance needs the world file (ctx["world_path"] or the criterion key world)')
    return worlds.resolve_world(p)


def world_distances(path, t, north, east, depth):
    """True distance to the closest obstacle surface at each sample (hrov_sim world_distance)."""
    with tempfile.NamedTemporaryFile('w', suffix='.csv', delete=False) as f:
        for row in zip(t, north, east, depth):
            f.write('%.3f,%.4f,%.4f,%.4f\n' % row)
        name = f.name
    try:
        out = subprocess.run(['rosrun', 'hrov_sim', 'world_distance', '--world', path, '--input', name],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, universal_newlines=True, check=False)
    finally:
        os.remove(name)
    if out.returncode != 0:
        raise RuntimeError('world_distance failed: %s' % out.stderr.strip())
    dist, names = [], []
    for line in out.stdout.splitlines():
        parts = line.split(',', 2)
        dist.append(float(parts[1]))
        names.append(parts[2] if len(parts) > 2 else '')
    return np.array(dist), names


def _target(c, ctx):
    tg = c.get('target')
    if isinstance(tg, (list, tuple)) and len(tg) >= 2:
        return float(tg[0]), float(tg[1])
    import yaml
    with open(world_path(ctx, c)) as f:
        w = yaml.safe_load(f)
    for t in w.get('targets', []) or []:
        if t.get('name') == tg:
            return float(t['north']), float(t['east'])
    raise RuntimeError('target %r is neither [north, east] nor a target of the world' % (tg,))


def goal_reached(run, c, ctx):
    radius = c.get('radius_m', 2.5)
    try:
        n, e = _target(c, ctx)
    except (RuntimeError, OSError) as exc:
        return {'value': None, 'bound': radius, 'pass': False, 'detail': str(exc)}
    if len(run.truth.t) == 0:
        return {'value': None, 'bound': radius, 'pass': False, 'detail': 'no ground truth'}
    d = np.hypot(run.truth.north - n, run.truth.east - e)
    i = int(np.argmin(d))
    ok = bool(d[i] <= radius)
    first = float(run.truth.t[np.argmax(d <= radius)]) if ok else None
    return {'value': round(float(d[i]), 3), 'bound': radius, 'pass': ok,
            'detail': {'closest_at_s': round(float(run.truth.t[i]), 2), 'time_to_goal_s': first,
                       'target': [n, e]}}


def min_obstacle_distance(run, c, ctx):
    bound = c['bound']
    try:
        path = world_path(ctx, c)
        tr = run.truth
        d, names = avoidance_data(run, ctx).true_distances(path, tr)
    except (RuntimeError, OSError, worlds.WorldNotFound) as exc:
        return {'value': None, 'bound': bound, 'pass': False, 'detail': str(exc)}
    if len(d) == 0:
        return {'value': None, 'bound': bound, 'pass': False, 'detail': 'no ground truth'}
    i = int(np.argmin(d))
    v = float(d[i])
    return {'value': round(v, 3), 'bound': bound, 'pass': bool(v >= bound),
            'detail': {'obstacle': names[i], 't_s': round(float(tr.t[i]), 2),
                       'north': round(float(tr.north[i]), 2), 'east': round(float(tr.east[i]), 2),
                       'samples_below_1m': int((d < 1.0).sum())}}


def method_time(run, c, ctx):
    try:
        a = avoidance_data(run, ctx)
    except (RuntimeError, OSError) as exc:
        return {'value': None, 'bound': c.get('min_total_s', 0.0), 'pass': False, 'detail': str(exc)}
    times = a.method_times()
    methods = c.get('methods', [m for m in METHODS if m != 'none'])
    total = round(sum(times.get(m, 0.0) for m in methods), 2)
    missing = [m for m in c.get('require', []) if times.get(m, 0.0) <= 0.0]
    ok = len(a.status_t) > 0 and total >= c.get('min_total_s', 0.0) and not missing
    detail = dict(times)
    if missing:
        detail['missing'] = missing
    if len(a.status_t) == 0:
        detail = 'no /hrov/avoidance/status recorded'
    return {'value': total, 'bound': c.get('min_total_s', 0.0), 'pass': bool(ok), 'detail': detail}


def emergencies(run, c, ctx):
    seen, ev = set(), []
    for (t, aid, typ, _text, v) in run.alerts:  # an alert may be republished: count its id once
        if typ == TYPE_OBSTACLE_EMERGENCY and aid not in seen:
            seen.add(aid)
            ev.append({'t_s': round(t, 2), 'distance_m': round(v, 2), 'id': aid})
    n = len(ev)
    if 'expected' in c:
        return {'value': n, 'expected': c['expected'], 'pass': n == c['expected'], 'detail': ev}
    return {'value': n, 'bound': c.get('bound', 0), 'pass': n <= c.get('bound', 0), 'detail': ev}


CRITERIA = {
    'goal_reached': goal_reached,
    'min_obstacle_distance': min_obstacle_distance,
    'method_time': method_time,
    'emergencies': emergencies,
}
