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
  criteria         list of {name, kind, bound | expected, ...} (the kinds of analysis.CAPABILITIES)
  faults           optional list of injected faults {kind, target, start_s, duration_s |
                   permanent: true, ...}: checked by the simulator's own loader
                   (hrov_sim/faults.h, `rosrun hrov_sim check_faults FILE`), which run_scenario
                   runs before anything starts

Every number is bounded (hrov_common/limits.h, mirrored by limits.py): initial north/east in
the operating area, depth within the vehicle's depth rating, times in (0, one day], rtf in
[0, 1000], current within 3 m/s, criteria numbers finite. Duplicate keys, unknown keys and
launch_args that sim.launch does not declare are refused; each error names the key, its
value and the bound.
"""
import math
import os
import xml.etree.ElementTree as ET

import yaml

from . import limits as lim, worlds

KEYS = {'description', 'world', 'operator_script', 'initial', 'current', 'max_sim_time_s', 'max_wall_time_s',
        'rtf', 'criteria', 'launch_args', 'record_topics', 'snapshot_times', 'faults'}
# sim.launch arguments that run_scenario sets itself.
RESERVED_ARGS = {'world', 'seed', 'rtf', 'initial_north', 'initial_east', 'initial_depth', 'initial_yaw_deg',
                 'initial_mode', 'script', 'result', 'logbook', 'bag', 'current_ned', 'current_sigma', 'record_topics',
                 'extra_record_topics', 'faults_file', 'tick_profile', 'startup_settle_s'}
MODES = ('AUV-UNT', 'ROV-UNT', 'AUV-T', 'ROV-T')


class ScenarioError(Exception):
    pass


def launch_arg_error(label, name, declared=None):
    """Why name cannot be given to sim.launch by a scenario or the command line, or None."""
    declared = launch_arg_names() if declared is None else declared
    if name in RESERVED_ARGS:
        return '%s is set by run_scenario itself' % label
    if name not in declared:
        return '%s: sim.launch has no such argument (it has: %s)' % (label, ', '.join(sorted(declared - RESERVED_ARGS)))
    return None


def parse_launch_override(text):
    """NAME:=VALUE of run_scenario --launch-arg -> (NAME, VALUE); ScenarioError naming the text."""
    name, sep, value = text.partition(':=')
    if not sep or not name:
        raise ScenarioError('--launch-arg %r: expected NAME:=VALUE (a sim.launch argument)' % text)
    e = launch_arg_error('--launch-arg %s' % name, name)
    if e:
        raise ScenarioError(e)
    return name, value


def scenarios_dir():
    return os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), 'scenarios')


def find_package_path(pkg):
    return worlds.find_package_path(pkg)


def resolve_world(world):
    try:
        return worlds.resolve_world(world)
    except worlds.WorldNotFound as exc:
        raise ScenarioError(str(exc))


def launch_arg_names():
    """The arguments sim.launch declares that a caller may set (those without a fixed value)."""
    path = os.path.join(os.path.dirname(scenarios_dir()), 'launch', 'sim.launch')
    root = ET.parse(path).getroot()
    return {a.get('name') for a in root.iter('arg') if a.get('value') is None}


def _numbers(v, key):
    """(key, number) for every number in a criterion value (lists included)."""
    if isinstance(v, (list, tuple)):
        for i, x in enumerate(v):
            yield from _numbers(x, '%s[%d]' % (key, i))
    elif lim.is_number(v):
        yield key, v


def load(name_or_path):
    path = name_or_path if name_or_path.endswith('.yaml') else os.path.join(scenarios_dir(), name_or_path + '.yaml')
    if not os.path.isfile(path):
        avail = sorted(f[:-5] for f in os.listdir(scenarios_dir()) if f.endswith('.yaml') and not f.endswith('_operator.yaml'))
        raise ScenarioError('scenario %r not found; available: %s' % (name_or_path, ', '.join(avail)))
    try:
        doc = lim.load_yaml(path)
    except lim.DuplicateKeyError as exc:
        raise ScenarioError('%s: %s' % (path, exc))
    except yaml.YAMLError as exc:
        raise ScenarioError('%s: YAML syntax error: %s' % (path, exc))
    except (OSError, ValueError) as exc:
        raise ScenarioError('%s: %s' % (path, exc))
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
    if not isinstance(init, dict):
        errs.append('initial must be a mapping {north, east, depth, yaw_deg, mode}')
        init = {}
    area = lim.AREA_HALF_WIDTH_M
    bounds = {'north': (-area, area, 'm (operating area)'), 'east': (-area, area, 'm (operating area)'),
              'depth': (0.0, lim.DEPTH_RATING_M, 'm (depth rating)'), 'yaw_deg': (-360.0, 360.0, 'deg')}
    for k in init:
        if k not in bounds and k != 'mode':
            errs.append('initial: unknown key %r (north, east, depth, yaw_deg, mode)' % k)
    for k, (lo, hi, unit) in bounds.items():
        e = lim.range_error('initial.' + k, init.get(k, 0.0), lo, hi, unit)
        if e:
            errs.append(e)
    if init.get('mode', 'AUV-T') not in MODES:
        errs.append('initial.mode = %r is not one of %s' % (init.get('mode'), ', '.join(MODES)))
    for k, lo, hi, lo_open, unit in (('max_sim_time_s', 0.0, lim.MAX_DURATION_S, True, 's'),
                                     ('max_wall_time_s', 0.0, lim.MAX_DURATION_S, True, 's'),
                                     ('rtf', 0.0, lim.MAX_REAL_TIME_FACTOR, False, '(0 = as fast as possible)')):
        if k in doc:
            e = lim.range_error(k, doc[k], lo, hi, unit, lo_open)
            if e:
                errs.append(e)
    cur = doc.get('current', {}) or {}
    if not isinstance(cur, dict):
        errs.append('current must be a mapping {mean_ned_m_s, gm_sigma_m_s}')
        cur = {}
    for k in cur:
        if k not in ('mean_ned_m_s', 'gm_sigma_m_s'):
            errs.append('current: unknown key %r (mean_ned_m_s, gm_sigma_m_s)' % k)
    mean = cur.get('mean_ned_m_s', [0.0, 0.0, 0.0])
    if not isinstance(mean, list) or len(mean) != 3:
        errs.append('current.mean_ned_m_s must be a list [north, east, down] (m/s)')
    else:
        for i, v in enumerate(mean):
            e = lim.range_error('current.mean_ned_m_s[%d]' % i, v, -lim.MAX_CURRENT_M_S, lim.MAX_CURRENT_M_S, 'm/s')
            if e:
                errs.append(e)
    e = lim.range_error('current.gm_sigma_m_s', cur.get('gm_sigma_m_s', 0.0), 0.0, lim.MAX_CURRENT_M_S, 'm/s')
    if e:
        errs.append(e)
    la = doc.get('launch_args', {}) or {}
    if not isinstance(la, dict):
        errs.append('launch_args must be a mapping of sim.launch argument names to values')
        la = {}
    declared = launch_arg_names()
    for k, v in la.items():
        e = launch_arg_error('launch_args.%s' % k, k, declared)
        if e:
            errs.append(e)
        if not isinstance(v, (bool, int, float, str)):
            errs.append('launch_args.%s must be a scalar' % k)
    doc['launch_args'] = la
    rt = doc.get('record_topics', []) or []
    if not isinstance(rt, list) or any(not isinstance(t, str) or not t.startswith('/') for t in rt):
        errs.append('record_topics must be a list of absolute topic names')
        rt = []
    doc['record_topics'] = rt
    st = doc.get('snapshot_times', []) or []
    if not isinstance(st, list):
        errs.append('snapshot_times must be a list of simulation times (s)')
        st = []
    for i, v in enumerate(st):
        e = lim.range_error('snapshot_times[%d]' % i, v, 0.0, lim.MAX_DURATION_S, 's')
        if e:
            errs.append(e)
            st = []
            break
    doc['snapshot_times'] = [float(v) for v in st]
    crit = doc.get('criteria', [])
    if not isinstance(crit, list):
        errs.append('criteria must be a list')
        crit = []
    from . import analysis
    kinds = analysis.criteria()
    for i, c in enumerate(crit):
        if not isinstance(c, dict) or 'name' not in c or c.get('kind') not in kinds:
            errs.append('criteria[%d]: needs name and kind (one of %s)' % (i, ', '.join(sorted(kinds))))
            continue
        for k, v in c.items():
            for key, x in _numbers(v, 'criteria[%d].%s' % (i, k)):
                if not math.isfinite(x):
                    errs.append('%s = %g is not finite' % (key, x))
    if errs:
        raise ScenarioError('%s:\n  %s' % (path, '\n  '.join(errs)))
    doc['path'] = path
    doc['name'] = os.path.basename(path)[:-5]
    doc['operator_script'] = os.path.join(os.path.dirname(path), doc['operator_script'])
    if not os.path.isfile(doc['operator_script']):
        raise ScenarioError('%s: operator script %s not found' % (path, doc['operator_script']))
    # The scripted operator reads it with PyYAML (hrov_operator/script.py), which keeps the
    # last of repeated keys silently: refuse them here, before anything starts.
    try:
        lim.load_yaml(doc['operator_script'])
    except (lim.DuplicateKeyError, ValueError) as exc:
        raise ScenarioError('%s: %s' % (doc['operator_script'], exc))
    except yaml.YAMLError:
        pass  # the scripted operator reports syntax errors itself
    doc.setdefault('max_wall_time_s', 1800)
    doc.setdefault('rtf', 0.0)
    init.setdefault('mode', 'AUV-T')
    doc['initial'] = init
    return doc
