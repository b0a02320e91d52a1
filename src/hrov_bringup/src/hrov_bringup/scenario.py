"""Scenario definitions (hrov_bringup/scenarios/NAME.yaml): loading and validation.

Keys:
  description      free text
  world            a world name (hrov_sim/worlds/NAME.yaml) or a path
  operator_script  the operator script, relative to the scenario file
  initial          {north, east, depth, yaw_deg, mode}
  current          optional {mean_ned_m_s: [n, e, d], gm_sigma_m_s}
  max_sim_time_s   the run fails beyond this simulated time
  max_wall_time_s  and beyond this wall time
  rtf              default real-time factor (0 = as fast as possible; default 0)
  launch_args      optional {name: value} passed to sim.launch as name:=value (e.g. tether: true)
  record_topics    optional list of extra topics recorded in the bag
  snapshot_times   optional list of simulation times (s) for extra snapshots and console
                   screenshots in the report (mode changes and alerts always get one)
  criteria         list of {name, kind, bound | expected, ...} (see metrics.py)
"""
import math
import os

import yaml

KEYS = {'description', 'world', 'operator_script', 'initial', 'current', 'max_sim_time_s', 'max_wall_time_s',
        'rtf', 'criteria', 'launch_args', 'record_topics', 'snapshot_times'}
# sim.launch arguments that run_scenario sets itself.
RESERVED_ARGS = {'world', 'seed', 'rtf', 'initial_north', 'initial_east', 'initial_depth', 'initial_yaw_deg',
                 'initial_mode', 'script', 'result', 'logbook', 'bag', 'current_ned', 'current_sigma', 'record_topics',
                 'extra_record_topics'}
MODES = ('AUV-UNT', 'ROV-UNT', 'AUV-T', 'ROV-T')


def _finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


class ScenarioError(Exception):
    pass


def scenarios_dir():
    return os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), 'scenarios')


def find_package_path(pkg):
    import rospkg
    return rospkg.RosPack().get_path(pkg)


def resolve_world(world):
    if os.path.sep in world or world.endswith('.yaml'):
        path = os.path.abspath(world)
    else:
        path = os.path.join(find_package_path('hrov_sim'), 'worlds', world + '.yaml')
    if not os.path.isfile(path):
        raise ScenarioError('world %r not found (%s)' % (world, path))
    return path


def load(name_or_path):
    path = name_or_path if name_or_path.endswith('.yaml') else os.path.join(scenarios_dir(), name_or_path + '.yaml')
    if not os.path.isfile(path):
        avail = sorted(f[:-5] for f in os.listdir(scenarios_dir()) if f.endswith('.yaml') and not f.endswith('_operator.yaml'))
        raise ScenarioError('scenario %r not found; available: %s' % (name_or_path, ', '.join(avail)))
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError as exc:
        raise ScenarioError('%s: YAML syntax error: %s' % (path, exc))
    errs = []
    if not isinstance(doc, dict):
        raise ScenarioError('%s: must be a mapping' % path)
    for k in doc:
        if k not in KEYS:
            errs.append('unknown key %r' % k)
    for k in ('world', 'operator_script', 'initial', 'max_sim_time_s', 'criteria'):
        if k not in doc:
            errs.append('missing key %r' % k)
    init = doc.get('initial', {}) or {}
    for k in ('north', 'east', 'depth', 'yaw_deg'):
        v = init.get(k, 0.0)
        if not isinstance(v, (int, float)) or not math.isfinite(v):
            errs.append('initial.%s must be a finite number' % k)
    if init.get('mode', 'AUV-T') not in MODES:
        errs.append('initial.mode must be one of %s' % ', '.join(MODES))
    for k in ('max_sim_time_s', 'max_wall_time_s', 'rtf'):
        if k in doc and (not isinstance(doc[k], (int, float)) or doc[k] < 0):
            errs.append('%s must be a number >= 0' % k)
    la = doc.get('launch_args', {}) or {}
    if not isinstance(la, dict):
        errs.append('launch_args must be a mapping of sim.launch argument names to values')
        la = {}
    for k, v in la.items():
        if k in RESERVED_ARGS:
            errs.append('launch_args.%s is set by run_scenario itself' % k)
        if not isinstance(v, (bool, int, float, str)):
            errs.append('launch_args.%s must be a scalar' % k)
    doc['launch_args'] = la
    rt = doc.get('record_topics', []) or []
    if not isinstance(rt, list) or any(not isinstance(t, str) or not t.startswith('/') for t in rt):
        errs.append('record_topics must be a list of absolute topic names')
        rt = []
    doc['record_topics'] = rt
    st = doc.get('snapshot_times', []) or []
    if not isinstance(st, list) or any(not _finite(v) or v < 0 for v in st):
        errs.append('snapshot_times must be a list of simulation times >= 0 (s)')
        st = []
    doc['snapshot_times'] = [float(v) for v in st]
    crit = doc.get('criteria', [])
    if not isinstance(crit, list):
        errs.append('criteria must be a list')
        crit = []
    from . import metrics
    metrics.load_extensions()
    for i, c in enumerate(crit):
        if not isinstance(c, dict) or 'name' not in c or c.get('kind') not in metrics.CRITERIA:
            errs.append('criteria[%d]: needs name and kind (one of %s)' % (i, ', '.join(sorted(metrics.CRITERIA))))
    if errs:
        raise ScenarioError('%s:\n  %s' % (path, '\n  '.join(errs)))
    doc['path'] = path
    doc['name'] = os.path.basename(path)[:-5]
    doc['operator_script'] = os.path.join(os.path.dirname(path), doc['operator_script'])
    if not os.path.isfile(doc['operator_script']):
        raise ScenarioError('%s: operator script %s not found' % (path, doc['operator_script']))
    doc.setdefault('max_wall_time_s', 1800)
    doc.setdefault('rtf', 0.0)
    init.setdefault('mode', 'AUV-T')
    doc['initial'] = init
    return doc
